#!/usr/bin/env python3
"""Scores `armdyn-cli track` on a virtual-lab video of `synth --video`
against its truth CSV (frame,marker,u,v,visible): each marker seeded once,
0.5 px off its truth like a click, at its first visible frame (or, with
--backward, its last), nothing clicked after. Prints, over the visible
marker-frames after the seeds, the share tracked within 1 px, and the
tracked rows more than 3 px off (anywhere).
    track_vlab_score.py CLI VIDEO TRUTH [--backward] [--quiet]
    track_vlab_score.py CLI --pair DIR CALIB [--backward]
(--pair: both cameras of DIR, a `synth --video` output, tracked together
with the calibration CALIB and the offset of DIR/videos.csv.)
Exit status 0; the figures are for tests and benchmarks to judge."""
import csv
import math
import os
import subprocess
import sys
import tempfile


def score(cli, video, truth_csv, backward=False):
    truth = {}
    with open(truth_csv) as f:
        for r in csv.DictReader(f):
            if r["u"] == "":
                continue
            truth[(int(r["frame"]), r["marker"])] = (float(r["u"]), float(r["v"]),
                                                     r["visible"] == "1")
    markers = sorted({m for (_, m) in truth})
    frames = sorted({f for (f, _) in truth})
    seeds = {}
    for m in markers:
        vis = [f for f in frames if truth.get((f, m), (0, 0, False))[2]]
        if vis:
            seeds[m] = vis[-1] if backward else vis[0]
    with tempfile.TemporaryDirectory() as d:
        seed = os.path.join(d, "seed.csv")
        out = os.path.join(d, "track.csv")
        with open(seed, "w") as f:
            f.write("marker,frame,u,v\n")
            for m, fr in seeds.items():
                u, v, _ = truth[(fr, m)]
                f.write("%s,%d,%.3f,%.3f\n" % (m, fr, u + 0.5, v - 0.3))
        args = [cli, "track", "--video", video, "--seed", seed, "--out", out]
        if backward:
            args.append("--backward")
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError("track failed: " + p.stderr)
        rows = {}
        with open(out) as f:
            for r in csv.DictReader(f):
                rows[(int(r["frame"]), r["marker"])] = (float(r["u"]), float(r["v"]),
                                                        r["state"])
    visible = good = off3 = 0
    per_marker = {}
    for (fr, m), (u, v, vis) in truth.items():
        if m not in seeds or (fr <= seeds[m] if not backward else fr >= seeds[m]):
            continue
        row = rows.get((fr, m))
        tracked = row is not None and row[2] == "tracked"
        err = math.hypot(row[0] - u, row[1] - v) if row else float("inf")
        if tracked and err > 3.0:
            off3 += 1
        if vis:
            visible += 1
            ok = tracked and err <= 1.0
            good += ok
            if not ok:
                per_marker[m] = per_marker.get(m, 0) + 1
    return visible, good, off3, per_marker


def _load(truth_csv):
    truth = {}
    with open(truth_csv) as f:
        for r in csv.DictReader(f):
            if r["u"] != "":
                truth[(int(r["frame"]), r["marker"])] = (float(r["u"]), float(r["v"]),
                                                         r["visible"] == "1")
    return truth


def _seeds(truth, backward):
    frames = sorted({f for (f, _) in truth})
    seeds = {}
    for m in sorted({m for (_, m) in truth}):
        vis = [f for f in frames if truth.get((f, m), (0, 0, False))[2]]
        if vis:
            seeds[m] = vis[-1] if backward else vis[0]
    return seeds


def _judge(truth, seeds, rows, backward):
    visible = good = off3 = 0
    per_marker = {}
    for (fr, m), (u, v, vis) in truth.items():
        if m not in seeds or (fr <= seeds[m] if not backward else fr >= seeds[m]):
            continue
        row = rows.get((fr, m))
        tracked = row is not None and row[2] == "tracked"
        err = math.hypot(row[0] - u, row[1] - v) if row else float("inf")
        if tracked and err > 3.0:
            off3 += 1
        if vis:
            visible += 1
            ok = tracked and err <= 1.0
            good += ok
            if not ok:
                per_marker[m] = per_marker.get(m, 0) + 1
    return visible, good, off3, per_marker


def score_pair(cli, videos, truths, calib, offset, backward=False):
    """Both cameras tracked together (track with two --video, --calib,
    --offset): the same seeds and scoring per camera as score(). Returns
    [(visible, good, off3, per_marker)] for cameras 1 and 2."""
    truth = [_load(t) for t in truths]
    seeds = [_seeds(t, backward) for t in truth]
    with tempfile.TemporaryDirectory() as d:
        args = [cli, "track", "--calib", calib, "--offset", str(offset)]
        for c in range(2):
            seed = os.path.join(d, "seed%d.csv" % c)
            with open(seed, "w") as f:
                f.write("marker,frame,u,v\n")
                for m, fr in seeds[c].items():
                    u, v, _ = truth[c][(fr, m)]
                    f.write("%s,%d,%.3f,%.3f\n" % (m, fr, u + 0.5, v - 0.3))
            args += ["--video", videos[c], "--seed", seed,
                     "--out", os.path.join(d, "track%d.csv" % c)]
        if backward:
            args.append("--backward")
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError("track failed: " + p.stderr)
        result = []
        for c in range(2):
            rows = {}
            with open(os.path.join(d, "track%d.csv" % c)) as f:
                for r in csv.DictReader(f):
                    rows[(int(r["frame"]), r["marker"])] = (float(r["u"]), float(r["v"]),
                                                            r["state"])
            result.append(_judge(truth[c], seeds[c], rows, backward))
    return result


if __name__ == "__main__":
    if sys.argv[2] == "--pair":
        cli, _, d, calib = sys.argv[1:5]
        with open(os.path.join(d, "videos.csv")) as f:
            delay = [int(r["delay_frames"]) for r in csv.DictReader(f) if r["take"] == "dynamic"]
        res = score_pair(cli, [os.path.join(d, "dynamic-cam%d.mp4" % c) for c in (1, 2)],
                         [os.path.join(d, "dynamic-cam%d-truth.csv" % c) for c in (1, 2)],
                         calib, delay[1] - delay[0], "--backward" in sys.argv)
        for c, (vis, good, off3, per) in enumerate(res):
            print("camera %d%s, both tracked together: %d visible marker-frames, %.2f %% tracked "
                  "within 1 px with no click, %d tracked > 3 px off; misses by marker %s" %
                  (c + 1, " backward" if "--backward" in sys.argv else "", vis,
                   100.0 * good / max(vis, 1), off3, per))
        sys.exit(0)
    cli, video, truth_csv = sys.argv[1:4]
    vis, good, off3, per = score(cli, video, truth_csv, "--backward" in sys.argv)
    print("%s%s: %d visible marker-frames, %.2f %% tracked within 1 px with no click, "
          "%d tracked > 3 px off; misses by marker %s" %
          (os.path.basename(video), " backward" if "--backward" in sys.argv else "", vis,
           100.0 * good / max(vis, 1), off3, per))
