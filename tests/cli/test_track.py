#!/usr/bin/env python3
"""armdyn-cli track, sync and reconstruct --track (issue 11 contracts).

Videos are made here with the ffmpeg program from PGM frames drawn in this
script (anti-aliased discs whose centres are known, pixel column i covering
u in [i, i + 1) so u = 0.5 is the centre of the first column), independent
of ArmDyn's renderer and writer:
  - track forwards, backwards and over --from/--to: the T.csv header of the
    contract, rows within 0.3 px of the truth, no row while a marker is
    hidden (never a confident wrong position);
  - track with --calib/--camera/--other on the virtual lab's cameras
    (synth-cameras), the partner's track giving the epipolar lines;
  - reconstruct --track reads T.csv as is: the same TRC as from plain tracks;
  - sync --method audio on a clap (B started 3 frames later: d = 3) and
    --method flash;
  - bad input exits non-zero naming the file.
"""
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

from cli_util import Checks

CLI = sys.argv[1]
check = Checks()
FFMPEG = shutil.which("ffmpeg")


def run(*args, ok=True):
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if ok and p.returncode != 0:
        print("command failed:", " ".join(args), p.stdout, p.stderr)
    return p


def disc_frame(w, h, discs, bg=40, level=240, flash=0):
    """A PGM of discs [(u, v, r)] blended by 4x4 supersampled coverage."""
    img = bytearray([min(255, bg + flash)]) * (w * h)
    for (u, v, r) in discs:
        for j in range(max(0, int(v - r - 2)), min(h, int(v + r + 3))):
            for i in range(max(0, int(u - r - 2)), min(w, int(u + r + 3))):
                cov = 0
                for b in range(4):
                    for a in range(4):
                        if math.hypot(i + (a + 0.5) / 4 - u, j + (b + 0.5) / 4 - v) <= r:
                            cov += 1
                if cov:
                    p = img[j * w + i]
                    img[j * w + i] = int(round(p + cov / 16 * (level - p)))
    return b"P5\n%d %d\n255\n" % (w, h) + bytes(img)


def wav(path, rate, n, clap_s):
    """Mono 16-bit WAV: quiet noise and a decaying click at clap_s."""
    import random
    rnd = random.Random(7)
    samples = []
    for k in range(n):
        t = k / rate
        x = 0.01 * rnd.gauss(0, 1)
        if clap_s <= t < clap_s + 0.04:
            x += 0.7 * math.exp(-(t - clap_s) / 0.008) * rnd.gauss(0, 1)
        samples.append(max(-32767, min(32767, int(x * 32767))))
    with open(path, "wb") as f:
        data = struct.pack("<%dh" % n, *samples)
        f.write(b"RIFF" + struct.pack("<I", 36 + len(data)) + b"WAVEfmt " +
                struct.pack("<IHHIIHH", 16, 1, 1, rate, rate * 2, 2, 16) + b"data" +
                struct.pack("<I", len(data)) + data)


def encode(frames_dir, rate, out, audio=None):
    args = [FFMPEG, "-v", "error", "-y", "-framerate", str(rate), "-i",
            os.path.join(frames_dir, "f%04d.pgm")]
    if audio:
        args += ["-i", audio, "-c:a", "aac", "-b:a", "128k"]
    args += ["-c:v", "libx264", "-crf", "8", "-pix_fmt", "yuv420p", out]
    subprocess.run(args, check=True)


def read_csv(path):
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if l.strip()]
    head = lines[0].split(",")
    return head, [dict(zip(head, l.split(","))) for l in lines[1:]]


W, H, N, RATE = 160, 120, 40, 25


def truth(m, f):
    """Marker m's centre at frame f (px); marker B hidden in frames 15-19."""
    if m == "A":
        return (30.3 + 2.1 * f, 40.6 + 10 * math.sin(0.15 * f))
    if 15 <= f <= 19:
        return None
    return (120.7 - 1.3 * f, 80.2 + 0.4 * f)


