"""The Python stream client against a stand-in REP server: what it puts on the wire (protocol v1,
src/stream/PROTOCOL.md) and how it behaves when no reply comes."""

import json
import os
import sys
import threading
import time

import pytest
import zmq

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src", "python"))
from semsafe.stream import StreamClient, StreamTimeout  # noqa: E402


class EchoServer:
    """Answers each request with {"echo": <the parsed request>}, after delay_s."""

    def __init__(self, endpoint, delay_s=0.0):
        self.socket = zmq.Context.instance().socket(zmq.REP)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.bind(endpoint)
        self.delay_s = delay_s
        self.received = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.running = True
        self.thread.start()

    def _serve(self):
        while self.running:
            if not self.socket.poll(20):
                continue
            text = self.socket.recv_string()
            self.received.append(text)
            time.sleep(self.delay_s)
            self.socket.send_string(json.dumps({"echo": json.loads(text)}))

    def close(self):
        self.running = False
        self.thread.join()
        self.socket.close(linger=0)


@pytest.fixture
def endpoint(tmp_path):
    return "ipc://" + str(tmp_path / "s.sock")


def test_a_twist_goes_out_as_protocol_v1_with_rising_seq_and_a_monotonic_stamp(endpoint):
    server = EchoServer(endpoint)
    try:
        with StreamClient(endpoint, timeout_s=2) as c:
            before = time.monotonic()
            first = c.send_twist([0.1, 0, -0.2], [0, 0, 0.3])["echo"]
            second = c.send_dq([0.1] * 7)["echo"]
            third = c.send_stop("done")["echo"]
        assert set(first) == {"v", "seq", "t_send_s", "twist"}
        assert first["v"] == 1
        assert first["twist"] == [0.1, 0, -0.2, 0, 0, 0.3]
        assert before <= first["t_send_s"] <= time.monotonic()
        assert second["seq"] == first["seq"] + 1 and third["seq"] == second["seq"] + 1
        assert second["dq"] == [0.1] * 7
        assert third["stop"] == "done"
    finally:
        server.close()


def test_wrong_lengths_and_non_finite_values_are_caught_before_sending(endpoint):
    server = EchoServer(endpoint)
    try:
        with StreamClient(endpoint, timeout_s=2) as c:
            with pytest.raises(ValueError, match="7 joint velocities"):
                c.send_dq([0.0] * 6)
            with pytest.raises(ValueError, match="non-finite"):
                c.send_twist([float("nan"), 0, 0])
        assert server.received == []
    finally:
        server.close()


def test_no_reply_raises_a_timeout_and_the_client_can_send_again(endpoint):
    server = EchoServer(endpoint, delay_s=0.3)
    try:
        with StreamClient(endpoint, timeout_s=0.1) as c:
            with pytest.raises(StreamTimeout, match="within 0.1 s"):
                c.send_twist([0, 0, 0])
            server.delay_s = 0.0   # the late reply goes to the closed socket, the next one to us
            c.timeout_s = 2.0
            assert c.send_twist([0, 0, 0])["echo"]["seq"] == 2
    finally:
        server.close()


def test_waiting_for_an_episode_that_never_listens_times_out(endpoint):
    with pytest.raises(StreamTimeout, match="no episode listening"):
        StreamClient(endpoint, connect_timeout_s=0.1)


def test_waiting_for_the_episode_returns_once_it_listens(endpoint):
    late = threading.Timer(0.2, lambda: holder.append(EchoServer(endpoint)))
    holder = []
    late.start()
    try:
        with StreamClient(endpoint, timeout_s=2, connect_timeout_s=5) as c:
            assert c.send_twist([0, 0, 0])["echo"]["seq"] == 1
    finally:
        late.join()
        for s in holder:
            s.close()
