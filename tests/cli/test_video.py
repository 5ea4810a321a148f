#!/usr/bin/env python3
"""armdyn-cli video info|frame (issue 11 contracts).

Videos are made here with the ffmpeg program from PPM frames that carry
their own index as a 4 x 4 block code (12 bits + a 4-bit check), so the
truth is independent of ArmDyn's writer: `video frame --index N` must
return the picture that says N, in MP4/H.264 with B-frames, MKV, MOV and
AVI/MJPEG; `video info --csv` must give the header of the contract and
the numbers ffmpeg was told. A lossless sequence checks the pixel
convention byte for byte (origin top-left, rows top to bottom). Errors
exit non-zero naming the file.
"""
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

from cli_util import Checks, cli_runner, read_pnm

CLI = sys.argv[1]
check = Checks()
run = cli_runner(CLI)
FFMPEG = shutil.which("ffmpeg")
W, H, N, RATE = 160, 120, 48, 25


def code_of(i):
    return (i & 0xFFF) | ((((i * 7) + 3) & 15) << 12)


def frame_ppm(i):
    code = code_of(i)
    rows = bytearray()
    for y in range(H):
        by = y * 4 // H
        for x in range(W):
            bx = x * 4 // W
            v = 220 if (code >> (by * 4 + bx)) & 1 else 30
            rows += bytes((v, v, v))
    return b"P6\n%d %d\n255\n" % (W, H) + bytes(rows)


def grey_of(magic, pixels):
    if magic == b"P5":
        return pixels
    return bytes((77 * pixels[k] + 150 * pixels[k + 1] + 29 * pixels[k + 2] + 128) >> 8
                 for k in range(0, len(pixels), 3))


def read_code(w, h, grey):
    code = 0
    for by in range(4):
        for bx in range(4):
            x0, x1 = bx * w // 4 + w // 16, (bx + 1) * w // 4 - w // 16
            y0, y1 = by * h // 4 + h // 16, (by + 1) * h // 4 - h // 16
            vals = [grey[y * w + x] for y in range(y0, y1) for x in range(x0, x1)]
            m = sum(vals) / len(vals)
            if 90 < m < 170:
                return -1
            if m >= 170:
                code |= 1 << (by * 4 + bx)
    i = code & 0xFFF
    return i if code_of(i) == code else -1


