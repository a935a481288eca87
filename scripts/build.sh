#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Configures and builds isoplane (Release) into ${BUILD_DIR:-build}.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
# ccache, where installed, lets several checkouts of the tree share their compiled objects.
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# GDCM (DICOM series) is optional in CMake but required here: setup.sh installs it.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DISOPLANE_REQUIRE_GDCM=ON "${launcher[@]}" "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
