#!/usr/bin/env bash
# The README's main command: installs the Debian packages, builds (Release) and runs the main job on
# the embedded default input. BUILD_DIR picks the build tree (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" --target kazeslam
"$build_dir/tools/kazeslam/kazeslam" detect --width 640 --height 480 --repeat 20 \
  --draw "$build_dir/graf1_keypoints.png" --keypoints "$build_dir/graf1_keypoints.csv"
