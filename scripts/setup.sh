#!/usr/bin/env bash
# Installs flcgen's build and test dependencies from Debian 12 packages.
# Idempotent: installs only the packages that are missing, and does nothing when all are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libnlopt-cxx-dev libyaml-cpp-dev libcli11-dev libkainjow-mustache-dev
  libgtest-dev libgmock-dev libbenchmark-dev libfuzzylite-dev fuzzylite libmuparser-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi
  qemu-system-arm libunicorn-dev
  nlohmann-json3-dev libssl-dev gnuplot-nox cppcheck python3 clang
  octave octave-fuzzy-logic-toolkit
  verilator iverilog yosys nextpnr-ice40 fpga-icestorm
  # clang with libFuzzer and its sanitizer runtimes (scripts/fuzz.sh, scripts/sanitize.sh); the
  # fuzzylite package ships the example controllers that seed the interop fuzzers.
  clang-14 libclang-rt-14-dev fuzzylite
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
