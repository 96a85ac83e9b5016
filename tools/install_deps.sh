#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds, tests and plots with (run as root).
# Does nothing when all are present, so it is cheap to run before every build.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libtinyxml2-dev
  libmujoco-dev
  libbullet-dev libbullet-extras-dev
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  python3-matplotlib python3-distributed
  iproute2
  ffmpeg libegl-dev libegl-mesa0 libgl1-mesa-dri nlohmann-json3-dev
  libglfw3-dev xvfb xauth xdotool
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
