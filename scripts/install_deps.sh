#!/usr/bin/env bash
# Installs the Debian packages lrfcal needs, skipping those already present.
# Runs apt-get update once, and only when something is missing.
# LRFCAL_WITH_MRPT=1 also installs MRPT, which only the peer benchmark uses
# (mrpt::slam::CICP); it is big, so not by default.
set -euo pipefail

packages=(
  cmake g++ make
  libceres-dev libeigen3-dev libgoogle-glog-dev libgflags-dev
  libpcl-dev libgtest-dev libbenchmark-dev
  nlohmann-json3-dev  # JSON reports
  libcairo2-dev pkg-config  # plots (calibrate --plot): PNG, SVG and PDF from one
                            # drawing API; CMake finds cairo with pkg-config
  libyaml-cpp-dev     # sensor model files and ROS map_server maps are YAML
  libpng-dev          # ROS map images in PNG, read exactly (16 bits, alpha)
)
if [ "${LRFCAL_WITH_MRPT:-0}" = "1" ]; then
  packages+=(libmrpt-dev)
fi
# Extra packages a target needs besides these (make fuzz: clang, libFuzzer).
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "deps: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
