#!/usr/bin/env bash
# Fuzzes the readers of users' files and the detector (tests/fuzz/): builds the fuzz targets with Clang's
# libFuzzer over a tree built with AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/, or
# BUILD_DIR), then runs each target from its committed corpus, for a number of inputs (--runs N, with a
# fixed seed, so that a run can be repeated; default 20000) or of seconds (--seconds S). Inputs that add
# coverage collect in BUILD_DIR/fuzz-corpus/TARGET; an input that breaks a rule is written to
# BUILD_DIR/fuzz-findings/ and the script fails naming it. Commit such an input to
# tests/fuzz/corpus/TARGET/ with its fix: every build replays that folder (ctest -L fuzz).
#   bash tools/fuzz.sh [--runs N | --seconds S] [TARGET...]   (targets: the names in tests/fuzz/CMakeLists.txt)
set -euo pipefail
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
limit=(-runs=20000 -seed=1)
targets=()
while (($#)); do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --runs) limit=(-runs="${2:?--runs needs a count}" -seed=1); shift 2 ;;
    --seconds) limit=(-max_total_time="${2:?--seconds needs a count}"); shift 2 ;;
    -*) usage >&2; echo "$(basename "$0"): unknown option '$1'" >&2; exit 1 ;;
    *) targets+=("$1"); shift ;;
  esac
done
cd "$(dirname "$0")/.."
bash tools/setup.sh
build_dir=${BUILD_DIR:-build-fuzz}
if ((${#targets[@]} == 0)); then
  targets=($(sed -n 's/^  \([a-z_]*\)=kazeslam::.*/\1/p' tests/fuzz/CMakeLists.txt))
fi
CXX=${CXX:-clang++-15} cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKAZESLAM_FUZZ=ON \
  -DKAZESLAM_BUILD_BENCH=OFF
cmake --build "$build_dir" --target "${targets[@]/#/fuzz_}"

# Stack traces with function names where a symbolizer is installed (clang 15 brings none of its own).
if symbolizer=$(command -v llvm-symbolizer-15 || command -v llvm-symbolizer); then
  export ASAN_SYMBOLIZER_PATH=$symbolizer
fi
findings="$build_dir/fuzz-findings"
mkdir -p "$findings"
failed=()
for target in "${targets[@]}"; do
  corpus="$build_dir/fuzz-corpus/$target"
  mkdir -p "$corpus"
  echo "== fuzz_$target ${limit[*]}"
  # The first folder receives the new inputs; the committed corpus is read only. An input that takes
  # 10 s, or leaks, is a finding.
  if ! "$build_dir/tests/fuzz/fuzz_$target" "${limit[@]}" -timeout=10 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$findings/${target}-" "$corpus" "tests/fuzz/corpus/$target" \
    > "$build_dir/fuzz-$target.log" 2>&1; then
    tail -n 40 "$build_dir/fuzz-$target.log" | cat -v
    failed+=("$target")
  fi
  grep -aE "^stat::number_of_executed_units|^#[0-9]+ *DONE" "$build_dir/fuzz-$target.log" | tail -n 2 || true
done
if ((${#failed[@]})); then
  echo "fuzz targets that found an input breaking their rules: ${failed[*]} (inputs in $findings;" \
    "repeat one with $build_dir/tests/fuzz/fuzz_TARGET FILE)" >&2
  exit 1
fi
echo "every fuzz target ran clean: ${targets[*]}"
