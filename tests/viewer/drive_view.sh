#!/usr/bin/env bash
# drive_view.sh NEBULA SCENE WORKDIR: `nebula view` in a real X server (Xvfb) driven by real X
# input events (xdotool, through XTEST: the same path a keyboard takes), then checked by
# check_view.py: the recorded camera moved as the keys said, go-to landed on the target, and
# the window's pixels equal `nebula render` of the same camera (within check_view.py's stated
# tolerance). Needs Xvfb and xdotool (tools/install-deps).
set -euo pipefail
nebula=$1; scene=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_view
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 1024x768

"$nebula" view "$scene" --record camera.csv --screenshot shot --no-vsync --target-ms 8 >view.log 2>&1 &
view_pid=$!

wait_for_window  # its title gains "fps" once frames are being drawn (the scene is set up)
title() { xdotool getwindowname "$wid"; }
echo "window $wid: $(title)"
# No window manager: give the window the keyboard and put the pointer on it.
xdotool windowfocus --sync "$wid"
xdotool mousemove --window "$wid" 80 64
sleep 0.3

shot() {  # P, then wait for the file
    local n=$1
    xdotool key p
    for _ in $(seq 100); do [ -s "shot-$n.png" ] && [ -s "shot-$n.csv" ] && return 0; sleep 0.1; done
    echo "no shot-$n.png"; cat view.log; exit 1
}
shot 0001                               # the scene's own camera
# Fly forward for about a second; meanwhile dynamic resolution (--target-ms 8, far below what
# even this scene takes) shows a lowered quality in the title.
xdotool keydown w; sleep 0.7; title >moving_title.txt; sleep 0.3; xdotool keyup w
sleep 0.3
# Drag 40 pixels to the right with the left button: look right by 40 pixels' angle.
xdotool mousedown 1
for dx in 10 20 30 40; do xdotool mousemove --window "$wid" $((80 + dx)) 64; sleep 0.05; done
xdotool mouseup 1
sleep 0.3
shot 0002
# Go to the next nebula (the scene's first), which ends orbiting it.
xdotool key n
for _ in $(seq 200); do title | grep -q "| orbit " && break; sleep 0.1; done
title | grep -q "| orbit " || { echo "go-to did not end in orbit: $(title)"; cat view.log; exit 1; }
sleep 0.3
shot 0003
# Type a name: G, "fa", Tab completes to "far", Return flies there.
xdotool key g; xdotool type fa; xdotool key Tab
title | grep -q "go to: far_" || { sleep 0.5; title | grep -q "go to: far_" || { echo "no completion: $(title)"; exit 1; }; }
xdotool key Return
sleep 0.3
for _ in $(seq 200); do title | grep -q "| orbit far" && break; sleep 0.1; done
title | grep -q "| orbit far" || { echo "go-to far did not land: $(title)"; cat view.log; exit 1; }
sleep 0.3
shot 0004
# Click on "near" where it is in that view (projected from shot 4's camera): go-to it. Clicking
# leaves orbit; the pointer goes there first so that no drag is seen.
read -r px py < <(python3 "$here/check_view.py" --project "$scene" shot-0004.csv near)
echo "near is at pixel $px $py"
xdotool mousemove --window "$wid" "$px" "$py"; sleep 0.2; xdotool click 1
for _ in $(seq 200); do title | grep -q "| orbit near" && break; sleep 0.1; done
title | grep -q "| orbit near" || { echo "click on near did not land: $(title)"; cat view.log; exit 1; }
sleep 0.3
shot 0005
# Resize: the frame is shown scaled into the new size.
xdotool windowsize "$wid" 320 256
sleep 0.5
shot 0006
# Full screen (F11): the whole 1024x768 Xvfb screen; F11 again: back to 320x256.
xdotool key F11; sleep 0.5
shot 0007
xdotool key F11; sleep 0.5
shot 0008
xdotool key Escape
for _ in $(seq 100); do kill -0 "$view_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$view_pid" 2>/dev/null; then echo "Escape did not quit"; exit 1; fi
status=0; wait "$view_pid" || status=$?
view_pid=""
cat view.log
check_clean_quit view.log
[ "$status" = 0 ] || { echo "nebula view exited with $status"; exit 1; }
python3 "$here/check_view.py" "$nebula" "$scene" "$work"
