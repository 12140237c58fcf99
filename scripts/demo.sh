#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds the dam-break example in build/release,
# runs it (about a minute on 2 cores) and prints where its frames are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_BUILD_TESTS=OFF -DPAINTSPH_BUILD_BENCH=OFF >/dev/null
cmake --build build/release --target dam_break -j "$jobs"
./build/release/examples/dam_break/dam_break --out out/dam_break
echo "demo output: $(pwd)/out/dam_break (PNG side views and PLY particles, one per frame)"
