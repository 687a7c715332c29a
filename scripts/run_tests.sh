#!/usr/bin/env bash
# README command 2: installs the dependencies, builds, and runs the whole test suite (ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${SEMSAFE_JOBS:-$(nproc)}" --timeout 600
