#!/usr/bin/env bash
# expect_video.sh NEBULA DIR: `nebula render --video` encodes the sequence with ffmpeg; ffprobe
# must find every frame at the scene's size (48x32) and rate (24/1), H.264 yuv420p tagged BT.709;
# and the EXR frames carry the attributes compositors read (exrheader); a fisheye frame names its
# projection instead of a worldToNDC no matrix could hold.
nebula=$1; dir=$2
scene="$(dirname "$0")/../data/scenes/cli/sequence.toml"
rm -rf -- "$dir" && mkdir -p -- "$dir" || exit 1
fail() { echo "FAIL: $*"; cat -- "$dir"/*.log 2>/dev/null; exit 1; }

"$nebula" render "$scene" --out "$dir/frames" --video "$dir/film.mp4" >"$dir/render.log" 2>&1 ||
    fail "render --video failed"
probe=$(ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames,color_space \
    -of default=noprint_wrappers=1 "$dir/film.mp4") || fail "ffprobe cannot read the video"
for want in codec_name=h264 pix_fmt=yuv420p width=48 height=32 r_frame_rate=24/1 nb_read_frames=12 color_space=bt709; do
    grep -qx "$want" <<<"$probe" || fail "video: expected $want, ffprobe says: $probe"
done
ls -A "$dir" | grep -q partial && fail "the encode left a temporary"

header=$(exrheader "$dir/frames/sequence_0006.exr") || fail "exrheader cannot read frame 6"
for want in "chromaticities (type chromaticities)" "red   (0.64 0.33)" "white (0.3127 0.329)" \
            "worldToCamera (type m44f)" "worldToNDC (type m44f)" "framesPerSecond (type rational): 24/1" \
            "nebulaFrame (type int): 6" "nebulaTimeSeconds (type double): 0.25" "nebulaScene (type string)" \
            "nebulaCommand (type string)" 'nebulaProjection (type string): "perspective"'; do
    grep -qF -- "$want" <<<"$header" || fail "frame 6: exrheader shows no '$want'"
done
file "$dir/frames/sequence_0006.png" | grep -q "8-bit/color RGB," || fail "PNG frames are not RGB without --alpha"
# A dome master has no NDC matrix (no 4x4 describes a fisheye): it names its projection instead.
"$nebula" render "$scene" --out "$dir/dome" --frames 0 --format exr --projection fisheye --quiet || fail "fisheye render failed"
dome=$(exrheader "$dir/dome/sequence_0000.exr") || fail "exrheader cannot read the fisheye frame"
grep -qF 'nebulaProjection (type string): "fisheye"' <<<"$dome" || fail "fisheye frame: no nebulaProjection"
grep -qF "worldToNDC" <<<"$dome" && fail "fisheye frame: a worldToNDC matrix that cannot describe it"
grep -qF "worldToCamera (type m44f)" <<<"$dome" || fail "fisheye frame: no worldToCamera"

# Refusals: nothing encoded, exit 2.
"$nebula" render "$scene" --out "$dir/frames" --format exr --video "$dir/x.mp4" >"$dir/noexr.log" 2>&1
[ $? = 2 ] && grep -q "^nebula render: --video encodes the PNG frames: add png to --format" "$dir/noexr.log" ||
    fail "--video without png frames was not refused"
"$nebula" render "$scene" --out "$dir/frames" --video "$dir/x.avi" >"$dir/badext.log" 2>&1
[ $? = 2 ] && grep -q "expected a .mp4, .mov or .mkv file for h264" "$dir/badext.log" || fail "--video x.avi was not refused"
[ -e "$dir/x.mp4" ] || [ -e "$dir/x.avi" ] && fail "a refused --video wrote a file"
echo "ok: 12 frames of 48x32 at 24/1 in H.264 yuv420p BT.709; EXR chromaticities, camera, frame and provenance attributes"
