#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (PAINTSPH_FUZZ=ON, in build/fuzz; ASan + UBSan, leaks
# checked) and runs each for a bounded time, seeded, from a temporary copy of its committed seed corpus
# tests/fuzz/corpus/<target>/ (the committed corpus is never modified). Fails on any crash, leak, sanitizer
# report, time-out or out-of-memory; the input that caused it is kept in build/fuzz/artifacts/.
# scripts/test.sh runs it for a few seconds per target; a longer run: scripts/fuzz.sh --seconds 600
# Usage: scripts/fuzz.sh [--seconds N] [--seed S] [--keep DIR] [target ...]
#   --seconds N  time per target, s (default 5)
#   --seed S     libFuzzer's random seed (default 1, so a short run is repeatable)
#   --keep DIR   keep the grown corpora in DIR/<target>/ (e.g. to pick new seeds)
#   target       png, image_mask, ply, obj, scene (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=5 seed=1 keep="" targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    -*) echo "paintsph: unknown option $1 (see the usage at the top of $0)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [[ ${#targets[@]} -eq 0 ]]; then
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
scripts/install_deps.sh --fuzz
cxx=clang++-16
# -O1 -g1: fast to build, line numbers in reports. Only the fuzz targets and the library sources they use are built.
cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DPAINTSPH_FUZZ=ON -DPAINTSPH_WERROR=ON -DPAINTSPH_BUILD_TESTS=OFF \
  -DPAINTSPH_BUILD_EXAMPLES=OFF -DPAINTSPH_BUILD_BENCH=OFF -DPAINTSPH_INSTALL=OFF >/dev/null
cmake --build build/fuzz -j "$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p build/fuzz/artifacts
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  cp -r "tests/fuzz/corpus/$t/." "$work/$t/"
  log="$work/$t.log"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: over 2 GiB is a failed size check.
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build/fuzz/tests/fuzz/fuzz_$t" "$work/$t" -seed="$seed" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/${t}-" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
    echo "fuzz_$t: ${runs:-?} inputs in ${seconds} s (${rate:-?}/s), ${cov:-cov: ?}, corpus $(find "$work/$t" -type f | wc -l) files: no crash, leak or sanitizer report"
  else
    grep -E -A 30 '^==[0-9]+== ?ERROR|runtime error|paintsph fuzz:|Test unit written' "$log" | head -n 60 >&2 || tail -n 40 "$log" >&2
    failed+=("fuzz_$t")
  fi
  if [[ -n "$keep" ]]; then mkdir -p "$keep/$t" && cp -r "$work/$t/." "$keep/$t/"; fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "paintsph: FAILED: ${failed[*]}; the inputs are in build/fuzz/artifacts/ (rerun one: build/fuzz/tests/fuzz/fuzz_<target> <file>)" >&2
  exit 1
fi
