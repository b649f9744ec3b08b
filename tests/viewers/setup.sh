#!/usr/bin/env bash
# ctest viewers_setup (the viewer tests' fixture): installs ParaView, its Python, Xvfb, LAMMPS, ASE and ffmpeg
# when they are missing and this runs as root (tools/deps.sh --viewers). Passes when every viewer is there
# afterwards; skips (exit 77, the viewer tests then skip one by one and say why) when they cannot be
# installed here (not root, no network); fails when the installer said it installed them and one is missing.
here=$(cd "$(dirname "$0")" && pwd)
installed=1
timeout 900 "$here/../../tools/deps.sh" --viewers || installed=0
missing=()
for tool in pvpython xvfb-run lmp ffmpeg; do
  command -v "$tool" >/dev/null || missing+=("$tool")
done
/usr/bin/python3 -c "import ase" 2>/dev/null || missing+=("python3-ase")
if [ ${#missing[@]} -eq 0 ]; then
  echo "viewers_setup: every viewer is installed"
  exit 0
fi
if [ "$installed" -eq 0 ]; then
  echo "SKIP: tools/deps.sh --viewers could not install ${missing[*]} here; the viewer tests that need them skip"
  exit 77
fi
echo "FAIL: tools/deps.sh --viewers succeeded but ${missing[*]} is still missing"
exit 1
