#!/usr/bin/env bash
# Installs the Debian (bookworm) packages arapedit needs, and only those that are missing.
# Idempotent; uses sudo when not run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsuitesparse-dev libopenblas0-serial
  libglfw3-dev libglm-dev libimgui-dev libosmesa6-dev
  libtinyobjloader-dev nlohmann-json3-dev libstb-dev libcli11-dev doctest-dev
  libbenchmark-dev libcgal-dev
  clang libclang-rt-14-dev
  xvfb xauth xdotool x11-utils imagemagick
  fonts-dejavu-core fonts-wqy-microhei
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
