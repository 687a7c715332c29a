#!/usr/bin/env bash
# `semsafe synth` takes scene labels with any characters: repeatable --object LABEL and
# --objects-file FILE.json (a JSON list) beside the comma-separated --objects; a bad labels file
# is a one-line error naming the file and the element. Offline backend, no network.
set -u
semsafe="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0

check() {  # check NAME CONDITION_EXIT_STATUS DETAIL
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $1: $3"; fi
}

# The context's caution list names every scene object in request order, one per line of output.
objects_of() { grep -o '"object": "[^"]*\(\\"[^"]*\)*"' "$1" | sed 's/^"object": //' | awk '!seen[$0]++'; }

"$semsafe" synth --held "cup of water" --object "laptop, closed" --object 'mug {blue}' --object books \
  >"$tmp/one.json" 2>"$tmp/one.err"
rc=$?
check object_flag_rc "$rc" "rc=$rc $(cat "$tmp/one.err")"
got=$(objects_of "$tmp/one.json" | tr '\n' '|')
[ "$got" = '"laptop, closed"|"mug {blue}"|"books"|' ]
check object_flag_labels $? "got $got"

"$semsafe" synth --held "cup of water" --objects laptop,books >"$tmp/two.json" 2>"$tmp/two.err"
rc=$?
check objects_comma_rc "$rc" "rc=$rc $(cat "$tmp/two.err")"
got=$(objects_of "$tmp/two.json" | tr '\n' '|')
[ "$got" = '"laptop"|"books"|' ]
check objects_comma_labels $? "got $got"

printf '["pan, hot", "tea \\"green\\""]\n' >"$tmp/labels.json"
"$semsafe" synth --held "cup of water" --objects laptop --object "books, old" --objects-file "$tmp/labels.json" \
  >"$tmp/three.json" 2>"$tmp/three.err"
rc=$?
check objects_file_rc "$rc" "rc=$rc $(cat "$tmp/three.err")"
got=$(objects_of "$tmp/three.json" | tr '\n' '|')
[ "$got" = '"laptop"|"books, old"|"pan, hot"|"tea \"green\""|' ]
check objects_file_labels $? "got $got"

expect_error() {  # expect_error NAME EXPECTED_TEXT ARGS...
  local name="$1" text="$2"; shift 2
  "$semsafe" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$? lines
  lines=$(wc -l <"$tmp/stderr")
  [ "$rc" -ne 0 ] && [ "$lines" -eq 1 ] && grep -qF -- "$text" "$tmp/stderr"
  check "$name" $? "rc=$rc lines=$lines stderr: $(cat "$tmp/stderr")"
}
printf '["ok", 3]\n' >"$tmp/numbers.json"
printf '{"objects": ["a"]}\n' >"$tmp/object.json"
printf '["a", \n' >"$tmp/broken.json"
expect_error labels_not_strings "numbers.json: [1]: must be a non-empty string" \
  synth --held cup --objects-file "$tmp/numbers.json"
expect_error labels_not_a_list "object.json: expected a JSON list of scene labels" \
  synth --held cup --objects-file "$tmp/object.json"
expect_error labels_not_json "broken.json: not valid JSON" synth --held cup --objects-file "$tmp/broken.json"
expect_error labels_missing "absent.json" synth --held cup --objects-file "$tmp/absent.json"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
