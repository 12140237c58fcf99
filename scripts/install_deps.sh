#!/usr/bin/env bash
# Installs the Debian 12 packages paintsph needs to build, test and run its demo, when they are missing.
# Run as root (or as a user who can sudo). Usage: scripts/install_deps.sh [--plots] [--fuzz]
#   --plots  also install python3-matplotlib, used by the sweep charts
#   --fuzz   also install clang 16 and its libFuzzer runtime, used by scripts/fuzz.sh (and so by scripts/test.sh)
set -euo pipefail

# git: scripts/test.sh checks the formatting of the files git tracks.
packages=(g++ make cmake ninja-build pkg-config git libeigen3-dev libtbb-dev catch2 libbenchmark-dev libfmt-dev libpng-dev nlohmann-json3-dev
  clang-format)
for arg in "$@"; do
  case "$arg" in
    --plots) packages+=(python3 python3-matplotlib) ;;
    --fuzz) packages+=(clang-16 libclang-rt-16-dev) ;;
    *) echo "paintsph: unknown option $arg (use --plots or --fuzz)" >&2; exit 2 ;;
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
