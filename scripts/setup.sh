#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian 12 packages that isoplane builds and tests with, and any further packages
# named as arguments (scripts/setup-fuzz.sh). Idempotent: when every package is already installed
# it does nothing.
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libceres-dev libhdf5-dev libzstd-dev
          catch2 libpng-dev zlib1g-dev python3-numpy python3-zstandard python3-h5py
          pybind11-dev python3-dev python3-pytest libopenmpi-dev openmpi-bin nlohmann-json3-dev)
# pip install . and its test in a venv (docs/guide/install.md).
packages+=(python3-setuptools python3-wheel python3-pip python3-venv)
# DICOM series (GDCM); NIfTI files from a second writer in the tests (nibabel).
packages+=(libgdcm-dev python3-nibabel)
# Notebooks: ipywidgets for isoplane.show, nbclient and a kernel for its test.
packages+=(python3-ipywidgets jupyter-notebook python3-nbclient python3-ipykernel)
# isoview's server library, and the headless browser its page is tested in.
packages+=(libcpp-httplib-dev chromium chromium-driver python3-selenium)
packages+=("$@")
missing=()
for p in "${packages[@]}"; do
  [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
