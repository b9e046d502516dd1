#!/usr/bin/env bash
# drive_round_trip.sh NEBULA SCENE SCRIPT WORKDIR: a `nebula view --script` that changes panel
# values, takes a screenshot and saves the scene (issue 18). Checks, against `nebula render`
# with check_view.py's window-vs-render tolerance, that the saved scene renders the window's
# frame, and that the unchanged scene from the screenshot's camera does not (so the comparison
# can fail).
set -euo pipefail
nebula=$1; scene=$2; script=$3; work=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_round_trip
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 640x480
cp "$scene" scene.toml
status=0
timeout 180 "$nebula" view scene.toml --script "$script" --screenshot shot --save-scene "$work/saved" \
    --no-vsync --fixed-quality >view.log 2>&1 || status=$?
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
cat view.log
check_clean_quit view.log
[ -s shot-0001.png ] && [ -s saved-0001.toml ] || { echo "no screenshot or no saved scene"; exit 1; }
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>scene.toml
"$nebula" render scene.toml --format png --out render --quiet
"$nebula" render saved-0001.toml --format png --out render --quiet
if python3 "$here/check_view.py" --compare shot-0001.png render/scene_0000.png "the unchanged scene" >/dev/null; then
    echo "the window looks like the unchanged scene: the panel's changes changed nothing"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0001.png render/saved-0001_0000.png "the saved scene"
echo "drive_round_trip: ok"
