#!/usr/bin/env bash
# Installs every build, test and run-time dependency of motive from Debian 12
# packages. Idempotent: running it again installs nothing new.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  libeigen3-dev
  libopencv-dev
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev libpng-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libfcl-dev libccd-dev
  libqhull-dev
  libassimp-dev
  libsqlite3-dev sqlite3
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libreadline-dev
  libtorch-dev
  ffmpeg tmux time bc parallel
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
