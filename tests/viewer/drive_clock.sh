#!/usr/bin/env bash
# drive_clock.sh NEBULA WORKDIR: the viewer's time controls (issue 18) in a real X server with
# real key events: a time-evolving nebula (gen --time-steps) on a [clock]; Space pauses, "."
# and "," step a frame, "]" doubles the rate and "B" reverses it. Each change prints the clock
# line, which must show the frame and the scene-clock time `nebula render` uses for that frame
# (0.005 Myr a frame here; the data span 0.3 Myr, 60 frames); a screenshot while paused equals `nebula render --frames N` of its
# camera (check_view.py's window-vs-render tolerance, and why, in its compare()).
set -euo pipefail
nebula=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_clock
rm -rf "$work"; mkdir -p "$work"; cd "$work"
"$nebula" gen --out evolving.h5 --resolution 16 --time-steps 4 --time-span-myr 0.3 -q
cat >evolving.toml <<'TOML'
[render]
width = 96
height = 96
steps = 32
jitter = false
[camera]
position = [0.0, -30.0, 0.0]
[animation]
frames = 300
frames_per_second = 10.0
[clock]
rate_myr_per_s = 0.05
mode = "once"
[[nebula]]
name = "evolving"
data = "evolving.h5"
size_pc = 12.0
TOML

start_xvfb 640x480

"$nebula" view evolving.toml --screenshot shot --no-vsync --fixed-quality --no-labels >view.log 2>&1 &
view_pid=$!
wait_for_window
xdotool getwindowname "$wid" | grep -q "| clock " || { echo "no clock in the title: $(xdotool getwindowname "$wid")"; exit 1; }
xdotool windowfocus --sync "$wid"
sleep 0.3
lines() { grep -c '^\[view\] clock ' view.log || true; }
press() {  # press KEY: one key, then wait for its clock line
    local before; before=$(lines)
    xdotool key "$1"
    for _ in $(seq 100); do [ "$(lines)" -gt "$before" ] && return 0; sleep 0.05; done
    echo "no clock line after $1"; cat view.log; exit 1
}
last() { grep '^\[view\] clock ' view.log | tail -1; }
press space
paused=$(last)
echo "$paused" | grep -q ", paused$" || { echo "Space did not pause: $paused"; exit 1; }
n=$(sed -E 's/.*\(frame ([0-9]+)\).*/\1/' <<<"$paused")
press period; press period; press period
python3 - "$(last)" "$((n + 3))" <<'PY' || exit 1
import re, sys
line, frame = sys.argv[1], int(sys.argv[2])
m = re.search(r"clock ([0-9.e+-]+) Myr \(frame (\d+)\), x1, paused", line)
assert m, "unexpected clock line: " + line
# The scene clock of frame f: 0.05 Myr/s at 10 frames/s, 0.005 Myr a frame (mode once).
assert int(m.group(2)) == frame, f"three steps from {frame - 3} gave frame {m.group(2)}"
assert abs(float(m.group(1)) - 0.005 * frame) < 1e-6, f"frame {frame} at {m.group(1)} Myr, expected {0.005 * frame}"
PY
press comma
last | grep -q "(frame $((n + 2))), x1, paused" || { echo "',' did not step back: $(last)"; exit 1; }
press bracketright
last | grep -q ", x2, paused" || { echo "']' did not double the rate: $(last)"; exit 1; }
press b
last | grep -q ", x-2, paused" || { echo "'B' did not reverse: $(last)"; exit 1; }
# A screenshot of the paused frame n + 2, to compare with the renderer's frame.
xdotool key p
for _ in $(seq 100); do [ -s shot-0001.png ] && [ -s shot-0001.csv ] && break; sleep 0.1; done
[ -s shot-0001.png ] || { echo "no screenshot"; cat view.log; exit 1; }
press space
last | grep -q ", x-2$" || { echo "Space did not play again: $(last)"; exit 1; }
xdotool key Escape
for _ in $(seq 100); do kill -0 "$view_pid" 2>/dev/null || break; sleep 0.1; done
status=0; wait "$view_pid" || status=$?
view_pid=""
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
"$nebula" render evolving.toml --frames $((n + 2)) --format png --out render --quiet
# The comparison can fail: frame 0 of the same camera is another image.
"$nebula" render evolving.toml --frames 0 --format png --out render0 --quiet
if python3 "$here/check_view.py" --compare shot-0001.png render0/evolving_0000.png "frame 0" >/dev/null; then
    echo "frame 0 looks like frame $((n + 2)): the nebula does not evolve enough to tell frames apart"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0001.png "render/evolving_$(printf %04d $((n + 2))).png" \
    "paused frame $((n + 2))" || { cat view.log; exit 1; }
echo "drive_clock: ok (paused at frame $n, stepped to $((n + 3)) and back to $((n + 2)))"
