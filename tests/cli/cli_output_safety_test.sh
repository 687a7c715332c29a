#!/usr/bin/env bash
# Nothing a user owns is ever deleted or overwritten: every command that writes puts its output only
# into a folder that is new, empty or its own (or a file that does not exist, unless --overwrite),
# one process at a time; a killed run's temporaries are removed by the next run.
set -u
semsafe="$1"
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL $*"; }

# refuses NAME TARGET ARGS...: TARGET holds a user file; the command must exit non-zero with one
# line on stderr naming TARGET, and the user file must survive unchanged.
refuses() {
  local name="$1" target="$2"; shift 2
  "$semsafe" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" -ne 0 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && grep -qF -- "$target" "$tmp/stderr" &&
     [ "$(cat "$target/user.txt" 2>/dev/null || cat "$target" 2>/dev/null)" = "mine" ]; then ok
  else fail "$name: rc=$rc stderr: $(cat "$tmp/stderr")"; fi
}
user_dir() { mkdir -p "$1" && echo mine >"$1/user.txt"; }
user_file() { echo mine >"$1"; }

# One short episode for video (and its folder for reuse checks).
"$semsafe" run --scene books --held "cup of water" --steps 3 --out "$tmp/ep" >/dev/null 2>&1 || fail "setup run"

user_dir "$tmp/u_render"; refuses render "$tmp/u_render" render --scene books --frames 1 --width 32 --height 32 --out "$tmp/u_render"
user_dir "$tmp/u_map";    refuses map "$tmp/u_map" map --scene books --frames 1 --width 32 --height 32 --out "$tmp/u_map"
user_dir "$tmp/u_run";    refuses run "$tmp/u_run" run --scene books --steps 2 --out "$tmp/u_run"
user_dir "$tmp/u_bench";  refuses bench "$tmp/u_bench" bench table2 --quick --out "$tmp/u_bench"
user_dir "$tmp/u_merge";  refuses merge "$tmp/u_merge" bench merge "$tmp/ep" --out "$tmp/u_merge"
user_dir "$tmp/u_eval";   refuses eval-synth "$tmp/u_eval" eval-synth --out "$tmp/u_eval"
user_file "$tmp/v.mp4";   refuses video "$tmp/v.mp4" video --episode "$tmp/ep" --every 100 --out "$tmp/v.mp4"
user_file "$tmp/rv.mp4";  refuses run_video "$tmp/rv.mp4" run --scene books --steps 2 --video "$tmp/rv.mp4" --out "$tmp/rv_ep"
user_file "$tmp/c.json";  refuses synth "$tmp/c.json" synth --held "cup of water" --objects laptop --out "$tmp/c.json"
user_file "$tmp/t1.md";   refuses table1 "$tmp/t1.md" bench table1 --out "$tmp/t1.md"
user_file "$tmp/plain";   refuses render_onto_file "$tmp/plain" render --scene books --frames 1 --out "$tmp/plain"

# --out . in a folder of the user's: refused, and the folder keeps everything.
mkdir -p "$tmp/cwd" && echo mine >"$tmp/cwd/user.txt"
(cd "$tmp/cwd" && "$semsafe" render --scene books --frames 1 --width 32 --height 32 --out . >/dev/null 2>&1)
if [ $? -ne 0 ] && [ "$(cat "$tmp/cwd/user.txt")" = "mine" ] && [ "$(ls -A "$tmp/cwd" | wc -l)" -eq 1 ]; then ok
else fail "render --out . touched the current folder: $(ls -A "$tmp/cwd")"; fi

# A folder of the same command and settings is taken again; other settings are refused.
if "$semsafe" render --scene books --frames 1 --width 32 --height 32 --out "$tmp/r" >/dev/null 2>&1 &&
   "$semsafe" render --scene books --frames 1 --width 32 --height 32 --out "$tmp/r" >/dev/null 2>&1; then ok
else fail "render again with the same settings"; fi
if ! "$semsafe" render --scene books --frames 2 --width 32 --height 32 --out "$tmp/r" 2>"$tmp/stderr" >/dev/null &&
   grep -q "other settings" "$tmp/stderr"; then ok; else fail "render with other settings: $(cat "$tmp/stderr")"; fi
if ! "$semsafe" map --scene books --frames 1 --out "$tmp/r" 2>"$tmp/stderr" >/dev/null &&
   grep -q 'made by `semsafe render`' "$tmp/stderr"; then ok; else fail "map into render's folder: $(cat "$tmp/stderr")"; fi
# --overwrite replaces a file when the user asks for it.
if "$semsafe" synth --held "cup of water" --objects laptop --out "$tmp/c.json" --overwrite >/dev/null 2>&1 &&
   grep -q '"held"' "$tmp/c.json"; then ok; else fail "synth --overwrite"; fi

# No default writes into the committed results/: bench and table1 need --out.
for args in "bench table2 --quick" "bench table1" "bench all --quick"; do
  # shellcheck disable=SC2086
  if ! "$semsafe" $args >/dev/null 2>"$tmp/stderr" && grep -q -- "--out" "$tmp/stderr"; then ok
  else fail "$args without --out: $(cat "$tmp/stderr")"; fi
done

# A killed run leaves a temporary; the next run of the same command removes it, and a second
# process on a folder in use is refused with the holder's pid.
run_long=(run --scene books --steps 200000 --out "$tmp/k")
wait_for() { for _ in $(seq 1 200); do eval "$1" && return 0; sleep 0.1; done; return 1; }
"$semsafe" "${run_long[@]}" >/dev/null 2>&1 & first=$!; pids+=("$first")
if wait_for "ls $tmp/k/steps.jsonl.tmp.$first >/dev/null 2>&1"; then ok; else fail "no step-log temporary appeared"; fi
kill -9 "$first"; wait "$first" 2>/dev/null
"$semsafe" "${run_long[@]}" >/dev/null 2>"$tmp/second.err" & second=$!; pids+=("$second")
if wait_for "grep -q 'removed 1 temporary' $tmp/second.err" && [ ! -e "$tmp/k/steps.jsonl.tmp.$first" ]; then ok
else fail "the killed run's temporary was not removed: $(cat "$tmp/second.err"; ls "$tmp/k")"; fi
"$semsafe" "${run_long[@]}" >/dev/null 2>"$tmp/third.err"
if [ $? -ne 0 ] && grep -q "in use by another semsafe process (pid $second)" "$tmp/third.err"; then ok
else fail "a second process on the same --out: $(cat "$tmp/third.err")"; fi
kill -9 "$second"; wait "$second" 2>/dev/null

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
