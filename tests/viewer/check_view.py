#!/usr/bin/env python3
"""check_view.py NEBULA SCENE WORKDIR: checks what drive_view.sh made `nebula view` do.

shot-000N.png is the window's pixels (glReadPixels of what the next swap shows), shot-000N.csv
its camera (scene/CameraPathFile.h format), camera.csv every frame's camera. Checks:
  1. shot 1 is the scene's [camera];
  2. holding W for ~1 s moved the eye along the view direction, as far as the speed law says
     (speed = distance to the nearest surface / 1 s: between 25% and 100% of that distance);
  3. the 40-pixel drag turned the view right by 40 pixels' angle (fov / height per pixel);
  4. go-to (N, then G fa<Tab><Return>, then a click on "near") landed with its target centred
     at goToDistance;
  5. the window's pixels equal `nebula render` of the same camera (shots 1, 3 and 4);
  6. the recorded path is a valid camera file (times increasing, unit vectors) that contains
     the shots' cameras;
  7. dynamic resolution lowered the quality while W was held (and came back: 5 holds at full);
  8. after the resize the window (and its screenshot) is 320x256; F11 makes it the whole screen
     and F11 again brings it back.
"""
import math
import os
import re
import struct
import subprocess
import sys
import zlib

compare_args = None
if sys.argv[1] == "--project":
    # --project SCENE CAMERA.csv NEBULA: the window pixel (x, y from the top) of NEBULA's centre.
    _, _, scene_path, camera_csv, which = sys.argv[:5]
    nebula, scene, work = None, scene_path, None
elif sys.argv[1] == "--compare":
    # --compare WINDOW.png RENDER.png WHAT: check 5 alone, for drive_clock.sh.
    compare_args = sys.argv[2:5]
    nebula, scene, work = None, None, None
elif sys.argv[1] == "--changed-within":
    # --changed-within A.png B.png X0 Y0 X1 Y1: pixels that differ inside and outside the box
    # (drive_panel.sh: the panel is drawn in its rectangle and nowhere else).
    compare_args = None
    changed_args = sys.argv[2:8]
    nebula, scene, work = None, None, None
else:
    nebula, scene, work = sys.argv[1:4]
failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def read_png(path):
    """8-bit RGB/RGBA PNG -> (width, height, channels, bytes); enough for OSG's writer."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (path, depth, colour)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    out = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return width, height, channels, bytes(out)


def read_cameras(path):
    rows = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("time_s"):
            continue
        # The 11 camera columns; exposure_stops and overlay_opacity may follow, empty or not
        # (CameraPathFile.h).
        v = [float(x) for x in line.split(",")[:11]]
        rows.append({"t": v[0], "eye": v[1:4], "forward": v[4:7], "up": v[7:10], "fov": v[10]})
    return rows


def sub(a, b): return [x - y for x, y in zip(a, b)]
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def norm(a): return math.sqrt(dot(a, a))
def angle(a, b): return math.degrees(math.acos(max(-1.0, min(1.0, dot(a, b) / (norm(a) * norm(b))))))


def scene_text():
    return open(scene).read()


def section(name):
    """The lines of TOML table [name] (up to the next table header)."""
    m = re.search(r"^\[" + name + r"\]\n((?:(?!\[).*\n)*)", scene_text(), re.M)
    return m.group(1)


def toml_vec(name):
    m = re.search(r"^" + name + r"\s*=\s*\[([^\]]*)\]", section("camera"), re.M)
    return [float(x) for x in m.group(1).split(",")]


def toml_num(name, table):
    return float(re.search(r"^" + name + r"\s*=\s*([-0-9.e]+)", section(table), re.M).group(1))


def nebulae():
    """(name, centre, bounding radius) of the scene's [[nebula]] entries, in order."""
    out = []
    for block in scene_text().split("[[nebula]]")[1:]:
        name = re.search(r'^name\s*=\s*"([^"]*)"', block, re.M).group(1)
        pos = [float(x) for x in re.search(r"^position\s*=\s*\[([^\]]*)\]", block, re.M).group(1).split(",")]
        size = float(re.search(r"^size_pc\s*=\s*([-0-9.e]+)", block, re.M).group(1))
        out.append((name, pos, 0.5 * math.sqrt(3.0) * size))
    return out


def fmt(v): return "[" + ", ".join(repr(x) for x in v) + "]"


