#!/usr/bin/env bash
# Regenerates every sweep CSV and chart in docs/images/ (issue 10): one command, under 15 minutes on 2 cores
# (measured: 5 min 47 s from a fresh clone, both builds included, on the nearly idle 2-core Xeon).
#
#   scripts/regenerate_charts.sh [--full]   from the repository root or anywhere
#
# --full runs the sweeps at their full size (no --quick): the size of the committed stability, diffusion,
# policy-cost and thread-scaling figures that docs/validation.md quotes; 26 min on the same machine, partly loaded.
#
# Stages (each prints its wall time):
#   1. deps       scripts/install_deps.sh --plots, only when Debian's python3 cannot import matplotlib
#   2. build      build/sweeps (Release, float) with only the bench/sweeps programs, and build/sweeps-double
#                 (Release, -DPAINTSPH_DOUBLE=ON) with only pressure_sweep and resolution_sweep
#   3. sweeps     every bench/sweeps program with --quick --out <csv> (--full: without --quick); the float CSVs are <name>.csv
#                 (diffusion_sweep: diffusion_convergence.csv, diffusion_stability_sweep: diffusion_stability.csv),
#                 the double ones <name>_double.csv
#   4. plots      every bench/plots/*.py but the _-prefixed helper modules, as: python3 bench/plots/X.py <csv folder> <png folder>
# The CSVs are written to build/sweeps/csv/ and copied to docs/images/ when their program succeeded, so a failed
# run never leaves a truncated CSV behind. A sweep whose source is missing or whose program does not build is
# skipped with a message; the script then exits with status 1 after doing everything else.
# Environment: JOBS (build jobs, default 2), PYTHON (default /usr/bin/python3, Debian's, which has
# python3-matplotlib), OUT (default docs/images).
set -uo pipefail

size=(--quick)
case "${1:-}" in
  "") ;;
  --full) size=() ;;
  *)
    echo "usage: scripts/regenerate_charts.sh [--full]" >&2
    exit 2
    ;;
esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root" || exit 1
jobs=${JOBS:-2}
out=${OUT:-docs/images}
py=${PYTHON:-/usr/bin/python3}
[[ -x "$py" ]] || py=python3
csv_dir=build/sweeps/csv
status=0
t_all=$(date +%s.%N)
declare -a summary=()

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
# cpu_now = CPU seconds (user + system) of all finished child processes so far: bash's `times`, run in this
# shell (not in a $(...) subshell, which would count its own children only), second line.
cpu_file=$(mktemp)
trap 'rm -f "$cpu_file"' EXIT
cpu_now=0
read_cpu() {
  times >"$cpu_file"
  cpu_now=$(tail -1 "$cpu_file" | awk '{ s = 0; for (i = 1; i <= NF; ++i) { split($i, p, "m"); s += p[1] * 60 + p[2] } printf "%.1f", s }')
}
read_cpu
cpu_mark=$cpu_now
stage_done() {  # name start: prints the stage's wall time and the CPU time its processes used
  local s c
  s=$(since "$2")
  read_cpu
  c=$(awk -v a="$cpu_mark" -v b="$cpu_now" 'BEGIN { printf "%.1f", b - a }')
  cpu_mark=$cpu_now
  summary+=("$(printf '%-58s %8s s wall %8s s CPU' "$1" "$s" "$c")")
  echo "== $1: ${s} s wall, ${c} s CPU (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
}

csv_name() {  # program -> CSV file name
  case "$1" in
    diffusion_sweep) echo diffusion_convergence.csv ;;
    diffusion_stability_sweep) echo diffusion_stability.csv ;;
    *) echo "$1.csv" ;;
  esac
}

echo "== paintsph: regenerating the sweep charts into $out (${size[*]:-full size}; load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores)"

# ---- 1. dependencies
t=$(now)
if ! "$py" -c 'import matplotlib' >/dev/null 2>&1; then
  scripts/install_deps.sh --plots || { echo "paintsph: could not install python3-matplotlib" >&2; exit 1; }
  py=/usr/bin/python3
fi
stage_done "deps" "$t"

