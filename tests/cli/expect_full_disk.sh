#!/usr/bin/env bash
# expect_full_disk.sh NEBULA DIR: a render that fills its disk (issue 16). On a 200 KiB tmpfs
# the 8-frame flight's EXRs run out of space part-way: the render must stop with exit 2 and a
# message naming the frame and "No space left on device", leave only complete frames (no
# temporaries), and, once there is room again, --resume must render exactly the missing frames,
# equal to an uninterrupted render. Needs root to mount a tmpfs: skipped (77) where it cannot.
nebula=$1; dir=$2
scene="$(dirname "$0")/../scenes/flight.toml"
umount "$dir/disk" 2>/dev/null  # left mounted by a run that was killed
rm -rf -- "$dir" && mkdir -p -- "$dir/disk" || exit 1
mount -t tmpfs -o size=200k nebula-full-disk "$dir/disk" 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
trap 'umount "$dir/disk" 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; ls -la -- "$dir/disk/out" 2>/dev/null; cat -- "$dir"/*.log 2>/dev/null; exit 1; }

"$nebula" render "$scene" --out "$dir/ref" --format exr --quiet || fail "reference render failed"
"$nebula" render "$scene" --out "$dir/disk/out" --format exr --quiet >"$dir/full.log" 2>&1
status=$?
[ "$status" -eq 2 ] || fail "expected exit 2 on a full disk, got $status"
grep -Eq "^nebula render: cannot write $dir/disk/out/flight_[0-9]{4}\.exr: .*No space left on device" "$dir/full.log" ||
    fail "the message does not name the frame and the full disk"
ls -a "$dir/disk/out" | grep -q partial && fail "a temporary was left behind"
complete=$(ls "$dir/disk/out" | grep -c '^flight_.*\.exr$')
[ "$complete" -ge 1 ] && [ "$complete" -lt 8 ] || fail "expected some but not all frames before the disk filled, got $complete"
for f in "$dir"/disk/out/flight_*.exr; do
    idiff -q -fail 0 -warn 0 "$f" "$dir/ref/$(basename "$f")" >/dev/null || fail "$(basename "$f") is not the complete frame"
done

mount -o remount,size=4m "$dir/disk" || fail "cannot grow the tmpfs"
"$nebula" render "$scene" --out "$dir/disk/out" --format exr --resume >"$dir/resume.log" 2>&1 || fail "--resume failed"
grep -q -- "--resume: $complete of 8 frame(s) already complete" "$dir/resume.log" || fail "--resume did not skip the $complete complete frames"
for n in 0 1 2 3 4 5 6 7; do
    f=$(printf 'flight_%04d.exr' "$n")
    idiff -q -fail 0 -warn 0 "$dir/disk/out/$f" "$dir/ref/$f" >/dev/null || fail "frame $n after --resume differs from the uninterrupted render"
done
echo "PASS: stopped after $complete frame(s) with exit 2 and a clear message; --resume rendered the rest"
