#!/usr/bin/env bash
# Installs the Debian bookworm packages homing builds and tests with, only those that
# are missing; silent when everything is already there. Run as root.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config clang-format
  libeigen3-dev libopencv-dev libvisp-dev visp-images-data
  libassimp-dev libembree-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev libpugixml-dev
  libmrcal-dev python3-matplotlib ffmpeg
  slurm-wlm munge clang-16 libclang-rt-16-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
