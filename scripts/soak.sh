#!/usr/bin/env bash
# Soak and stress (issue 19, item 4; figures in docs/validation.md, "Soak and stress"). Not part of scripts/test.sh:
# with the defaults it takes hours of CPU. Installs what is missing (scripts/install_deps.sh), builds the Release
# tree (warnings as errors) and its bench/soak program, then runs bench/soak for every shipped scene, each in its own
# process so that its RSS figures are its own, and the large dam break; the output goes to the terminal and to the
# log. Exits 1 when any run failed (a fault flag, a conservation drift at or over the limit, memory growth after the
# warm-up; bench/scenes/soak.cpp says how each is judged), 0 when every run passed.
#
# Usage: scripts/soak.sh [--substeps N] [--threads T] [--budget-seconds S] [--scenes "a b ..."]
#                        [--dam-break-particles N] [--dam-break-substeps M] [--build-dir DIR] [--log FILE]
#   --substeps             sub-steps per scene (default 100000)
#   --threads              oneTBB threads (default 1)
#   --budget-seconds       stop a scene after this much CPU time, reporting what it did (default 0: no limit)
#   --scenes               the scenes to run (default: all of `soak --list`; "" for none)
#   --dam-break-particles  fluid particles of the dam break (default 1000000; 0 = skip it)
#   --dam-break-substeps   its sub-steps (default 50)
#   --build-dir            the build tree (default build/soak-release)
#   --log                  the log file (default <build-dir>/soak-<UTC date and time>.log)
# Example (the figures of docs/validation.md were taken this way, scenes split over two niced processes):
#   nice -n 10 scripts/soak.sh --scenes "hydrostatic dam_break ink" --dam-break-particles 0
set -euo pipefail
cd "$(dirname "$0")/.."

substeps=100000
threads=1
budget=0
scenes=all
dam_particles=1000000
dam_substeps=50
build_dir=build/soak-release
log=
while [[ $# -gt 0 ]]; do
  case "$1" in
    --substeps) substeps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --budget-seconds) budget=$2; shift 2 ;;
    --scenes) scenes=$2; shift 2 ;;
    --dam-break-particles) dam_particles=$2; shift 2 ;;
    --dam-break-substeps) dam_substeps=$2; shift 2 ;;
    --build-dir) build_dir=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    -h | --help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "paintsph: unknown option $1 (see scripts/soak.sh --help)" >&2; exit 2 ;;
  esac
done

scripts/install_deps.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_WERROR=ON >/dev/null
cmake --build "$build_dir" --target soak -j "$(nproc)"
soak="$build_dir/bench/soak"
if [[ "$scenes" == all ]]; then scenes=$("$soak" --list | awk '{ print $1 }' | tr '\n' ' '); fi
if [[ -z "$log" ]]; then log="$build_dir/soak-$(date -u +%Y%m%dT%H%M%SZ).log"; fi
mkdir -p "$(dirname "$log")"

status=0
{
  echo "== paintsph soak, $(date -u '+%Y-%m-%d %H:%M:%S') UTC, commit $(git -c safe.directory="$PWD" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "== $(nproc) CPUs, $(lscpu | grep 'Model name' | sed 's/  */ /g'), $threads thread(s), $substeps sub-steps per scene"
} | tee "$log"
for s in $scenes; do
  echo "== $soak --scene $s --substeps $substeps --threads $threads --budget-seconds $budget" | tee -a "$log"
  "$soak" --scene "$s" --substeps "$substeps" --threads "$threads" --budget-seconds "$budget" 2>&1 | tee -a "$log" || status=1
done
if [[ "$dam_particles" != 0 ]]; then
  echo "== $soak --dam-break-particles $dam_particles --dam-break-substeps $dam_substeps --threads $threads" | tee -a "$log"
  "$soak" --dam-break-particles "$dam_particles" --dam-break-substeps "$dam_substeps" --threads "$threads" 2>&1 | tee -a "$log" || status=1
fi
echo "== done, $(date -u '+%Y-%m-%d %H:%M:%S') UTC, status $status; log: $log" | tee -a "$log"
exit "$status"
