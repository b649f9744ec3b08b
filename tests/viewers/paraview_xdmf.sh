#!/usr/bin/env bash
# ctest viewers_paraview_xdmf: a tiny collapse with snapshots, cracks, contact forces and stress (talus simulate),
# its XDMF opened by ParaView's pvpython under a virtual X server: paraview_xdmf.py checks grains (their contact
# forces and stress too), bonds, cracks, walls, times and the colour range, by the XDMF's bare name in its
# folder, by a relative path from another folder and by its full path; then the recipe of docs/store.md
# ("Snapshots in other programs") runs exactly as written there and its frame is checked to be a picture.
# Skips (exit 77) where ParaView or Xvfb is not installed (`tools/deps.sh --viewers` installs them).
set -euo pipefail
talus=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
for tool in pvpython xvfb-run; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool is not installed; tools/deps.sh --viewers installs paraview, python3-paraview and xvfb"
    exit 77
  fi
done
rm -rf "$dir" && mkdir -p "$dir/run"
source "$here/tiny_run.sh"
tiny_run "$talus" "$dir/run/run.h5" --set snapshots=4 --set crack_dt_tff=0.05 --set snapshot_fields=all
test -s "$dir/run/run.xdmf"
# -noreset: an X server resets when its last client leaves, and ParaView opens and closes a connection
# just before its render window's; without it that window's connection is refused now and then.
pv() {  # pv DIR ARGS...: pvpython ARGS in DIR, its log (without a stack trace's addresses) shown
  local in=$1 rc=0
  shift
  (cd "$in" && xvfb-run -a -s "-screen 0 1024x768x24 -noreset" pvpython "$@") >"$dir/pvpython.log" 2>&1 || rc=$?
  grep -v "^\s*[0-9]* *0x" "$dir/pvpython.log" | head -40 || true
  [ "$rc" -eq 0 ] || { echo "FAIL: pvpython $* (in $in) exited with $rc"; exit 1; }
}
pv "$dir/run" "$here/paraview_xdmf.py" run.xdmf run.h5                    # the bare name, in its folder
pv "$dir" "$here/paraview_xdmf.py" run/run.xdmf run/run.h5                # from another folder
pv / "$here/paraview_xdmf.py" "$dir/run/run.xdmf" "$dir/run/run.h5"       # by its full path
# docs/store.md's recipe, as written there (the python block that starts with "# frame.py")
/usr/bin/python3 - "$src/docs/store.md" "$dir/run/frame.py" <<'PY'
import re, sys, textwrap
text = open(sys.argv[1]).read()
m = re.search(r"\n( *)```python\n(\1# frame\.py.*?)\n\1```", text, re.S)
assert m, "docs/store.md has no '# frame.py' recipe"
open(sys.argv[2], "w").write(textwrap.dedent(m.group(2)) + "\n")
PY
pv "$dir/run" frame.py
test -s "$dir/run/frame.png" || { echo "FAIL: the recipe rendered no frame.png"; exit 1; }
# The frame is a picture of grains: many colours (glyphs shaded and coloured), not a blank view.
/usr/bin/python3 - "$dir/run/frame.png" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])[..., :3]
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
print("frame %dx%d, %d colours" % (img.shape[1], img.shape[0], colours))
sys.exit(0 if colours > 200 else "FAIL: the frame looks blank")
PY
echo "paraview_xdmf: ok"
