#!/usr/bin/env bash
# Installs the Debian 12 packages paintsph needs to build, test and run its demo, when they are missing.
# Run as root (or with sudo available). Usage: scripts/install_deps.sh [--plots]
#   --plots  also install python3-matplotlib, used by the sweep charts
set -euo pipefail

packages=(g++ make cmake ninja-build pkg-config libeigen3-dev libtbb-dev catch2 libbenchmark-dev libfmt-dev libpng-dev clang-format)
if [[ "${1:-}" == "--plots" ]]; then packages+=(python3 python3-matplotlib); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [[ ${#missing[@]} -eq 0 ]]; then exit 0; fi

echo "paintsph: installing missing packages: ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
