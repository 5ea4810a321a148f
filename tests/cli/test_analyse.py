#!/usr/bin/env python3
"""armdyn-cli synth → calibrate → reconstruct → analyse, end to end, against
the virtual lab's truth (noise-free: torques within 2 % of their range away
from the first and last half second); the arm-trial conformance data through
the CLI (skipped without ARMDYN_CONFORMANCE_DATA); bad input: exit 1 with
"armdyn-cli analyse: file…: reason", usage errors exit 2.

usage: test_analyse.py ARMDYN_CLI MODE   (MODE: chain | conformance | errors)
"""
import math
import os
import shutil
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv

CLI = sys.argv[1]
check = Checks()
run = cli_runner(CLI)
MODE = sys.argv[2]


def torque_errors(got_path, truth_path):
    """RMS error per component in % of the true range, 0.5 s from the ends."""
    got, truth = read_csv(got_path), read_csv(truth_path)
    check(len(got) == len(truth), f"{len(got)} frames vs {len(truth)} in the truth")
    t_end = float(truth[-1]["t"])
    out = {}
    for name in TORQUES:
        vals = [float(r[name]) for r in truth]
        span = max(vals) - min(vals)
        ss, k = 0.0, 0
        for g, r in zip(got, truth):
            t = float(r["t"])
            if t < 0.5 or t > t_end - 0.5:
                continue
            if g["valid"] != "1":
                ss = math.inf
                continue
            ss += (float(g[name]) - float(r[name])) ** 2
            k += 1
        out[name] = 100.0 * math.sqrt(ss / max(k, 1)) / span
    return out


def chain(tmp):
    d = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "reach", "--noise", "0", "--out", d)
    check(r.returncode == 0, "synth: " + r.stderr)
    for name in ["cube.csv", "cam1.csv", "cam2.csv", "static_cam1.csv", "dyn_cam2.csv",
                 "truth_torques.csv", "truth_angles.csv", "truth_dyn.trc", "README.txt"]:
        check(os.path.exists(os.path.join(d, name)), "synth did not write " + name)
    p = lambda n: os.path.join(d, n)
    r = run("calibrate", "--cube", p("cube.csv"), "--view", p("cam1.csv"), "--view",
            p("cam2.csv"), "--out", p("calib.ini"))
    check(r.returncode == 0, "calibrate: " + r.stderr)
    for trial in ["static", "dyn"]:
        r = run("reconstruct", "--calib", p("calib.ini"), "--track", p(trial + "_cam1.csv"),
                "--track", p(trial + "_cam2.csv"), "--out", p(trial + ".trc"))
        check(r.returncode == 0, "reconstruct " + trial + ": " + r.stderr)
    r = run("analyse", "--markers", p("dyn.trc"), "--static", p("static.trc"), "--mass", "65",
            "--height", "1.74", "--anthropometry", "paper", "--out", p("torques.csv"))
    check(r.returncode == 0, "analyse: " + r.stderr)
    check("valgus angle 95.0" in r.stdout, "analyse summary: " + r.stdout)
    if r.returncode != 0:
        return
    errs = torque_errors(p("torques.csv"), p("truth_torques.csv"))
    print("synth reach, noise-free, through calibrate/reconstruct/analyse: torque RMS error % "
          "of range", " ".join(f"{k} {v:.3f}" for k, v in errs.items()))
    check(max(errs.values()) < 2.0, f"noise-free chain: {errs}")
    # Joint angles against the truth.
    got, truth = read_csv(p("torques.csv")), read_csv(p("truth_angles.csv"))
    worst = max(abs(float(g[c]) - float(t[c])) for g, t in zip(got, truth)
                for c in truth[0] if c != "t")
    check(worst < 0.05, f"joint angles off by {worst} deg")
    # A left arm: the mirrored trial gives the same torques and angles.
    for trial in ["static", "dyn"]:
        mirror_trc(p(trial + ".trc"), p(trial + "_left.trc"))
    r = run("analyse", "--markers", p("dyn_left.trc"), "--static", p("static_left.trc"),
            "--mass", "65", "--height", "1.74", "--anthropometry", "paper", "--side", "left",
            "--out", p("left.csv"))
    check(r.returncode == 0, "analyse --side left: " + r.stderr)
    if r.returncode == 0:
        right, left = read_csv(p("torques.csv")), read_csv(p("left.csv"))
        worst = max(abs(float(a[c]) - float(b[c])) for a, b in zip(right, left)
                    for c in TORQUES + ["elbow_flexion_deg", "pronation_deg"])
        check(worst < 1e-4, f"left arm differs from the right by {worst}")
        dy = max(abs(float(a["hand_y_m"]) + float(b["hand_y_m"])) for a, b in zip(right, left))
        check(dy < 1e-6, f"left hand y is not mirrored back ({dy})")
    # The paper's fixed 15 Hz and the raw path run too.
    for extra in (["--cutoff", "15"], ["--kinematics", "raw"],
                  ["--smoother", "butterworth", "--cutoff", "10"], ["--spline", "cubic"],
                  ["--anthropometry", "clauser"], ["--anthropometry", "deleva", "--sex", "female"],
                  ["--max-gap", "3"]):
        anthro = [] if "--anthropometry" in extra else ["--anthropometry", "paper"]
        r = run("analyse", "--markers", p("dyn.trc"), "--static", p("static.trc"), "--mass",
                "65", "--height", "1.74", *anthro, *extra, "--out", p("t2.csv"))
        check(r.returncode == 0, f"analyse {extra}: {r.stderr}")
    # The joint-space Kalman / RTS path (issue 9): selected by name, as accurate noise-free.
    r = run("analyse", "--markers", p("dyn.trc"), "--static", p("static.trc"), "--mass", "65",
            "--height", "1.74", "--anthropometry", "paper", "--kinematics", "rts",
            "--out", p("rts.csv"))
    check(r.returncode == 0, "analyse --kinematics rts: " + r.stderr)
    if r.returncode == 0:
        errs = torque_errors(p("rts.csv"), p("truth_torques.csv"))
        print("--kinematics rts:", " ".join(f"{k} {v:.3f}" for k, v in errs.items()))
        check(max(errs.values()) < 2.0, f"noise-free chain, rts: {errs}")


