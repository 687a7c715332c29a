#!/usr/bin/env bash
# Each case: the command must exit non-zero, print exactly one line on stderr that contains the
# expected text, and leave no output directory behind.
set -u
semsafe="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0

expect_error() {  # expect_error NAME EXPECTED_TEXT ARGS...
  local name="$1" text="$2"; shift 2
  "$semsafe" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$? lines
  lines=$(wc -l <"$tmp/stderr")
  if [ "$rc" -ne 0 ] && [ "$lines" -eq 1 ] && grep -qF -- "$text" "$tmp/stderr" && [ ! -e "$tmp/out" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $name: rc=$rc lines=$lines stderr: $(cat "$tmp/stderr")"
  fi
  rm -rf "$tmp/out"
}

echo '{"name": "broken", "objects": [' >"$tmp/malformed.json"
echo '{"name": "x", "objects": [{"name": "a", "label": "a", "parts": [{"type": "box", "size": [1,1,1]}]}]}' >"$tmp/nopos.json"

expect_error unknown_scene "unknown scene 'atlantis'" render --scene atlantis --frames 1 --out "$tmp/out"
expect_error malformed_scene "malformed.json: not valid JSON" render --scene "$tmp/malformed.json" --frames 1 --out "$tmp/out"
expect_error missing_field "missing field 'pos'" render --scene "$tmp/nopos.json" --frames 1 --out "$tmp/out"
expect_error missing_scene_file "cannot open" render --scene "$tmp/absent.json" --frames 1 --out "$tmp/out"
expect_error unknown_held "unknown held object 'teapot'" render --scene books --held teapot --frames 1 --out "$tmp/out"
expect_error zero_frames "frames" render --scene books --frames 0 --out "$tmp/out"
expect_error unknown_subcommand "" dance

# The sim-to-real switch: configuration errors stop `semsafe run` before a backend is created.
echo '{"robot": {"backend": "franka", "robot_ip": "192.0.2.1"}}' >"$tmp/franka.json"
echo '{"pipeline": {"envelopes": "map"}}' >"$tmp/map_without_dir.json"
echo '{"robot": {"backend": "mujoco"}, "filter": ' >"$tmp/broken_run.json"
expect_error unknown_backend "unknown backend 'kuka'" run --backend kuka --out "$tmp/out"
expect_error franka_without_ip "needs 'robot_ip'" run --backend franka --out "$tmp/out"
# Without libfranka: "not part of this build"; with it, the unreachable TEST-NET address fails.
expect_error franka_backend "franka" run --config "$tmp/franka.json" --steps 1 --out "$tmp/out"
expect_error map_without_dir "needs 'map_dir'" run --config "$tmp/map_without_dir.json" --out "$tmp/out"
expect_error broken_run_config "broken_run.json: not valid JSON" run --config "$tmp/broken_run.json" --out "$tmp/out"
expect_error unknown_operator "unknown operator 'ghost'" run --operator ghost --steps 1 --out "$tmp/out"
echo '{"episode": {"log_steps": false}}' >"$tmp/no_log.json"
expect_error video_not_mp4 ".mp4" run --steps 1 --video "$tmp/v.avi" --out "$tmp/out"
expect_error video_without_log "--video needs the step log" run --config "$tmp/no_log.json" --video "$tmp/v.mp4" --out "$tmp/out"

if "$semsafe" --help | grep -q render; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL help lists render"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
