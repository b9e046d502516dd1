#!/usr/bin/env python3
"""Rebuilds the Stellarium fixtures (stellarium/ beside this script) and the fuzz seeds
(tests/fuzz/corpus/stars_stellarium/) from the real catalogue files.

Usage: make_stellarium_fixtures.py DIR   (DIR is catalogs/stellarium after
tools/fetch-stellarium-data: it holds stars/ and skycultures/western/)

Writes, in stellarium/:
  stars_0_0v0_8.cat  the real level-0 header; the zone table rebuilt for six real 28-byte records
                     kept in their zones (Sirius, Betelgeuse, Polaris, Rigel, Vega and the first
                     record without a HIP number)
  stars_2_0v0_8.cat  the same for level 2: Barnard's star, Kapteyn's star, Proxima Centauri and
                     the first Hipparcos record with parallax 0
  stars_3_1v0_4.cat  level 3, 10-byte records: the first two records of zones 0, 700 and 1279
  name.fab, star_names.fab   the real lines of those HIP numbers
  stars_hip_sp_0v0_1.cat     their spectral types; the records' spectral indices are renumbered
                             to it (the only bytes of a record that change)
and in the corpus: level0.cat, level2.cat, level3-tycho.cat, truncated-records.cat,
truncated-zones.cat and star3-synthetic.cat (6-byte records made up here, no real data).
"""
import os
import struct
import sys

src = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
out_dir = os.path.join(here, "stellarium")
corpus = os.path.join(here, "..", "..", "fuzz", "corpus", "stars_stellarium")
os.makedirs(out_dir, exist_ok=True)
os.makedirs(corpus, exist_ok=True)
RECORD = {0: 28, 1: 10, 2: 6}


def read_catalogue(name):
    d = open(os.path.join(src, "stars", name), "rb").read()
    header = d[:32]
    kind, level = struct.unpack_from("<I", d, 4)[0], struct.unpack_from("<I", d, 16)[0]
    zones = 20 * 4 ** level
    counts = struct.unpack_from("<%dI" % zones, d, 32)
    size, at, records = RECORD[kind], 32 + 4 * zones, []
    for zone, n in enumerate(counts):
        for _ in range(n):
            records.append((zone, d[at:at + size]))
            at += size
    return header, zones, records


def write_catalogue(path, header, zones, picked):
    counts = [0] * zones
    picked = sorted(picked, key=lambda zr: zr[0])  # zone order; stable within a zone
    for zone, _ in picked:
        counts[zone] += 1
    data = header + struct.pack("<%dI" % zones, *counts) + b"".join(r for _, r in picked)
    open(path, "wb").write(data)
    return data


def hip(record):
    return struct.unpack_from("<I", record, 0)[0] & 0xFFFFFF


spectral = open(os.path.join(src, "stars", "stars_hip_sp_0v0_4.cat"), encoding="utf-8").read()
spectral = spectral.split("\n")
fixture_types = [""]


def renumber(record):
    old = struct.unpack_from("<H", record, 14)[0]
    fixture_types.append(spectral[old])
    return record[:14] + struct.pack("<H", len(fixture_types) - 1) + record[16:]


wanted = {0: [32349, 27989, 11767, 24436, 91262], 2: [87937, 24186, 70890]}
hips = []
outputs = {}
for level, name in ((0, "stars_0_0v0_8.cat"), (2, "stars_2_0v0_8.cat")):
    header, zones, records = read_catalogue(name)
    picked = [(z, r) for z, r in records if hip(r) in wanted[level]]
    if level == 0:
        picked.append(next((z, r) for z, r in records if hip(r) == 0))
    else:
        picked.append(next((z, r) for z, r in records
                           if hip(r) != 0 and struct.unpack_from("<i", r, 24)[0] == 0))
    picked = [(z, renumber(r)) for z, r in picked]
    hips += [hip(r) for _, r in picked if hip(r)]
    outputs[level] = write_catalogue(os.path.join(out_dir, name), header, zones, picked)

header, zones, records = read_catalogue("stars_3_1v0_4.cat")
first = {}
for z, r in records:
    first.setdefault(z, []).append((z, r))
picked = first[0][:2] + first[700][:2] + first[1279][:2]
outputs[3] = write_catalogue(os.path.join(out_dir, "stars_3_1v0_4.cat"), header, zones, picked)

with open(os.path.join(out_dir, "stars_hip_sp_0v0_1.cat"), "w", encoding="utf-8") as f:
    f.write("\n".join(fixture_types) + "\n")
for fab, folder in (("name.fab", "stars"), ("star_names.fab", "skycultures/western")):
    lines = open(os.path.join(src, folder, fab), encoding="utf-8").read().split("\n")
    keep = [l for l in lines if "|" in l and l.split("|")[0].strip().isdigit()
            and int(l.split("|")[0]) in hips]
    with open(os.path.join(out_dir, fab), "w", encoding="utf-8") as f:
        f.write("\n".join(keep) + "\n")

# --- fuzz seeds -------------------------------------------------------------------------------
seeds = {
    "level0.cat": outputs[0],
    "level2.cat": outputs[2],
    "level3-tycho.cat": outputs[3],
    "truncated-records.cat": outputs[0][:-13],
    "truncated-zones.cat": outputs[0][:32 + 4 * 11],
}
# Type 2 (6-byte records: x0:18 x1:18 bV:7 mag:5) at level 0, two stars in zone 3, one in 17.
star3 = struct.pack("<I7i", 0x835F040A, 2, 0, 0, 0, 10500, 1500, 30)
counts = [0] * 20
counts[3], counts[17] = 2, 1
star3 += struct.pack("<20I", *counts)
for x0, x1, bv, mag in ((1000, -2000, 40, 3), (-131071, 131071, 127, 31), (0, 0, 0, 0)):
    bits = (x0 & 0x3FFFF) | (x1 & 0x3FFFF) << 18 | bv << 36 | mag << 43
    star3 += bits.to_bytes(6, "little")
seeds["star3-synthetic.cat"] = star3
for name, data in seeds.items():
    open(os.path.join(corpus, name), "wb").write(data)
print("wrote", out_dir, "and", os.path.normpath(corpus))
