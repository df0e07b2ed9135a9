#!/bin/sh
# Installs every Debian 12 package gridshadow needs to build, test, view and benchmark.
# Idempotent: apt-get skips what is already installed. Must run as root (CI does).
set -eu
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential g++ cmake pkg-config ninja-build git \
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev \
  libopenmesh-dev libassimp-dev libglm-dev libfmt-dev libcli11-dev nlohmann-json3-dev \
  libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev libstb-dev \
  libosmesa6-dev libegl-dev libgl-dev libglfw3-dev libimgui-dev \
  python3-glad xvfb xauth libembree-dev gnuplot-nox \
  >/dev/null
