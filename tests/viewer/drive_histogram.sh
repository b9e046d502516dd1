#!/usr/bin/env bash
# drive_histogram.sh NEBULA SCENE SCRIPT WORKDIR: min/max picking on the histogram overlay
# (issue 18, thesis 3.4.3) in a real X server through `nebula view --script`: normalisation and
# overlay turned on, a click on the graph moves K_max where it was clicked. Checks that K_max
# moved (to a percentile between K_min and 99.9), that the window's frame is not the one of the
# un-picked range (so the comparison can fail), and that the saved scene renders the window's
# frame (check_view.py's window-vs-render tolerance).
set -euo pipefail
nebula=$1; scene=$2; script=$3; work=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_histogram
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 640x480
cp "$scene" scene.toml
status=0
timeout 180 "$nebula" view scene.toml --size 256x192 --script "$script" --screenshot shot \
    --save-scene "$work/saved" --no-vsync --fixed-quality >view.log 2>&1 || status=$?
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
cat view.log
check_clean_quit view.log
picked=$(sed -n 's/^histogram_high_percentile = //p' saved-0001.toml)
[ -n "$picked" ] || { echo "the pick did not reach the saved scene"; cat saved-0001.toml; exit 1; }
python3 -c "import sys; p = float('$picked'); sys.exit(0 if 0.1 < p < 99.9 else 1)" ||
    { echo "K_max picked at $picked %: expected between K_min (0.1) and the default 99.9"; exit 1; }
echo "drive_histogram: K_max picked at $picked %"
# The same scene with the normalisation and overlay but the default range, at the window's size.
sed -e 's/^width = 128$/width = 256/' -e 's/^height = 96$/height = 192/' \
    -e 's/^\[render\]$/[render]\nhistogram_normalization = "luminance"\nhistogram_overlay = true/' \
    "$scene" >unpicked.toml
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>unpicked.toml
"$nebula" render unpicked.toml --format png --out render --quiet
"$nebula" render saved-0001.toml --format png --out render --quiet
if python3 "$here/check_view.py" --compare shot-0001.png render/unpicked_0000.png "the default range" >/dev/null; then
    echo "the window looks like the default range: the pick changed nothing"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0001.png render/saved-0001_0000.png "the saved scene with the picked K_max"
echo "drive_histogram: ok"
