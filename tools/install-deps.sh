#!/usr/bin/env bash
# Installs the Debian packages icedem needs, only those missing (apt-get
# update once, and only when something is missing). Run as root.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libopenmpi-dev openmpi-bin                 # MPI
  libhdf5-openmpi-dev hdf5-tools             # parallel HDF5, h5diff/h5dump
  libeigen3-dev libmetis-dev                 # found by CMake (see README)
  libtoml11-dev libcli11-dev                 # case files, command line
  nlohmann-json3-dev                         # icedem info --json
  libgtest-dev googletest                    # tests
  python3 python3-numpy python3-scipy python3-matplotlib python3-h5py python3-pil   # analysis, pictures
  clang-format
  slurm-wlm munge                            # the one-node SLURM of the slurm test (tests/slurm)
  mount                                      # tmpfs for the disk-full tests (tests/faults)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
