#!/usr/bin/env bash
# Installs the Debian 12 packages paintsph needs to build, test and run its demo, when they are missing.
# Run as root (or as a user who can sudo). Usage: scripts/install_deps.sh [--plots] [--fuzz] [--app]
#   --plots  also install python3-matplotlib, used by the sweep charts
#   --fuzz   also install clang 16 and its libFuzzer runtime, used by scripts/fuzz.sh (and so by scripts/test.sh)
#   --app    also install GLFW, OpenGL, Dear ImGui, Xvfb and Mesa's software OpenGL: examples/paint_app and its headless
#            test under Xvfb (scripts/test.sh asks for them)
set -euo pipefail

# git: scripts/test.sh checks the formatting of the files git tracks.
packages=(g++ make cmake ninja-build pkg-config git libeigen3-dev libtbb-dev catch2 libbenchmark-dev libfmt-dev libpng-dev nlohmann-json3-dev
  clang-format)
for arg in "$@"; do
  case "$arg" in
    --plots) packages+=(python3 python3-matplotlib) ;;
    --fuzz) packages+=(clang-16 libclang-rt-16-dev) ;;
    # xauth: xvfb-run needs it; libgl1-mesa-dri: Mesa's llvmpipe, the software OpenGL the test uses under Xvfb.
    --app) packages+=(libglfw3-dev libgl-dev libimgui-dev xvfb xauth libgl1-mesa-dri) ;;
    *) echo "paintsph: unknown option $arg (use --plots, --fuzz or --app)" >&2; exit 2 ;;
  esac
done

if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
  echo "paintsph: this is not a Debian-like system; install by hand: ${packages[*]}" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [[ ${#missing[@]} -eq 0 ]]; then exit 0; fi

echo "paintsph: installing missing packages: ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "paintsph: not root and sudo is not installed; as root run: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
