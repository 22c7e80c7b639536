#!/usr/bin/env bash
# On a GPU machine, from the repository root, with the kit of tools/device/make_kit.sh: finds the
# machine's OpenCL driver, then times the opencl backend (the whole-image schedule a GPU gets, and the
# bands forced), the cpu backend and OpenCV's OpenCL AKAZE at every size, and writes to OUT_DIR (default:
# $OUT, else build/device_check) the machine, the results of the OpenCL and agreement tests run there
# first, the benchmark's JSON and console output, and the tables of tools/bench_report.py (keypoint
# counts per backend included). Exits non-zero when a test failed, after the benchmarks.
#
#   tools/device/opencl_gpu_check.sh [--kit DIR] [--out OUT_DIR] [--min-time SECONDS]
#
# With the device tool: run make_kit.sh here, then run this with carry ["build/device_kit"]. Where the
# driver installed no ICD file under /etc/OpenCL/vendors, one is made for the libnvidia-opencl.so.1 that
# ldconfig knows or that lies in KAZESLAM_OPENCL_DRIVER_DIRS (default: the folders container runtimes
# mount NVIDIA's driver in) (OCL_ICD_VENDORS); KAZESLAM_OPENCL_ICD=path names another driver.
set -euo pipefail

kit=build/device_kit
out=${OUT:-build/device_check}
min_time=0.5
while [[ $# -gt 0 ]]; do
  case "$1" in
    --kit|--out|--min-time)
      [[ $# -ge 2 ]] || { echo "opencl_gpu_check.sh: $1 needs a value" >&2; exit 2; }
      case "$1" in --kit) kit=$2 ;; --out) out=$2 ;; --min-time) min_time=$2 ;; esac
      shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "opencl_gpu_check.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bench="$kit/bench_detect_synthetic"
[[ -x "$bench" ]] || { echo "opencl_gpu_check.sh: $bench not found (run tools/device/make_kit.sh and carry its folder)" >&2; exit 1; }
mkdir -p "$out"
export LD_LIBRARY_PATH="$kit/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OPENCV_OPENCL_RUNTIME="$kit/lib/libOpenCL.so.1"  # OpenCV loads OpenCL itself, by this name

# The ICD loader's own folder (ocl-icd and Khronos' loader read it unless OCL_ICD_VENDORS says otherwise).
vendors=/etc/OpenCL/vendors
driver=${KAZESLAM_OPENCL_ICD:-}
[[ -z "$driver" || -f "$driver" ]] || { echo "opencl_gpu_check.sh: KAZESLAM_OPENCL_ICD=$driver: no such file" >&2; exit 1; }
if [[ -z "$driver" ]] && ! compgen -G "$vendors/*.icd" >/dev/null; then
  driver=$(ldconfig -p 2>/dev/null | awk '/libnvidia-opencl\.so\.1 / {print $NF; exit}')
  # Where container runtimes mount NVIDIA's driver without registering it with ldconfig.
  for folder in ${KAZESLAM_OPENCL_DRIVER_DIRS:-/usr/local/nvidia/lib64 /usr/local/nvidia/lib}; do
    if [[ -z "$driver" && -e "$folder/libnvidia-opencl.so.1" ]]; then driver="$folder/libnvidia-opencl.so.1"; fi
  done
  [[ -n "$driver" ]] || { echo "opencl_gpu_check.sh: no ICD file in $vendors and no libnvidia-opencl.so.1 found" >&2; exit 1; }
fi
if [[ -n "$driver" ]]; then
  icd_dir=$(mktemp -d)
  trap 'rm -rf "$icd_dir"' EXIT
  echo "$driver" > "$icd_dir/driver.icd"
  export OCL_ICD_VENDORS=$icd_dir
fi
{
  echo "date: $(date -u +%FT%TZ)"
  echo "OpenCL driver: ${driver:-$(cat "$vendors"/*.icd | tr '\n' ' ')}"
  command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv,noheader
  nproc
} | tee "$out/machine.txt"

# First the OpenCL tests and the backends' agreement with the reference on this machine's default device
# (a GPU where there is one): timings of a device that computes something else would mean nothing.
tests_status=0
"$kit/opencl_device_tests" --gtest_brief=1 --gtest_output="json:$out/tests.json" 2>&1 | tee "$out/tests.txt" ||
  tests_status=$?

# One run, so that the ratios come from one machine state: the GPU paths, and the cpu backend with two
# threads (as on the 2-core machine of the other figures).
"$bench" --benchmark_filter='^(opencl|opencl/schedule:(bands|images)|opencv_akaze_opencl|cpu/threads:2)/' \
  --benchmark_min_time="$min_time" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/bench.json" --benchmark_out_format=json 2>&1 | tee "$out/bench.txt"
python3 "$(dirname "$0")/../bench_report.py" "$out/bench.json" | tee "$out/report.md"
if [[ $tests_status -ne 0 ]]; then
  echo "opencl_gpu_check.sh: opencl_device_tests failed (status $tests_status): see $out/tests.txt" >&2
  exit 1
fi
