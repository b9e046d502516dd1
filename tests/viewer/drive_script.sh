#!/usr/bin/env bash
# drive_script.sh NEBULA SCENE SCRIPT WORKDIR: `nebula view --script` (issue 18) in a real X
# server: the script (tests/viewer/panel_edits.script) selects the nebula, turns the camera by a
# drag, changes the albedo, moves a star, raises [OIII] and the exposure, waits for the new
# light, takes a screenshot, saves the scene and quits. Checks, each against `nebula render`
# with check_view.py's window-vs-render tolerance:
#  - the same changes made in the scene file by hand (sed), seen from the screenshot's camera
#    (its CSV as the [flight] camera_file), render what the window showed: the panel changes
#    the image as the scene file's keys do;
#  - the unchanged scene from that camera does not (so the comparison can fail);
#  - the saved scene renders what the window showed (the save-scene round trip).
set -euo pipefail
nebula=$1; scene=$2; script=$3; work=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/xvfb_session.sh"
require_tools drive_script
rm -rf "$work"; mkdir -p "$work"; cd "$work"
start_xvfb 640x480
cp "$scene" scene.toml

# The albedo the script sets needs its scattering table; made here, in the foreground, so the
# window's background sweep (nice 19) does not spend minutes computing it on a loaded machine
# (76 s measured on an empty cache while a build ran). The sweep itself is what is tested.
sed -e 's/^density_scale = 5.0$/density_scale = 5.0\nalbedo = 0.8/' "$scene" >warm.toml
"$nebula" render warm.toml --format png --out warm --quiet
status=0
timeout 180 "$nebula" view scene.toml --size 256x192 --script "$script" --screenshot shot \
    --save-scene "$work/saved" --no-vsync --fixed-quality >view.log 2>&1 || status=$?
[ "$status" = 0 ] || { echo "nebula view exited with $status"; cat view.log; exit 1; }
cat view.log
check_clean_quit view.log
grep -q '(re-illuminating)' view.log || { echo "no background sweep was asked for"; exit 1; }
[ -s shot-0001.png ] && [ -s shot-0001.csv ] && [ -s shot-0001.exr ] || { echo "no screenshot (PNG, CSV and EXR)"; exit 1; }
[ -s saved-0001.toml ] || { echo "no saved scene"; exit 1; }

# The same changes by hand in the scene file, at the window's size, from the screenshot's camera.
sed -e 's/^width = 128$/width = 256/' -e 's/^height = 96$/height = 192/' "$scene" >size.toml
sed -e 's/^exposure = -3.5$/exposure = -3.0/' \
    -e 's/^density_scale = 5.0$/density_scale = 5.0\nalbedo = 0.8/' \
    -e 's/^oiii_strength = 5.0$/oiii_strength = 9.0/' \
    -e 's/^offset_pc = \[-4.0, 2.0, 1.0\]$/offset_pc = [-3.0, 1.5, 1.0]/' size.toml >edited.toml
for line in 'exposure = -3.0' 'albedo = 0.8' 'oiii_strength = 9.0' 'offset_pc = \[-3.0, 1.5, 1.0\]' 'width = 256'; do
    grep -q "^$line$" edited.toml || { echo "the scene has no line to change into '$line'"; exit 1; }
done
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>edited.toml
printf '\n[flight]\ncamera_file = "shot-0001.csv"\n' >>size.toml
"$nebula" render edited.toml --format png --out render --quiet
"$nebula" render size.toml --format png --out render --quiet
"$nebula" render saved-0001.toml --format png --out render --quiet
if python3 "$here/check_view.py" --compare shot-0001.png render/size_0000.png "the unchanged scene" >/dev/null; then
    echo "the window looks like the unchanged scene: the panel's changes changed nothing"; exit 1
fi
python3 "$here/check_view.py" --compare shot-0001.png render/edited_0000.png "the same changes in the scene file"
python3 "$here/check_view.py" --compare shot-0001.png render/saved-0001_0000.png "the saved scene"
grep -q '^albedo = 0.8$' saved-0001.toml || { echo "the saved scene lost the albedo"; cat saved-0001.toml; exit 1; }
echo "drive_script: ok"
