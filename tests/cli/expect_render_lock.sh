#!/usr/bin/env bash
# expect_render_lock.sh NEBULA DIR: two `nebula render` into one output folder. While a long render
# runs, a second into the same folder exits 2 with the refusal, writing nothing; after the first
# is killed with SIGKILL (no clean-up code runs), the folder is free again.
nebula=$1; dir=$2
scenes="$(dirname "$0")/../data/scenes/cli"
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; ls -la -- "$dir/frames"; cat -- "$dir".*.log 2>/dev/null; kill -9 "$pid" 2>/dev/null; exit 1; }

"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --quiet >"$dir.first.log" 2>&1 &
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
grep -qE "^nebula render: output folder .*/frames is in use by another nebula render; wait for it or choose another --out" "$dir.second.log" ||
    fail "second render: no refusal naming the folder"
[ -e "$dir/frames/many_frames_4000.png" ] && fail "the refused render wrote a frame"
kill -0 "$pid" 2>/dev/null || fail "the first render did not survive the second"

kill -9 "$pid"; wait "$pid" 2>/dev/null
"$nebula" render "$scenes/many_frames.toml" --out "$dir/frames" --frames 4000 --quiet >"$dir.third.log" 2>&1 ||
    fail "after SIGKILL of the holder the folder is still locked (exit $?)"
[ -e "$dir/frames/many_frames_4000.png" ] || fail "the render after SIGKILL wrote no frame"
echo "ok: a second render into a busy output folder is refused (exit 2); SIGKILL frees the folder"
