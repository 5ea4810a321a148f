#!/usr/bin/env python3
"""The demo store's videos and `synth --video` (issue 11), checked from the
outside: the store read with Python's sqlite3, the files hashed with
hashlib, frames and sound decoded by `armdyn-cli video` and the ffmpeg
program (when present), never by the code that wrote them.

- demo-db writes <db>-videos/ with six videos and each camera's session
  (cam1.mp4, cam2.mp4: the takes joined); every trial video row names
  an existing file whose SHA-256 matches, with the sync offsets of the
  timeline (camera 2 started 7 frames late); the cameras have the videos'
  size; the calibrations point at the cube videos; session 1 is digitised,
  session 2 has the videos only.
- the digitised points lie on bright blobs of the decoded frames.
- the clap, found on each sound track by an envelope threshold, is 7
  frames earlier in camera 2's video.
- synth --video writes the named videos, their truth files and videos.csv,
  and each camera's session (cam1.mp4, cam2.mp4): its three takes joined,
  frame for frame their pictures, camera 2 still 7 frames late.

usage: test_demo_videos.py CLI
"""
import csv
import hashlib
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import time

from cli_util import Checks, cli_runner

cli = sys.argv[1]
run = cli_runner(cli)
check = Checks()
tmp = tempfile.mkdtemp(prefix="armdyn-demo-videos-")
ffmpeg = shutil.which("ffmpeg")


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def info(path):
    r = run("video", "info", path, "--csv")
    check(r.returncode == 0, "video info %s (%s)" % (path, r.stderr))
    rows = list(csv.DictReader(r.stdout.splitlines()))
    return rows[0] if rows else {}


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    return w, h, parts[4][-w * h:]


