#!/usr/bin/env bash
# drive_screenshot_size.sh NEBULA SCENE SCRIPT WORKDIR: `nebula view --screenshot-size 320x256`
# on a 160x128 window (issue 18: "screenshot writes PNG + EXR, at window size or a chosen size"):
# the screenshot is 320x256 and equals `nebula render` of the scene at 320x256 from the
# screenshot's camera (check_view.py's window-vs-render tolerance), while the -labels.png is the
# window as it was shown (160x128); a clean quit with the extra renderer made and gone.
set -euo pipefail
nebula=$1; scene=$2; script=$3; work=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_screenshot_size
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 640x480
cp "$scene" scene.toml
status=0
timeout 180 "$nebula" view scene.toml --script "$script" --screenshot shot --screenshot-size 320x256 \
    --no-vsync --fixed-quality --no-labels >view.log 2>&1 || status=$?
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
cat view.log
check_clean_quit view.log
size() { python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print("%dx%d" % struct.unpack(">II", d[16:24]))' "$1"; }
[ "$(size shot-0001.png)" = 320x256 ] || { echo "the screenshot is $(size shot-0001.png), not 320x256"; exit 1; }
[ "$(size shot-0001-labels.png)" = 160x128 ] || { echo "the window's image is $(size shot-0001-labels.png), not 160x128"; exit 1; }
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>scene.toml
"$nebula" render scene.toml --size 320x256 --format png --out render --quiet
python3 "$here/check_view.py" --compare shot-0001.png render/scene_0000.png "the screenshot at 320x256"
echo "drive_screenshot_size: ok"
