#!/usr/bin/env bash
# Installs the Debian packages afm needs that are missing: with apt-get when
# run as root, otherwise prints the exact command to run.
set -eu
pkgs=(
  build-essential pkg-config
  libeigen3-dev liboctomap-dev libdynamicedt3d-dev libfcl-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  liblzf-dev nlohmann-json3-dev liblinear-dev
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev
  default-jdk-headless libjchart2d-java iproute2
  cyclonedds-dev cyclonedds-tools
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev
  python3-venv python3-numpy # pip's cyclonedds for test_afmd_dds_outside; gen_imbalanced.py for make bench
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  echo "deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  $cmd
else
  echo "deps: missing Debian packages; run as root:" >&2
  echo "  sudo apt-get update && sudo $cmd" >&2
  exit 1
fi
