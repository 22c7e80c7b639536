#!/usr/bin/env bash
# Regenerates docs/results.md: the paper's section 3 (Sengupta & Elanattil, Tables 1-2, Figs. 1-3) on
# sequences rendered along the real fr1_room and fr1_360 trajectories at their real frame stamps, plus the
# 37 real fr1_xyz frames, and the combined-runtime table of every detector.
#
#   bash tools/experiments.sh [--build DIR] [--out DIR] [--max-frames N] [--exposures "0.0 0.02 0.04"]
#                             [--seeds "1 2 3 4 5"] [--shared DIR] [--results FILE] [--figure-exposure E]
#                             [--timing-exposure E] [--timing-frames N] [--timing-repeats N] [--no-build]
#
# Every accuracy run (each sequence, exposure and detector, and the 37 real frames) is repeated once per
# --seeds value with `kazeslam run --seed N` (the seed of 1-point RANSAC's hypotheses, which alone moves
# the ATE by a factor of several): the report compares the detectors' distributions over the seeds, not
# single runs. The renders do not depend on that seed and are made once.
#
# Everything generated goes under --out (default BUILD/experiments), never into the repository, except the
# report (--results, default docs/results.md) and three figure PNGs beside it in figures/ (each kept under
# 300 KB). Renders are reused when their stamp file says they were made with the same parameters, so a
# re-run after a code change costs only the tracking runs. Timing runs are run one after another, never
# in parallel with each other or with a render, because the machine has only two cores.
set -Eeuo pipefail
# set -e ends the script silently: say where (a pipe cut short by `head` or `grep -q` is such a failure
# under pipefail, so the script avoids those).
trap 'echo "experiments.sh: error: a command failed with status $? at line $LINENO" >&2' ERR

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
REPORT_PY="$ROOT/tools/experiments_report.py"

# ---------------------------------------------------------------- options
BUILD="$ROOT/build"
OUT=""
MAX_FRAMES=0
EXPOSURES="0.0 0.02 0.04"
SEEDS="1 2 3 4 5"
SHARED="$ROOT/../shared"
RESULTS="$ROOT/docs/results.md"
FIGURE_EXPOSURE=""
TIMING_EXPOSURE=""
TIMING_FRAMES=300
TIMING_REPEATS=3
DO_BUILD=1
SEQUENCES=(fr1_room fr1_360)
DETECTORS=(fast orb akaze)
# The renderer's parameters other than the exposure, passed explicitly so that the stamp file records them.
RENDER_FIXED=(--width 640 --height 480 --preset fr1 --noise 2 --seed 1)