def clap_frame(path, rate_hz):
    """First 1 ms window whose mean |x| passes 20 x the track's median."""
    out = subprocess.run([ffmpeg, "-v", "error", "-i", path, "-f", "s16le", "-ac", "1",
                          "-ar", "48000", "-"], capture_output=True).stdout
    x = struct.unpack("<%dh" % (len(out) // 2), out[: len(out) // 2 * 2])
    w = 48
    env = [sum(abs(v) for v in x[k:k + w]) / w for k in range(0, len(x) - w, w)]
    floor = sorted(env)[len(env) // 2]
    for k, e in enumerate(env):
        if e > 20 * floor:
            return int(k * w / 48000.0 * rate_hz)
    return -1


# ---- the demo store ------------------------------------------------------
db = os.path.join(tmp, "demo.db")
start = time.monotonic()
r = run("demo-db", "--to", db)
elapsed = time.monotonic() - start
check(r.returncode == 0, "demo-db exits 0 (%s)" % r.stderr)
check(elapsed < 60, "demo-db took %.1f s" % elapsed)
vdir = db + "-videos"
names = ["%s-cam%d.mp4" % (t, c) for t in ("cube", "static", "dynamic") for c in (1, 2)]
for n in names + ["cam1.mp4", "cam2.mp4"]:
    check(os.path.isfile(os.path.join(vdir, n)), "demo video %s written" % n)
for c in (1, 2):  # each camera's session: its three takes one after the other
    takes = [int(info(os.path.join(vdir, "%s-cam%d.mp4" % (t, c))).get("frames", -1))
             for t in ("cube", "static", "dynamic")]
    whole = int(info(os.path.join(vdir, "cam%d.mp4" % c)).get("frames", -1))
    check(whole == sum(takes), "demo cam%d.mp4: %d frames = %s" % (c, whole, takes))

con = sqlite3.connect(db)
cams = {row[0]: row[1:] for row in con.execute(
    "SELECT id, session_id, camera_index, width_px, height_px FROM cameras")}
check(len(cams) == 4, "two cameras in each of the two video sessions (%d)" % len(cams))
for cid, (sid, idx, w, h) in cams.items():
    check((w, h) == (640, 480), "camera %d image size %sx%s" % (cid, w, h))
rows = con.execute("SELECT t.id, t.session_id, t.kind, t.frame_count, v.camera_id, v.video_path, "
                   "v.video_sha256, v.sync_offset_frames FROM trial_videos v "
                   "JOIN trials t ON t.id = v.trial_id").fetchall()
check(len(rows) == 8, "8 trial videos (2 sessions x 2 trials x 2 cameras): %d" % len(rows))
lead = {"static": 20, "dynamic": 20}
for tid, sid, kind, count, cid, path, digest, offset in rows:
    check(os.path.isabs(path) and os.path.isfile(path), "trial %d video %s exists" % (tid, path))
    if not os.path.isfile(path):
        continue
    check(digest == sha256(path), "trial %d: SHA-256 of %s matches the store" % (tid, path))
    idx = cams[cid][1]
    check(offset == lead[kind] - 7 * idx, "trial %d camera %d: sync offset %d" % (tid, idx, offset))
    meta = info(path)
    check(int(meta.get("frames", -1)) == lead[kind] + count + 5,
          "%s: %s frames for a %d-frame trial" % (path, meta.get("frames"), count))
    check(abs(float(meta.get("rate_hz", 0)) - 60.0) < 1e-6, "%s at 60 Hz" % path)
    check(meta.get("codec") in ("h264", "mpeg4", "mjpeg"), "%s codec %s" % (path, meta.get("codec")))
    check(meta.get("has_audio") == "1", "%s has its sound track" % path)
calib = con.execute("SELECT c.camera_id, c.image_path, c.image_frame FROM calibrations c").fetchall()
check(len(calib) == 2, "session 1's two cameras calibrated, session 2's not (%d)" % len(calib))
for cid, path, frame in calib:
    idx = cams[cid][1]
    check(path == os.path.join(vdir, "cube-cam%d.mp4" % (idx + 1)), "calibration image %s" % path)
    check(frame == 16 - 7 * idx, "calibration frame %d for camera %d" % (frame, idx))
sessions = sorted({r[1] for r in rows})
for sid in sessions:
    n = con.execute("SELECT count(*) FROM points p JOIN trials t ON t.id = p.trial_id "
                    "WHERE t.session_id = ?", (sid,)).fetchone()[0]
    check((n > 0) == (sid == sessions[0]), "session %d: %d points" % (sid, n))

# The digitised points of session 1 lie on the markers of the videos.
on, off = 0, 0
for tid, sid, kind, count, cid, path, digest, offset in rows:
    if sid != sessions[0] or kind != "dynamic":
        continue
    for f in (0, 90, 150, 239):
        pgm = os.path.join(tmp, "f.pgm")
        r = run("video", "frame", path, "--index", str(offset + f), "--out", pgm)
        check(r.returncode == 0, "video frame %d of %s (%s)" % (offset + f, path, r.stderr))
        w, h, px = read_pgm(pgm)
        pts = con.execute("SELECT u_px, v_px FROM points WHERE trial_id = ? AND camera_id = ? AND "
                          "frame = ? AND occluded = 0 AND source != 'predicted'",
                          (tid, cid, f)).fetchall()
        for u, v in pts:
            i, j = int(u), int(v)
            box = [px[(j + b) * w + i + a] for b in range(-5, 6) for a in range(-5, 6)]
            near = max(px[(j + b) * w + i + a] for b in range(-2, 3) for a in range(-2, 3))
            if near > sorted(box)[len(box) // 2] + 25:
                on += 1
            else:
                off += 1
check(on > 0 and off <= 0.05 * (on + off),
      "digitised points on bright blobs: %d, elsewhere: %d" % (on, off))

if ffmpeg:
    for kind in ("static", "dynamic"):
        a = clap_frame(os.path.join(vdir, "%s-cam1.mp4" % kind), 60.0)
        b = clap_frame(os.path.join(vdir, "%s-cam2.mp4" % kind), 60.0)
        check(a == 10 and b == 3, "%s: clap at frames %d and %d (10 and 3)" % (kind, a, b))
else:
    print("no ffmpeg program: the clap is not checked here")

r = run("demo-db", "--to", db)
check(r.returncode == 1, "demo-db never overwrites")

# A folder where the videos cannot be written: a clear error, no database left.
ro = os.path.join(tmp, "ro")
os.mkdir(ro)
open(os.path.join(ro, "demo.db-videos"), "w").close()  # a file where the folder should be
r = run("demo-db", "--to", os.path.join(ro, "demo.db"))
check(r.returncode == 1, "demo-db fails when its videos folder cannot be made (%d)" % r.returncode)
check("demo.db-videos" in r.stderr, "the message names the folder: %s" % r.stderr.strip())
check(not os.path.exists(os.path.join(ro, "demo.db")), "no half-made database left")

# ---- synth --video -------------------------------------------------------
out = os.path.join(tmp, "synth")
r = run("synth", "--motion", "reach", "--noise", "0.5", "--duration", "1", "--out", out, "--video")
check(r.returncode == 0, "synth --video exits 0 (%s)" % r.stderr)
for n in names:
    check(os.path.isfile(os.path.join(out, n)), "synth wrote %s" % n)
    truth = os.path.join(out, n.replace(".mp4", "-truth.csv"))
    check(os.path.isfile(truth), "synth wrote %s" % truth)
    if os.path.isfile(truth):
        with open(truth) as f:
            rows_t = list(csv.reader(f))
        check(rows_t[0] == ["frame", "marker", "u", "v", "visible"], "%s header" % truth)
        check(any(r_[4] == "1" for r_ in rows_t[1:]), "%s has visible markers" % truth)
with open(os.path.join(out, "videos.csv")) as f:
    vids = list(csv.DictReader(f))
check(len(vids) == 8, "videos.csv lists the six takes and the two sessions")
for v in vids:
    check(int(v["delay_frames"]) == (7 if v["camera"] == "2" else 0), "delay of %s" % v["file"])
    check(int(v["frames"]) == int(info(os.path.join(out, v["file"])).get("frames", -1)),
          "%s: frame count as the decoder reads it" % v["file"])
with open(os.path.join(out, "README.txt")) as f:
    readme = f.read()
check("dynamic-cam1.mp4" in readme and "videos.csv" in readme and "cam1.mp4, cam2.mp4" in readme,
      "README.txt names the videos")

# Each camera's session (cam1.mp4, cam2.mp4): its takes one after the other,
# frame for frame the takes' own pictures (decoded by `video frame`, compared
# byte for byte), at one rate, and camera 2 still 7 frames late by the sound.
by_take = {(v["take"], v["camera"]): v for v in vids}
for c in ("1", "2"):
    sess = by_take.get(("session", c))
    check(sess is not None and sess["file"] == "cam%s.mp4" % c, "videos.csv has cam%s.mp4" % c)
    if sess is None:
        continue
    lens = [int(by_take[(t, c)]["frames"]) for t in ("cube", "static", "dynamic")]
    check(int(sess["frames"]) == sum(lens), "cam%s.mp4: %s frames = %s" % (c, sess["frames"], lens))
    meta = info(os.path.join(out, sess["file"]))
    check(meta.get("variable_rate") == "0" and meta.get("has_audio") == "1",
          "cam%s.mp4 constant rate, with sound" % c)
    check(int(sess["trial_frame0"]) == lens[0] + lens[1] + int(by_take[("dynamic", c)]["trial_frame0"]),
          "cam%s.mp4: the dynamic trial's frame 0 at %s" % (c, sess["trial_frame0"]))
    for take, base, k in (("cube", 0, 0), ("static", lens[0], 0), ("static", lens[0], lens[1] - 1),
                          ("dynamic", lens[0] + lens[1], 3)):
        a, b = os.path.join(tmp, "a.ppm"), os.path.join(tmp, "b.ppm")
        ra = run("video", "frame", os.path.join(out, sess["file"]), "--index", str(base + k), "--out", a)
        rb = run("video", "frame", os.path.join(out, "%s-cam%s.mp4" % (take, c)), "--index", str(k),
                 "--out", b)
        same = ra.returncode == 0 and rb.returncode == 0 and open(a, "rb").read() == open(b, "rb").read()
        check(same, "cam%s.mp4 frame %d is %s-cam%s.mp4's frame %d" % (c, base + k, take, c, k))
r = run("sync", "--video", os.path.join(out, "cam1.mp4"), "--video", os.path.join(out, "cam2.mp4"))
check(r.returncode == 0 and "offset: 7 frames" in r.stdout, "sync of the sessions: %s" % r.stdout)

# Visibility in both cameras from the truth files (camera 2's frame g shows
# trial frame g - trial_frame0, as camera 1's frame f does f - trial_frame0):
# every dynamic marker in >= 60 % of the trial's frames (measured 0.93-1.00
# in the reach; HA2 and HA3 were 5 % before the hand cluster moved to the
# back of the hand); in the static trial all but the medial ELM, WRU, MC5
# (hidden from camera 2 with the arm hanging) in every frame.
def truth_visible(path):
    with open(path) as f:
        return {(int(r_[0]), r_[1]): r_[4] == "1" for r_ in list(csv.reader(f))[1:]}


by_file = {v["file"]: v for v in vids}
for take in ("dynamic", "static"):
    t1 = truth_visible(os.path.join(out, "%s-cam1-truth.csv" % take))
    t2 = truth_visible(os.path.join(out, "%s-cam2-truth.csv" % take))
    f1 = int(by_file["%s-cam1.mp4" % take]["trial_frame0"])
    f2 = int(by_file["%s-cam2.mp4" % take]["trial_frame0"])
    for name in sorted({k[1] for k in t1}):
        pairs = [(t1[(f, name)], t2[(f - f1 + f2, name)]) for (f, m) in t1
                 if m == name and f >= f1 and (f - f1 + f2, name) in t2]
        share = sum(a and b for a, b in pairs) / max(len(pairs), 1)
        floor = 0.6 if take == "dynamic" else (0.0 if name in ("ELM", "WRU", "MC5") else 1.0)
        check(len(pairs) > 0 and share >= floor,
              "%s %s seen by both cameras in %.2f of %d frames (floor %.2f)"
              % (take, name, share, len(pairs), floor))

# synth-cameras: the cube's frame also in colour.
lab = os.path.join(tmp, "lab")
r = run("synth-cameras", "--out", lab)
check(r.returncode == 0, "synth-cameras exits 0 (%s)" % r.stderr)
for c in (1, 2):
    with open(os.path.join(lab, "cam%d.ppm" % c), "rb") as f:
        data = f.read()
    check(data.startswith(b"P6\n640 480\n255\n") and len(data) == 15 + 640 * 480 * 3,
          "cam%d.ppm is a 640x480 colour frame" % c)
    px = data[15:]
    coloured = sum(1 for k in range(0, len(px), 3 * 97)
                   if max(px[k:k + 3]) - min(px[k:k + 3]) > 30)
    check(coloured > 100, "cam%d.ppm is in colour (%d sampled pixels)" % (c, coloured))

con.close()
shutil.rmtree(tmp)
print("demo-db with videos: %.1f s" % elapsed)
check.finish()
