#!/usr/bin/env bash
# expect_resume.sh NEBULA DIR: image sequences that stop and resume (`nebula render --resume`).
#  - frame N is the same image whichever range renders it: frames 3-5 alone equal frames 3-5 of
#    a 0-11 render (PNG bytes; EXR pixels through idiff, since the EXR header names the command);
#  - a render killed with SIGKILL leaves only complete frames; --resume renders the rest, removes
#    the killed process's temporaries, and the result equals the uninterrupted render;
#  - --resume re-renders a frame cut short and one with a format missing, and nothing else;
#  - --resume refuses a folder whose frames another render made (another size), naming it.
nebula=$1; dir=$2
scene="$(dirname "$0")/../data/scenes/cli/sequence.toml"
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; ls -la -- "$dir"/* 2>/dev/null; cat -- "$dir"/*.log 2>/dev/null; exit 1; }
same_frame() {  # same_frame DIR_A DIR_B N
    local f; f=$(printf 'sequence_%04d' "$3")
    cmp -s "$1/$f.png" "$2/$f.png" || fail "frame $3: PNG of $1 and $2 differ"
    idiff -q -fail 0 -warn 0 "$1/$f.exr" "$2/$f.exr" >/dev/null || fail "frame $3: EXR pixels of $1 and $2 differ"
}

"$nebula" render "$scene" --out "$dir/ref" --quiet || fail "reference render failed"
"$nebula" render "$scene" --out "$dir/range" --frames 3-5 --quiet || fail "range render failed"
for n in 3 4 5; do same_frame "$dir/ref" "$dir/range" $n; done

# Killed mid-sequence (SIGKILL runs no clean-up code): a long sequence of cheap frames, killed
# once its third frame is there (some tens of frames in), then frames 0-149 resumed and compared.
long="$(dirname "$0")/../data/scenes/cli/many_frames.toml"
"$nebula" render "$long" --out "$dir/long_ref" --frames 0-149 --quiet || fail "long reference render failed"
"$nebula" render "$long" --out "$dir/long" --quiet >"$dir/killed.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
    [ -e "$dir/long/many_frames_0002.exr" ] && break
    kill -0 "$pid" 2>/dev/null || fail "the long render ended early"
    sleep 0.05
done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
for f in "$dir"/long/many_frames_*.png; do
    file "$f" | grep -q "PNG image data, 64 x 64" || fail "killed render left $f incomplete"
done
"$nebula" render "$long" --out "$dir/long" --frames 0-149 --resume >"$dir/resume1.log" 2>&1 || fail "resume after SIGKILL failed"
grep -qE -- "--resume: [0-9]+ of 150 frame\(s\) already complete in .*, [1-9][0-9]* to render" "$dir/resume1.log" ||
    fail "the render was not killed mid-sequence (nothing left to resume), so this checks nothing"
ls -A "$dir/long" | grep -q partial && fail "--resume left the killed render's temporaries"
for n in $(seq 0 149); do
    f=$(printf 'many_frames_%04d' "$n")
    cmp -s "$dir/long_ref/$f.png" "$dir/long/$f.png" || fail "frame $n: PNG after SIGKILL + resume differs"
    # EXR pixels of a sample (idiff starts slowly): the first frames and the last.
    if [ "$n" -lt 12 ] || [ "$n" = 149 ]; then
        idiff -q -fail 0 -warn 0 "$dir/long_ref/$f.exr" "$dir/long/$f.exr" >/dev/null || fail "frame $n: EXR after SIGKILL + resume differs"
    fi
done

# The damaged frames below are those of a whole render.
"$nebula" render "$scene" --out "$dir/killed" --quiet || fail "render to damage failed"

# A frame cut short (as by a full disk under another writer) and a format missing.
head -c 200 "$dir/killed/sequence_0005.png" >"$dir/cut.png" && mv "$dir/cut.png" "$dir/killed/sequence_0005.png"
rm "$dir/killed/sequence_0007.exr"
"$nebula" render "$scene" --out "$dir/killed" --resume >"$dir/resume2.log" 2>&1 || fail "second resume failed"
grep -q -- "--resume: 10 of 12 frame(s) already complete in $dir/killed, 2 to render" "$dir/resume2.log" ||
    fail "second resume did not find exactly frames 5 and 7 to render"
for n in 5 7; do same_frame "$dir/ref" "$dir/killed" $n; done

# Frames of another render are not mixed in.
"$nebula" render "$scene" --out "$dir/killed" --resume --size 64x48 >"$dir/other.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "--resume over another size: expected exit 2, got $status"
grep -qE "^nebula render: --resume: .*killed holds frames of sequence from another render \(size: 48x32 there, 64x48 now\)" "$dir/other.log" ||
    fail "--resume over another size: no message naming what differs"
echo "ok: frames independent of the range, SIGKILL + --resume equals an uninterrupted render, damaged frames re-rendered, another render's frames refused"
