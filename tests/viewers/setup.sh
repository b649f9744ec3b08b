#!/usr/bin/env bash
# ctest viewers_setup (the viewer tests' fixture): installs ParaView, its Python and Xvfb when they are
# missing and this runs as root (tools/deps.sh --viewers). Never fails: where they cannot be installed
# the viewer tests skip and say why.
here=$(cd "$(dirname "$0")" && pwd)
timeout 900 "$here/../../tools/deps.sh" --viewers || echo "viewers_setup: ParaView not installed; the viewer tests will skip"
exit 0
