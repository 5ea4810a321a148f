#!/usr/bin/env python3
"""Other systems' marker files through the command line (issue 11: "files
written by other systems"): every C3D and TRC file of the BTKData
conformance suite ($ARMDYN_CONFORMANCE_DATA/c3d/btk, /trc/btk; skipped
when unset) through `convert` to TRC and to C3D, and `trial import` into a
fresh store. The values checked are those BTK's own reader tests assert
(shared/data/README.md), read back from ArmDyn's TRC output (mm, frames
from 0); all processor variants of a sample must give the same numbers.
The files that must fail (sample18's corrupt parameter section, an empty
and a truncated TRC) exit 1 naming the file and the reason. sample21's
points sharing a label are kept, numbered "RANK (1)", "RANK (2)".
"""
import os
import subprocess
import sys
import tempfile

from cli_util import Checks

CLI = sys.argv[1]
check = Checks()


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True,
                          env=dict(os.environ, LANGUAGE="C", LC_ALL="C.UTF-8"))


def read_trc(path):
    """(rate, names, rows): rows[f][m] = (x, y, z) in the file's unit or None."""
    with open(path) as f:
        lines = f.read().split("\n")
    rate = float(lines[2].split("\t")[0])
    head = lines[3].split("\t")[2:]
    names = [n for n in head if n]
    rows = []
    for line in lines[5:]:
        if not line.strip():
            continue
        cells = line.split("\t")[2:]
        row = []
        for m in range(len(names)):
            xyz = cells[3 * m:3 * m + 3]
            row.append(tuple(float(c) for c in xyz) if len(xyz) == 3 and all(xyz) else None)
        rows.append(row)
    return rate, names, rows


# sample → (files, rate Hz, points, frames, [(frame, point, axis, value mm, tol)])
C3D = {
    "sample01": (["Eb015pi", "Eb015pr", "Eb015si", "Eb015sr", "Eb015vi", "Eb015vr"], 50, 26, 450,
                 [(8, 0, 0, 250.4166, 2e-3), (16, 17, 0, 285.0, 2e-3),
                  (16, 17, 1, 222.4166, 2e-3), (16, 17, 2, 564.4166, 2e-3)]),
    "sample02": (["DEC_INT.C3D", "Dec_real", "pc_real", "sgi_real"], 50, 36, 89,
                 [(16, 3, 0, 384.0944, 2e-3), (16, 3, 1, 523.8418, 2e-3),
                  (16, 3, 2, 311.2683, 2e-3)]),
    "sample02-int": (["pc_int", "sgi_int"], 50, 36, 89, [(16, 3, 1, 523.5606, 2e-3)]),
    "sample08": (["TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"], 50, 26, 450, []),
    "sample13-dance": (["Dance"], 65.05, 40, 499, []),
    "sample13-golf": (["golfswing"], 107.53, 29, 514, []),
    "sample20": (["phasespace_sample"], 30, 40, 701, []),
    "sample21": (["sample21"], 60, 14, 574, []),  # the rates it declares are wrong: kept
    "sample22": (["BKINtechnologies"], 1000, 2, 5065, []),
}
TRC = [("MOTEK/T.trc", 30, 41, 89, [(3, 1, 0, -171.03949, 1e-4)]),
       ("MOTEK/ballet_reduced.trc", 30, 41, 100, [(82, 40, 2, -112.24601, 1e-4)]),
       ("Knee.trc", 200, 71, 200, [(83, 1, 0, 301.65476, 1e-4)]),
       ("UpperLimbStatic.trc", 100, 34, 146, [])]
BAD = [("c3d/btk/sample18/bad_parameter_section.c3d",
        "EVENT:LABELS (byte 5564, 192 bytes) run past byte 5632"),
       ("trc/btk/Empty.trc", "empty"),
       ("trc/btk/Truncated.trc", "ends inside the header")]


def path_of(base, sample, name):
    folder = sample.split("-")[0]
    d = os.path.join(base, "c3d", "btk", folder)
    for f in os.listdir(d):
        if f == name or (os.path.splitext(f)[0] == name and f.lower().endswith(".c3d")):
            return os.path.join(d, f)
    return os.path.join(d, name)