usage() { sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

die() { echo "experiments.sh: error: $*" >&2; exit 1; }
note() { echo "[$(date +%H:%M:%S)] $*" >&2; }
# in_list WORD ITEMS...: whether WORD is one of ITEMS.
in_list() {
  local word=$1 item
  shift
  for item in "$@"; do [[ "$item" == "$word" ]] && return 0; done
  return 1
}

# need_value OPTION ARGS...: an error naming OPTION when no value follows it (another option, or the end).
need_value() {
  (($# >= 2)) && [[ -n "$2" && "$2" != --* ]] || die "$1 needs a value"
}

# to_seconds OPTION VALUE NAME: sets the variable NAME to VALUE as seconds with 3 decimals, the
# precision that names the render folders; a finer value is refused rather than silently merged with its
# rounded neighbour.
to_seconds() {
  [[ "$2" =~ ^[0-9]*\.?[0-9]+$ ]] || die "$1: '$2' is not a number of seconds"
  local to_seconds_value  # a name no caller passes as NAME, which a local would hide
  printf -v to_seconds_value '%.3f' "$2"
  awk -v a="$2" -v b="$to_seconds_value" 'BEGIN { exit !(a == b) }' ||
    die "$1: '$2' has more than 3 decimals (renders are named to the millisecond)"
  printf -v "$3" '%s' "$to_seconds_value"
}

parse_args() {
  while (($#)); do
    case "$1" in
      --build) need_value "$@"; BUILD=$(realpath -m "$2"); shift 2 ;;
      --out) need_value "$@"; OUT=$(realpath -m "$2"); shift 2 ;;
      --max-frames) need_value "$@"; MAX_FRAMES=$2; shift 2 ;;
      --exposures) need_value "$@"; EXPOSURES=$2; shift 2 ;;
      --seeds) need_value "$@"; SEEDS=$2; shift 2 ;;
      --shared) need_value "$@"; SHARED=$(realpath -m "$2"); shift 2 ;;
      --results) need_value "$@"; RESULTS=$(realpath -m "$2"); shift 2 ;;
      --figure-exposure) need_value "$@"; FIGURE_EXPOSURE=$2; shift 2 ;;
      --timing-exposure) need_value "$@"; TIMING_EXPOSURE=$2; shift 2 ;;
      --timing-frames) need_value "$@"; TIMING_FRAMES=$2; shift 2 ;;
      --timing-repeats) need_value "$@"; TIMING_REPEATS=$2; shift 2 ;;
      --no-build) DO_BUILD=0; shift ;;
      -h|--help) usage; exit 0 ;;
      *) usage >&2; die "unknown option '$1'" ;;
    esac
  done
  [[ -n "$OUT" ]] || OUT="$BUILD/experiments"
  SHARED=$(realpath -m "$SHARED")
  [[ "$MAX_FRAMES" =~ ^[0-9]+$ ]] || die "--max-frames wants a whole number, got '$MAX_FRAMES'"
  [[ "$TIMING_FRAMES" =~ ^[1-9][0-9]*$ ]] || die "--timing-frames wants a positive number, got '$TIMING_FRAMES'"
  [[ "$TIMING_REPEATS" =~ ^[1-9][0-9]*$ ]] || die "--timing-repeats wants a positive number, got '$TIMING_REPEATS'"

  local e rounded list=()
  for e in $EXPOSURES; do
    to_seconds --exposures "$e" rounded
    list+=("$rounded")
  done
  ((${#list[@]})) || die "--exposures is empty"
  mapfile -t EXPOSURE_LIST < <(printf '%s\n' "${list[@]}" | sort -n -u)
  # RANSAC seeds: whole numbers below 2^63 (bash's arithmetic), each once, in the order given.
  local s
  SEED_LIST=()
  for s in $SEEDS; do
    [[ "$s" =~ ^[0-9]{1,18}$ ]] || die "--seeds: '$s' is not a whole number below 10^18"
    s=$((10#$s))
    in_list "$s" "${SEED_LIST[@]}" || SEED_LIST+=("$s")
  done
  ((${#SEED_LIST[@]})) || die "--seeds is empty"
  # The figures and the timing runs use a blurred render; by default the longest exposure, which the
  # accuracy runs render anyway, so that they cost no extra render.
  local longest=${EXPOSURE_LIST[-1]}
  to_seconds --figure-exposure "${FIGURE_EXPOSURE:-$longest}" FIGURE_EXPOSURE
  to_seconds --timing-exposure "${TIMING_EXPOSURE:-$longest}" TIMING_EXPOSURE
  for e in "$FIGURE_EXPOSURE" "$TIMING_EXPOSURE"; do
    in_list "$e" "${EXPOSURE_LIST[@]}" || die "exposure $e (figures/timing) is not in --exposures"
  done
}

# ---------------------------------------------------------------- inputs and tools
trajectory_of() { echo "$SHARED/data/tum/groundtruth/$1.txt"; }
stamps_of() { echo "$SHARED/data/tum/rgb_timestamps/$1.txt"; }
REAL37() { echo "$SHARED/data/tum/rgbd_dataset_freiburg1_xyz_first37"; }

check_inputs() {
  [[ -d "$SHARED" ]] || die "shared data folder $SHARED not found (--shared DIR; it holds data/tum/)"
  local seq f
  for seq in "${SEQUENCES[@]}"; do
    for f in "$(trajectory_of "$seq")" "$(stamps_of "$seq")"; do
      [[ -s "$f" ]] || die "missing $f: the TUM ground truth and frame stamps of $seq come from ../shared"
    done
  done
  [[ -s "$(REAL37)/rgb.txt" && -s "$(REAL37)/groundtruth.txt" ]] ||
    die "missing the 37 real frames in $(REAL37) (rgb.txt, rgb/, groundtruth.txt)"
  command -v python3 >/dev/null || die "python3 is needed for the tables (standard library only)"
  [[ -f "$REPORT_PY" ]] || die "missing $REPORT_PY"
}

# Before anything is written to --out (a mistyped --build must not empty an earlier run's manifest).
check_build_tree() {
  if ((DO_BUILD)); then
    [[ -f "$BUILD/CMakeCache.txt" ]] ||
      die "$BUILD is not a configured build tree (cmake -S . -B $BUILD -G Ninja -DCMAKE_BUILD_TYPE=Release)"
  else
    [[ -x "$BUILD/tools/kazeslam/kazeslam" ]] ||
      die "$BUILD/tools/kazeslam/kazeslam not found: build it (cmake --build $BUILD --target kazeslam)"
  fi
}

# Builds the kazeslam target. Another engineer may be building in the same tree: a failed build is
# retried a few times (ninja refuses while the tree is locked), and only then reported.
build_tool() {
  KAZESLAM="$BUILD/tools/kazeslam/kazeslam"
  if ((DO_BUILD)); then
    local try
    for try in 1 2 3 4 5; do
      if cmake --build "$BUILD" -j1 --target kazeslam >"$OUT/build.log" 2>&1; then break; fi
      ((try < 5)) || { tail -5 "$OUT/build.log" >&2; die "building kazeslam failed (log: $OUT/build.log)"; }
      note "build failed (try $try, maybe the tree is locked by another build); retrying in 60 s"
      sleep 60
    done
  fi
  # Runs use a copy: another engineer's rebuild of the shared tree during a long run must not change the
  # program half-way through the experiment.
  mkdir -p "$OUT/bin"
  cp "$KAZESLAM" "$OUT/bin/kazeslam"
  KAZESLAM_BUILT=$KAZESLAM
  KAZESLAM="$OUT/bin/kazeslam"
}

# ---------------------------------------------------------------- bookkeeping
# commands.txt: every command run, with paths relative to the repository, for the report.
# manifest.tsv: one line per tracking run, read by experiments_report.py.
relative() {
  local s="$*" parent
  parent=$(dirname "$ROOT")
  s=${s//"$ROOT/"/}
  s=${s//"$parent/"/"../"}
  echo "$s"
}

log_command() {
  local line
  line=$(printf '%q ' "$@")
  relative "${line% }" >>"$OUT/commands.txt"
}

load1() { cut -d' ' -f1 /proc/loadavg; }

# manifest_add kind seq exposure detector backend schedule realtime repeat seed status prefix load error
manifest_add() {
  local IFS=$'\t'
  echo "$*" | tr -d '\r' >>"$OUT/manifest.tsv"
}

# run_tracker PREFIX SEQUENCE_DIR DETECTOR BACKEND SCHEDULE REALTIME(0|1) [extra args...]
# Writes PREFIX.json (stdout), PREFIX.err, PREFIX.traj.txt, PREFIX.stats.csv. Sets RUN_STATUS and
# RUN_ERROR (the last line on stderr) instead of failing: a detector that errors (OpenCL without a
# device, say) must show up in the report, not end the whole experiment.
run_tracker() {
  local prefix=$1 seq_dir=$2 detector=$3 backend=$4 schedule=$5 realtime=$6
  shift 6
  local cmd=("$KAZESLAM" run --sequence "$seq_dir" --detector "$detector" --backend "$backend"
    --pipeline "$schedule" --out "$prefix.traj.txt" --stats "$prefix.stats.csv" --json --no-progress "$@")
  ((realtime)) && cmd+=(--realtime)
  log_command "${cmd[@]}"
  RUN_LOAD=$(load1)
  if "${cmd[@]}" >"$prefix.json" 2>"$prefix.err"; then
    RUN_STATUS=ok RUN_ERROR=""
  else
    RUN_STATUS=error
    RUN_ERROR=$(grep -v '^\s*$' "$prefix.err" | tail -1 | tr '\t' ' ')
    [[ -n "$RUN_ERROR" ]] || RUN_ERROR="exit status without a message"
    note "run failed: $(relative "${cmd[*]}"): $RUN_ERROR"
  fi
}

# ---------------------------------------------------------------- rendering
# render_dir SEQUENCE EXPOSURE [FORMAT]: PNG frames (TUM's format) unless FORMAT is pgm.
render_dir() { echo "$OUT/render/${1}_exp${2}_n${MAX_FRAMES}${3:+_$3}"; }

# Renders (sequence, exposure[, format]) once. The stamp file holds the exact command and the checksums of
# its inputs; a folder whose stamp matches is reused, any other is rendered afresh.
render_sequence() {
  local seq=$1 exposure=$2 format=${3:-} dir
  dir=$(render_dir "$seq" "$exposure" "$format")
  local cmd=("$KAZESLAM" render --trajectory "$(trajectory_of "$seq")" --timestamps "$(stamps_of "$seq")"
    --out "$dir" --exposure "$exposure" --max-frames "$MAX_FRAMES" "${RENDER_FIXED[@]}" ${format:+--format "$format"})
  local stamp
  # The program's path is left out (it is a fresh copy on every run); its arguments and inputs are in.
  stamp=$(printf '%q ' "${cmd[@]:1}"; echo; md5sum "$(trajectory_of "$seq")" "$(stamps_of "$seq")" | cut -d' ' -f1)
  log_command "${cmd[@]}"
  if [[ -f "$dir/render.stamp" && "$(cat "$dir/render.stamp")" == "$stamp" && -s "$dir/rgb.txt" ]]; then
    note "render $seq at ${exposure} s: up to date ($(relative "$dir"))"
    return
  fi
  note "render $seq at ${exposure} s into $(relative "$dir")"
  rm -rf "$dir"
  mkdir -p "$(dirname "$dir")"
  local start=$SECONDS
  "${cmd[@]}" >"$dir.render.out" 2>"$dir.render.err" ||
    die "render failed: $(tail -1 "$dir.render.err") (log: $dir.render.err)"
  mv "$dir.render.out" "$dir/render.out"
  mv "$dir.render.err" "$dir/render.err"
  echo "$((SECONDS - start))" >"$dir/render.seconds"
  echo "$stamp" >"$dir/render.stamp"
}

render_all() {
  local seq e
  for seq in "${SEQUENCES[@]}"; do
    for e in "${EXPOSURE_LIST[@]}"; do render_sequence "$seq" "$e"; done
  done
}

# ---------------------------------------------------------------- accuracy (Tables 1-2, real frames)
evaluate() {
  local gt=$1 prefix=$2
  shift 2
  local cmd=("$KAZESLAM" eval "$gt" "$prefix.traj.txt" --json --rpe-sim3-scale "$@")
  log_command "${cmd[@]}"
  "${cmd[@]}" >"$prefix.eval.json" 2>"$prefix.eval.err" || {
    note "eval failed for $prefix: $(tail -1 "$prefix.eval.err")"
    rm -f "$prefix.eval.json"
  }
}

# One accuracy run per detector and seed on the sequence in DIR: SEQUENCE and EXPOSURE name it in the
# manifest, NAME in the run files and the log.
track_every_detector_and_seed() {
  local sequence=$1 exposure=$2 dir=$3 name=$4 det seed prefix
  for det in "${DETECTORS[@]}"; do
    for seed in "${SEED_LIST[@]}"; do
      prefix="$OUT/runs/${name}_${det}_seed${seed}"
      note "track $name with $det, seed $seed"
      run_tracker "$prefix" "$dir" "$det" cpu on 0 --seed "$seed"
      [[ $RUN_STATUS == ok ]] && evaluate "$dir/groundtruth.txt" "$prefix"
      manifest_add accuracy "$sequence" "$exposure" "$det" cpu on 0 0 "$seed" "$RUN_STATUS" "$prefix" "$RUN_LOAD" "$RUN_ERROR"
    done
  done
}

run_accuracy() {
  local seq e
  # Every run is made afresh: stale files of an earlier experiment (other seeds) must not linger beside.
  rm -rf "$OUT/runs"
  mkdir -p "$OUT/runs"
  for seq in "${SEQUENCES[@]}"; do
    for e in "${EXPOSURE_LIST[@]}"; do
      track_every_detector_and_seed "$seq" "$e" "$(render_dir "$seq" "$e")" "${seq}_exp${e}"
    done
  done
  # The 37 real frames: ground truth of the whole fr1_xyz run in the folder; fr1 preset from its name.
  track_every_detector_and_seed fr1_xyz_real37 real "$(REAL37)" real37
}

# ---------------------------------------------------------------- figures
# Figs. 1-2: the eval plots of FAST and AKAZE on fr1_room, each of the detector's median run over the seeds
# (the run whose Sim(3) RMSE is the median: the run the tables show), plotted by evaluating that run again
# with --plot. Fig. 3: the overlay of one frame of AKAZE's median run, on the blurred fr1_room render and
# on the 37 real frames, chosen from the run's statistics (a detected frame with RANSAC rejections); the
# overlay run uses that run's seed, stops at that frame (--max-frames) and draws only it (--viz-frames).
make_figures() {
  local figdir
  figdir="$(dirname "$RESULTS")/figures"
  mkdir -p "$figdir"
  local e=$FIGURE_EXPOSURE det seed prefix
  for det in fast akaze; do
    seed=$(python3 "$REPORT_PY" median-seed "$OUT" fr1_room "$e" "$det")
    echo "$seed" >"$OUT/fig_${det}.seed"
    prefix="$OUT/runs/fr1_room_exp${e}_${det}_seed${seed}"
    [[ -n "$seed" ]] && evaluate "$(render_dir fr1_room "$e")/groundtruth.txt" "$prefix" --plot "$prefix.plot.png"
    if [[ -n "$seed" && -f "$prefix.plot.png" ]]; then
      python3 "$REPORT_PY" shrink-png "$prefix.plot.png" "$figdir/fr1_room_${det}_trajectory.png"
    else
      note "no trajectory plot for $det (runs or evals failed)"
    fi
  done
  overlay_figure fig3 "$(render_dir fr1_room "$e")" "$OUT/runs/fr1_room_exp${e}_akaze_seed$(cat "$OUT/fig_akaze.seed")" \
    "$(cat "$OUT/fig_akaze.seed")" "$figdir/fr1_room_akaze_overlay.png" "fr1_room frame"
  seed=$(python3 "$REPORT_PY" median-seed "$OUT" fr1_xyz_real37 real akaze)
  echo "$seed" >"$OUT/fig_akaze_real.seed"
  overlay_figure fig3_real "$(REAL37)" "$OUT/runs/real37_akaze_seed${seed}" "$seed" \
    "$figdir/real37_akaze_overlay.png" "real fr1_xyz frame"
}

# overlay_figure KEY SEQUENCE_DIR RUN_PREFIX SEED PNG LABEL: the Fig. 3 overlay of the frame pick-frame
# chooses from the run's statistics; KEY names its files under OUT (KEY.frame, KEY.stats.csv, KEY_viz/).
overlay_figure() {
  local key=$1 dir=$2 run=$3 seed=$4 png_out=$5 label=$6
  [[ -n "$seed" && -s "$run.stats.csv" ]] || { note "no AKAZE statistics for the $label overlay"; return; }
  local frame
  frame=$(python3 "$REPORT_PY" pick-frame "$run.stats.csv")
  echo "$frame" >"$OUT/$key.frame"
  local viz="$OUT/${key}_viz"
  rm -rf "$viz"
  note "Fig. 3: overlay of $label $frame (AKAZE, seed $seed)"
  run_tracker "$OUT/$key" "$dir" akaze cpu on 0 --seed "$seed" --max-frames "$((frame + 1))" --viz "$viz" \
    --viz-frames "$frame"
  local png
  png=$(printf '%s/frame_%06d.png' "$viz" "$frame")
  if [[ $RUN_STATUS == ok && -f "$png" ]]; then
    python3 "$REPORT_PY" shrink-png "$png" "$png_out"
  else
    note "the $label overlay run failed: $RUN_ERROR"
  fi
}

# ---------------------------------------------------------------- combined runtime
# Per detector configuration (fast, orb, akaze on cpu, akaze on OpenCL, each reading PGM frames; akaze on
# cpu reading the PNG frames too, and with an initialisation surplus of 5 features, docs/slam.md, which
# changes the tracking and so the accuracy), on the first TIMING_FRAMES frames of the timing render (--max-frames)
# with the default RANSAC seed: TIMING_REPEATS offline runs sequential and pipelined, interleaved so that
# a change of the machine's load hits both alike, then one real-time pipelined run. A warm-up run first
# fills the page cache and OpenCL's kernel cache. The PGM render has the PNG render's pixels; decoding a
# PNG takes 3 ms a frame here, as long as the whole filter, so the PNG rows time the decoder as much as
# the tracker.
run_timing() {
  local src
  render_sequence fr1_room "$TIMING_EXPOSURE" pgm
  src=$(render_dir fr1_room "$TIMING_EXPOSURE")
  rm -rf "$OUT/timing"
  mkdir -p "$OUT/timing"
  # The OpenCL device, for the report (a failure is reported there, not fatal), on the first frame.
  local first_png
  first_png="$src/$(awk '!/^#/ && NF >= 2 { print $2; exit }' "$src/rgb.txt")"
  log_command "$KAZESLAM" detect "$first_png" --backend opencl --json
  "$KAZESLAM" detect "$first_png" --backend opencl --json >"$OUT/timing/opencl_detect.json" \
    2>"$OUT/timing/opencl_detect.err" || true

  local config det backend format surplus frames seq name rep schedule prefix
  for config in fast:cpu:pgm:0 orb:cpu:pgm:0 akaze:cpu:pgm:0 akaze:opencl:pgm:0 akaze:cpu:png:0 akaze:cpu:pgm:5; do
    IFS=: read -r det backend format surplus <<<"$config"
    # The manifest's sequence field names the frames' format and any surplus: fr1_room.pgm,
    # fr1_room.png, fr1_room.pgm.surplus5.
    seq=fr1_room.$format name=${det}_${backend}_${format}
    ((surplus == 0)) || { seq+=.surplus$surplus; name+=_surplus$surplus; }
    frames=$src
    [[ $format == png ]] || frames=$(render_dir fr1_room "$TIMING_EXPOSURE" "$format")
    note "timing $det ($backend, $format frames, initialisation surplus $surplus)"
    local tracker_args=(--max-frames "$TIMING_FRAMES")
    ((surplus == 0)) || tracker_args+=(--init-surplus "$surplus")
    run_tracker "$OUT/timing/${name}_warmup" "$frames" "$det" "$backend" on 0 "${tracker_args[@]}"
    if [[ $RUN_STATUS != ok ]]; then
      # Reported as the error line in every row of this configuration.
      manifest_add timing "$seq" "$TIMING_EXPOSURE" "$det" "$backend" off 0 1 1 error \
        "$OUT/timing/${name}_warmup" "$RUN_LOAD" "$RUN_ERROR"
      continue
    fi
    for ((rep = 1; rep <= TIMING_REPEATS; rep++)); do
      for schedule in off on; do
        prefix="$OUT/timing/${name}_${schedule}_${rep}"
        run_tracker "$prefix" "$frames" "$det" "$backend" "$schedule" 0 "${tracker_args[@]}"
        manifest_add timing "$seq" "$TIMING_EXPOSURE" "$det" "$backend" "$schedule" 0 "$rep" 1 \
          "$RUN_STATUS" "$prefix" "$RUN_LOAD" "$RUN_ERROR"
      done
    done
    prefix="$OUT/timing/${name}_realtime"
    run_tracker "$prefix" "$frames" "$det" "$backend" on 1 "${tracker_args[@]}"
    manifest_add timing "$seq" "$TIMING_EXPOSURE" "$det" "$backend" on 1 1 1 "$RUN_STATUS" "$prefix" \
      "$RUN_LOAD" "$RUN_ERROR"
  done
}

# ---------------------------------------------------------------- report
write_meta() {
  local meta="$OUT/meta.txt"
  {
    echo "invocation=$INVOCATION"
    echo "date_start=$DATE_START"
    echo "date_end=$(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "seconds=$((SECONDS - START_SECONDS))"
    echo "load_start=$LOAD_START"
    echo "load_end=$(cut -d' ' -f1-3 /proc/loadavg)"
    echo "nproc=$(nproc)"
    echo "cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "kernel=$(uname -sr)"
    # shellcheck disable=SC1091
    echo "os=$(. /etc/os-release 2>/dev/null && echo "${PRETTY_NAME:-unknown}")"
    echo "build=$(relative "$BUILD")"
    echo "binary=$(relative "$KAZESLAM")"
    echo "binary_source=$(relative "$KAZESLAM_BUILT")"
    echo "build_type=$(grep -m1 '^CMAKE_BUILD_TYPE:' "$BUILD/CMakeCache.txt" 2>/dev/null | cut -d= -f2)"
    echo "out=$(relative "$OUT")"
    echo "root=$ROOT"
    echo "shared=$SHARED"
    echo "max_frames=$MAX_FRAMES"
    echo "exposures=${EXPOSURE_LIST[*]}"
    echo "seeds=${SEED_LIST[*]}"
    echo "figure_exposure=$FIGURE_EXPOSURE"
    echo "timing_exposure=$TIMING_EXPOSURE"
    echo "timing_frames=$TIMING_FRAMES"
    echo "timing_repeats=$TIMING_REPEATS"
    echo "sequences=${SEQUENCES[*]}"
    local seq e
    for seq in "${SEQUENCES[@]}"; do
      for e in "${EXPOSURE_LIST[@]}"; do echo "render_${seq}_${e}=$(render_dir "$seq" "$e")"; done
    done
    echo "fig3_frame=$(cat "$OUT/fig3.frame" 2>/dev/null || true)"
    echo "fig3_real_frame=$(cat "$OUT/fig3_real.frame" 2>/dev/null || true)"
    echo "fig_akaze_real_seed=$(cat "$OUT/fig_akaze_real.seed" 2>/dev/null || true)"
    echo "fig_fast_seed=$(cat "$OUT/fig_fast.seed" 2>/dev/null || true)"
    echo "fig_akaze_seed=$(cat "$OUT/fig_akaze.seed" 2>/dev/null || true)"
  } >"$meta"
}

main() {
  INVOCATION="bash tools/experiments.sh$(printf ' %q' "$@")"
  parse_args "$@"
  check_inputs
  check_build_tree
  mkdir -p "$OUT"
  : >"$OUT/commands.txt"
  : >"$OUT/manifest.tsv"
  START_SECONDS=$SECONDS
  DATE_START=$(date -u '+%Y-%m-%d %H:%M UTC')
  LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
  build_tool
  rm -f "$OUT/fig3.frame" "$OUT/fig3_real.frame" "$OUT/fig_fast.seed" "$OUT/fig_akaze.seed" "$OUT/fig_akaze_real.seed"
  note "output in $(relative "$OUT"); max frames $MAX_FRAMES; exposures ${EXPOSURE_LIST[*]} s; seeds ${SEED_LIST[*]}"
  render_all
  run_accuracy
  make_figures
  run_timing
  write_meta
  python3 "$REPORT_PY" report --out "$OUT" --results "$RESULTS"
  note "wrote $(relative "$RESULTS") in $((SECONDS - START_SECONDS)) s"
  # Failed runs are in the report; an accuracy run that failed still makes the experiment a failure
  # (a failed OpenCL timing run does not: the table says why).
  if awk -F'\t' '$1 == "accuracy" && $10 != "ok" { bad = 1 } END { exit !bad }' "$OUT/manifest.tsv"; then
    die "some tracking runs failed (see the report and $OUT/runs/*.err)"
  fi
}

main "$@"