def test_track(tmp):
    fdir = os.path.join(tmp, "frames")
    os.mkdir(fdir)
    for f in range(N):
        discs = [(*truth(m, f), 3.5) for m in "AB" if truth(m, f)]
        open(os.path.join(fdir, "f%04d.pgm" % f), "wb").write(disc_frame(W, H, discs))
    video = os.path.join(tmp, "v.mp4")
    encode(fdir, RATE, video)
    seeds = os.path.join(tmp, "s.csv")
    with open(seeds, "w") as s:
        s.write("marker,frame,u,v\n")
        for m in "AB":
            u, v = truth(m, 0)
            s.write("%s,0,%.2f,%.2f\n" % (m, u + 0.8, v - 0.5))  # a click 1 px off
    out = os.path.join(tmp, "t.csv")
    p = run("track", "--video", video, "--seed", seeds, "--out", out)
    check(p.returncode == 0, "track runs: " + p.stderr)
    head, rows = read_csv(out)
    check(head == ["frame", "marker", "u", "v", "state", "quality"], "T.csv header %s" % head)
    worst, tracked, hidden_rows = 0.0, 0, 0
    for r in rows:
        t = truth(r["marker"], int(r["frame"]))
        check(r["state"] in ("tracked", "uncertain"), "state %s" % r["state"])
        if t is None:
            hidden_rows += 1
            continue
        e = math.hypot(float(r["u"]) - t[0], float(r["v"]) - t[1])
        if r["state"] == "tracked":
            tracked += 1
            worst = max(worst, e)
        check(0 <= float(r["quality"]) <= 1, "quality in [0, 1]")
    print("track: %d rows, %d tracked, worst %.3f px" % (len(rows), tracked, worst))
    check(hidden_rows == 0, "no row while B is hidden (%d)" % hidden_rows)
    check(worst < 0.3, "tracked within 0.3 px of the truth (%.3f)" % worst)
    check(tracked >= N + 15, "A tracked throughout and B before its occlusion (%d)" % tracked)
    check([int(r["frame"]) for r in rows] == sorted(int(r["frame"]) for r in rows), "rows by frame")
    # Backwards from the last frame, over --from/--to.
    with open(seeds, "w") as s:
        s.write("marker,frame,u,v\n")
        u, v = truth("A", 30)
        s.write("A,30,%.2f,%.2f\n" % (u, v))
    p = run("track", "--video", video, "--seed", seeds, "--out", out, "--from", "10", "--to",
            "30", "--backward")
    check(p.returncode == 0, "track --backward runs: " + p.stderr)
    head, rows = read_csv(out)
    frames = sorted(int(r["frame"]) for r in rows)
    check(frames == list(range(10, 31)), "backward rows are frames 10-30: %s" % frames[:5])
    for r in rows:
        t = truth("A", int(r["frame"]))
        check(math.hypot(float(r["u"]) - t[0], float(r["v"]) - t[1]) < 0.3, "backward position")
    # Bad input.
    p = run("track", "--video", video, "--seed", os.path.join(tmp, "none.csv"), "--out", out,
            ok=False)
    check(p.returncode == 1 and "none.csv" in p.stderr, "a missing seed file is named")
    with open(seeds, "w") as s:
        s.write("marker,frame,u,v\nA,0,1,1\nA,99,1,1\n")
    p = run("track", "--video", video, "--seed", seeds, "--out", out, ok=False)
    check(p.returncode == 1 and "s.csv:3" in p.stderr, "a seed beyond the video: " + p.stderr)
    p = run("track", "--video", video, "--seed", seeds, "--out", out, "--calib", "x.ini", ok=False)
    check(p.returncode == 2, "--calib without --camera/--other is a usage error")


def test_stereo_and_reconstruct(tmp):
    d = os.path.join(tmp, "lab")
    p = run("synth-cameras", "--out", d, "--noise", "0", "--frames", "30")
    check(p.returncode == 0, "synth-cameras: " + p.stderr)
    calib = os.path.join(d, "truth-calib.ini")
    tracks = [read_csv(os.path.join(d, "track%d.csv" % k))[1] for k in (1, 2)]
    # Camera 1's video of the three points.
    fdir = os.path.join(tmp, "frames1")
    os.mkdir(fdir)
    by_frame = {}
    for r in tracks[0]:
        by_frame.setdefault(int(r["frame"]), []).append((float(r["u"]), float(r["v"]), 4.0))
    for f in range(30):
        open(os.path.join(fdir, "f%04d.pgm" % f), "wb").write(
            disc_frame(640, 480, by_frame.get(f, [])))
    video = os.path.join(tmp, "cam1.mp4")
    encode(fdir, 60, video)
    seeds = os.path.join(tmp, "s1.csv")
    with open(seeds, "w") as s:
        s.write("marker,frame,u,v\n")
        for r in tracks[0]:
            if r["frame"] == "0":
                s.write("%s,0,%s,%s\n" % (r["marker"], r["u"], r["v"]))
    out = os.path.join(tmp, "t1.csv")
    p = run("track", "--video", video, "--seed", seeds, "--out", out, "--calib", calib,
            "--camera", "1", "--other", os.path.join(d, "track2.csv"))
    check(p.returncode == 0, "track with the partner camera: " + p.stderr)
    _, rows = read_csv(out)
    want = {(int(r["frame"]), r["marker"]): (float(r["u"]), float(r["v"])) for r in tracks[0]}
    worst = max(math.hypot(float(r["u"]) - want[(int(r["frame"]), r["marker"])][0],
                           float(r["v"]) - want[(int(r["frame"]), r["marker"])][1])
                for r in rows if r["state"] == "tracked")
    n_tracked = sum(r["state"] == "tracked" for r in rows)
    print("stereo track: %d of %d tracked, worst %.3f px" % (n_tracked, len(want), worst))
    check(worst < 0.3 and n_tracked >= 0.95 * len(want), "stereo tracking")
    # reconstruct --track reads T.csv as is: the same TRC as from the plain tracks.
    tcsv = []
    for k in (1, 2):
        path = os.path.join(tmp, "T%d.csv" % k)
        with open(path, "w") as f:
            f.write("frame,marker,u,v,state,quality\n")
            for r in tracks[k - 1]:
                f.write("%s,%s,%s,%s,tracked,0.97\n" % (r["frame"], r["marker"], r["u"], r["v"]))
        tcsv.append(path)
    a, b = os.path.join(tmp, "a.trc"), os.path.join(tmp, "b.trc")
    pa = run("reconstruct", "--calib", calib, "--track", os.path.join(d, "track1.csv"), "--track",
             os.path.join(d, "track2.csv"), "--out", a)
    pb = run("reconstruct", "--calib", calib, "--track", tcsv[0], "--track", tcsv[1], "--out", b)
    check(pa.returncode == 0 and pb.returncode == 0, "reconstruct: " + pb.stderr)
    body = [open(x).read().split("\n", 1)[1] for x in (a, b)]  # line 1 names the file
    check(body[0] == body[1], "reconstruct --track T.csv gives the same TRC")


