#!/usr/bin/env bash
# The README's test command: installs what is missing, then
#   1. checks the formatting of every tracked C++ file with clang-format,
#   2. builds everything in Release with warnings as errors and runs the whole test suite,
#   3. builds the libFuzzer targets with clang and runs each for a few seconds from its seed corpus (scripts/fuzz.sh),
#   4. builds again under ASan + UBSan and runs the test suite again, all but the [long] cases (eleven physics runs of
#      thousands of sub-steps, up to 171 s each under ASan; the short cases cover the same code),
#   5. builds the test programs with [threads] cases under ThreadSanitizer and runs those cases, with the library's
#      loops on a std::thread task system that TSan can see (tests/tsan_tasks.cpp; oneTBB is not instrumented).
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
# --app: GLFW, OpenGL, Dear ImGui, Xvfb and Mesa for examples/paint_app and its headless window test.
scripts/install_deps.sh --app
jobs=$(nproc)
start=$SECONDS
# CPU seconds (user + sys) used by finished child processes, from bash's `times`; with the wall time it shows
# whether a slow stage was slow or only starved of CPU by other work on the machine.
times_file=$(mktemp)
trap 'rm -f "$times_file"' EXIT
# `times` must run in this shell (not in a pipe or $(...)) to see its children, so it writes to a file.
child_cpu() { awk 'NR == 2 { n = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); n += a[1] * 60 + a[2] } printf "%.0f", n }' "$times_file"; }
times >"$times_file"
stage_start=$SECONDS
stage_cpu=$(child_cpu)
stage() {  # prints the wall and CPU time of the previous stage, then the next stage's name
  local cpu
  times >"$times_file"
  cpu=$(child_cpu)
  if [[ $SECONDS -gt $stage_start ]]; then echo "   ($((SECONDS - stage_start)) s wall, $((cpu - stage_cpu)) s CPU)"; fi
  stage_start=$SECONDS
  stage_cpu=$cpu
  echo "== $1"
}

stage "clang-format check ($(clang-format --version | grep -o 'version [0-9.]*'))"
# Tracked files only (git ls-files), every C++ extension; safe.directory lets root check a tree owned by another user.
# A failure is reported at the end, so one CI run also shows whether everything builds and passes.
failed=()
git_=(git -c safe.directory="$PWD")
if "${git_[@]}" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -d '' files < <("${git_[@]}" ls-files -z -- '*.hpp' '*.cpp' '*.h' '*.hh' '*.cc' '*.cxx' '*.hxx' '*.ipp' '*.inl' '*.tpp')
  unformatted=()
  for f in "${files[@]}"; do
    if [[ -f "$f" ]] && ! clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then unformatted+=("$f"); fi
  done
  echo "checked ${#files[@]} tracked files"
  # A nested style file (DisableFormat, another style) would quietly exempt a folder from the repo's style.
  nested=$("${git_[@]}" ls-files -- '*.clang-format' '*_clang-format' '*.clang-format-ignore' | grep -vx '.clang-format' || true)
  if [[ -n "$nested" ]]; then
    echo "paintsph: only the top-level .clang-format may set the style; remove: $nested" >&2
    failed+=("clang-format (nested style files)")
  fi
  if [[ ${#unformatted[@]} -gt 0 ]]; then
    clang-format --dry-run "${unformatted[@]}" 2>&1 | head -n 30 || true
    echo "paintsph: ${#unformatted[@]} files are not clang-formatted; fix with: clang-format -i ${unformatted[*]}" >&2
    failed+=("clang-format")
  fi
else
  echo "paintsph: not a git work tree, so there are no tracked files to check; skipping the format check" >&2
fi

stage "Release build (warnings are errors)"
cmake -S . -B build/ci-release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_WERROR=ON >/dev/null
cmake --build build/ci-release -j "$jobs"
stage "Release tests"
# The paint app's window test needs an X server; without one it reports itself skipped (ctest SKIP_RETURN_CODE).
if command -v xvfb-run >/dev/null 2>&1 && xvfb-run -a true >/dev/null 2>&1; then
  echo "paint_app: the window test runs under Xvfb with Mesa's software OpenGL"
else
  echo "paintsph: no X server can be started here (xvfb-run); the paint_app window test will be reported as skipped" >&2
fi
ctest --test-dir build/ci-release --output-on-failure -j "$jobs" --timeout 900

stage "fuzz targets (clang, 4 s each)"
# Seeded and time-bounded; the committed corpus is copied, not grown. A longer run: scripts/fuzz.sh --seconds 600
scripts/fuzz.sh --seconds 4

if [[ "${1:-}" != "--no-sanitize" ]]; then
  stage "ASan + UBSan build"
  # -g1 (line tables) is enough for file:line in sanitizer reports and compiles about a third faster than -g.
  # Benchmarks and examples are not tests (the Release pass already builds them with -Werror): left out here.
  cmake -S . -B build/ci-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DPAINTSPH_WERROR=ON -DPAINTSPH_SANITIZE=ON -DPAINTSPH_BUILD_BENCH=OFF -DPAINTSPH_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build build/ci-sanitize -j "$jobs"
  stage "ASan + UBSan tests"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/ci-sanitize --output-on-failure -j "$jobs" --timeout 1800

  stage "ThreadSanitizer build (the [threads] test cases)"
  cmake -S . -B build/ci-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DPAINTSPH_WERROR=ON -DPAINTSPH_TSAN=ON -DPAINTSPH_BUILD_BENCH=OFF -DPAINTSPH_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build build/ci-tsan -j "$jobs"
  stage "ThreadSanitizer tests"
  # GCC 12's TSan runtime cannot map its shadow memory on kernels with more address randomisation (vm.mmap_rnd_bits
  # above 28); there the programs stop at start-up, and running them with ASLR off (setarch -R) is the known fix.
  # A program that starts lists its test names. (Catch2 2.x exits with the number of tests listed, so the exit code
  # says nothing; the output is checked instead.)
  tsan_starts() { local out; out=$("$@" build/ci-tsan/tests/test_core --list-test-names-only 2>&1 || true); [[ $out == *fnv1a_64* ]]; }
  tsan_run=()
  if ! tsan_starts; then
    if tsan_starts setarch "$(uname -m)" -R; then
      echo "paintsph: TSan programs need ASLR off on this kernel (vm.mmap_rnd_bits = $(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?')): running them under setarch -R"
      tsan_run=(setarch "$(uname -m)" -R)
    else
      echo "paintsph: ThreadSanitizer programs do not start on this machine, even with ASLR off:" >&2
      build/ci-tsan/tests/test_core --list-test-names-only 2>&1 | head -n 5 >&2 || true
      failed+=("ThreadSanitizer (the programs do not start)")
    fi
  fi
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 "${tsan_run[@]}" ctest --test-dir build/ci-tsan --output-on-failure -j "$jobs" --timeout 1800
fi
stage "done"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "paintsph: FAILED: ${failed[*]} (builds and tests passed; $((SECONDS - start)) s)" >&2
  exit 1
fi
echo "paintsph: all checks passed in $((SECONDS - start)) s"
