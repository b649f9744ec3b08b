#!/usr/bin/env bash
# ctest viewers_movie: `make movie` on a tiny run with snapshots, coloured both ways; the movie has one
# frame per snapshot (a GIF read back with Pillow; and the default MP4, where ffmpeg is installed, counted by
# ffprobe); a run file
# without snapshots is refused with exit code 2 and a message, and nothing is written.
set -euo pipefail
talus=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
rm -rf "$dir" && mkdir -p "$dir"
source "$here/tiny_run.sh"
tiny_run "$talus" "$dir/run.h5" --set snapshots=4
tiny_run "$talus" "$dir/plain.h5"
make -s -C "$src" movie RUN="$dir/run.h5" COLOR=height OUT="$dir/height.gif"
make -s -C "$src" movie RUN="$dir/run.h5"  # COLOR=fragment, the default name and format
default=$dir/run_fragment.gif
if /usr/bin/python3 -c "import matplotlib.animation as a, sys; sys.exit(0 if a.writers.is_available('ffmpeg') else 1)"; then
  default=$dir/run_fragment.mp4
fi
test -s "$default" || { echo "FAIL: no $default"; exit 1; }
if [ "${default##*.}" = mp4 ] && command -v ffprobe >/dev/null; then  # ffmpeg's own reader counts the frames
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$default")
  count=$(/usr/bin/python3 -c "import h5py, sys; print(int(h5py.File(sys.argv[1], 'r')['snapshots'].attrs['count']))" "$dir/run.h5")
  echo "$default: $frames frames (ffprobe), $count snapshots"
  [ "$frames" = "$count" ] || { echo "FAIL: the MP4 has $frames frames, the run $count snapshots"; exit 1; }
fi
/usr/bin/python3 - "$dir/run.h5" "$dir/height.gif" <<'PY'
import sys
import h5py
from PIL import Image
count = int(h5py.File(sys.argv[1], "r")["snapshots"].attrs["count"])
im = Image.open(sys.argv[2])
print("%s: %d frames, %dx%d; %d snapshots" % (sys.argv[2], im.n_frames, im.size[0], im.size[1], count))
assert im.n_frames == count, (im.n_frames, count)
im.seek(count - 1)
colours = len(set(im.convert("RGB").getdata()))
assert colours > 20, "the last frame looks blank (%d colours)" % colours
PY
rc=0
make -s -C "$src" movie RUN="$dir/plain.h5" OUT="$dir/plain.gif" 2>"$dir/err" || rc=$?
cat "$dir/err"
[ "$rc" -ne 0 ] && grep -q "has no snapshots" "$dir/err" && [ ! -e "$dir/plain.gif" ] || { echo "FAIL: a run without snapshots was not refused"; exit 1; }
echo "movie: ok"
