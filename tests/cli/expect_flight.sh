#!/usr/bin/env bash
# expect_flight.sh NEBULA DIR: a scripted flight (tests/scenes/flight.toml) as a user renders it.
#  - frames 3-5 rendered alone equal frames 3-5 of the whole 0-7 render (PNG bytes);
#  - `nebula flight export` writes its per-frame camera; a scene playing that file back as its
#    [flight] camera_file renders the same frames, bitwise; so does a flight that fades the
#    [overlay] (tests/scenes/overlay_fade.toml: the file carries overlay_opacity), where the
#    Stellarium catalogue is fetched;
#  - a bad flight is refused with file:line:col and exit 2, writing nothing.
nebula=$1; dir=$2
scenes="$(cd "$(dirname "$0")/../scenes" && pwd)"
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; cat -- "$dir"/*.log 2>/dev/null; exit 1; }

"$nebula" render "$scenes/flight.toml" --out "$dir/all" --format png --quiet || fail "flight render failed"
[ "$(ls "$dir"/all/flight_*.png | wc -l)" = 8 ] || fail "expected 8 frames (the flight's length), got $(ls "$dir"/all | wc -l)"
"$nebula" render "$scenes/flight.toml" --out "$dir/part" --frames 3-5 --format png --quiet || fail "range render failed"
for n in 3 4 5; do
    f=$(printf 'flight_%04d.png' "$n")
    cmp -s "$dir/all/$f" "$dir/part/$f" || fail "frame $n of the flight differs rendered alone"
done

"$nebula" flight export "$scenes/flight.toml" -o "$dir/camera.csv" >"$dir/export.log" 2>&1 || fail "flight export failed"
[ "$(grep -vc "^#" "$dir/camera.csv")" = 9 ] || fail "camera file: expected a header and 8 rows"
# The same scene with the camera file instead of the keys.
sed -e '/^\[flight\]/,$d' "$scenes/flight.toml" >"$dir/playback.toml"
printf '[flight]\ncamera_file = "%s"\n' "$dir/camera.csv" >>"$dir/playback.toml"
"$nebula" render "$dir/playback.toml" --out "$dir/playback" --format png --quiet || fail "playback render failed"
for n in $(seq 0 7); do
    cmp -s "$dir/all/$(printf 'flight_%04d.png' "$n")" "$dir/playback/$(printf 'playback_%04d.png' "$n")" ||
        fail "frame $n played back from the exported camera file differs from the flight"
done

if [ -d "$scenes/../../catalogs/stellarium/stars" ]; then
    repo="$(cd "$scenes/../.." && pwd)"
    "$nebula" render "$scenes/overlay_fade.toml" --out "$dir/fade" --format png --quiet || fail "overlay flight render failed"
    "$nebula" flight export "$scenes/overlay_fade.toml" -o "$dir/fade.csv" >"$dir/export_fade.log" 2>&1 || fail "overlay flight export failed"
    grep -q "overlay_opacity" "$dir/fade.csv" || fail "the exported camera file has no overlay_opacity column"
    sed -e '/^\[flight\]/,$d' -e "s#\.\./\.\./catalogs#$repo/catalogs#" "$scenes/overlay_fade.toml" >"$dir/fade_playback.toml"
    printf '[flight]\ncamera_file = "%s"\n' "$dir/fade.csv" >>"$dir/fade_playback.toml"
    "$nebula" render "$dir/fade_playback.toml" --out "$dir/fade_playback" --format png --quiet || fail "overlay playback render failed"
    for n in $(seq 0 3); do
        cmp -s "$dir/fade/$(printf 'overlay_fade_%04d.png' "$n")" "$dir/fade_playback/$(printf 'fade_playback_%04d.png' "$n")" ||
            fail "frame $n of the overlay fade played back from its camera file differs"
    done
fi

cp "$dir/playback.toml" "$dir/bad.toml"
printf 'time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg\n0,0,0,0,0,1,0,0,0,1,45\n0.5,nan,0,0,0,1,0,0,0,1,45\n' >"$dir/camera.csv"
"$nebula" render "$dir/bad.toml" --out "$dir/bad" --quiet >"$dir/bad.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "a camera file with NaN: expected exit 2, got $status"
grep -qE "bad.toml:[0-9]+:15: flight.camera_file: .*camera.csv:3: eye_x_pc: expected a finite number, got 'nan'" "$dir/bad.log" ||
    fail "a camera file with NaN: no message naming the scene, the file, the line and the field"
[ -e "$dir/bad" ] && [ -n "$(ls -A "$dir/bad")" ] && fail "the refused render wrote into its folder"
echo "ok: flight frames independent of the range, exported camera plays back bitwise (the overlay fade too), a bad camera file refused"
