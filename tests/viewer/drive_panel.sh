#!/usr/bin/env bash
# drive_panel.sh NEBULA SCENE WORKDIR: the viewer's panel (issue 18) in a real X server with
# real pointer events: `nebula view --panel`, two clicks on the exposure field's "+" (0.5 stops
# a step), a screenshot, Ctrl+S (save the scene); then checks that the window's frame equals `nebula render` of the same
# camera with the scene's exposure raised by 1 stop (check_view.py's window-vs-render tolerance)
# and differs from the render at the scene's own exposure (the comparison can fail), and that
# the panel is drawn in its rectangle and nowhere else (STEM-labels.png is what the window
# shows), and that the saved scene file renders to the window's frame. The clicks land on the "+" button by Dear ImGui 1.86's default layout: the panel at
# (8, 8), 300 px wide, items 150 px wide whose last 19 px are the "+" button, the first row's
# centre 36.5 px below the panel's top (title 19 px, padding 8 px, half a 19 px row).
set -euo pipefail
nebula=$1; scene=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_panel
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 800x600

"$nebula" view "$scene" --size 480x384 --panel --screenshot shot --save-scene "$work/saved" --no-vsync --fixed-quality --no-labels >view.log 2>&1 &
view_pid=$!
wait_for_window
xdotool windowfocus --sync "$wid"
sleep 0.3
changes() { grep -c '^\[view\] panel: ' view.log || true; }
click_plus() {
    local before; before=$(changes)
    xdotool mousemove --window "$wid" 156 44 click 1
    for _ in $(seq 100); do [ "$(changes)" -gt "$before" ] && return 0; sleep 0.05; done
    echo "the click on the exposure's + changed nothing"; cat view.log; exit 1
}
click_plus; sleep 0.2; click_plus
grep '^\[view\] panel: ' view.log | tail -1 | grep -q "exposure 1.5 stops" ||
    { echo "expected exposure 1.5 (0.5 + 2 x 0.5): $(grep '^\[view\] panel: ' view.log | tail -1)"; exit 1; }
# Clicks on the panel are not navigation: nothing was flown to.
grep -q '^\[view\] clicked' view.log && { echo "a click on the panel went to the navigation"; cat view.log; exit 1; }
xdotool key p
for _ in $(seq 100); do [ -s shot-0001.png ] && [ -s shot-0001-labels.png ] && break; sleep 0.1; done
[ -s shot-0001.png ] || { echo "no screenshot"; cat view.log; exit 1; }
xdotool key ctrl+s
for _ in $(seq 100); do grep -q '^\[view\] saved the scene to' view.log && break; sleep 0.1; done
grep -q "^\[view\] saved the scene to $work/saved-0001.toml" view.log || { echo "Ctrl+S saved nothing"; cat view.log; exit 1; }
xdotool key Escape
for _ in $(seq 100); do kill -0 "$view_pid" 2>/dev/null || break; sleep 0.1; done
status=0; wait "$view_pid" || status=$?
view_pid=""
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }

# The same scene, at the window's size, with the exposure the panel set, and with the scene's own.
sed -e 's/^exposure = 0.5$/exposure = 1.5/' -e 's/^width = 160$/width = 480/' -e 's/^height = 128$/height = 384/' "$scene" >brighter.toml
sed -e 's/^width = 160$/width = 480/' -e 's/^height = 128$/height = 384/' "$scene" >same.toml
grep -q "^exposure = 1.5$" brighter.toml || { echo "the scene has no 'exposure = 0.5' line to change"; exit 1; }
"$nebula" render brighter.toml --format png --out render --quiet
"$nebula" render same.toml --format png --out render --quiet
if python3 "$here/check_view.py" --compare shot-0001.png render/same_0000.png "scene exposure" >/dev/null; then
    echo "the window at +1 stop looks like the scene's own exposure: the panel changed nothing"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0001.png render/brighter_0000.png "exposure +1 stop from the panel"
# The saved scene (the window's size, camera and exposure) renders to what the window showed.
grep -q '^exposure = 1.5$' saved-0001.toml || { echo "the saved scene lost the panel's exposure"; cat saved-0001.toml; exit 1; }
"$nebula" render saved-0001.toml --format png --out render --quiet
python3 "$here/check_view.py" --compare shot-0001.png render/saved-0001_0000.png "the scene saved by Ctrl+S"
# The panel: drawn inside its rectangle, nowhere else: 300 px wide at (8, 8); 11 rows (title,
# exposure, tone curve, opacity, labels, the quality and nebula headers closed, the save button,
# the status' three lines) end at y ~ 272.
read -r inside outside < <(python3 "$here/check_view.py" --changed-within shot-0001.png shot-0001-labels.png 8 8 308 280)
echo "drive_panel: the panel changed $inside pixels inside its rectangle, $outside outside"
[ "$inside" -gt 2000 ] && [ "$outside" = 0 ] || { echo "the panel is not where it should be"; exit 1; }
echo "drive_panel: ok"