def render_like(cam, n):
    """`nebula render` of the scene from camera `cam`; returns the PNG path."""
    text = scene_text()
    look = [e + f for e, f in zip(cam["eye"], cam["forward"])]
    camera = "[camera]\nposition = %s\nlook_at = %s\nup = %s\nfov_deg = %r\n" % (
        fmt(cam["eye"]), fmt(look), fmt(cam["up"]), cam["fov"])
    text = re.sub(r"^\[camera\]\n(?:(?!\[).*\n)*", camera + "\n", text, flags=re.M)
    path = os.path.join(work, "render%d.toml" % n)
    open(path, "w").write(text)
    out = os.path.join(work, "render%d" % n)
    subprocess.run([nebula, "render", path, "--out", out, "--format", "png", "--quiet"], check=True)
    return os.path.join(out, "render%d_0000.png" % n)


def compare(window_png, render_png, what):
    # Same SceneRenderer, same llvmpipe, same frame 0: the only difference allowed is the one of
    # two GL contexts (GLX in the window, EGL for render) rasterising the same draws. Measured
    # identical here; the tolerance leaves room for another Mesa: no channel off by more than
    # 3/255, and at most 0.5% of pixels off by more than 1/255.
    w1, h1, c1, a = read_png(window_png)
    w2, h2, c2, b = read_png(render_png)
    if (w1, h1) != (w2, h2):
        check(False, "%s: window %dx%d, render %dx%d" % (what, w1, h1, w2, h2))
        return
    worst, off, lit = 0, 0, 0
    for i in range(w1 * h1):
        d = max(abs(a[i * c1 + k] - b[i * c2 + k]) for k in range(3))
        worst = max(worst, d)
        off += d > 1
        lit += max(b[i * c2:i * c2 + 3]) > 8
    print("      %s: max difference %d/255, %.3f%% of pixels off by > 1/255, %.1f%% lit" % (
        what, worst, 100.0 * off / (w1 * h1), 100.0 * lit / (w1 * h1)))
    check(lit > 0.01 * w1 * h1, what + ": the render is not black (something to compare)")
    check(worst <= 3 and off <= 0.005 * w1 * h1, what + ": window equals `nebula render` of its camera")


def pixel_of(cam, centre, width, height):
    """Window pixel (x right, y down from the top) of a point seen from camera `cam`."""
    f, u = cam["forward"], cam["up"]
    r = [f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]]
    d = sub(centre, cam["eye"])
    t = math.tan(math.radians(0.5 * cam["fov"]))
    x = dot(d, r) / (dot(d, f) * t * width / height)
    y = dot(d, u) / (dot(d, f) * t)
    return (x + 1) / 2 * width, (1 - y) / 2 * height


if compare_args:
    compare(*compare_args)
    sys.exit(1 if failures else 0)

if len(sys.argv) > 1 and sys.argv[1] == "--changed-within":
    a_png, b_png = changed_args[:2]
    x0, y0, x1, y1 = (int(v) for v in changed_args[2:])
    wa, ha, ca, a = read_png(a_png)
    wb, hb, cb, b = read_png(b_png)
    assert (wa, ha) == (wb, hb), "sizes differ"
    inside = outside = 0
    for y in range(ha):
        for x in range(wa):
            i = y * wa + x
            if any(a[i * ca + k] != b[i * cb + k] for k in range(3)):
                if x0 <= x < x1 and y0 <= y < y1:
                    inside += 1
                else:
                    outside += 1
    print(inside, outside)
    sys.exit(0)

if work is None:
    cam = read_cameras(camera_csv)[0]
    width, height = int(toml_num("width", "render")), int(toml_num("height", "render"))
    centre = [c for name, c, r in nebulae() if name == which][0]
    px, py = pixel_of(cam, centre, width, height)
    print(int(round(px)), int(round(py)))
    sys.exit(0)

shots = {n: read_cameras(os.path.join(work, "shot-%04d.csv" % n))[0] for n in range(1, 9)}
path = read_cameras(os.path.join(work, "camera.csv"))
width, height = int(toml_num("width", "render")), int(toml_num("height", "render"))
fov = toml_num("fov_deg", "camera")
eye0, look0 = toml_vec("position"), toml_vec("look_at")
forward0 = [x / norm(sub(look0, eye0)) for x in sub(look0, eye0)]
neb = nebulae()

# 1. The start is the scene's camera.
s1 = shots[1]
check(norm(sub(s1["eye"], eye0)) < 1e-9 and angle(s1["forward"], forward0) < 1e-6 and abs(s1["fov"] - fov) < 1e-9,
      "shot 1 is the scene's camera")

# 2. W moved the eye forward, as far as the speed law allows in about a second.
s2 = shots[2]
moved = sub(s2["eye"], s1["eye"])
surface0 = min(norm(sub(eye0, c)) - r for _, c, r in neb)
print("      moved %.3f pc along the view (nearest surface was %.3f pc away)" % (norm(moved), surface0))
check(angle(moved, forward0) < 0.5, "W moved the eye along the view direction")
check(0.25 * surface0 < norm(moved) < surface0, "W for ~1 s moved 25-100% of the distance to the nearest surface")

