#!/usr/bin/env bash
# expect_interrupt.sh NEBULA DIR: a real SIGINT and SIGTERM sent to real long-running `nebula gen`
# and `nebula render` processes. Each must stop within a second with exit 130 / 143 and a
# one-line message, remove the temporary it was writing and keep every complete output; and a
# later run must remove the temporaries a dead process left (but not a live one's).
nebula=$1; dir=$2
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; ls -la -- "$dir"; [ -f "$dir.log" ] && cat -- "$dir.log"; exit 1; }

# Waits up to 60 s for a file matching the glob $1 to exist.
await() {
    for _ in $(seq 600); do
        compgen -G "$1" >/dev/null && return 0
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.1
    done
    return 1
}
# Sends signal $1 to $pid; expects exit $2 within 1 s and message $3.
interrupt() {
    local start end status
    start=$(date +%s%N)
    kill -"$1" "$pid"
    wait "$pid"; status=$?
    end=$(date +%s%N)
    [ "$status" = "$2" ] || fail "SIG$1: expected exit $2, got $status"
    [ $(( (end - start) / 1000000 )) -le 1000 ] || fail "SIG$1: took $(( (end - start) / 1000000 )) ms to stop"
    grep -qE "$3" "$dir.log" || fail "SIG$1: no message /$3/"
}

# A complete output from before, which no interrupt may touch; temporaries of a dead process
# (a PID above any pid_max: never alive) and of a live one (this shell).
"$nebula" gen --resolution 16 --seed 1 --out "$dir/kept.h5" >/dev/null 2>&1 || fail "gen 16"
touch "$dir/old.h5.partial-2147483646" "$dir/.old_0000.partial-2147483646.png" "$dir/live.h5.partial-$$"

# A non-interactive shell starts background jobs with SIGINT ignored, and nebula (rightly) keeps
# an ignored SIGINT ignored; env --default-signal gives them the disposition a terminal would.
# SIGINT while an HII region is written step by step (its temporary exists throughout).
env --default-signal=INT "$nebula" gen --time-steps 1000 --time-span-myr 0.5 --resolution 32 --out "$dir/hii.h5" >"$dir.log" 2>&1 &
pid=$!
await "$dir/hii.h5.partial-$pid" || fail "gen --time-steps never wrote its temporary"
sleep 0.3
interrupt INT 130 "^nebula: interrupted \(SIGINT\); removed the temporary files"
[ -e "$dir/hii.h5.partial-$pid" ] && fail "SIGINT left the temporary hii.h5.partial-$pid"
[ -e "$dir/hii.h5" ] && fail "SIGINT left an incomplete hii.h5"
grep -q "removed .*old.h5.partial-2147483646, left by a process that no longer runs" "$dir.log" ||
    fail "the stale temporary of a dead process was not reported removed"
[ -e "$dir/old.h5.partial-2147483646" ] && fail "the stale temporary of a dead process is still there"
[ -e "$dir/.old_0000.partial-2147483646.png" ] && fail "the stale image temporary of a dead process is still there"
[ -e "$dir/live.h5.partial-$$" ] || fail "the temporary of a live process was removed"

# SIGTERM while a 256^3 nebula is generated (before or while its file is written).
env --default-signal=INT "$nebula" gen --resolution 256 --out "$dir/big.h5" >"$dir.log" 2>&1 &
pid=$!
sleep 1
kill -0 "$pid" 2>/dev/null || fail "gen 256 ended within a second: too fast to interrupt"
interrupt TERM 143 "^nebula: terminated \(SIGTERM\)"
compgen -G "$dir/big.h5*" >/dev/null && fail "SIGTERM left $(ls "$dir"/big.h5*)"

# SIGTERM during a render of many frames: the frames written are complete, no temporary stays.
env --default-signal=INT "$nebula" render "$(dirname "$0")/../data/scenes/cli/many_frames.toml" --out "$dir/frames" >"$dir.log" 2>&1 &
pid=$!
await "$dir/frames/many_frames_0001.png" || fail "render never wrote frame 1"
interrupt TERM 143 "^nebula: terminated \(SIGTERM\)"
compgen -G "$dir/frames/.*partial*" >/dev/null && fail "SIGTERM left $(ls -a "$dir"/frames/.*partial*)"
for f in "$dir"/frames/*.png; do
    # A complete PNG ends with its IEND chunk.
    [ "$(tail -c 8 "$f" | od -An -c | tr -d ' \n')" = 'IEND256B`202' ] || fail "$f is not a complete PNG"
done
[ -e "$dir/kept.h5" ] || fail "a complete output was removed"
rm -f -- "$dir/live.h5.partial-$$"
echo "ok: SIGINT and SIGTERM stop gen and render within a second, nothing partial left, complete outputs kept"
