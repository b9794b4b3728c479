#!/usr/bin/env bash
# Installs lcerl's Debian 12 dependencies (idempotent; as root or through sudo), then configures and builds
# everything into build/. Shared first half of deploy/quickstart.sh and deploy/test.sh.
#   LCERL_PORTABLE=1 deploy/setup.sh    build without -march=native
#   LCERL_BUILD_DIR=/tmp/b deploy/setup.sh
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${LCERL_BUILD_DIR:-$repo/build}"

# The design card's packages, plus what a bare Debian 12 lacks to build: cmake, g++, a Java runtime (fastddsgen);
# and for `lcerl render` (docs/render.md says why): Mesa's EGL and software OpenGL, FFmpeg's libraries.
packages=(
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libmujoco-dev libprotobuf-dev protobuf-compiler
  libspdlog-dev libgtest-dev
  cmake g++ make default-jre-headless pkg-config
  libegl-dev libegl-mesa0 libgl1 libgl1-mesa-dri
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  # Test-only: another vendor's DDS for the interop test (tests/interop); nothing of lcerl links it.
  cyclonedds-dev
)

bash "$repo/deploy/install_packages.sh" "${packages[@]}"

portable=OFF
[[ "${LCERL_PORTABLE:-0}" == 1 ]] && portable=ON
cmake -S "$repo" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DLCERL_PORTABLE="$portable"
cmake --build "$build_dir" -j "$(nproc)"