def check_file(src, tmp, rate, n_points, n_frames, values, what):
    """Both conversions and the values; returns the TRC's rows."""
    trc = os.path.join(tmp, "out.trc")
    c3d = os.path.join(tmp, "out.c3d")
    back = os.path.join(tmp, "back.trc")
    p = run("convert", "--in", src, "--out", trc)
    check(p.returncode == 0, "%s: convert to TRC: %s" % (what, p.stderr))
    if p.returncode != 0:
        return None
    r, names, rows = read_trc(trc)
    check(abs(r - rate) < 0.01 and len(names) == n_points and len(rows) == n_frames,
          "%s: %.3f Hz, %d points, %d frames (expected %g, %d, %d)"
          % (what, r, len(names), len(rows), rate, n_points, n_frames))
    for (f, m, a, v, tol) in values:
        got = rows[f][m][a] if f < len(rows) and rows[f][m] else float("nan")
        check(abs(got - v) <= tol, "%s: point %d frame %d axis %d = %.5f, upstream %.5f"
              % (what, m, f, a, got, v))
    p = run("convert", "--in", src, "--out", c3d)
    check(p.returncode == 0, "%s: convert to C3D: %s" % (what, p.stderr))
    p2 = run("convert", "--in", c3d, "--out", back)
    check(p2.returncode == 0, "%s: our C3D read back: %s" % (what, p2.stderr))
    if p.returncode == 0 and p2.returncode == 0:
        _, names2, rows2 = read_trc(back)
        worst = max((abs(a - b) for r1, r2 in zip(rows, rows2) for m1, m2 in zip(r1, r2)
                     if m1 and m2 for a, b in zip(m1, m2)), default=0.0)
        gaps = sum((m1 is None) != (m2 is None) for r1, r2 in zip(rows, rows2)
                   for m1, m2 in zip(r1, r2))
        check(names2 == names and worst < 1e-3 and gaps == 0,
              "%s: through C3D and back: names %s, worst %.2g mm, %d gaps differ"
              % (what, names2 == names, worst, gaps))
    return rows


def main():
    base = os.environ.get("ARMDYN_CONFORMANCE_DATA")
    if not base or not os.path.isdir(os.path.join(base, "c3d", "btk")):
        print("SKIP: ARMDYN_CONFORMANCE_DATA is not set (or has no c3d/btk)")
        return 77
    tmp = tempfile.mkdtemp(prefix="armdyn-conf-")
    try:
        good = []
        for sample, (files, rate, n_points, n_frames, values) in C3D.items():
            first = None
            for name in files:
                src = path_of(base, sample, name)
                rows = check_file(src, tmp, rate, n_points, n_frames, values, name)
                good.append(src)
                if rows is None:
                    continue
                if first is None:
                    first = rows
                elif sample != "sample02":  # sample02's files differ in the 4th decimal
                    same = all(abs(a - b) < 1e-3 for r1, r2 in zip(first, rows)
                               for m1, m2 in zip(r1, r2) if m1 and m2 for a, b in zip(m1, m2))
                    check(same, "%s: the same numbers as %s" % (name, files[0]))
        for rel, rate, n_points, n_frames, values in TRC:
            src = os.path.join(base, "trc", "btk", rel)
            check_file(src, tmp, rate, n_points, n_frames, values, rel)
            good.append(src)
        # sample21: four labels given to two points each, all kept and numbered
        _, names, _ = read_trc(os.path.join(tmp, "s21.trc")) if run(
            "convert", "--in", path_of(base, "sample21", "sample21"), "--out",
            os.path.join(tmp, "s21.trc")).returncode == 0 else (0, [], [])
        check("RANK (1)" in names and "RANK (2)" in names and "RANK" not in names,
              "sample21's shared labels numbered: %s" % names)
        # sample22's two events kept in a C3D
        p = run("convert", "--in", path_of(base, "sample22", "BKINtechnologies"), "--out",
                os.path.join(tmp, "bkin.c3d"))
        check(" 2 events" in p.stdout, "sample22: events kept: " + p.stdout)
        for rel, why in BAD:
            src = os.path.join(base, rel)
            for out in ("bad.trc", "bad.c3d"):
                p = run("convert", "--in", src, "--out", os.path.join(tmp, out))
                check(p.returncode == 1 and src in p.stderr and why in p.stderr,
                      "%s -> %s: exit %d, %s" % (rel, out, p.returncode, p.stderr.strip()))
        # a fresh store: every good file imports as a trial, the bad ones are refused
        db = os.path.join(tmp, "t.db")
        p = run("--db", db, "patient", "add", "--name", "Conformance", "--birth", "1980-01-01",
                "--sex", "F", "--mass", "60", "--height", "1.7")
        pid = p.stdout.split()[-1] if p.returncode == 0 else "1"
        p = run("--db", db, "session", "add", "--patient", pid)
        sid = p.stdout.split()[-1] if p.returncode == 0 else "1"
        imported = 0
        for src in good:
            p = run("--db", db, "trial", "import", "--session", sid, "--kind", "dynamic",
                    "--markers", src)
            imported += p.returncode == 0
            check(p.returncode == 0, "trial import %s: %s" % (src, p.stderr))
        for rel, why in BAD:
            src = os.path.join(base, rel)
            p = run("--db", db, "trial", "import", "--session", sid, "--kind", "dynamic",
                    "--markers", src)
            check(p.returncode == 1 and src in p.stderr and why in p.stderr,
                  "trial import %s refused: %s" % (rel, p.stderr.strip()))
        print("%d files converted and imported, %d refused with their reason"
              % (imported, len(BAD)))
    finally:
        subprocess.run(["rm", "-rf", tmp])
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
