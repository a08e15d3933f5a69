#!/usr/bin/env bash
# Installs everything walkreach needs, from Debian 12 packages only. Idempotent: packages
# already present are left as they are. Run as root (or with sudo available).
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config python3
  # maths and robot model
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev
  # simulator (double precision ODE)
  libode-dev
  # learning (epsilon-SVR)
  libsvm-dev
  # reference dynamics for tests
  liborocos-kdl-dev libkdl-parser-dev
  # host tools: JSON files, command line
  nlohmann-json3-dev libcli11-dev
  # table signatures (Ed25519)
  libsodium-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev r-cran-quadprog
  # CAN and the User-Mode Linux vcan harness
  can-utils user-mode-linux busybox-static qemu-user-static iproute2
  # cross toolchains: aarch64 Linux target, bare-metal no-heap check
  g++-aarch64-linux-gnu gcc-aarch64-linux-gnu libstdc++-12-dev-arm64-cross
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  # fuzzing
  clang-14 libclang-rt-14-dev
  # plots
  python3-matplotlib python3-pil python3-numpy
  # the evaluation across processes and machines (docs/eval.md "Past one machine")
  parallel
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages: ${missing[*]}"
