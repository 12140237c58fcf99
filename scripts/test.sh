#!/usr/bin/env bash
# The README's test command: installs what is missing, then
#   1. checks formatting with clang-format,
#   2. builds everything in Release with warnings as errors and runs the whole test suite,
#   3. builds again under ASan + UBSan and runs the whole test suite again.
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
jobs=$(nproc)

echo "== clang-format check"
git ls-files '*.hpp' '*.cpp' | xargs clang-format --dry-run -Werror

echo "== Release build (warnings are errors)"
cmake -S . -B build/ci-release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_WERROR=ON >/dev/null
cmake --build build/ci-release -j "$jobs"
echo "== Release tests"
ctest --test-dir build/ci-release --output-on-failure -j "$jobs" --timeout 900

if [[ "${1:-}" != "--no-sanitize" ]]; then
  echo "== ASan + UBSan build"
  cmake -S . -B build/ci-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPAINTSPH_WERROR=ON -DPAINTSPH_SANITIZE=ON \
    -DPAINTSPH_BUILD_BENCH=OFF >/dev/null
  cmake --build build/ci-sanitize -j "$jobs"
  echo "== ASan + UBSan tests"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/ci-sanitize --output-on-failure -j "$jobs" --timeout 1800
fi
echo "paintsph: all checks passed"
