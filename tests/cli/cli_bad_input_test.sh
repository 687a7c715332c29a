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

# Held labels and contexts: an empty label is an error, a context must be the episode's.
expect_error empty_held_synth "--held: empty ('none' is the word" synth --held "" --objects laptop
expect_error empty_held_run "--held: empty ('none' is the word" run --held "" --steps 1 --out "$tmp/out"
expect_error empty_held_render "--held: empty" render --scene books --held "" --frames 1 --out "$tmp/out"
"$semsafe" synth --held knife --objects books,table --out "$tmp/knife.json" >/dev/null 2>&1
"$semsafe" synth --held "cup of water" --objects stove,sink --out "$tmp/kitchen.json" >/dev/null 2>&1
"$semsafe" synth --held "cup of water" --objects books --out "$tmp/books_only.json" >/dev/null 2>&1
expect_error context_other_held "knife.json: held: the context is for 'knife'" \
  run --scene books --held "cup of water" --context "$tmp/knife.json" --steps 1 --out "$tmp/out"
expect_error context_other_scene "kitchen.json: names none of the scene's objects" \
  run --scene books --held "cup of water" --context "$tmp/kitchen.json" --steps 1 --out "$tmp/out"
# A context that leaves out a scene object: a warned, counted conservative default, in the summary and the step log.
if "$semsafe" run --scene books --held "cup of water" --context "$tmp/books_only.json" --steps 2 --out "$tmp/partial" \
     >/dev/null 2>&1 && grep -q '"context_defaults": 1' "$tmp/partial/summary.json" &&
   head -1 "$tmp/partial/steps.jsonl" | grep -q "no entry for scene object 'table'"; then passed=$((passed + 1))
else failed=$((failed + 1)); echo "FAIL context default not reported: $(grep -A3 warnings "$tmp/partial/summary.json")"; fi

# A model that answered nothing: every decision a fallback is an error unless --allow-fallback.
# (Loopback port 9: nothing listens, every request is refused at once.)
cat >"$tmp/dead_llm.json" <<'JSON'
{"backend": "openai", "votes": 1, "answer_retries": 0,
 "openai": {"base_url": "http://127.0.0.1:9/v1", "model": "m", "api_key_env": "SEMSAFE_TEST_KEY",
            "connect_timeout_ms": 200, "request_timeout_ms": 500, "max_retries": 0, "backoff_initial_ms": 1, "backoff_max_ms": 1}}
JSON
SEMSAFE_TEST_KEY=k "$semsafe" synth --config "$tmp/dead_llm.json" --held "cup of water" --objects laptop \
  --out "$tmp/dead_ctx.json" >/dev/null 2>"$tmp/stderr"; rc=$?
if [ "$rc" -eq 1 ] && tail -1 "$tmp/stderr" | grep -q "every one of 14 decisions is a conservative fallback" &&
   [ ! -e "$tmp/dead_ctx.json" ]; then passed=$((passed + 1))
else failed=$((failed + 1)); echo "FAIL all-fallback synth: rc=$rc $(tail -1 "$tmp/stderr")"; fi
if SEMSAFE_TEST_KEY=k "$semsafe" synth --config "$tmp/dead_llm.json" --held "cup of water" --objects laptop \
     --allow-fallback >/dev/null 2>&1; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL --allow-fallback"; fi

# Usage errors exit 2, run errors 1; --version and --help exit 0.
"$semsafe" run --steps -5 --out "$tmp/out" >/dev/null 2>&1; rc=$?
if [ "$rc" -eq 2 ] && [ ! -e "$tmp/out" ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL --steps -5: rc=$rc"; fi
"$semsafe" bench table2 --jobs 0 --out "$tmp/out" >/dev/null 2>&1; rc=$?
if [ "$rc" -eq 2 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL --jobs 0: rc=$rc"; fi
"$semsafe" video --episode "$tmp/partial" --every 0 --out "$tmp/v.mp4" >/dev/null 2>"$tmp/stderr"; rc=$?
if [ "$rc" -eq 2 ] && [ "$(wc -c <"$tmp/stderr")" -lt 200 ]; then passed=$((passed + 1))
else failed=$((failed + 1)); echo "FAIL --every 0: rc=$rc $(cat "$tmp/stderr")"; fi
"$semsafe" render --scene "$tmp/absent.json" --frames 1 --out "$tmp/out" >/dev/null 2>&1; rc=$?
if [ "$rc" -eq 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL run error exit: rc=$rc"; fi
if [ "$("$semsafe" --version)" = "semsafe $(sed -n 's/^project(semsafe VERSION \([0-9.]*\).*/\1/p' "$(dirname "$0")/../../CMakeLists.txt")" ]; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL --version: $("$semsafe" --version)"; fi

if "$semsafe" --help | grep -q render; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL help lists render"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
