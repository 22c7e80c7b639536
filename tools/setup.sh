#!/usr/bin/env bash
# Installs every Debian package kazeslam needs to build, test and benchmark.
# Non-interactive and idempotent: packages already present are left as they are.
set -euo pipefail
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
case "${1:-}" in
  -h|--help) usage; exit 0 ;;
  "") ;;
  *) usage >&2; echo "$(basename "$0"): takes no arguments, got '$1'" >&2; exit 1 ;;
esac

packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev opencv-doc
  libeigen3-dev libtbb-dev libhwy-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev valgrind
  ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo
  clang-15
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
