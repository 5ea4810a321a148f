#!/usr/bin/env python3
"""RMS 3D distance (mm) between two TRC files' common markers, and the number
of marker-frames missing in the first. An independent reader (not ArmDyn's)
for the CLI tests. Usage: trc_rms.py RECONSTRUCTED.trc TRUTH.trc"""
import math
import sys


def read(path):
    with open(path) as f:
        lines = [l.rstrip("\r\n") for l in f]
    keys = lines[1].split("\t")
    vals = lines[2].split("\t")
    hdr = dict(zip(keys, vals))
    scale = {"mm": 1.0, "m": 1000.0}[hdr["Units"]]
    names = [n.strip() for n in lines[3].split("\t")[2:] if n.strip()]
    data = {}
    for line in lines[5:]:
        if not line.strip():
            continue
        f = line.split("\t")
        frame = int(f[0])
        for k, n in enumerate(names):
            xyz = f[2 + 3 * k: 5 + 3 * k]
            if len(xyz) == 3 and all(x.strip() for x in xyz):
                data[(frame, n)] = [float(x) * scale for x in xyz]
            else:
                data[(frame, n)] = None
    return int(hdr["NumFrames"]), names, data


nf, names, rec = read(sys.argv[1])
nf_t, names_t, truth = read(sys.argv[2])
assert nf == nf_t and sorted(names) == sorted(names_t), "frames or markers differ"
s2, n, gaps = 0.0, 0, 0
for key, p in rec.items():
    if p is None:
        gaps += 1
        continue
    q = truth[key]
    s2 += sum((a - b) ** 2 for a, b in zip(p, q))
    n += 1
print("%.4f %d" % (math.sqrt(s2 / n), gaps))
