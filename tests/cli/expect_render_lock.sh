#!/usr/bin/env bash
# expect_render_lock.sh NEBULA DIR: `nebula render`s into one output folder (app/FrameRangeLock.h).
# While a long render of frames 0-4499 runs, a second of an overlapping frame exits 2 with the
# refusal, writing nothing, while one of a frame outside its range (a render farm's other task)
# runs beside it; after the first is killed with SIGKILL (no clean-up code runs), its frames are
# free again.
nebula=$1; dir=$2
scenes="$(dirname "$0")/../data/scenes/cli"
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; ls -la -- "$dir/frames"; cat -- "$dir".*.log 2>/dev/null; kill -9 "$pid" 2>/dev/null; exit 1; }

"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --frames 0-4499 --quiet >"$dir.first.log" 2>&1 &
pid=$!
# The first frame written means the lock is held (it is taken before the GL context).
for _ in $(seq 600); do
    [ -e "$dir/frames/many_frames_0001.png" ] && break
    kill -0 "$pid" 2>/dev/null || fail "the first render ended early"
    sleep 0.1
done
[ -e "$dir/frames/many_frames_0001.png" ] || fail "the first render never wrote frame 1"

"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --frames 4000 --quiet >"$dir.second.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "second render into the same folder: expected exit 2, got $status"
grep -qE "^nebula render: output folder .*/frames: frame 4000 of many_frames overlap a nebula render running into it; wait for it, render other --frames, or choose another --out" "$dir.second.log" ||
    fail "second render: no refusal naming the folder and the frame"
[ -e "$dir/frames/many_frames_4000.png" ] && fail "the refused render wrote a frame"
kill -0 "$pid" 2>/dev/null || fail "the first render did not survive the second"

"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --frames 4600-4601 --quiet >"$dir.beside.log" 2>&1 ||
    fail "a render of frames outside the running one's range was refused (exit $?)"
[ -e "$dir/frames/many_frames_4601.png" ] || fail "the render beside the first wrote no frame"
kill -0 "$pid" 2>/dev/null || fail "the first render did not survive the one beside it"

kill -9 "$pid"; wait "$pid" 2>/dev/null
"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --frames 4000 --quiet >"$dir.third.log" 2>&1 ||
    fail "after SIGKILL of the holder the folder is still locked (exit $?)"
[ -e "$dir/frames/many_frames_4000.png" ] || fail "the render after SIGKILL wrote no frame"
echo "ok: a render of frames another render holds is refused (exit 2), one of other frames runs beside it; SIGKILL frees the frames"
