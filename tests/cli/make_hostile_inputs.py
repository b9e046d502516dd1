#!/usr/bin/env python3
"""make_hostile_inputs.py DIR: the hostile inputs of the CLI robustness tests (issue 15).

PNGs and the nebula catalogue with the standard library; the nebula files with h5py (Debian's
python3-h5py, in tools/install-deps), because "as h5py writes it" is what they test. Each file is
small: the point is what a file declares, not what it holds.
"""
import os
import struct
import sys
import zlib

SCENE_HEAD = """[render]
width = 32
height = 32
steps = 8
[camera]
position = [0.0, -30.0, 0.0]
look_at = [0.0, 0.0, 0.0]
"""


def chunk(kind, data, crc=None):
    crc = zlib.crc32(kind + data) if crc is None else crc
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc & 0xFFFFFFFF)


def png(width, height, ztxt=None, bad_ztxt_crc=False):
    """An 8-bit RGB PNG, with a zTXt chunk (as Stellarium's milkyway.png has) before IDAT."""
    rows = b"".join(b"\0" + bytes([40, 60, 90]) * width for _ in range(height))
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    if ztxt is not None:
        data = b"Comment\0\0" + zlib.compress(ztxt)
        out += chunk(b"zTXt", data, crc=0x12345678 if bad_ztxt_crc else None)
    return out + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def write(directory, name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(directory, name), mode) as f:
        f.write(data)


def milky_way_scene(image):
    return SCENE_HEAD + '[milky_way]\nimage = "%s"\n' % image


def pngs(directory):
    comment = bytes(range(256)) * 8  # incompressible enough to make zTXt ~2 KB
    whole = png(64, 32, ztxt=comment)
    ztxt_at = whole.index(b"zTXt") - 4
    write(directory, "sky-good.png", whole)
    # Cut inside the first zTXt chunk, 100 bytes into its data (the reported 100-2000 bytes).
    write(directory, "sky-truncated-ztxt.png", whole[: ztxt_at + 8 + 100])
    # Complete, tiny, but the zTXt CRC is wrong.
    write(directory, "sky-bad-crc.png", png(4, 2, ztxt=b"hello", bad_ztxt_crc=True))
    for name in ("sky-good", "sky-truncated-ztxt", "sky-bad-crc"):
        write(directory, name + ".toml", milky_way_scene(name + ".png"))


def nebula_catalogue(directory):
    write(directory, "nebulae-tiny.csv",
          "name,ids,type,ra_deg,dec_deg,distance_pc,distance_source,major_arcmin,minor_arcmin\n"
          "Fine,Fine one,emission,83.8,-5.4,412,test,60,\n"
          "Tiny,Tiny one,emission,83.8,-5.4,412,test,1e-200,\n")
    write(directory, "tiny-catalog.toml",
          SCENE_HEAD + '[catalogs]\nnebulae = "nebulae-tiny.csv"\n[[nebula]]\ncatalog = "Tiny"\n')


def nebula_files(directory):
    import h5py
    import numpy as np

    def nullterm(f, name, text):
        # A fixed-length, null-terminated string: what nebula itself writes.
        tid = h5py.h5t.C_S1.copy()
        tid.set_size(len(text) + 1)
        tid.set_strpad(h5py.h5t.STR_NULLTERM)
        f.attrs.create(name, np.array(text.encode(), dtype="S%d" % (len(text) + 1)),
                       dtype=h5py.Datatype(tid))

    def header(f, channels="density,emission", defaults=True):
        if defaults:
            # h5py's defaults: np.bytes_ is a fixed-length, null-padded string (no terminator)...
            f.attrs["format"] = np.bytes_("nebula-sandbox nebula")
            f.attrs["channels"] = np.bytes_(channels)
            # ...and a Python str a variable-length UTF-8 one.
            f.attrs["creator"] = "h5py writer"
            f.attrs["provenance"] = "written by make_hostile_inputs.py with h5py's defaults"
        else:
            for name, text in (("format", "nebula-sandbox nebula"), ("channels", channels),
                               ("creator", "h5py writer"), ("provenance", "make_hostile_inputs.py")):
                nullterm(f, name, text)
        f.attrs["format_version"] = np.int64(2)
        f.attrs["time_steps"] = np.int64(1)

    # A file as a user would write one with h5py: every string attribute in h5py's defaults.
    with h5py.File(os.path.join(directory, "h5py-defaults.h5"), "w") as f:
        header(f)
        z, y, x = np.mgrid[0:16, 0:16, 0:16]
        blob = np.exp(-((x - 7.5) ** 2 + (y - 7.5) ** 2 + (z - 7.5) ** 2) / 20.0).astype(np.float16)
        g = f.create_group("level_16")
        g.attrs["resolution"] = np.int64(16)
        g["density"] = blob[np.newaxis]
        g["emission"] = (blob * blob)[np.newaxis]

    # 16 KB declaring a 1024^3 .. 16^3 chain: chunked datasets, never written. Its strings are
    # nebula's own kind, so that only the sizes are hostile here.
    with h5py.File(os.path.join(directory, "huge-declared.h5"), "w") as f:
        header(f, defaults=False)
        n = 1024
        while n >= 16:
            g = f.create_group("level_%d" % n)
            g.attrs["resolution"] = np.int64(n)
            c = min(n, 32)
            for name in ("density", "emission"):
                g.create_dataset(name, shape=(1, n, n, n), dtype=np.float16, chunks=(1, c, c, c))
            n //= 2
    write(directory, "huge-declared.toml",
          SCENE_HEAD + '[[nebula]]\nname = "huge"\nposition = [0.0, 0.0, 0.0]\nsize_pc = 10.0\n'
          'optics_model = "emission_absorption"\ndata = "huge-declared.h5"\n')


def not_hdf5(directory):
    write(directory, "not-hdf5.h5", b"this is not HDF5\n")
    write(directory, "not-hdf5.toml",
          SCENE_HEAD + '[[nebula]]\nname = "n"\nsize_pc = 10.0\noptics_model = "emission_absorption"\n'
          'data = "not-hdf5.h5"\n')


def many_nebulae(directory):
    # 2000 distinct 64^3 volumes: ~15 GB by the renderer's estimate, refused before any is made.
    entries = "".join('[[nebula]]\nname = "n%d"\nposition = [%d.0, 0.0, 0.0]\nsize_pc = 1.0\n'
                      'optics_model = "emission_absorption"\n[nebula.generator]\nseed = %d\n'
                      'resolution = 64\n' % (i, i, i) for i in range(2000))
    write(directory, "many-nebulae.toml", SCENE_HEAD + entries)


def main():
    directory = sys.argv[1]
    os.makedirs(directory, exist_ok=True)
    pngs(directory)
    nebula_catalogue(directory)
    not_hdf5(directory)
    many_nebulae(directory)
    nebula_files(directory)


if __name__ == "__main__":
    main()
