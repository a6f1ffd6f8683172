#!/usr/bin/env bash
# Installs icedem's build and run dependencies from Debian 12's packages.
# Idempotent: packages already present are skipped, `apt-get update` runs at most once.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libbullet-dev libeigen3-dev libassimp-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev libcli11-dev libtomlplusplus-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  python3 python3-numpy python3-h5py python3-matplotlib
)
if [[ "${1:-}" == "--dev" ]]; then
  packages+=(clang clang-format libclang-rt-14-dev)  # clang: the fuzz build
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