# ---- 2. builds (only the sweep programs)
mapfile -t sweeps < <(for f in bench/sweeps/*.cpp; do basename "$f" .cpp; done | sort)
double_sweeps=()
for s in pressure_sweep resolution_sweep; do
  if [[ -f bench/sweeps/$s.cpp ]]; then double_sweeps+=("$s"); else echo "paintsph: bench/sweeps/$s.cpp is missing: skipped (float and double)"; fi
done
declare -A built=()
build_dir() {  # dir extra-cmake-args... -- targets...
  local dir=$1
  shift
  local args=()
  while [[ $1 != -- ]]; do
    args+=("$1")
    shift
  done
  shift
  local t0 log
  t0=$(now)
  log=$dir.log
  mkdir -p "$(dirname "$log")"
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_BUILD_TESTS=OFF -DPAINTSPH_BUILD_EXAMPLES=OFF \
    -DPAINTSPH_BUILD_BENCH=ON "${args[@]}" >"$log" 2>&1 || {
    echo "paintsph: configuring $dir failed, see $log" >&2
    tail -20 "$log" >&2
    return 1
  }
  stage_done "configure $dir" "$t0"
  t0=$(now)
  # -k 0: build every target that compiles even if another one does not. The second pass is a no-op unless a
  # source or header changed during the first (a shared working tree): then it rebuilds what is stale, so a
  # library object and a program never disagree on a header (that mix crashed a sweep once).
  cmake --build "$dir" -j "$jobs" --target "$@" -- -k 0 >>"$log" 2>&1
  cmake --build "$dir" -j "$jobs" --target "$@" -- -k 0 >"$log.pass2" 2>&1
  cat "$log.pass2" >>"$log"
  if grep -q 'Building' "$log.pass2"; then echo "paintsph: sources changed during the build of $dir; rebuilt what was stale"; fi
  local tgt
  for tgt in "$@"; do
    if [[ -x $dir/bench/$tgt ]] && ! grep -Eq "FAILED: (bench/CMakeFiles/$tgt\.dir/|bench/$tgt\$)" "$log.pass2"; then
      built["$dir/$tgt"]=1
    else
      echo "paintsph: $tgt did not build in $dir (see $log): skipped" >&2
      status=1
    fi
  done
  stage_done "build $dir ($# targets)" "$t0"
}
build_dir build/sweeps -DPAINTSPH_DOUBLE=OFF -- "${sweeps[@]}"
if [[ ${#double_sweeps[@]} -gt 0 ]]; then build_dir build/sweeps-double -DPAINTSPH_DOUBLE=ON -- "${double_sweeps[@]}"; fi

# ---- 3. sweeps
mkdir -p "$csv_dir" "$out"
run_sweep() {  # dir program csv
  local dir=$1 prog=$2 csv=$3 t0
  if [[ -z ${built["$dir/$prog"]:-} ]]; then
    echo "paintsph: $prog ($dir) was not built: no $csv"
    return
  fi
  t0=$(now)
  if "$dir/bench/$prog" "${size[@]}" --out "$csv_dir/$csv" >"$csv_dir/$csv.stdout" 2>"$csv_dir/$csv.stderr"; then
    cp "$csv_dir/$csv" "$out/$csv"
    stage_done "run $prog ($(basename "$dir")) -> $csv" "$t0"
  else
    echo "paintsph: $prog failed (see $csv_dir/$csv.stderr): $out/$csv left as it was" >&2
    tail -5 "$csv_dir/$csv.stderr" >&2
    status=1
  fi
}
for s in "${sweeps[@]}"; do run_sweep build/sweeps "$s" "$(csv_name "$s")"; done
for s in "${double_sweeps[@]}"; do run_sweep build/sweeps-double "$s" "${s}_double.csv"; done

# ---- 4. plots
for p in bench/plots/[!_]*.py; do  # _*.py: modules the scripts import
  t=$(now)
  if "$py" "$p" "$out" "$out" >"$csv_dir/$(basename "$p").log" 2>&1; then
    grep -h '^wrote' "$csv_dir/$(basename "$p").log" || true
    stage_done "plot $(basename "$p")" "$t"
  else
    echo "paintsph: $p failed (see $csv_dir/$(basename "$p").log)" >&2
    tail -5 "$csv_dir/$(basename "$p").log" >&2
    status=1
  fi
done

echo
echo "== summary (wall time per stage; CPU = user + system seconds of the stage's processes, all threads)"
printf '%s\n' "${summary[@]}"
read_cpu
echo "== total: $(since "$t_all") s wall, ${cpu_now} s CPU, load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
exit $status
