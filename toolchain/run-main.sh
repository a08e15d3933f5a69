#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: installs the dependencies, builds
# everything (host preset) and runs the firmware's 5 ms control loop against the mock HAL
# for a few seconds in real time, printing tick timing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh
cmake --preset host > /dev/null
cmake --build --preset host -j "$(nproc)"
echo "==== firmware control loop, mock HAL, 3 s real time"
build/host/firmware/app/walkreach-controller --hal mock --seconds 3
