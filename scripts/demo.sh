#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds the watercolor-flower example (Lee et al.
# 2013, Figure 7) in build/release, runs its small version (about half a minute on 2 cores, under two
# minutes on a loaded machine) and prints where the painting is.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAINTSPH_BUILD_TESTS=OFF -DPAINTSPH_BUILD_BENCH=OFF >/dev/null
cmake --build build/release --target flower -j "$jobs"
./build/release/examples/flower/flower --out out/flower
echo "demo output: $(pwd)/out/flower (flower.png = the finished painting, flower_<t>s.png = earlier frames,"
echo "  flower_lit.png and flower_lit_<t>s.png = the same lit on cold-press paper, summary.json)"
echo "the painting: $(pwd)/out/flower/flower.png"