def mirror_trc(src, dst):
    """Y → −Y for every marker of a TRC file (mm)."""
    with open(src) as f:
        lines = f.read().split("\n")
    out = lines[:6]
    for line in lines[6:]:
        if not line.strip():
            out.append(line)
            continue
        cells = line.split("\t")
        for i in range(2, len(cells)):
            if (i - 2) % 3 == 1 and cells[i].strip():
                cells[i] = repr(-float(cells[i]))
        out.append("\t".join(cells))
    with open(dst, "w") as f:
        f.write("\n".join(out))


def conformance(tmp):
    base = os.environ.get("ARMDYN_CONFORMANCE_DATA")
    if not base:
        print("SKIP: ARMDYN_CONFORMANCE_DATA is not set; vectors/arm-trial not checked")
        sys.exit(77)
    d = os.path.join(base, "vectors", "arm-trial")
    out = os.path.join(tmp, "arm.csv")
    r = run("analyse", "--markers", os.path.join(d, "dyn.trc"), "--static",
            os.path.join(d, "static.trc"), "--mass", "65", "--height", "1.74",
            "--anthropometry", "paper", "--out", out)
    check(r.returncode == 0, "analyse arm-trial: " + r.stderr)
    if r.returncode == 0:
        errs = torque_errors(out, os.path.join(d, "truth_torques.csv"))
        print("arm-trial through the CLI: torque RMS error % of range",
              " ".join(f"{k} {v:.4f}" for k, v in errs.items()))
        # Noise-free trial: the default quintic reproduces it to ~3e-4 % of range.
        check(max(errs.values()) < 0.01, f"arm-trial: {errs}")


