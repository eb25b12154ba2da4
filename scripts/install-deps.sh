#!/usr/bin/env bash
# Installs the Debian 12 packages objscan needs to build and test.
# Only packages that are missing are installed; nothing is fetched from
# anywhere but the Debian archive.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtbb-dev libspng-dev libjpeg62-turbo-dev libzip-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libnanoflann-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # dataset: download (libcurl), the SLURM test (a single-node SLURM with munge),
  # the local HTTP test server (python3)
  libcurl4-openssl-dev slurm-wlm munge python3
  # record (issue 20): OpenNI2 cameras, the window (GLFW, OpenGL 3.3, Dear ImGui),
  # its tests under a virtual display (Xvfb with Mesa's software GL)
  libopenni2-dev libglfw3-dev libgl-dev libimgui-dev xvfb xauth libgl1-mesa-dri
  # the Python module (issue 23) and the recording formats it reads
  pybind11-dev python3-dev python3-numpy python3-pytest zlib1g-dev libbz2-dev liblz4-dev
  # the dataset web site (issue 22): three.js for its mesh viewer, Chromium to test it
  libjs-three chromium
  # make fuzz (issue 24): clang and its libFuzzer runtime
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
