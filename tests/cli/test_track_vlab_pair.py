#!/usr/bin/env python3
"""armdyn-cli track with both cameras' videos (two --video, --seed and
--out, --calib, --offset): the virtual lab's lift (synth --video, H.264,
640 x 480, camera 2 started 7 frames later), calibrated from the cube's
clicks as a technician would (calibrate), each marker seeded once in each
camera at its first (backward: last) visible frame, 0.5 px off like a
click, and scored against the renderer's truth (track_vlab_score.py).

  - no tracked row more than 3 px off in either camera: asserted;
  - camera 1, where the hand's balls cross with the hand edge-on and the
    cluster's 2D prediction is 16-22 px off, gets its searching hand
    markers back from camera 2's rays and the hand's 3D distances: >= 78 %
    within 1 px with no click after the seeds, both directions (measured
    78.9 / 79.3 %; one camera alone, `track` without --calib: 76.3 /
    73.9 %, which the old code gave with no way to track both together);
  - neither camera worse than tracked alone (1 point of slack);
  - each camera tracked alone (`track` with one video, no --calib), as
    cli-track-vlab asserted before it was folded in here: no row more than
    3 px off, >= 65 % within 1 px (measured 74-77 % forwards; the DESIGN
    goal of 98 % is not met alone on these views: the hand's three balls
    sit 3-9 px apart and merge in motion, and the forearm's are lost
    together when the arm swings fast);
  - both cameras >= 97 % within 1 px, both directions: the hand lost in
    both views in the fast part is found again where the lift ends, from
    the forearm seen in both views in 3D (tracker_next3d.c), and no longer
    marked uncertain where it slows down in front of the lighter forearm
    (its contrast falls, its brightness against its own background and its
    size do not: tracker_look.c) (measured 98.19 / 98.99 % camera 1,
    98.13 / 99.16 % camera 2, forwards / backwards; before tracker_look.c
    89.7 / 91.1 % and 89.0 / 91.0 %, before tracker_next3d.c 84.3 / 86.9 %
    and 82.2 / 80.8 %). The bar is 96 %: the same lift re-encoded as MJPEG
    measured 96.98-99.12 %, so another machine's encoder can move these
    figures by more than a point (the worst H.264 run, 98.13 %, less 1.1
    points would be at the edge of what was measured).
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
    calib = os.path.join(out, "calib.ini")
    p = subprocess.run([CLI, "calibrate", "--cube", os.path.join(out, "cube.csv"),
                        "--view", os.path.join(out, "cam1.csv"),
                        "--view", os.path.join(out, "cam2.csv"), "--out", calib],
                       capture_output=True, text=True)
    check(p.returncode == 0, "calibrate: " + p.stderr)
    videos = [os.path.join(out, "dynamic-cam%d.mp4" % c) for c in (1, 2)]
    truths = [os.path.join(out, "dynamic-cam%d-truth.csv" % c) for c in (1, 2)]
    for backward in (False, True):
        way = "backward" if backward else "forward"
        pair = track_vlab_score.score_pair(CLI, videos, truths, calib, 7, backward)
        for c in range(2):
            vis, good, off3, per = pair[c]
            share = good / max(vis, 1)
            mvis, mgood, moff3, _ = track_vlab_score.score(CLI, videos[c], truths[c], backward)
            mono = mgood / max(mvis, 1)
            print("camera %d %s, both together: %d visible marker-frames, %.2f %% within 1 px "
                  "with no click (alone %.2f %%), %d tracked > 3 px off; misses by marker %s" %
                  (c + 1, way, vis, 100 * share, 100 * mono, off3, per))
            check(vis > 2000, "camera %d: %d visible marker-frames" % (c + 1, vis))
            check(off3 == 0, "camera %d %s: %d tracked rows > 3 px off" % (c + 1, way, off3))
            check(share >= mono - 0.01, "camera %d %s: %.2f %% together, %.2f %% alone" %
                  (c + 1, way, 100 * share, 100 * mono))
            # one camera alone (what cli-track-vlab asserted on the same lab and
            # runs, folded in here: the same four runs were made twice)
            check(mvis > 2000, "camera %d alone: %d visible marker-frames" % (c + 1, mvis))
            check(moff3 == 0, "camera %d %s alone: %d tracked rows > 3 px off" % (c + 1, way, moff3))
            check(mono >= 0.65, "camera %d %s alone: %.2f %% within 1 px" % (c + 1, way, 100 * mono))
            check(share >= 0.96, "camera %d %s: %.2f %% within 1 px" % (c + 1, way, 100 * share))
    # Bad input: two videos need --calib; a third --video is refused.
    p = subprocess.run([CLI, "track", "--video", videos[0], "--video", videos[1],
                        "--seed", "a.csv", "--seed", "b.csv", "--out", "x.csv", "--out", "y.csv"],
                       capture_output=True, text=True)
    check(p.returncode == 2 and "--calib" in p.stderr, "two videos without --calib: " + p.stderr)
    p = subprocess.run([CLI, "track", "--video", videos[0], "--video", videos[1],
                        "--video", videos[1], "--seed", "a.csv", "--out", "x.csv"],
                       capture_output=True, text=True)
    check(p.returncode == 2 and "more than twice" in p.stderr, "three videos: " + p.stderr)

check.finish()