# 3. The drag turned the view right by 40 pixels' angle.
turned = angle(s2["forward"], s1["forward"])
right0 = [forward0[1] * s1["up"][2] - forward0[2] * s1["up"][1], forward0[2] * s1["up"][0] - forward0[0] * s1["up"][2],
          forward0[0] * s1["up"][1] - forward0[1] * s1["up"][0]]
expected = 40.0 * fov / height
print("      turned %.3f deg (40 px x %.4f deg/px = %.3f deg)" % (turned, fov / height, expected))
check(dot(s2["forward"], right0) > 0, "the drag to the right turned the view right")
check(abs(turned - expected) < 0.25 * expected, "the drag turned the view by 40 pixels' angle (+-25%)")


# 4. Go-to: N went to the first nebula, G fa<Tab><Return> to "far"; each centred at goToDistance.
def landed(shot, target):
    name, centre, radius = target
    distance = norm(sub(centre, shot["eye"]))
    want = radius / (0.6 * math.tan(math.radians(0.5 * shot["fov"])))
    off = angle(shot["forward"], sub(centre, shot["eye"]))
    print("      %s: %.4f pc away (goToDistance %.4f), %.2e deg off centre" % (name, distance, want, off))
    check(abs(distance - want) < 1e-6 * want and off < 1e-4, "go-to landed on %s, centred" % name)


landed(shots[3], neb[0])
landed(shots[4], [n for n in neb if n[0] == "far"][0])
landed(shots[5], [n for n in neb if n[0] == "near"][0])  # clicked

# 5. The window shows what `nebula render` writes for the same camera.
for n in (1, 3, 4):
    compare(os.path.join(work, "shot-%04d.png" % n), render_like(shots[n], n), "shot %d" % n)

# 6. The recorded path: valid, and it passed through every shot's camera.
check(len(path) > 10, "camera.csv has a row per frame (%d rows)" % len(path))
check(all(b["t"] > a["t"] for a, b in zip(path, path[1:])), "camera.csv times strictly increase")
check(all(abs(norm(r["forward"]) - 1) < 1e-12 and abs(norm(r["up"]) - 1) < 1e-12 and abs(dot(r["forward"], r["up"])) < 1e-12
          for r in path), "camera.csv forward and up are orthonormal")
for n in (1, 2, 3, 4):
    check(any(norm(sub(r["eye"], shots[n]["eye"])) < 1e-12 and angle(r["forward"], shots[n]["forward"]) < 1e-9 for r in path),
          "camera.csv contains shot %d's camera" % n)

# 6b. Labels: the window with labels differs from the frame only in a box beside each nebula's
# projected centre (the label's text starts 4 px right of and above it, 6x13 px glyphs).
for n in (1, 3):
    w1, h1, c1, a = read_png(os.path.join(work, "shot-%04d.png" % n))
    _, _, c2, b = read_png(os.path.join(work, "shot-%04d-labels.png" % n))
    boxes = []
    for name, centre, radius in neb:
        px, py = pixel_of(shots[n], centre, w1, h1)
        boxes.append((px + 2, px + 6 + 6 * len(name) + 2, py - 4 - 13 - 2, py - 4 + 4))
    changed = [(i % w1, i // w1) for i in range(w1 * h1)
               if max(abs(a[i * c1 + k] - b[i * c2 + k]) for k in range(3)) > 0]
    outside = [p for p in changed if not any(x0 <= p[0] <= x1 and y0 <= p[1] <= y1 for x0, x1, y0, y1 in boxes)]
    print("      shot %d: labels changed %d pixels, %d outside the label boxes" % (n, len(changed), len(outside)))
    check(len(changed) > 20 and not outside, "shot %d: labels drawn beside the nebulae and nowhere else" % n)

# 7. Dynamic resolution engaged while moving (the title names the lowered scale and steps); the
# screenshots above, taken still, are at full quality, or they would not equal the render.
moving_title = open(os.path.join(work, "moving_title.txt")).read().strip()
print("      title while moving: " + moving_title)
check(re.search(r"\| [0-9.]+x, [0-9]+ steps", moving_title) is not None, "dynamic resolution lowered the quality while moving")

# 8. The resize.
w5, h5, _, _ = read_png(os.path.join(work, "shot-0006.png"))
check((w5, h5) == (320, 256), "after the resize the window is 320x256 (got %dx%d)" % (w5, h5))
w7, h7, _, _ = read_png(os.path.join(work, "shot-0007.png"))
check((w7, h7) == (1024, 768), "F11: full screen, 1024x768 (got %dx%d)" % (w7, h7))
w8, h8, _, _ = read_png(os.path.join(work, "shot-0008.png"))
check((w8, h8) == (320, 256), "F11 again: back to 320x256 (got %dx%d)" % (w8, h8))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
