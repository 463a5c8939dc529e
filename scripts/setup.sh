#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds against, only those that are missing.
# Nothing else is downloaded: the build uses system packages only.
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libmujoco-dev libompl-dev libeigen3-dev libosmesa6-dev libpng-dev
      nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
      libmujoco-samples
      # libompl-dev links these without depending on their -dev packages; mujoco's CMake
      # config names the qhull headers directory.
      libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libqhull-dev
      # ompl_benchmark_statistics: the tests read the benchmark log back with OMPL's own reader
      ompl-demos
      # the needle tracker's image work (--observer camera)
      libopencv-dev
      # simulate-and-verify --video: H.264 MP4 through the ffmpeg program (docs/DESIGN.md)
      ffmpeg
      # the fuzz build (libFuzzer)
      clang-14 libclang-rt-14-dev
      # scripts/function_size.sh (readability-function-size)
      clang-tidy
      # the Python module, its demonstrations (HDF5) and sweeps (Dask distributed), its tests
      pybind11-dev python3-dev python3-numpy python3-pytest python3-h5py python3-distributed)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
