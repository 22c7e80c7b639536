#!/usr/bin/env bash
# Packs what a GPU machine without OpenCV, oneTBB, Highway or Google Benchmark needs to time the opencl
# backend there and check it against the reference: bench_detect_synthetic, opencl_device_tests and every
# shared library they load except glibc's and GCC's (such a machine has its own, at least as new as
# Debian 12's), into a kit folder of the build tree. Carry the kit to the machine and run
# tools/device/opencl_gpu_check.sh there (docs/performance.md, "On a GPU").
#
#   tools/device/make_kit.sh [--build DIR]     (default: build; the kit goes to DIR/device_kit)
set -euo pipefail

build=build
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) [[ $# -ge 2 ]] || { echo "make_kit.sh: --build needs a folder" >&2; exit 2; }; build=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "make_kit.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f "$build/CMakeCache.txt" ]] || { echo "make_kit.sh: $build is not a configured build tree (run tools/setup.sh)" >&2; exit 1; }

binaries=("$build/bench/bench_detect_synthetic" "$build/tests/scalespace/opencl_device_tests")
for binary in "${binaries[@]}"; do
  [[ -x "$binary" ]] || { echo "make_kit.sh: $binary not found (cmake --build $build --target $(basename "$binary"))" >&2; exit 1; }
done
kit="$build/device_kit"
rm -rf "$kit"
mkdir -p "$kit/lib"
cp "${binaries[@]}" "$kit/"

# glibc's libraries and loader stay behind (the machine's must serve its kernel), and so do GCC's run-time
# libraries: the machine's are at least as new, and its OpenCL driver may need their newer symbols.
system='^(linux-vdso|libc|libm|libdl|libpthread|librt|libresolv|ld-linux-x86-64|libstdc\+\+|libgcc_s)\.so'
missing=$(ldd "${binaries[@]}" | awk '/not found/ {print $1}')
[[ -z "$missing" ]] || { echo "make_kit.sh: the binaries need libraries not found here: $missing" >&2; exit 1; }
ldd "${binaries[@]}" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | sort -u | while read -r name path; do
  if [[ ! "$name" =~ $system ]]; then cp -L "$path" "$kit/lib/$name"; fi
done
# The ICD loader finds the machine's OpenCL drivers; PoCL's is not taken along. Everything else must now
# come from the kit.
outside=$(for binary in "${binaries[@]}"; do LD_LIBRARY_PATH="$kit/lib" ldd "$kit/$(basename "$binary")"; done |
  awk -v kit="$kit/lib/" '$1 !~ /:$/ {name = $1; sub(".*/", "", name); path = ($2 == "=>") ? $3 : $1} $1 !~ /:$/ && index(path, kit) != 1 {print name}' |
  grep -Ev "$system" | sort -u || true)
[[ -z "$outside" ]] || { echo "make_kit.sh: the kit still loads from outside it: $outside" >&2; exit 1; }
echo "make_kit.sh: $kit holds $(ls "$kit/lib" | wc -l) libraries, $(du -sh "$kit" | cut -f1) in all"
