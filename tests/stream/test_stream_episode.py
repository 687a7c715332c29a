"""`semsafe run --operator stream` driven from another process (issue 15 item 2): the replies carry
certified commands; when the driving process is killed the episode decelerates to rest within the
FR3's acceleration limit, says why in the step log and the summary, and exits 0.

Needs SEMSAFE_BIN (the semsafe executable) and SEMSAFE_DATA_DIR, as ctest sets them."""

import json
import os
import signal
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
DQ_MAX = [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26]
DDQ_MAX = 10.0   # rad/s^2, every joint (fr3_facts §2.1)
STEPS = 300
COMMANDS_BEFORE_KILL = 40


@pytest.fixture
def episode(tmp_path):
    semsafe = os.environ.get("SEMSAFE_BIN")
    if not semsafe:
        pytest.fail("SEMSAFE_BIN is not set (the path of the semsafe executable)")
    endpoint = "ipc://" + str(tmp_path / "s.sock")
    out = tmp_path / "out"
    run = subprocess.Popen(
        [semsafe, "run", "--operator", "stream", "--stream-endpoint", endpoint, "--steps", str(STEPS),
         "--scene", "laptop_books", "--held", "cup of water", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = subprocess.Popen([sys.executable, os.path.join(HERE, "drive_episode.py"), endpoint],
                              stdout=subprocess.PIPE, text=True)
    replies = []
    try:
        for line in client.stdout:
            replies.append(json.loads(line))
            if sum(r["accepted"] for r in replies) == COMMANDS_BEFORE_KILL:
                break
        client.send_signal(signal.SIGKILL)   # the client dies mid-stream, without a word
        client.wait(timeout=10)
        stdout, stderr = run.communicate(timeout=120)
    finally:
        for p in (client, run):
            if p.poll() is None:
                p.kill()
                p.wait()
    return {"replies": replies, "rc": run.returncode, "stdout": stdout, "stderr": stderr, "out": out}


def test_a_streamed_episode_answers_with_certified_commands_and_stops_safely_when_the_client_dies(episode):
    assert episode["rc"] == 0, episode["stderr"]
    # The first command may be refused as stale on a busy machine (the episode took longer than
    # max_age_s from binding to its first step); nothing else may be refused.
    replies = [r for r in episode["replies"] if r["accepted"]]
    stale = [r for r in episode["replies"] if not r["accepted"]]
    assert all(r["error"] == "stale" and r["seq"] <= len(stale) for r in stale), stale
    assert len(replies) == COMMANDS_BEFORE_KILL

    # Every command was answered after its step, in order, with what the filter made of it.
    for k, r in enumerate(replies):
        assert r["v"] == 1
        assert r["seq"] == len(stale) + k + 1 and r["step"] == replies[0]["step"] + k
        assert r["status"] in ("certified", "relaxed") and r["enforced"] is True, r
        assert len(r["u_sent"]) == 7 and all(abs(u) <= m for u, m in zip(r["u_sent"], DQ_MAX))
        assert set(r["h_min"]) == {"sem", "env", "self", "lim"}
        assert all(h is None or h > 0 for h in r["h_min"].values()), r["h_min"]
    assert any(abs(u) > 0.01 for u in replies[-1]["u_sent"]), "the client's twist moved the arm"

    rows = [json.loads(line) for line in open(episode["out"] / "steps.jsonl")]
    assert len(rows) == STEPS
    # The step log's certified command is what the client was told.
    for r in replies:
        assert rows[r["step"]]["u_cert"] == pytest.approx(r["u_sent"], abs=1e-12)
        assert rows[r["step"]]["operator_stop"] is None
    # After the client died: every later step is a stop, with the reason in the log. A REQ client
    # has at most one command in flight, so the episode may have used one more than we read.
    # (Every row has "operator_stop": null, or the reason the step stopped.)
    first_stop = next(i for i in range(replies[-1]["step"] + 1, STEPS) if rows[i]["operator_stop"])
    in_flight = first_stop - replies[-1]["step"] - 1
    assert in_flight in (0, 1)
    last = first_stop - 1
    stopped = rows[first_stop:]
    assert all("no valid command" in (row["operator_stop"] or "") for row in stopped), stopped[0]
    # ... decelerating within the FR3's acceleration limit to rest, and staying there. The loop's
    # stop ramp passes through the filter, whose rotation cost for the cup still corrects the wrist
    # a little: the certified speed falls steadily (not in one step) to zero.
    dt = 1.0 / 45.0
    previous = rows[last]["u_cert"]
    for row in stopped:
        u = row["u_cert"]
        assert all(abs(u[j] - previous[j]) <= DDQ_MAX * dt * (1 + 1e-6) for j in range(7)), (previous, u)
        assert max(map(abs, u)) <= max(map(abs, previous)) + 1e-6, "never speeding up while stopping"
        previous = u
    assert max(max(map(abs, row["u_cert"])) for row in stopped[-50:]) < 1e-3
    assert max(abs(v) for v in stopped[-1]["dq"]) < 1e-3, "the arm itself is at rest"

    summary = json.load(open(episode["out"] / "summary.json"))
    s = summary["stream"]
    assert s["accepted"] == COMMANDS_BEFORE_KILL + in_flight
    assert s["timeouts"] == 1 and s["rejected"] == 0 and s["stale"] == len(stale)
    assert s["steps_without_command"] == STEPS - first_stop
    assert "no valid command" in s["last_stop_reason"]
    assert any(w.startswith("stream: 1 timeouts") for w in summary["warnings"]), summary["warnings"]
    assert summary["violations"]["any"] == 0
    assert "no valid command within" in episode["stderr"], "the log says why it stopped"


def run_semsafe(*args):
    return subprocess.run([os.environ["SEMSAFE_BIN"], "run", *args], capture_output=True, text=True, timeout=120)


def test_bad_stream_settings_are_one_line_errors_before_anything_moves(tmp_path):
    r = run_semsafe("--operator", "stream", "--stream-endpoint", "udp://x", "--steps", "5", "--out", str(tmp_path / "a"))
    assert r.returncode != 0
    assert "--stream-endpoint: endpoint: 'udp://x' is neither ipc://PATH nor tcp://HOST:PORT" in r.stderr, r.stderr
    r = run_semsafe("--stream-endpoint", "ipc:///tmp/x.sock", "--steps", "5", "--out", str(tmp_path / "b"))
    assert r.returncode != 0 and "--stream-endpoint needs --operator stream" in r.stderr, r.stderr
    config = tmp_path / "run.json"
    config.write_text('{"episode": {"operator": "stream"}, "stream": {"timeout_s": -1}}')
    r = run_semsafe("--config", str(config), "--steps", "5", "--out", str(tmp_path / "c"))
    assert r.returncode != 0
    assert str(config) + ": stream: timeout_s: must be a finite positive number of seconds" in r.stderr, r.stderr


def test_an_endpoint_another_episode_listens_on_is_refused(tmp_path):
    import zmq
    endpoint = "ipc://" + str(tmp_path / "busy.sock")
    other = zmq.Context.instance().socket(zmq.REP)
    other.bind(endpoint)
    try:
        r = run_semsafe("--operator", "stream", "--stream-endpoint", endpoint, "--steps", "5", "--out", str(tmp_path / "o"))
    finally:
        other.close(linger=0)
    assert r.returncode != 0
    assert "another process is listening there" in r.stderr, r.stderr
    assert not (tmp_path / "o" / "summary.json").exists()
