#!/usr/bin/env bash
# Installs the Debian 12 packages keyray needs to build, test and render, when any is missing.
# Does nothing (and needs no network or root) when everything is present.
# Usage: scripts/install-deps.sh [lint|fuzz]     (lint: also clang-tidy, for make lint; fuzz: Clang and
#                                                 its libFuzzer and sanitizer runtimes, for make test-fuzz)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libembree-dev libtbb-dev
  libopenimageio-dev openimageio-tools
  libglm-dev libyaml-cpp-dev libcli11-dev
  libtinyobjloader-dev libtinygltf-dev libassimp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  fonts-dejavu-core ffmpeg
)
# The sanitizer build needs nothing more: GCC's libasan and libubsan come with g++
if [ "${1:-}" = lint ]; then packages+=(clang-tidy); fi
if [ "${1:-}" = fuzz ]; then packages+=(clang-14 libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
