#!/usr/bin/env python3
"""A phone's rotation tag and the pixel convention (issue 11).

ArmDyn reports the display-matrix tag and does not apply it: `video frame`,
`track` (and the digitiser, which reads through the same frame cache) work
in the stored orientation. Checked here on a video made by ffmpeg from PGM
frames with one anti-aliased disc at a known, asymmetric position (pixel
column i covers u in [i, i + 1)), then tagged rotate=90 and 270 by stream
copy into a MOV:
  - ffmpeg itself shows the tagged files upright (120 x 160: the tag works);
  - `video info` gives the stored size, a non-zero rotation and says it is
    not applied; the two tags give rotations summing to 360;
  - `video frame` writes the stored 160 x 120 picture, the disc's centroid
    within 0.3 px of its stored-orientation truth;
  - `track` on the tagged files gives the same rows as on the untagged one,
    within 0.3 px of the stored-orientation truth.
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile

from cli_util import Checks, read_pnm

CLI = sys.argv[1]
check = Checks()
FFMPEG = shutil.which("ffmpeg")
W, H, N, RATE = 160, 120, 20, 25


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True,
                          env=dict(os.environ, LANGUAGE="C", LC_ALL="C.UTF-8"))


def truth(f):
    return (40.3 + 1.5 * f, 30.7 + 0.5 * f)


def disc_frame(u, v, r=3.5, bg=40, level=240):
    img = bytearray([bg]) * (W * H)
    for j in range(max(0, int(v - r - 2)), min(H, int(v + r + 3))):
        for i in range(max(0, int(u - r - 2)), min(W, int(u + r + 3))):
            cov = sum(1 for b in range(4) for a in range(4)
                      if math.hypot(i + (a + 0.5) / 4 - u, j + (b + 0.5) / 4 - v) <= r)
            img[j * W + i] = int(round(bg + cov / 16 * (level - bg)))
    return b"P5\n%d %d\n255\n" % (W, H) + bytes(img)


def centroid(w, h, pix, bg=40):
    su = sv = sw = 0.0
    for j in range(h):
        for i in range(w):
            x = pix[j * w + i] - bg - 20
            if x > 0:
                su += x * (i + 0.5)
                sv += x * (j + 0.5)
                sw += x
    return su / sw, sv / sw


def main():
    if not FFMPEG:
        print("SKIP: the ffmpeg program is not installed")
        return 77
    tmp = tempfile.mkdtemp(prefix="armdyn-rot-")
    try:
        for f in range(N):
            with open(os.path.join(tmp, "f%04d.pgm" % f), "wb") as o:
                o.write(disc_frame(*truth(f)))
        plain = os.path.join(tmp, "plain.mp4")
        subprocess.run([FFMPEG, "-v", "error", "-y", "-framerate", str(RATE), "-i",
                        os.path.join(tmp, "f%04d.pgm"), "-c:v", "libx264", "-crf", "8",
                        "-bf", "2", "-g", "10", "-pix_fmt", "yuv420p", plain], check=True)
        seeds = os.path.join(tmp, "s.csv")
        with open(seeds, "w") as s:
            s.write("marker,frame,u,v\nA,0,%.2f,%.2f\n" % truth(0))
        ref_csv = os.path.join(tmp, "plain.csv")
        p = run("track", "--video", plain, "--seed", seeds, "--out", ref_csv)
        check(p.returncode == 0, "track on the untagged file: " + p.stderr)
        ref_rows = open(ref_csv).read()
        rotations = []
        for tag in (90, 270):
            mov = os.path.join(tmp, "rot%d.mov" % tag)
            subprocess.run([FFMPEG, "-v", "error", "-y", "-i", plain, "-c", "copy",
                            "-metadata:s:v", "rotate=%d" % tag, mov], check=True)
            shown = os.path.join(tmp, "shown%d.pgm" % tag)
            subprocess.run([FFMPEG, "-v", "error", "-y", "-i", mov, "-frames:v", "1",
                            "-pix_fmt", "gray", shown], check=True)
            _, sw, sh, _ = read_pnm(shown)
            check((sw, sh) == (H, W), "ffmpeg shows rot%d upright: %d x %d" % (tag, sw, sh))
            p = run("video", "info", mov, "--csv")
            row = p.stdout.splitlines()[1].split(",") if p.returncode == 0 else []
            check(row[3:5] == [str(W), str(H)], "video info: stored size %s" % row[3:5])
            p = run("video", "info", mov)
            line = [l for l in p.stdout.splitlines() if l.startswith("rotation tag:")]
            rot = int(line[0].split(":")[1].strip().rstrip("°")) if line else 0
            rotations.append(rot)
            check(rot in (90, 270), "rot%d: rotation tag %d" % (tag, rot))
            check("not applied" in p.stdout and "%d × %d" % (W, H) in p.stdout,
                  "video info says the tag is not applied: " + p.stdout)
            out = os.path.join(tmp, "frame%d.pgm" % tag)
            p = run("video", "frame", mov, "--index", "7", "--out", out)
            check(p.returncode == 0, "video frame: " + p.stderr)
            _, w, h, pix = read_pnm(out)
            check((w, h) == (W, H), "video frame writes the stored size: %d x %d" % (w, h))
            cu, cv = centroid(w, h, pix)
            tu, tv = truth(7)
            err = math.hypot(cu - tu, cv - tv)
            print("rot%d: tag %d, video frame 7 disc at (%.2f, %.2f), truth (%.2f, %.2f): %.3f px"
                  % (tag, rot, cu, cv, tu, tv, err))
            check(err < 0.3, "disc in the stored orientation (%.3f px)" % err)
            t_csv = os.path.join(tmp, "rot%d.csv" % tag)
            p = run("track", "--video", mov, "--seed", seeds, "--out", t_csv)
            check(p.returncode == 0, "track on rot%d: %s" % (tag, p.stderr))
            rows = open(t_csv).read()
            check(rows == ref_rows, "track on rot%d gives the untagged file's rows" % tag)
            worst = 0.0
            for l in rows.splitlines()[1:]:
                fr, _m, u, v = l.split(",")[:4]
                tu, tv = truth(int(fr))
                worst = max(worst, math.hypot(float(u) - tu, float(v) - tv))
            check(len(rows.splitlines()) == N + 1 and worst < 0.3,
                  "rot%d: %d rows, worst %.3f px from the stored truth"
                  % (tag, len(rows.splitlines()) - 1, worst))
        check(sum(rotations) == 360, "the two tags are opposite turns: %s" % rotations)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
