#!/usr/bin/env bash
# Installs the Debian bookworm packages homing needs, only those that are missing; silent when
# everything is already there. Run as root.
#   scripts/install-deps.sh          the tool and the whole suite (tests, fuzzers, Slurm, format)
#   scripts/install-deps.sh --tool   what building and running the `homing` tool needs
set -euo pipefail

# Building and running the tool: its libraries, the ViSP peers `homing bench` compares against,
# matplotlib for the report's plots and ffmpeg for overlay videos.
tool=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libvisp-dev
  libassimp-dev libembree-dev libtbb-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libpugixml-dev
  python3-matplotlib ffmpeg
)
# The suite on top: GoogleTest, the mrcal and ViSP-image oracles, the one-node Slurm cluster
# (also what campaigns on a cluster submit with), the libFuzzer compiler and the format check.
suite=(
  libgtest-dev libgmock-dev libmrcal-dev visp-images-data
  slurm-wlm munge clang-16 libclang-rt-16-dev clang-format
)

case "${1:-}" in
  --tool) packages=("${tool[@]}") ;;
  "") packages=("${tool[@]}" "${suite[@]}") ;;
  *) echo "usage: $0 [--tool]" >&2; exit 2 ;;
esac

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
