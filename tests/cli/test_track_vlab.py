#!/usr/bin/env python3
"""armdyn-cli track on the virtual lab's own videos (synth --video, issue
11): the dynamic trial filmed by both cameras (H.264, 640 x 480, the 9
dynamic markers as 1.3-2 px balls on skin, a workshop behind), each marker
seeded once at its first (backward: last) visible frame, 0.5 px off like
a click, and scored against the renderer's truth (track_vlab_score.py):

  - no tracked row more than 3 px off, anywhere (a wrong confident
    position is worse than a gap): asserted;
  - the share of visible marker-frames tracked within 1 px with no click
    after the seeds: printed, and guarded against regressions (>= 65 %;
    measured 74-77 % forwards on the lift; the DESIGN goal of 98 % is not
    met on these views: the hand's three balls sit 3-9 px apart and merge
    in motion, and the forearm's are lost together when the arm swings
    fast).
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import track_vlab_score  # noqa: E402
from cli_util import Checks  # noqa: E402

CLI = sys.argv[1]
check = Checks()

with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "lab")
    p = subprocess.run([CLI, "synth", "--motion", "lift", "--noise", "0", "--out", out,
                        "--video", "--duration", "4"], capture_output=True, text=True)
    check(p.returncode == 0, "synth --video: " + p.stderr)
    for cam in (1, 2):
        video = os.path.join(out, "dynamic-cam%d.mp4" % cam)
        truth = os.path.join(out, "dynamic-cam%d-truth.csv" % cam)
        for backward in (False, True):
            vis, good, off3, per = track_vlab_score.score(CLI, video, truth, backward)
            share = good / max(vis, 1)
            print("camera %d %s: %d visible marker-frames, %.2f %% within 1 px with no click, "
                  "%d tracked > 3 px off; misses by marker %s" %
                  (cam, "backward" if backward else "forward", vis, 100 * share, off3, per))
            check(vis > 2000, "camera %d: %d visible marker-frames" % (cam, vis))
            check(off3 == 0, "camera %d: %d tracked rows > 3 px off" % (cam, off3))
            check(share >= 0.65, "camera %d: %.2f %% within 1 px" % (cam, 100 * share))

check.finish()