def read_png_rgb(path):
    """8-bit RGB, non-interlaced PNG (what the CLI writes) -> (w, h, bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype == 2, "not 8-bit RGB"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, out, stride = zlib.decompress(idat), bytearray(), 3 * w
    prev = bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - 3] if x >= 3 else 0
            b, c = prev[x], prev[x - 3] if x >= 3 else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pr) & 255
        out += line
        prev = line
    return w, h, bytes(out)


def ffmpeg(*args):
    subprocess.run([FFMPEG, "-nostdin", "-hide_banner", "-loglevel", "error", "-y", *args],
                   check=True)


def damaged_frame(tmp, mp4):
    """A copy of the MP4 with zeros over the middle of one picture's packet
    (a lost disk sector): that frame exits 1 naming the file, the frame and
    the reason, writes nothing; a frame of a later group still reads. (HEVC:
    libav's decoder says nothing of such zeros; ArmDyn used to write the
    picture before it again.)"""
    probe = shutil.which("ffprobe")
    if not probe:
        print("(no ffprobe: the damaged frame is not checked)")
        return
    rows = subprocess.run([probe, "-v", "error", "-select_streams", "v:0", "-show_entries",
                           "packet=pts,pos,size,flags", "-of", "csv=p=0", mp4],
                          capture_output=True, text=True, check=True).stdout.split()
    pk = [dict(zip(("pts", "size", "pos", "flags"), r.split(","))) for r in rows]
    ranks = sorted(int(p["pts"]) for p in pk)
    # the first packet after the second key packet that is not a key: a P picture
    keys = [k for k, p in enumerate(pk) if "K" in p["flags"]]
    target = pk[keys[1] + 1]
    frame = ranks.index(int(target["pts"]))
    data = bytearray(open(mp4, "rb").read())
    pos, size = int(target["pos"]), int(target["size"])
    data[pos + size // 2:pos + size // 2 + max(8, size // 4)] = bytes(max(8, size // 4))
    bad = os.path.join(tmp, "zeroed-" + os.path.basename(mp4))
    open(bad, "wb").write(bytes(data))
    out = os.path.join(tmp, "damaged.png")
    if os.path.exists(out):
        os.remove(out)
    r = run("video", "frame", bad, "--index", str(frame), "--out", out)
    check(r.returncode == 1 and bad in r.stderr and ("frame %d " % frame) in r.stderr
          and "does not decode" in r.stderr and r.stdout == "",
          "damaged frame %d: exit %d, stderr %r" % (frame, r.returncode, r.stderr))
    check(not os.path.exists(out), "damaged frame: no file written")
    later = N - 2
    r = run("video", "frame", bad, "--index", str(later), "--out", out)
    check(r.returncode == 0, "frame %d after the damage: exit %d %r" % (later, r.returncode, r.stderr))
    if r.returncode == 0:
        w, h, px = read_png_rgb(out)
        check(read_code(w, h, grey_of(b"P6", px)) == later, "frame %d after the damage: its code" % later)


def main():
    if not FFMPEG:
        print("SKIP: the ffmpeg program is not installed")
        return 77
    tmp = tempfile.mkdtemp(prefix="armdyn-cli-video-")
    try:
        seq = os.path.join(tmp, "seq")
        os.mkdir(seq)
        for i in range(N):
            open(os.path.join(seq, "f%03d.ppm" % (i + 1)), "wb").write(frame_ppm(i))
        pattern = os.path.join(seq, "f%03d.ppm")
        src = ["-framerate", str(RATE), "-i", pattern]
        videos = {
            "h264-b.mp4": (src + ["-c:v", "libx264", "-bf", "3", "-g", "12", "-pix_fmt", "yuv420p"], "h264", 0),
            "h264.mkv": (src + ["-f", "lavfi", "-i", "sine=f=440:sample_rate=48000", "-shortest",
                                "-c:v", "libx264", "-bf", "2", "-pix_fmt", "yuv420p", "-c:a", "aac"], "h264", 1),
            "mpeg4.mov": (src + ["-c:v", "mpeg4", "-q:v", "3", "-bf", "2"], "mpeg4", 0),
            "mjpeg.avi": (src + ["-c:v", "mjpeg", "-q:v", "3"], "mjpeg", 0),
        }
        header = "file,frames,rate_hz,width,height,codec,duration_s,has_audio,variable_rate"
        for name, (args, codec, audio) in videos.items():
            path = os.path.join(tmp, name)
            ffmpeg(*args, path)
            r = run("video", "info", path, "--csv")
            check(r.returncode == 0, "%s: info exit %d: %s" % (name, r.returncode, r.stderr))
            lines = r.stdout.strip().split("\n")
            check(lines[0] == header, "%s: header %r" % (name, lines[0]))
            row = dict(zip(header.split(","), lines[1].split(",")))
            check(row["file"] == path, "file column")
            check(int(row["frames"]) == N, "%s: frames %s" % (name, row["frames"]))
            check(abs(float(row["rate_hz"]) - RATE) < 1e-6, "%s: rate %s" % (name, row["rate_hz"]))
            check((int(row["width"]), int(row["height"])) == (W, H), "%s: size" % name)
            check(row["codec"] == codec, "%s: codec %s" % (name, row["codec"]))
            check(abs(float(row["duration_s"]) - N / RATE) < 1e-3, "%s: duration %s" % (name, row["duration_s"]))
            check(int(row["has_audio"]) == audio, "%s: has_audio %s" % (name, row["has_audio"]))
            check(row["variable_rate"] == "0", "%s: variable_rate" % name)
            r = run("video", "info", path)
            check(r.returncode == 0 and "frames: %d" % N in r.stdout, "%s: plain info" % name)
            # frames in random order, as PGM (grey) and PPM (colour); under
            # the sanitizers (ARMDYN_MEDIA_QUICK_READS, scripts/test.sh) 4 of
            # the 16, each way of writing and of reading still used
            order = list(range(N))
            random.Random(name).shuffle(order)
            n_random = 4 if os.environ.get("ARMDYN_MEDIA_QUICK_READS") else 16
            for k, i in enumerate(order[:n_random] + [0, N - 1]):
                out = os.path.join(tmp, "out.pgm" if k % 2 else "out.ppm")
                r = run("video", "frame", path, "--index", str(i), "--out", out)
                check(r.returncode == 0, "%s: frame %d exit %d: %s" % (name, i, r.returncode, r.stderr))
                if r.returncode == 0:
                    magic, w, h, px = read_pnm(out)
                    check(magic == (b"P5" if k % 2 else b"P6") and (w, h) == (W, H), "%s: pnm header" % name)
                    got = read_code(w, h, grey_of(magic, px))
                    check(got == i, "%s: --index %d gave frame %d" % (name, i, got))
            out = os.path.join(tmp, "out.png")
            r = run("video", "frame", path, "--index", "17", "--out", out)
            check(r.returncode == 0, "%s: png: %s" % (name, r.stderr))
            w, h, px = read_png_rgb(out)
            check((w, h) == (W, H) and read_code(w, h, grey_of(b"P6", px)) == 17, "%s: png frame 17" % name)

        # variable rate
        vfr = os.path.join(tmp, "vfr.mkv")
        ffmpeg(*src, "-vf", "settb=1/1000,setpts=(N+0.5*floor(N/2))/25/TB", "-fps_mode", "passthrough",
               "-enc_time_base", "1:1000", "-c:v", "libx264", vfr)
        r = run("video", "info", vfr, "--csv")
        row = dict(zip(header.split(","), r.stdout.strip().split("\n")[1].split(",")))
        check(row["variable_rate"] == "1" and int(row["frames"]) == N, "vfr: %s" % r.stdout)

        # pixel convention: a lossless sequence comes back byte for byte, in
        # PPM and in PNG (rows from the top, pixels from the left)
        for i in (0, 29):
            out = os.path.join(tmp, "px.ppm")
            r = run("video", "frame", seq, "--index", str(i), "--out", out)
            check(r.returncode == 0 and open(out, "rb").read() == frame_ppm(i), "sequence frame %d exact" % i)
        marked = os.path.join(tmp, "marked")
        os.mkdir(marked)
        img = bytearray(frame_ppm(0))
        off = len(img) - 3 * W * H
        img[off + 3 * (2 * W + 5):off + 3 * (2 * W + 5) + 3] = bytes((255, 0, 128))  # u = 5.5, v = 2.5
        open(os.path.join(marked, "m1.ppm"), "wb").write(img)
        out = os.path.join(tmp, "m.png")
        r = run("video", "frame", marked, "--index", "0", "--out", out)
        w, h, px = read_png_rgb(out)
        check(px[3 * (2 * W + 5):3 * (2 * W + 5) + 3] == bytes((255, 0, 128)), "pixel (5, 2) in the PNG")
        check(px == bytes(img[off:]), "the PNG equals the PPM")

        # errors: exit 1 naming the file, or 2 for usage
        junk = os.path.join(tmp, "junk.mp4")
        open(junk, "wb").write(os.urandom(5000))
        trunc = os.path.join(tmp, "trunc.mp4")
        open(trunc, "wb").write(open(os.path.join(tmp, "h264-b.mp4"), "rb").read()[:4000])
        for bad in (os.path.join(tmp, "missing.mp4"), junk, trunc):
            for args in (["video", "info", bad], ["video", "info", bad, "--csv"],
                         ["video", "frame", bad, "--index", "0", "--out", os.path.join(tmp, "x.png")]):
                r = run(*args)
                check(r.returncode == 1 and bad in r.stderr and r.stdout == "",
                      "%s: exit %d, stderr %r" % (" ".join(args), r.returncode, r.stderr))
        mp4 = os.path.join(tmp, "h264-b.mp4")
        r = run("video", "frame", mp4, "--index", str(N), "--out", os.path.join(tmp, "x.png"))
        check(r.returncode == 1 and mp4 in r.stderr and str(N) in r.stderr, "index out of range: %r" % r.stderr)
        check(not os.path.exists(os.path.join(tmp, "x.png")), "no file written on error")
        for args in (["video"], ["video", "play", mp4], ["video", "info"], ["video", "info", mp4, "--bogus"],
                     ["video", "frame", mp4, "--out", os.path.join(tmp, "x.png")],
                     ["video", "frame", mp4, "--index", "-3", "--out", os.path.join(tmp, "x.png")],
                     ["video", "frame", mp4, "--index", "2", "--out", os.path.join(tmp, "x.gif")]):
            r = run(*args)
            check(r.returncode == 2, "%s: exit %d" % (" ".join(args), r.returncode))
        r = run("video", "frame", mp4, "--index", "2", "--out", os.path.join(tmp, "nodir", "x.png"))
        check(r.returncode == 1 and "nodir" in r.stderr, "unwritable output: %r" % r.stderr)
        r = run("video", "--help")
        check(r.returncode == 0 and "video info FILE [--csv]" in r.stdout, "help")
        for name, enc in (("h264-b.mp4", None), ("hevc.mp4", "libx265")):
            path = os.path.join(tmp, name)
            if enc:
                try:
                    ffmpeg(*src, "-c:v", enc, "-x265-params", "log-level=error:keyint=12:bframes=3",
                           "-pix_fmt", "yuv420p", path)
                except subprocess.CalledProcessError:
                    print("(no %s: its damaged frame is not checked)" % enc)
                    continue
            damaged_frame(tmp, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
