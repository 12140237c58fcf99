#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds the demo in build/release and runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_BUILD_TESTS=OFF -DPAINTSPH_BUILD_BENCH=OFF >/dev/null
cmake --build build/release --target grid_demo -j "$jobs"
mkdir -p out
./build/release/examples/grid_demo/grid_demo out/grid_demo.png
echo "demo output: $(pwd)/out/grid_demo.png"
