#!/usr/bin/env bash
# package_install_test.sh BUILD_DIR CONSUMER_SRC GENERATOR CC CXX [LAUNCHER]
# Installs BUILD_DIR into a temporary prefix, moves the prefix, then checks: the package's files
# are where find_package and the code's include paths expect them and name no build or source
# path; the installed CLI finds the installed data by itself; the consumer example configures,
# builds and certifies a command against the moved prefix; a wrong data folder is one line naming it.
set -u
build="$1" consumer="$2" generator="$3" cc="$4" cxx="$5" launcher="${6:-}"
source_dir=$(cd "$consumer/../../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL $*"; }

if ! cmake --install "$build" --prefix "$tmp/staged" >"$tmp/install.log" 2>&1; then
  echo "FAIL install: $(tail -3 "$tmp/install.log")"
  echo "0 passed, 1 failed"
  exit 1
fi
# Moved after installing: nothing may depend on the prefix given to cmake --install.
mv "$tmp/staged" "$tmp/prefix"
p="$tmp/prefix"

for f in lib/cmake/semsafe/semsafeConfig.cmake lib/cmake/semsafe/semsafeConfigVersion.cmake \
         lib/cmake/semsafe/semsafeTargets.cmake lib/libsemsafe_filter.a lib/libsemsafe_runner.a bin/semsafe \
         include/semsafe/filter/safety_filter.h include/semsafe/core/data_dir.h include/semsafe/robot/robot_backend.h \
         include/semsafe/llm/context/semantic_context.h include/semsafe/bench/runner/ground_truth_objects.h \
         share/semsafe/scenes/laptop_books.json share/semsafe/models/fr3.xml share/semsafe/models/held_objects.json \
         share/semsafe/llm/data/constraints.jsonl share/semsafe/bench/configs/table2.json; do
  if [ -e "$p/$f" ]; then ok; else fail "installed file missing: $f"; fi
done
if [ -e "$p/include/semsafe/cli" ]; then fail "the CLI's internal headers are installed"; else ok; fi
if grep -lF -e "$source_dir" -e "$(cd "$build" && pwd)" "$p"/lib/cmake/semsafe/*.cmake >"$tmp/abs.txt"; then
  fail "package files name the source or build tree: $(tr '\n' ' ' <"$tmp/abs.txt")"
else ok; fi

# The installed CLI, without SEMSAFE_DATA_DIR and from elsewhere, on a scene that exists only in
# the installed data: it can only have found it beside itself.
cp "$p/share/semsafe/scenes/laptop_books.json" "$p/share/semsafe/scenes/package_probe.json"
if [ -e "$source_dir/scenes/package_probe.json" ]; then fail "the probe scene exists in the source tree"; fi
if (cd "$tmp" && env -u SEMSAFE_DATA_DIR "$p/bin/semsafe" run --scene package_probe --held "cup of water" --steps 3 \
      --out "$tmp/run" >"$tmp/run.out" 2>"$tmp/run.err") && [ -s "$tmp/run/summary.json" ]; then ok
else fail "installed CLI on installed data: $(cat "$tmp/run.err")"; fi

# The consumer, configured and built outside the source tree against the moved prefix.
args=(-G "$generator" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$p" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx")
[ -n "$launcher" ] && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
if cmake -S "$consumer" -B "$tmp/consumer" "${args[@]}" >"$tmp/configure.log" 2>&1 &&
   cmake --build "$tmp/consumer" >"$tmp/build.log" 2>&1; then ok
else
  fail "consumer configure/build: $(grep -h -m3 -A3 -i 'error' "$tmp/configure.log" "$tmp/build.log")"
  echo "$passed passed, $failed failed"
  exit 1
fi

expect_line() {  # expect_line FILE REGEX WHAT
  if grep -qE -- "$2" "$1"; then ok; else fail "consumer $3: $(cat "$1")"; fi
}
if SEMSAFE_DATA_DIR="$p/share/semsafe" "$tmp/consumer/semsafe_consumer" >"$tmp/consumer.out" 2>"$tmp/consumer.err"; then ok
else fail "consumer run: $(cat "$tmp/consumer.err")"; fi
expect_line "$tmp/consumer.out" "^consumer: data $p/share/semsafe \(SEMSAFE_DATA_DIR\)$" "data folder"
expect_line "$tmp/consumer.out" "^consumer: groups [1-9][0-9]*$" "barrier groups"
expect_line "$tmp/consumer.out" "^consumer: status certified$" "status"
expect_line "$tmp/consumer.out" "^consumer: min_h [0-9]+\.[0-9]+$" "smallest h (positive: the start is safe)"

# A data folder without scenes: exit 1 and one line that says where it looked.
mkdir "$tmp/empty"
SEMSAFE_DATA_DIR="$tmp/empty" "$tmp/consumer/semsafe_consumer" >/dev/null 2>"$tmp/empty.err"
rc=$?
if [ "$rc" -eq 1 ] && [ "$(wc -l <"$tmp/empty.err")" -eq 1 ] && grep -qF "no scenes in $tmp/empty/scenes" "$tmp/empty.err"; then ok
else fail "wrong data folder: rc=$rc stderr: $(cat "$tmp/empty.err")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