def errors(tmp):
    d = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "lift", "--noise", "0", "--duration", "2", "--out", d)
    check(r.returncode == 0, "synth: " + r.stderr)
    st, dy = os.path.join(d, "truth_static.trc"), os.path.join(d, "truth_dyn.trc")
    base = ["--mass", "65", "--height", "1.74", "--out", os.path.join(tmp, "o.csv")]
    # Usage errors: exit 2.
    for args in ([], ["--markers", dy, "--static", st, "--mass", "65", "--out", "x.csv"],
                 ["--markers", dy, "--static", st, "--mass", "heavy", "--height", "1.7",
                  "--out", "x.csv"],
                 ["--markers", dy, "--static", st, *base, "--side", "middle"],
                 ["--markers", dy, "--static", st, *base, "--kinematics", "magic"],
                 ["--markers", dy, "--static", st, *base, "--bogus", "1"],
                 ["--markers", dy, "--static", st, *base, "--smoother", "butterworth"]):
        r = run("analyse", *args)
        check(r.returncode == 2, f"usage error {args}: exit {r.returncode} {r.stderr}")
        check(r.stderr.startswith("armdyn-cli analyse:"), f"usage message: {r.stderr}")
    # Bad option values the files are not to blame for: the message names
    # the option, not the dynamic trial.
    r = run("analyse", "--markers", dy, "--static", st, "--mass", "5000", "--height", "1.74",
            "--out", os.path.join(tmp, "o.csv"))
    check(r.returncode == 1 and "5000" in r.stderr and "truth_dyn.trc" not in r.stderr,
          "implausible mass: " + r.stderr)
    r = run("analyse", "--markers", dy, "--static", st, *base, "--cutoff", "100")
    check(r.returncode == 2 and "--cutoff" in r.stderr and "truth_dyn.trc: joint" not in r.stderr,
          "cut-off above 0.4 x the rate: " + r.stderr)
    # A file that does not exist.
    r = run("analyse", "--markers", os.path.join(tmp, "none.trc"), "--static", st, *base)
    check(r.returncode == 1 and "none.trc" in r.stderr, "missing file: " + r.stderr)
    def bad_file(what, markers, static, file_name, *needles, extra=()):
        """analyse fails with exit 1 naming file_name and every needle."""
        r = run("analyse", "--markers", markers, "--static", static, *base, *extra)
        check(r.returncode == 1 and file_name in r.stderr and all(n in r.stderr for n in needles),
              f"{what}: exit {r.returncode} {r.stderr}")

    # A static trial lacking a marker: rename WRU.
    bad_static = os.path.join(tmp, "static_nowru.trc")
    replace_in(st, bad_static, "WRU", "WRX")
    bad_file("static trial lacking a marker", dy, bad_static, "static_nowru.trc", "WRU")
    # A static trial whose marker column is there but empty in every frame.
    blank_static = os.path.join(tmp, "static_blank.trc")
    blank_marker(st, blank_static, marker_index=4, first=0, last=10**9)
    bad_file("static marker missing in every frame", dy, blank_static, "static_blank.trc", "WRU",
             "missing")
    # Mismatched names between the files: the dynamic file calls FA2 something else.
    bad_dyn = os.path.join(tmp, "dyn_renamed.trc")
    replace_in(dy, bad_dyn, "FA2", "F_A2")
    bad_file("mismatched marker names", bad_dyn, st, "dyn_renamed.trc", "FA2")
    # Another lab's marker names, given by a protocol file: the same result.
    proto = os.path.join(tmp, "protocol.csv")
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data",
                           "protocols", "default.csv")) as f:
        text = f.read()
    with open(proto, "w") as f:
        f.write(text.replace(",FA2", ",FOREARM2").replace(",SHO", ",ACROMION"))
    st2, dy2 = os.path.join(tmp, "st2.trc"), os.path.join(tmp, "dy2.trc")
    replace_in(st, st2, "FA2", "FOREARM2")
    replace_in(st2, st2, "SHO", "ACROMION")
    replace_in(dy, dy2, "FA2", "FOREARM2")
    o1, o2 = os.path.join(tmp, "p1.csv"), os.path.join(tmp, "p2.csv")
    r1 = run("analyse", "--markers", dy, "--static", st, "--mass", "65", "--height", "1.74",
             "--out", o1)
    r2 = run("analyse", "--markers", dy2, "--static", st2, "--mass", "65", "--height", "1.74",
             "--protocol", proto, "--out", o2)
    check(r1.returncode == 0 and r2.returncode == 0, "protocol file: " + r2.stderr)
    if r1.returncode == 0 and r2.returncode == 0:
        check(read_csv(o1)[50]["T12y1"] == read_csv(o2)[50]["T12y1"], "protocol changes torques")
    bad_proto = os.path.join(tmp, "bad_protocol.csv")
    with open(bad_proto, "w") as f:
        f.write(text.replace("hand_3,HA3", "hand_3,HA1"))
    r = run("analyse", "--markers", dy, "--static", st, "--mass", "65", "--height", "1.74",
            "--protocol", bad_proto, "--out", o2)
    check(r.returncode == 1 and "bad_protocol.csv:" in r.stderr and "HA1" in r.stderr,
          "protocol with a marker used twice: " + r.stderr)
    # Collinear dynamic markers in the static trial.
    bad = os.path.join(tmp, "static_flat_hand.trc")  # no "collinear" in the name
    collinear_hand(st, bad)
    bad_file("collinear markers in the static trial", dy, bad, "static_flat_hand.trc", "collinear")
    # A dynamic trial whose hand marker disappears for 1 s: with the
    # consistent path those frames are excluded (valid 0, empty cells), the
    # others analysed; the default (rts) fits them to the 2 hand markers left.
    gappy = os.path.join(tmp, "dyn_gap.trc")
    blank_marker(dy, gappy, marker_index=7, first=30, last=90)
    out = os.path.join(tmp, "gap_rts.csv")
    r = run("analyse", "--markers", gappy, "--static", st, "--mass", "65", "--height", "1.74",
            "--out", out)
    check(r.returncode == 0 and all(row["valid"] == "1" and row["T10y1"] not in ("", "nan")
                                    for row in read_csv(out)),
          "gap trial, rts: every frame analysed " + r.stderr)
    out = os.path.join(tmp, "gap.csv")
    r = run("analyse", "--markers", gappy, "--static", st, "--mass", "65", "--height", "1.74",
            "--kinematics", "consistent", "--out", out)
    check(r.returncode == 0, "gap trial: " + r.stderr)
    if r.returncode == 0:
        rows = read_csv(out)
        flags = [row["valid"] for row in rows]
        check(all(flags[i] == "0" for i in range(30, 90)), "long gap frames not excluded")
        check(all(rows[i]["T10y1"] == "" for i in range(30, 90)), "excluded frames hold numbers")
        check(flags[10] == "1" and flags[110] == "1", "frames around the gap not analysed")
        check(all(r_["T10y1"] != "nan" for r_ in rows), "a NaN reached the file")
        with open(out) as f:
            widths = {len(line.rstrip("\n").split(",")) for line in f}
        check(len(widths) == 1, f"rows of different widths: {widths}")
    # Collinear hand markers in every frame: an error that says why.
    coll_all = os.path.join(tmp, "dyn_flat_hand.trc")  # no "collinear" in the name
    collinear_hand(dy, coll_all)
    for kin in ("consistent", "raw"):
        bad_file(f"{kin}: hand markers collinear in every frame", coll_all, st,
                 "dyn_flat_hand.trc", "collinear", extra=("--kinematics", kin))
    # Collinear hand markers in frames 40-69 (impossible on a rigid hand):
    # rejected as missing, so those frames are excluded, the rest analysed.
    coll = os.path.join(tmp, "dyn_collinear.trc")
    collinear_hand(dy, coll, frames=range(40, 70))
    out = os.path.join(tmp, "coll.csv")
    r = run("analyse", "--markers", coll, "--static", st, "--mass", "65", "--height", "1.74",
            "--out", out)
    check(r.returncode == 0, "collinear frames: " + r.stderr)
    check("30 segment-frames with collinear markers" in r.stdout, "summary: " + r.stdout)
    if r.returncode == 0:
        rows = read_csv(out)
        check(all(rows[i]["valid"] == "0" for i in range(40, 70)), "collinear frames analysed")
        check(rows[20]["valid"] == "1" and rows[100]["valid"] == "1", "other frames lost")


