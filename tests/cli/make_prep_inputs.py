#!/usr/bin/env python3
"""make_prep_inputs.py DIR: writes the small raw volumes the `nebula prep` CLI tests read.

DIR is emptied first: everything in it is made by the tests that require this fixture, so none
of them can pass on a file an earlier run left there.

Standard library only (no NumPy, no h5py), so the CLI tests need nothing beyond python3.
Every file is a cloud of 24 x 20 x 16 voxels (x fastest), a smooth blob with a dimmer lobe.
"""
import math
import os
import shutil
import struct
import sys

NX, NY, NZ = 24, 20, 16


def cloud():
    values = []
    for z in range(NZ):
        for y in range(NY):
            for x in range(NX):
                dx, dy, dz = (x + 0.5) / NX - 0.5, (y + 0.5) / NY - 0.5, (z + 0.5) / NZ - 0.5
                lobe = math.exp(-((dx - 0.2) ** 2 + dy ** 2 + dz ** 2) / 0.01)
                values.append(math.exp(-(dx * dx + dy * dy + dz * dz) / 0.04) + 0.5 * lobe)
    return values


def write(directory, name, fmt, values, header=b""):
    with open(os.path.join(directory, name), "wb") as f:
        f.write(header)
        f.write(struct.pack(fmt[0] + str(len(values)) + fmt[1], *values))


def main():
    directory = sys.argv[1]
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(directory)
    values = cloud()
    write(directory, "cloud-f32le.raw", ("<", "f"), values)
    # The same cloud as big-endian int16 after a 32-byte header. Read in the wrong byte order,
    # values whose low byte is >= 0x80 turn negative, so a byte-order bug fails the test.
    write(directory, "cloud-i16be-h32.raw", (">", "h"), [int(v * 20000) for v in values], b"H" * 32)
    # One value short: a truncated file.
    write(directory, "cloud-truncated.raw", ("<", "f"), values[:-1])
    bad = list(values)
    bad[5] = float("nan")
    write(directory, "cloud-nan.raw", ("<", "f"), bad)
    bad[5] = -1.0
    write(directory, "cloud-negative.raw", ("<", "f"), bad)
    write(directory, "zeros.raw", ("<", "f"), [0.0] * len(values))
    write_star_light_scene(directory)


def write_star_light_scene(directory):
    """lit.toml: the scene whose stars `nebula prep --scene` stores the light of in lit.h5 (two
    stars, one outside the cube); "dark" (emission-absorption, no stars) is there to be refused,
    "other" reads the file `nebula gen --scene` writes."""
    with open(os.path.join(directory, "lit.toml"), "w") as f:
        f.write("""format = 1
[render]
width = 32
height = 32
steps = 32
[camera]
position = [0.0, -30.0, 0.0]
look_at = [0.0, 0.0, 0.0]
[[nebula]]
name = "cloud"
data = "lit.h5"
size_pc = 10.0
[[nebula.star]]
name = "inner"
offset_pc = [1.0, 0.5, 0.0]
[[nebula.star]]
name = "outer"
offset_pc = [8.0, -3.0, 1.0]
temperature_k = 6000.0
[[nebula]]
name = "dark"
data = "lit.h5"
position = [20.0, 0.0, 0.0]
optics_model = "emission_absorption"
[[nebula]]
name = "other"
data = "gen-lit.h5"
position = [-20.0, 0.0, 0.0]
""")


if __name__ == "__main__":
    main()
