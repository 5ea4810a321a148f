#!/usr/bin/env python3
"""armdyn-cli plot: every --what into PNG, PDF and SVG from the file that
`armdyn-cli analyse --out` writes (a virtual-lab reach, also with frames
excluded). The files must be valid: PNG by its header and size, PDF by
pdfinfo (one page, the size asked), SVG by an XML parser with an <svg>
root. Errors: an unknown --what and a missing option are usage errors
(exit 2); a missing column names the file; a bad extension is refused.

usage: test_plot.py ARMDYN_CLI
"""
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

from cli_util import Checks, cli_runner

cli = sys.argv[1]
check = Checks()
run = cli_runner(cli)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


with tempfile.TemporaryDirectory() as tmp:
    lab = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "reach", "--noise", "0", "--duration", "3", "--out", lab)
    check(r.returncode == 0, "synth: " + r.stderr)
    t_csv = os.path.join(tmp, "T.csv")
    r = run("analyse", "--markers", os.path.join(lab, "truth_dyn.trc"), "--static",
            os.path.join(lab, "truth_static.trc"), "--mass", "65", "--height", "1.74",
            "--out", t_csv)
    check(r.returncode == 0, "analyse: " + r.stderr)
    if check.failures:
        sys.exit(1)
    # The same file with frames 40-79 excluded, as analyse writes them.
    lines = open(t_csv).read().splitlines()
    ncol = len(lines[0].split(","))
    gap = [lines[0]]
    for i, line in enumerate(lines[1:]):
        if 40 <= i < 80:
            gap.append(line.split(",")[0] + ",,,,,,,,,0,0" + "," * (ncol - 11))
        else:
            gap.append(line)
    gap_csv = os.path.join(tmp, "Tgap.csv")
    open(gap_csv, "w").write("\n".join(gap) + "\n")
    check(all(len(l.split(",")) == ncol for l in gap), "gap file has the header's columns")

    pdfinfo = shutil.which("pdfinfo")
    for src in [t_csv, gap_csv]:
        for what in ["angles", "moments", "speed", "workspace", "torques"]:
            for ext in ["png", "pdf", "svg"]:
                out = os.path.join(tmp, f"{what}.{ext}")
                r = run("plot", "--torques", src, "--what", what, "--out", out)
                check(r.returncode == 0, f"plot {what} {ext}: {r.stderr}")
                check(os.path.exists(out) and os.path.getsize(out) > 1000,
                      f"{out}: missing or tiny")
                if r.returncode != 0:
                    continue
                if ext == "png":
                    size = png_size(out)
                    check(size is not None and size[0] >= 1000 and size[1] >= 500,
                          f"{out}: PNG header/size {size}")
                elif ext == "pdf":
                    if pdfinfo:
                        info = subprocess.run([pdfinfo, out], capture_output=True, text=True)
                        check(info.returncode == 0, f"pdfinfo {out}: {info.stderr}")
                        fields = dict(l.split(":", 1) for l in info.stdout.splitlines() if ":" in l)
                        check(fields.get("Pages", "").strip() == "1", f"{out}: not one page")
                        check(fields.get("Page size", "").strip().endswith("pts"),
                              f"{out}: no page size")
                    else:
                        check(open(out, "rb").read(5) == b"%PDF-", f"{out}: not a PDF")
                else:
                    try:
                        root = ET.parse(out).getroot()
                        check(root.tag.endswith("svg"), f"{out}: root is {root.tag}")
                    except ET.ParseError as e:
                        check(False, f"{out}: SVG does not parse: {e}")
    if not pdfinfo:
        print("note: pdfinfo (poppler-utils) not found; PDFs checked by header only")

    # Every frame flagged near-singular by eq. 30: the moment plot has no
    # line to draw (it says so), the angle plot still has its lines.
    pdftotext = shutil.which("pdftotext")
    if pdftotext:
        header = lines[0].split(",")
        ns = header.index("near_singular")
        flagged = [lines[0]]
        for line in lines[1:]:
            f = line.split(",")
            if f[header.index("valid")] == "1":
                f[ns] = "1"
            flagged.append(",".join(f))
        flagged_csv = os.path.join(tmp, "Tns.csv")
        open(flagged_csv, "w").write("\n".join(flagged) + "\n")
        for what, empty in [("moments", True), ("torques", True), ("angles", False)]:
            out = os.path.join(tmp, f"ns-{what}.pdf")
            r = run("plot", "--torques", flagged_csv, "--what", what, "--out", out)
            check(r.returncode == 0, f"plot near-singular {what}: {r.stderr}")
            text = subprocess.run([pdftotext, out, "-"], capture_output=True, text=True).stdout
            said = "No analysed frame to plot" in text
            check(said == empty, f"near-singular {what}: empty text shown {said}, expected {empty}")
    else:
        print("note: pdftotext (poppler-utils) not found; near-singular frames not checked")

    # Uncertainty bands: columns <column>_lo/_hi or <stem>_lo/_hi_<unit>
    # beside a quantity are shaded (cairo writes the band's 22 % fill);
    # without them, or with only one of the pair, no band.
    def band_fills(header_lo, header_hi, with_hi=True):
        rows = ["t,hand_speed_m_s," + header_lo + ("," + header_hi if with_hi else "")]
        for i in range(120):
            v = 0.8 * math.sin(math.pi * i / 119)
            rows.append("%g,%g,%g" % (i / 60, v, v - 0.05) + (",%g" % (v + 0.07) if with_hi else ""))
        src = os.path.join(tmp, "band.csv")
        open(src, "w").write("\n".join(rows) + "\n")
        out = os.path.join(tmp, "band.svg")
        r = run("plot", "--torques", src, "--what", "speed", "--out", out)
        check(r.returncode == 0, "plot with band columns: " + r.stderr)
        return open(out).read().count("fill-opacity:0.22") if r.returncode == 0 else -1
    check(band_fills("hand_speed_m_s_lo", "hand_speed_m_s_hi") >= 1, "band <column>_lo/_hi not drawn")
    check(band_fills("hand_speed_lo_m_s", "hand_speed_hi_m_s") >= 1, "band <stem>_lo_<unit> not drawn")
    check(band_fills("hand_speed_m_s_lo", "", with_hi=False) == 0, "a lone _lo column drew a band")
    check(band_fills("other_lo", "other_hi") == 0, "columns of another quantity drew a band")

    # Errors.
    r = run("plot", "--torques", t_csv, "--what", "volume", "--out", os.path.join(tmp, "x.png"))
    check(r.returncode == 2 and "volume" in r.stderr, f"unknown --what: {r.returncode} {r.stderr}")
    r = run("plot", "--torques", t_csv, "--out", os.path.join(tmp, "x.png"))
    check(r.returncode == 2, f"missing --what: {r.returncode}")
    r = run("plot", "--torques", t_csv, "--what", "speed", "--out", os.path.join(tmp, "x.jpg"))
    check(r.returncode == 1 and "x.jpg" in r.stderr and ".png" in r.stderr,
          f"bad extension: {r.returncode} {r.stderr}")
    bad = os.path.join(tmp, "bad.csv")
    open(bad, "w").write("t,hand_speed\n0,1\n")
    r = run("plot", "--torques", bad, "--what", "speed", "--out", os.path.join(tmp, "x.png"))
    check(r.returncode == 1 and "bad.csv" in r.stderr and "hand_speed_m_s" in r.stderr,
          f"missing column: {r.returncode} {r.stderr}")
    open(bad, "w").write("t,hand_speed_m_s\n0,1\n0.1,abc\n")
    r = run("plot", "--torques", bad, "--what", "speed", "--out", os.path.join(tmp, "x.png"))
    check(r.returncode == 1 and "bad.csv:3" in r.stderr, f"bad number: {r.stderr}")
    r = run("plot", "--torques", os.path.join(tmp, "none.csv"), "--what", "speed", "--out",
            os.path.join(tmp, "x.png"))
    check(r.returncode == 1 and "none.csv" in r.stderr, f"missing file: {r.stderr}")
    r = run("plot", "--torques", t_csv, "--what", "speed", "--out",
            os.path.join(tmp, "no", "such", "x.pdf"))
    check(r.returncode == 1 and "x.pdf" in r.stderr, f"unwritable: {r.returncode} {r.stderr}")

check.finish()
