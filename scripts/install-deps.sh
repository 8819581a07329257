#!/usr/bin/env bash
# Install floe's build and test dependencies on Debian 12 (bookworm).
# Idempotent: does nothing (and needs no root) when everything is installed.
set -euo pipefail

packages=(
  build-essential
  g++
  cmake
  ninja-build
  libeigen3-dev
  libfmt-dev
  doctest-dev
  nlohmann-json3-dev
  libbenchmark-dev
  libopenmpi-dev
  openmpi-bin
  gnuplot-nox
  python3-vtk9
  doxygen
  git
  ca-certificates
)

missing=()
for pkg in "${packages[@]}"; do
  # `dpkg -s` alone succeeds for removed-but-not-purged packages; check the state.
  if ! dpkg-query -W -f='${Status}' "${pkg}" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("${pkg}")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if ((EUID == 0)); then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"