def test_sync(tmp):
    # The same scene filmed by A and by B, B started 3 frames later: B's
    # frame n is A's frame n + 3, the clap at 1.0 s in A is at 0.88 s in B.
    d = 3
    for name, first, clap in (("A", 0, 1.0), ("B", d, 1.0 - d / RATE)):
        fdir = os.path.join(tmp, "sync" + name)
        os.mkdir(fdir)
        for f in range(50):
            g = f + first
            flash = 120 if g >= 31 else 0  # a light switched on at A's frame 31
            open(os.path.join(fdir, "f%04d.pgm" % f), "wb").write(
                disc_frame(W, H, [(40 + g, 50, 3)], flash=flash))
        audio = os.path.join(tmp, name + ".wav")
        wav(audio, 48000, 48000 * 2, clap)
        encode(fdir, RATE, os.path.join(tmp, name + ".mp4"), audio)
    va, vb = os.path.join(tmp, "A.mp4"), os.path.join(tmp, "B.mp4")
    for method in ("audio", "flash"):
        p = run("sync", "--video", va, "--video", vb, "--method", method)
        print("sync %s: %s" % (method, p.stdout.strip().replace("\n", "; ")))
        check(p.returncode == 0, "sync %s runs: %s" % (method, p.stderr))
        lines = p.stdout.splitlines()
        check(len(lines) == 2 and lines[0].startswith("offset: %d frames" % d),
              "sync %s finds d = %d: %s" % (method, d, p.stdout))
        conf = float(lines[1].split(":")[1]) if len(lines) == 2 else 0
        check(conf > 0.5, "sync %s confidence %.2f" % (method, conf))
    # No flash in C: the flash method must not print an offset as measured
    # with status 0 (the demo's clap-only videos gave "-123 frames, 0.00").
    fdir = os.path.join(tmp, "syncC")
    os.mkdir(fdir)
    for f in range(50):
        open(os.path.join(fdir, "f%04d.pgm" % f), "wb").write(disc_frame(W, H, [(40 + f, 50, 3)]))
    vc = os.path.join(tmp, "C.mp4")
    encode(fdir, RATE, vc, os.path.join(tmp, "A.wav"))
    p = run("sync", "--video", va, "--video", vc, "--method", "flash", ok=False)
    print("sync flash without a flash in C: rc %d: %s" % (p.returncode, p.stderr.strip()))
    check(p.returncode == 1 and p.stderr.strip() != "", "no flash in one video: status 1, a reason")
    p = run("sync", "--video", vb, "--video", va)
    check(p.stdout.startswith("offset: -%d frames" % d), "A and B swapped: -d")
    p = run("sync", "--video", va, ok=False)
    check(p.returncode == 2, "sync needs two videos")
    p = run("sync", "--video", va, "--video", os.path.join(tmp, "none.mp4"), ok=False)
    check(p.returncode == 1 and "none.mp4" in p.stderr, "a missing video is named")


def main():
    if not FFMPEG:
        print("SKIP: the ffmpeg program is not installed")
        return 77
    tmp = tempfile.mkdtemp(prefix="armdyn-track-")
    try:
        test_track(tmp)
        test_stereo_and_reconstruct(tmp)
        test_sync(tmp)
    finally:
        shutil.rmtree(tmp)
    return check.summary()


sys.exit(main())
