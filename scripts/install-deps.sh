#!/usr/bin/env bash
# Installs every build and test dependency of JointWear from Debian 12 packages.
# Idempotent and quiet: packages already present are skipped by apt.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config
  qt6-base-dev qt6-charts-dev libqt6opengl6-dev libqt6sql6-sqlite qt6-svg-dev qt6-tools-dev
  libgl1-mesa-dev libvtk9-dev
  libeigen3-dev libsqlite3-dev libboost-dev
  libceres-dev libfftw3-dev libfast-float-dev libmatio-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin
  xvfb xauth x11-utils libgl1-mesa-dri poppler-utils sqlite3
  file desktop-file-utils shared-mime-info
  clang libclang-rt-14-dev
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
