#!/usr/bin/env bash
# README command 1: installs the dependencies, builds, and runs the main job.
# The main job renders the RGB-D dataset of every scene into out/datasets/<scene>/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/src/cli/semsafe render --scene all --frames 30 --noise --seed 1 --out out/datasets
