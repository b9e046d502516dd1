#!/usr/bin/env bash
# expect_histogram_csv.sh CSV FRAMES COMMAND [ARGS...]: runs `nebula render ... --histogram CSV`
# (COMMAND must write CSV), then checks the file: the header, kHistogramBins (64) bin rows and one
# row of each summary kind per frame, increasing bin edges, counts that add up with the black
# count to the number of samples, K_min < K_max, and the same cached range in every frame.
csv=$1; frames=$2; shift 2
rm -f -- "$csv"
output=$("$@" 2>&1); status=$?
if [ "$status" != 0 ]; then echo "expected exit 0, got $status from: $*"; echo "$output"; exit 1; fi
if [ ! -f "$csv" ]; then echo "no histogram file $csv"; echo "$output"; exit 1; fi
python3 - "$csv" "$frames" <<'PY' || exit 1
import csv, sys
path, frames = sys.argv[1], int(sys.argv[2])
rows = list(csv.reader(open(path)))
assert rows[0] == ["frame", "row", "lo", "hi", "r", "v", "b", "luminance"], rows[0]
by = {}
for r in rows[1:]:
    by.setdefault((int(r[0]), r[1]), []).append(r)
assert sorted({f for f, _ in by}) == list(range(frames)), sorted(by)
for f in range(frames):
    bins = by[(f, "bin")]
    assert len(bins) == 64, len(bins)
    edges = [float(b[2]) for b in bins] + [float(bins[-1][3])]
    assert all(a < b for a, b in zip(edges, edges[1:])), "bin edges not increasing"
    samples = int(by[(f, "samples")][0][4])
    black = [int(v) for v in by[(f, "black")][0][4:8]]
    for c in range(4):
        total = sum(int(b[4 + c]) for b in bins) + black[c]
        assert total == samples, (f, c, total, samples)
    lo = [float(v) for v in by[(f, "normalization_min")][0][4:8]]
    hi = [float(v) for v in by[(f, "normalization_max")][0][4:8]]
    assert 0 < lo[3] < hi[3], (lo, hi)
    for kind in ("percentile_low", "percentile_high"):
        assert len(by[(f, kind)]) == 1, kind
# The range is measured on the first frame and cached: later frames normalise with it although
# their own percentiles differ.
for kind in ("normalization_min", "normalization_max"):
    assert all(by[(f, kind)][0][4:8] == by[(0, kind)][0][4:8] for f in range(frames)), kind
print("ok: %d frame(s) of histogram data in %s" % (frames, path))
PY
