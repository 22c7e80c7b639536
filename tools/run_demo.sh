#!/usr/bin/env bash
# The README's main command: installs the Debian packages, builds (Release) and runs the main job on the
# embedded default input (no downloads): `kazeslam demo` renders a short motion-blurred sequence along a
# built-in hand-held path, tracks it with AKAZE + EKF MonoSLAM, prints the ATE and draws the trajectory.
# BUILD_DIR picks the build tree (default: build).
set -euo pipefail
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
case "${1:-}" in
  -h|--help) usage; exit 0 ;;
  "") ;;
  *) usage >&2; echo "$(basename "$0"): takes no arguments, got '$1'" >&2; exit 1 ;;
esac
cd "$(dirname "$0")/.."
bash tools/setup.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" --target kazeslam
"$build_dir/tools/kazeslam/kazeslam" demo --out "$build_dir/demo"
