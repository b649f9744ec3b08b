#!/usr/bin/env bash
# Installs the Debian packages Talus needs, if any is missing.
# As root: apt-get install. Otherwise: print the exact command and stop.
# `tools/deps.sh --viewers` installs the viewers instead: ParaView with its Python and a virtual X server,
# LAMMPS, ASE and ffmpeg (about 250 packages, 80-400 MB, under two minutes here; not part of the set-up: the
# viewer tests' fixture runs it, and they skip without them).
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libhdf5-dev libyaml-cpp-dev libcli11-dev libgtest-dev
      libxxhash-dev hdf5-tools python3-h5py python3-matplotlib python3-numpy python3-pandas python3-scipy python3-yaml
      python3-pil python3-xxhash)
install_opts=()
if [ "${1:-}" = "--viewers" ]; then
  pkgs=(paraview python3-paraview xvfb xauth lammps python3-ase ffmpeg)
  install_opts=(--no-install-recommends)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "talus: missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q || true
  apt-get install -y -q "${install_opts[@]}" "${missing[@]}"
else
  echo "talus: run this as root, then try again:"
  echo "  sudo apt-get install -y ${missing[*]}"
  exit 1
fi
