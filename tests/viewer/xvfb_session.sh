# Sourced by the viewer tests (drive_view.sh, drive_clock.sh, drive_panel.sh): a private Xvfb
# and the `nebula view` window in it.
#   require_tools NAME           Xvfb, xdotool and python3 are there, or fail naming them
#   start_xvfb WxH               an Xvfb of that screen size; DISPLAY set; stopped at exit
#   wait_for_window              after starting `nebula view ... &` (its pid in view_pid): waits
#                                until its title shows fps (the scene is set up), sets wid
xvfb_pid=""; view_pid=""; wid=""
cleanup_xvfb_session() {
    [ -n "$view_pid" ] && kill "$view_pid" 2>/dev/null || true
    [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
}
trap cleanup_xvfb_session EXIT

require_tools() {
    for tool in Xvfb xdotool python3; do
        command -v "$tool" >/dev/null || { echo "$1: $tool is missing (run tools/install-deps)"; exit 1; }
    done
}

start_xvfb() {
    # -displayfd: Xvfb picks a free display itself and writes its number (no guessing, no races
    # with other tests' servers).
    Xvfb -displayfd 3 -screen 0 "$1x24" -nolisten tcp 3>display.txt 2>xvfb.log &
    xvfb_pid=$!
    for _ in $(seq 100); do [ -s display.txt ] && break; sleep 0.1; done
    [ -s display.txt ] || { echo "Xvfb did not start"; cat xvfb.log; exit 1; }
    export DISPLAY=":$(head -1 display.txt)"
    echo "Xvfb on $DISPLAY"
}

wait_for_window() {
    for _ in $(seq 1200); do
        kill -0 "$view_pid" 2>/dev/null || { echo "nebula view exited early"; cat view.log; exit 1; }
        wid=$(xdotool search --name "nebula view" 2>/dev/null | head -1 || true)
        if [ -n "$wid" ] && xdotool getwindowname "$wid" | grep -q fps; then return 0; fi
        sleep 0.1
    done
    echo "no frame drawn in 120 s"; cat view.log; exit 1
}

# check_clean_quit LOG: `nebula view` quit cleanly (issue 18): no GL error in any frame, and no
# GL object (texture, buffer, framebuffer, program, shader) left in the window's context once
# the scene was destroyed (ViewCommand counts them by name; a scene kept alive leaves ~60).
check_clean_quit() {
    grep -qE '^\[view\] quit: 0 GL errors in [0-9]+ frames; GL objects left: 0 textures, 0 buffers, 0 framebuffers, 0 programs, 0 shaders$' "$1" ||
        { echo "nebula view did not quit cleanly:"; grep '^\[view\] quit' "$1" || echo "(no quit line)"; exit 1; }
    echo "quit cleanly: $(grep '^\[view\] quit' "$1")"
}
