#!/usr/bin/env bash
# ctest viewers_paraview_xdmf: a tiny run with snapshots, its XDMF opened by ParaView's pvpython under a
# virtual X server (paraview_xdmf.py checks time steps, grain count and fields, renders a frame), and the
# frame checked to be a picture. Skips (exit 77) where ParaView or Xvfb is not installed
# (`tools/deps.sh --viewers` installs them).
set -euo pipefail
talus=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
for tool in pvpython xvfb-run; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool is not installed; tools/deps.sh --viewers installs paraview, python3-paraview and xvfb"
    exit 77
  fi
done
rm -rf "$dir" && mkdir -p "$dir"
source "$here/tiny_run.sh"
tiny_run "$talus" "$dir/run.h5" --set snapshot_every_tff=1 --set crack_dt_tff=0.05
test -s "$dir/run.xdmf"
# -noreset: an X server resets when its last client leaves, and ParaView opens and closes a connection
# just before its render window's; without it that window's connection is refused now and then.
rc=0
xvfb-run -a -s "-screen 0 1024x768x24 -noreset" pvpython "$here/paraview_xdmf.py" "$dir/run.xdmf" "$dir/run.h5" \
  "$dir/frame.png" >"$dir/pvpython.log" 2>&1 || rc=$?
grep -v "^\s*[0-9]* *0x" "$dir/pvpython.log" | head -60  # (without the stack trace's addresses)
[ "$rc" -eq 0 ] || { echo "FAIL: pvpython exited with $rc"; exit 1; }
test -s "$dir/frame.png" || { echo "FAIL: ParaView rendered no frame"; exit 1; }
# The frame is a picture of grains: many colours (glyphs shaded and coloured by z0), not a blank view.
/usr/bin/python3 - "$dir/frame.png" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])[..., :3]
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
print("frame %dx%d, %d colours" % (img.shape[1], img.shape[0], colours))
sys.exit(0 if colours > 200 else "FAIL: the frame looks blank")
PY
