#!/usr/bin/env bash
# drive_reload.sh NEBULA SCENE WORKDIR: the scene file edited while `nebula view` shows it
# (issue 18: "a broken scene at start or after a live edit: the message in the window, nothing
# lost"), in a real X server with real key and pointer events:
#   1. the file does not load at start: the window opens and says why (exit would lose the
#      window the user is about to fix the file for);
#   2. the file is fixed: the scene appears; a drag turns the camera, P takes shot 1;
#   3. an edit that does not load: the window keeps the scene and the camera (shot 2's frame is
#      `nebula render` of the last good file from shot 2's camera, which is shot 1's) and shows
#      the error along the bottom of the window, nowhere else (shot 2 with and without it);
#   4. a good edit (exposure +1 stop): loaded into the same window from the same camera
#      (shot 3's camera is shot 1's, not the file's) and shot 3 is `nebula render` of the new
#      file from that camera (check_view.py's window-vs-render tolerance), unlike the old file;
#   5. Escape: a clean quit, the two scenes replaced before it released too.
set -euo pipefail
nebula=$1; scene=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_reload
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 800x600

grep -q '^exposure = 0.5$' "$scene" || { echo "$scene has no 'exposure = 0.5' line to edit"; exit 1; }
sed -e 's/^width = 160$/width = 480/' -e 's/^height = 128$/height = 384/' "$scene" >good.toml
sed -e 's/^exposure = 0.5$/exposure = "bright"/' good.toml >broken.toml
sed -e 's/^exposure = 0.5$/exposure = 1.5/' good.toml >brighter.toml
# Each edit is written whole and renamed over the file, as editors save.
edit() { cp "$1" scene.toml.tmp && mv scene.toml.tmp scene.toml; }
wait_log() {
    for _ in $(seq 300); do grep -qE "$1" view.log && return 0; sleep 0.1; done
    echo "not in the log after 30 s: $1"; cat view.log; exit 1
}
shot() {
    xdotool key p
    for _ in $(seq 200); do [ -s "shot-000$1.png" ] && [ -s "shot-000$1-labels.png" ] && return 0; sleep 0.1; done
    echo "no screenshot $1"; cat view.log; exit 1
}

edit broken.toml
"$nebula" view scene.toml --size 480x384 --screenshot shot --no-vsync --fixed-quality --no-labels >view.log 2>&1 &
view_pid=$!
# 1. The window is open, the error named on stderr (and in the window), no scene yet.
wait_log 'scene\.toml:[0-9]+:[0-9]+: render\.exposure: '
for _ in $(seq 300); do wid=$(xdotool search --name "nebula view" 2>/dev/null | head -1 || true); [ -n "$wid" ] && break; sleep 0.1; done
[ -n "$wid" ] || { echo "no window for a scene that does not load"; cat view.log; exit 1; }
kill -0 "$view_pid" 2>/dev/null || { echo "nebula view exited on a scene that does not load"; cat view.log; exit 1; }
# 2. Fixed: the scene appears (its title shows fps).
edit good.toml
wait_for_window
xdotool windowfocus --sync "$wid"
xdotool mousemove --window "$wid" 240 192 mousedown 1 mousemove --window "$wid" 280 192 mouseup 1
sleep 0.5
shot 1
# 3. An edit that does not load.
edit broken.toml
wait_log '^\[view\] scene\.toml does not load'
sleep 0.3
shot 2
kill -0 "$view_pid" 2>/dev/null || { echo "nebula view exited on a broken edit"; cat view.log; exit 1; }
# 4. A good edit.
edit brighter.toml
wait_log '^\[view\] reloaded scene\.toml'
sleep 0.3
shot 3
xdotool key Escape
for _ in $(seq 100); do kill -0 "$view_pid" 2>/dev/null || break; sleep 0.1; done
status=0; wait "$view_pid" || status=$?
view_pid=""
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
cat view.log
check_clean_quit view.log
grep -q '^\[view\] the scene file was loaded again 1 time(s)$' view.log ||
    { echo "expected one reload (the fix at start is the first load)"; exit 1; }

# The camera: turned by the drag (not the file's, which looks along +y), and kept through both
# edits.
awk -F, 'NR == 3 { exit !($5 > 0.01) }' shot-0001.csv ||
    { echo "the drag did not turn the camera (so the reload keeping it shows nothing)"; cat shot-0001.csv; exit 1; }
# Within 1e-12: the new scene's navigator takes the camera and orthonormalises its basis again,
# which may move the last bit; the file's camera is 0.07 away in forward_x.
python3 - shot-0001.csv shot-0003.csv <<'PY' || { echo "the reload moved the camera:"; cat shot-0001.csv shot-0003.csv; exit 1; }
import sys
rows = [open(p).read().splitlines()[2].split(",")[1:11] for p in sys.argv[1:3]]
sys.exit(0 if all(abs(float(a) - float(b)) < 1e-12 for a, b in zip(*rows)) else 1)
PY
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>good.toml
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>brighter.toml
"$nebula" render good.toml --format png --out render --quiet
"$nebula" render brighter.toml --format png --out render --quiet
python3 "$here/check_view.py" --compare shot-0001.png render/good_0000.png "the fixed file"
python3 "$here/check_view.py" --compare shot-0002.png render/good_0000.png "the scene kept through a broken edit"
# The error is drawn along the bottom (the notice's place) and nowhere else.
read -r inside outside < <(python3 "$here/check_view.py" --changed-within shot-0002.png shot-0002-labels.png 0 200 480 384)
[ "$inside" -gt 500 ] && [ "$outside" = 0 ] ||
    { echo "the broken edit's message: $inside pixels drawn along the bottom, $outside elsewhere"; exit 1; }
echo "ok:   the error shown along the bottom of the window ($inside pixels), nowhere else"
if python3 "$here/check_view.py" --compare shot-0003.png render/good_0000.png "the old file" >/dev/null; then
    echo "after the edit the window still looks like the old file"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0003.png render/brighter_0000.png "the edited file, loaded again"
echo "drive_reload: ok"
