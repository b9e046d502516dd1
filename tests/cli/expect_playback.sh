#!/usr/bin/env bash
# `nebula render` of a time-evolving nebula as a user runs it: a generated many-step file, a
# scene with a [clock], every frame written; --time for one clock time; a bad --time refused.
#   expect_playback.sh NEBULA OUTPUT_DIR
set -euo pipefail
nebula=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
"$nebula" gen --out "$out/evolving.h5" --resolution 16 --time-steps 4 --time-span-myr 0.3 -q
cat >"$out/evolving.toml" <<'TOML'
[render]
width = 24
height = 24
steps = 16
[camera]
position = [0.0, -30.0, 0.0]
[animation]
frames = 3
frames_per_second = 1.0
[clock]
rate_myr_per_s = 0.1
mode = "once"
[[nebula]]
name = "evolving"
data = "evolving.h5"
size_pc = 12.0
TOML
fail() { echo "expect_playback: $*" >&2; exit 1; }
log=$("$nebula" render "$out/evolving.toml" --out "$out/frames" --format png 2>&1) || fail "render failed: $log"
grep -q "1 time-evolving nebula(e); clock 0 .. 0.3 Myr" <<<"$log" || fail "no clock line in: $log"
[ "$(ls "$out/frames" | wc -l)" = 3 ] || fail "expected 3 frames, got $(ls "$out/frames")"
cmp -s "$out/frames/evolving_0000.png" "$out/frames/evolving_0002.png" && fail "frames 0 and 2 are identical: time did not move"
"$nebula" render "$out/evolving.toml" --out "$out/fixed" --format png --time 0.2 -q || fail "--time 0.2 failed"
cmp -s "$out/fixed/evolving_0000.png" "$out/fixed/evolving_0002.png" || fail "--time: frames differ"
cmp -s "$out/fixed/evolving_0000.png" "$out/frames/evolving_0002.png" || fail "--time 0.2 is not frame 2 (0.2 Myr)"
set +e
msg=$("$nebula" render "$out/evolving.toml" --out "$out/bad" --time nan 2>&1); code=$?
set -e
[ "$code" = 2 ] || fail "--time nan: exit $code, expected 2"
grep -q -- "--time" <<<"$msg" || fail "--time nan: message does not name the option: $msg"
echo "expect_playback: ok"
