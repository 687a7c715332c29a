#!/usr/bin/env bash
# README command 1: installs the dependencies, builds, and runs the main job: every closed-loop
# benchmark of the paper (`semsafe bench all`: Table II, Fig. 5, Fig. 4, kitchen Fig. 6, Table III),
# each case through the whole pipeline (noisy scan rendered and mapped, context synthesised,
# episodes with no / geometric / semantic filter), into out/results/ (JSON, CSV, Markdown, PNG).
# An interrupted run resumes where it stopped when started again.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/src/cli/semsafe bench all --jobs "$(nproc)" --out out/results
echo "main job: results in out/results/ (compare with the reference in results/README.md)"
