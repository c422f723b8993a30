#!/usr/bin/env bash
# Sets up a Debian 12 machine for dpslam and builds it:
#   scripts/setup.sh [PRESET]     PRESET is release (default), debug, asan or fuzz (clang; builds
#                                 only the libFuzzer harnesses, tests/fuzz)
# Installs the Debian packages that are missing (with apt-get as root, or through sudo),
# configures the CMake preset if needed and builds it. Safe to run again: it only does what is
# missing. Nothing is downloaded but Debian packages.
set -euo pipefail

preset="${1:-release}"
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(
  g++ cmake ninja-build pkg-config
  libbox2d-dev libeigen3-dev libopencv-dev
  libgtest-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev libtbb-dev nlohmann-json3-dev
  libfmt-dev zlib1g-dev libssl-dev
)

if [ "$preset" = fuzz ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "setup: missing packages (${missing[*]}) and neither root nor sudo to install them" >&2
    exit 1
  fi
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

if [ ! -f "build/${preset}/build.ninja" ]; then
  cmake --preset "$preset" >/dev/null
fi
if [ "$preset" = fuzz ]; then
  cmake --build --preset fuzz --target all_fuzzers
else
  cmake --build --preset "$preset"
fi