def replace_in(src, dst, old, new):
    with open(src) as f:
        text = f.read()
    with open(dst, "w") as f:
        f.write(text.replace(old, new))


def collinear_hand(src, dst, frames=None):
    """Moves HA3 onto the line through HA1 and HA2 in every frame (or those given)."""
    with open(src) as f:
        lines = f.read().split("\n")
    names = [c for c in lines[3].split("\t")[2:] if c]
    i1, i2, i3 = (names.index(n) for n in ("HA1", "HA2", "HA3"))
    out = lines[:6]
    for k, line in enumerate(lines[6:]):
        cells = line.split("\t")
        if len(cells) < 5 or (frames is not None and k not in frames):
            out.append(line)
            continue
        for c in range(3):
            a = float(cells[2 + 3 * i1 + c])
            b = float(cells[2 + 3 * i2 + c])
            cells[2 + 3 * i3 + c] = repr(2 * b - a)
        out.append("\t".join(cells))
    with open(dst, "w") as f:
        f.write("\n".join(out))


def blank_marker(src, dst, marker_index, first, last):
    with open(src) as f:
        lines = f.read().split("\n")
    out = lines[:6]
    for k, line in enumerate(lines[6:]):
        cells = line.split("\t")
        if len(cells) > 2 and first <= k < last:
            for c in range(3):
                cells[2 + 3 * marker_index + c] = ""
        out.append("\t".join(cells))
    with open(dst, "w") as f:
        f.write("\n".join(out))


tmp = tempfile.mkdtemp(prefix="armdyn-analyse-")
try:
    {"chain": chain, "conformance": conformance, "errors": errors}[MODE](tmp)
finally:
    shutil.rmtree(tmp, ignore_errors=True)
check.finish()
