#!/usr/bin/env bash
# The paint app's headless test: runs the app under Xvfb with Mesa's software OpenGL on a scripted set of strokes,
# reads its screenshot back and checks it. Exits 77 (ctest: skipped) when no X server can be started here.
#   run_xvfb_test.sh PAINT_APP CHECK_SCREENSHOT SCRIPT OUT_DIR
set -euo pipefail
app=$1 checker=$2 script=$3 out=$4
expect="${script%.txt}.expect"
if ! command -v xvfb-run >/dev/null 2>&1 || ! command -v Xvfb >/dev/null 2>&1; then
  echo "paint_app test: skipped: xvfb-run / Xvfb not found (Debian: apt-get install xvfb xauth, or scripts/install_deps.sh --app)"
  exit 77
fi
screen=(-s "-screen 0 1400x900x24 -nolisten tcp")
if ! xvfb-run -a "${screen[@]}" true >/dev/null 2>&1; then
  echo "paint_app test: skipped: xvfb-run could not start an X server here"
  exit 77
fi
mkdir -p "$out"
rm -f "$out/screenshot.png"
LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a "${screen[@]}" "$app" --script "$script" --frames 150 --screenshot "$out/screenshot.png"
"$checker" "$out/screenshot.png" "$expect"
