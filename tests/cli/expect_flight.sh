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
# plays_back SCENE NAME FRAMES: exports SCENE's camera, renders a copy of SCENE (paths made
# absolute) whose [flight] is that file instead of the keys, and compares FRAMES frames, bitwise,
# with the render of SCENE already in $dir/NAME.
plays_back() {
    local scene=$1 name=$2 frames=$3 stem repo
    stem=$(basename "$scene" .toml); repo="$(cd "$scenes/../.." && pwd)"
    "$nebula" flight export "$scene" -o "$dir/$name.csv" >"$dir/export_$name.log" 2>&1 || fail "$name: flight export failed"
    sed -e '/^\[flight\]/,$d' -e "s#\.\./\.\./catalogs#$repo/catalogs#" "$scene" >"$dir/${name}_playback.toml"
    printf '[flight]\ncamera_file = "%s"\n' "$dir/$name.csv" >>"$dir/${name}_playback.toml"
    "$nebula" render "$dir/${name}_playback.toml" --out "$dir/${name}_playback" --format png --quiet || fail "$name: playback render failed"
    for n in $(seq 0 $((frames - 1))); do
        cmp -s "$dir/$name/$(printf '%s_%04d.png' "$stem" "$n")" "$dir/${name}_playback/$(printf '%s_playback_%04d.png' "$name" "$n")" ||
            fail "$name: frame $n played back from the exported camera file differs"
    done
}

"$nebula" render "$scenes/flight.toml" --out "$dir/all" --format png --quiet || fail "flight render failed"
[ "$(ls "$dir"/all/flight_*.png | wc -l)" = 8 ] || fail "expected 8 frames (the flight's length), got $(ls "$dir"/all | wc -l)"
"$nebula" render "$scenes/flight.toml" --out "$dir/part" --frames 3-5 --format png --quiet || fail "range render failed"
for n in 3 4 5; do
    f=$(printf 'flight_%04d.png' "$n")
    cmp -s "$dir/all/$f" "$dir/part/$f" || fail "frame $n of the flight differs rendered alone"
done

plays_back "$scenes/flight.toml" all 8
[ "$(grep -vc "^#" "$dir/all.csv")" = 9 ] || fail "camera file: expected a header and 8 rows"
if [ -d "$scenes/../../catalogs/stellarium/stars" ]; then
    "$nebula" render "$scenes/overlay_fade.toml" --out "$dir/fade" --format png --quiet || fail "overlay flight render failed"
    plays_back "$scenes/overlay_fade.toml" fade 4
    grep -q "overlay_opacity" "$dir/fade.csv" || fail "the exported camera file has no overlay_opacity column"
fi

cp "$dir/all_playback.toml" "$dir/bad.toml"
printf 'time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg\n0,0,0,0,0,1,0,0,0,1,45\n0.5,nan,0,0,0,1,0,0,0,1,45\n' >"$dir/all.csv"
"$nebula" render "$dir/bad.toml" --out "$dir/bad" --quiet >"$dir/bad.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "a camera file with NaN: expected exit 2, got $status"
grep -qE "bad.toml:[0-9]+:15: flight.camera_file: .*all.csv:3: eye_x_pc: expected a finite number, got 'nan'" "$dir/bad.log" ||
    fail "a camera file with NaN: no message naming the scene, the file, the line and the field"
[ -e "$dir/bad" ] && [ -n "$(ls -A "$dir/bad")" ] && fail "the refused render wrote into its folder"
echo "ok: flight frames independent of the range, exported camera plays back bitwise (the overlay fade too), a bad camera file refused"
