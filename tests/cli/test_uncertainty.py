#!/usr/bin/env python3
"""armdyn-cli analyse --uncertainty N (issue 16): a virtual-lab lift with
known 3D marker noise (2 mm per coordinate, added here to the synth truth
TRCs) → the contract's <name>_lo/<name>_hi columns for every torque,
clinical moment, angle and the hand speed, each band holding its value;
the marker noise estimated from the data and printed (within 15 % of the
noise added); the same seed gives the same file, another seed another;
a larger --marker-noise gives wider bands; --summary's "uncertainty"
member (peak bands holding the peaks of the written columns, sensitivity
shares summing to 1); the true torques inside the bands of a 2 mm trial in
most frames; `plot` shades the bands; --trial stores them and the report
shades and explains them; option errors.

usage: test_uncertainty.py ARMDYN_CLI
"""
import json
import os
import random
import sqlite3
import subprocess
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv

CLI = sys.argv[1]
CONTROLS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data",
                        "controls", "compact-car.csv")
check = Checks()
run = cli_runner(CLI)
MOMENTS = ["shoulder_flexion_Nm", "shoulder_abduction_Nm", "shoulder_int_rotation_Nm",
           "elbow_flexion_Nm", "elbow_pronation_Nm", "wrist_flexion_Nm", "wrist_radial_dev_Nm"]
ANGLES = ["shoulder_flexion_deg", "shoulder_abduction_deg", "shoulder_rotation_deg",
          "elbow_flexion_deg", "pronation_deg", "wrist_flexion_deg", "wrist_radial_deviation_deg"]
SERIES = TORQUES + MOMENTS + ANGLES + ["hand_speed_m_s"]


def add_noise(src, dst, sigma_mm, seed):
    """Copies a TRC adding N(0, sigma) to every coordinate (mm)."""
    rng = random.Random(seed)
    with open(src) as f:
        lines = f.read().splitlines()
    out = lines[:5]
    for l in lines[5:]:
        if not l.strip():
            out.append(l)
            continue
        c = l.split("\t")
        for i in range(2, len(c)):
            if c[i].strip():
                c[i] = "%.6f" % (float(c[i]) + rng.gauss(0.0, sigma_mm))
        out.append("\t".join(c))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


def analyse(d, out, *extra):
    return run("analyse", "--markers", os.path.join(d, "dyn.trc"),
               "--static", os.path.join(d, "static.trc"), "--mass", "65", "--height", "1.74",
               "--anthropometry", "paper", "--out", os.path.join(d, out), *extra)


def half_width(rows, name):
    """The median over the frames of the band's upper half (hi − value): the
    lower one of a magnitude such as the hand speed stops at 0."""
    w = sorted(float(r[name + "_hi"]) - float(r[name]) for r in rows if r["valid"] == "1")
    return w[len(w) // 2]


with tempfile.TemporaryDirectory() as d:
    p = run("synth", "--motion", "lift", "--noise", "0", "--out", os.path.join(d, "trial"))
    check(p.returncode == 0, "synth: " + p.stderr)
    add_noise(os.path.join(d, "trial", "truth_static.trc"), os.path.join(d, "static.trc"), 2.0, 1)
    add_noise(os.path.join(d, "trial", "truth_dyn.trc"), os.path.join(d, "dyn.trc"), 2.0, 2)

    p = analyse(d, "u.csv", "--uncertainty", "80", "--seed", "5", "--summary",
                os.path.join(d, "s.json"), "--controls", CONTROLS)
    check(p.returncode == 0, "analyse --uncertainty: " + p.stderr)
    out = p.stdout
    check("80 Monte Carlo samples" in out and "seed 5" in out, "summary line: " + out[:200])
    est = None
    for line in out.splitlines():
        if line.startswith("marker noise:"):
            est = float(line.split()[2])
    check(est is not None and abs(est - 2.0) <= 0.3, f"estimated marker noise {est} mm vs 2 mm")
    check("sensitivity" in out and "dominant" in out, "sensitivity table printed")
    # The same from C3D (the contract's TRC/C3D): the noise estimated and
    # printed from the converted files, as from the TRCs (C3D keeps its
    # coordinates in single precision: equal to 0.05 mm).
    for f in ("dyn", "static"):
        p = run("convert", "--in", os.path.join(d, f + ".trc"), "--out", os.path.join(d, f + ".c3d"))
        check(p.returncode == 0, "convert to C3D: " + p.stderr)
    p = run("analyse", "--markers", os.path.join(d, "dyn.c3d"), "--static",
            os.path.join(d, "static.c3d"), "--mass", "65", "--height", "1.74", "--anthropometry",
            "paper", "--out", os.path.join(d, "c3d.csv"), "--uncertainty", "8")
    est3 = None
    for line in p.stdout.splitlines():
        if line.startswith("marker noise:"):
            est3 = float(line.split()[2])
    check(p.returncode == 0 and est3 is not None and abs(est3 - est) <= 0.05,
          f"C3D: estimated marker noise {est3} mm vs {est} mm from the TRC ({p.stderr})")
    rows = read_csv(os.path.join(d, "u.csv"))
    cols = rows[0].keys()
    for s in SERIES:
        check(s in cols and s + "_lo" in cols and s + "_hi" in cols, "columns of " + s)
    bad = 0
    for r in rows:
        if r["valid"] != "1":
            check(r["T10y1_lo"] == "" and r["T10y1_hi"] == "", "empty band where invalid")
            continue
        for s in SERIES:
            v, lo, hi = float(r[s]), float(r[s + "_lo"]), float(r[s + "_hi"])
            bad += not (lo <= v + 1e-9 and v - 1e-9 <= hi)
    check(bad == 0, f"{bad} cells whose band does not hold the value")

    # The truth inside the band in most frames (one trial: the core test
    # checks the calibration over many; here only a gross failure).
    truth = read_csv(os.path.join(d, "trial", "truth_torques.csv"))
    for s in ["T10y1", "T12y1", "T21x2", "T32y2"]:
        n = inside = 0
        for r, t in zip(rows, truth):
            if r["valid"] == "1":
                n += 1
                inside += float(r[s + "_lo"]) <= float(t[s]) <= float(r[s + "_hi"])
        check(n > 0 and inside >= 0.7 * n, f"{s}: truth inside the band in {inside} of {n} frames")

    with open(os.path.join(d, "s.json")) as f:
        summary = json.load(f)
    u = summary.get("uncertainty")
    check(u is not None, "S.json has 'uncertainty'")
    if u:
        check(u["samples"] == 80 and u["seed"] == 5, "samples and seed in S.json")
        check(u["sources"] == ["markers", "static", "anthropometry"], f"sources {u['sources']}")
        check(abs(u["marker_noise_mm"] - est) < 0.01 and u["marker_noise_estimated"],
              "marker noise in S.json")
        for s in SERIES:
            pk = u["peaks"][s]
            top = max(float(r[s]) for r in rows if r["valid"] == "1")
            low = min(float(r[s]) for r in rows if r["valid"] == "1")
            check(abs(pk["max"] - top) <= 1e-6 * max(1.0, abs(top)), f"{s} peak {pk['max']} vs {top}")
            check(abs(pk["min"] - low) <= 1e-6 * max(1.0, abs(low)), f"{s} min {pk['min']} vs {low}")
            check(pk["max_lo"] <= pk["max"] <= pk["max_hi"], f"{s} peak band")
            sh = u["sensitivity"][s]
            total = sum(v for k, v in sh.items() if k != "dominant")
            check(abs(total - 1.0) < 1e-9, f"{s} shares sum to {total}")
            check(sh["dominant"] in ("markers", "static", "anthropometry"), f"{s} dominant")
        # The workspace volume's band, about the summary's own volume.
        wv = u["workspace_volume_cm3"]
        check(abs(wv["value"] - summary["workspace_volume_cm3"]) <= 1e-6 * summary["workspace_volume_cm3"],
              f"workspace volume {wv['value']} vs {summary['workspace_volume_cm3']}")
        check(wv["lo"] < wv["value"] < wv["hi"], f"workspace volume band {wv}")
        # Joint angles do not depend on segment masses.
        check(u["sensitivity"]["elbow_flexion_deg"]["anthropometry"] < 1e-9,
              "angles independent of anthropometry")
        # Each control's demand / capacity band beside the existing keys:
        # about the ratio, and at least as wide as the capacity's band
        # alone gives (the ratio over the peak's upper end in the demand's
        # direction).
        measured = [c for c in summary["controls"] if c["measured"]]
        check(len(measured) > 0, "measured controls")
        n_band = 0
        for c in measured:
            for key in ("capacity_ratio", "capacity_ratio_by_joint", "limiting_joint",
                        "capacity_ratio_lo", "capacity_ratio_hi", "capacity_ratio_hi_unbounded",
                        "capacity_ratio_by_joint_lo", "capacity_ratio_by_joint_hi"):
                check(key in c, f"{c['name']}: key {key}")
            for j, r in c["capacity_ratio_by_joint"].items():
                lo, hi = c["capacity_ratio_by_joint_lo"][j], c["capacity_ratio_by_joint_hi"][j]
                if r is None:
                    continue
                dem = c["demand_Nm"][j]
                pk = u["peaks"][j + "_Nm"]
                top = pk["max_hi"] if dem >= 0 else -pk["min_lo"]
                check(lo is not None and lo <= r * (1 + 1e-12), f"{c['name']} {j}: lo {lo} r {r}")
                check(hi is None or hi >= r * (1 - 1e-12), f"{c['name']} {j}: hi {hi} r {r}")
                if lo is not None and top > 0.05:
                    check(lo <= abs(dem) / top * (1 + 1e-9),
                          f"{c['name']} {j}: lo {lo} above |demand| / peak's upper end")
                n_band += hi is not None
            if c["capacity_ratio"] is not None:
                lj = c["limiting_joint"]
                check(c["capacity_ratio_lo"] == c["capacity_ratio_by_joint_lo"][lj],
                      f"{c['name']}: limiting band is its joint's")
        check(n_band > 0, f"{n_band} finite ratio bands")

    # Reproducible from the seed.
    p1 = analyse(d, "a.csv", "--uncertainty", "30", "--seed", "9")
    p2 = analyse(d, "b.csv", "--uncertainty", "30", "--seed", "9")
    p3 = analyse(d, "c.csv", "--uncertainty", "30", "--seed", "10")
    check(p1.returncode == p2.returncode == p3.returncode == 0, "seed runs")
    read = lambda n: open(os.path.join(d, n)).read()
    check(read("a.csv") == read("b.csv"), "same seed, same file")
    check(read("a.csv") != read("c.csv"), "another seed, another file")

    # A given marker noise: four times the data's own noise (2 mm) gives a
    # band of the marker-dominated hand speed 2-6 times as wide: less than 4
    # times, as each noisier sample is smoothed more, and under the rts
    # default the band's bias term (rts_bias.c, measured on the data) does
    # not grow with the noise given. (From an understated 1 mm it is the
    # bias term that keeps the rts band as wide as at 2 mm: 0.0060 against
    # 0.0061 m/s, where the consistent path's falls to 0.0061 from 0.0096.)
    p1 = analyse(d, "n1.csv", "--uncertainty", "40", "--sources", "markers", "--marker-noise", "2")
    p4 = analyse(d, "n4.csv", "--uncertainty", "40", "--sources", "markers", "--marker-noise", "8")
    check(p1.returncode == 0 and p4.returncode == 0, "--marker-noise runs: " + p1.stderr + p4.stderr)
    check("as given" in p1.stdout, "given noise printed")
    if p1.returncode == 0 and p4.returncode == 0:
        ratio = half_width(read_csv(os.path.join(d, "n4.csv")), "hand_speed_m_s") / \
            half_width(read_csv(os.path.join(d, "n1.csv")), "hand_speed_m_s")
        check(2.0 < ratio < 6.0, f"band ratio for 4x the noise: {ratio}")

    # --uncertainty-method: the first order against Monte Carlo on the same
    # trial (the markers and the static trial): the bands about as wide, the
    # truth inside most frames, the method named in the summary line and
    # S.json; Monte Carlo by default.
    # (The first order needs a marker-smoothing kinematics: consistent.)
    pm = analyse(d, "mc.csv", "--uncertainty", "100", "--sources", "markers,static",
                 "--uncertainty-method", "mc", "--kinematics", "consistent")
    pl = analyse(d, "lin.csv", "--uncertainty", "60", "--sources", "markers,static",
                 "--uncertainty-method", "linear", "--kinematics", "consistent",
                 "--summary", os.path.join(d, "lin.json"))
    check(pm.returncode == 0 and pl.returncode == 0, "method runs: " + pm.stderr + pl.stderr)
    check("100 Monte Carlo samples" in pm.stdout, "mc summary line: " + pm.stdout[:200])
    check("first order" in pl.stdout and "50 Monte Carlo samples" in pl.stdout,
          "linear summary line: " + pl.stdout[:200])
    if pm.returncode == 0 and pl.returncode == 0:
        rm, rl = read_csv(os.path.join(d, "mc.csv")), read_csv(os.path.join(d, "lin.csv"))
        for s in ["hand_speed_m_s", "T10y1", "T21x2", "elbow_flexion_deg", "pronation_deg"]:
            ratio = half_width(rl, s) / half_width(rm, s)
            check(0.8 < ratio < 1.25, f"{s}: linear / Monte Carlo band {ratio:.2f}")
        for s in ["T10y1", "T12y1", "T21x2", "T32y2"]:
            n = inside = 0
            for r, t in zip(rl, truth):
                if r["valid"] == "1":
                    n += 1
                    inside += float(r[s + "_lo"]) <= float(t[s]) <= float(r[s + "_hi"])
            check(n > 0 and inside >= 0.7 * n, f"linear {s}: truth inside in {inside} of {n}")
        with open(os.path.join(d, "lin.json")) as f:
            check(json.load(f)["uncertainty"]["method"] == "linear", "method in S.json")
    # Its frames are the trial's: a time window is refused with a reason.
    p = analyse(d, "w.csv", "--uncertainty", "20", "--uncertainty-method", "linear",
                "--kinematics", "consistent", "--from", "1")
    check(p.returncode == 1 and "time window" in p.stderr, f"linear with --from: {p.stderr!r}")
    # With the rts kinematics it is refused with a reason.
    p = analyse(d, "r.csv", "--uncertainty", "20", "--uncertainty-method", "linear",
                "--kinematics", "rts")
    check(p.returncode == 1 and "consistent or the raw" in p.stderr,
          f"linear with rts: {p.stderr!r}")

    # Without --uncertainty, no band columns.
    p = analyse(d, "plain.csv")
    check(p.returncode == 0 and "T10y1_lo" not in read("plain.csv"), "no bands by default")

    # `plot` shades the bands: the same plot with and without them differs.
    pa = run("plot", "--torques", os.path.join(d, "u.csv"), "--what", "moments", "--out",
             os.path.join(d, "band.png"))
    pb = run("plot", "--torques", os.path.join(d, "plain.csv"), "--what", "moments", "--out",
             os.path.join(d, "plain.png"))
    check(pa.returncode == 0 and pb.returncode == 0, "plot: " + pa.stderr + pb.stderr)
    if pa.returncode == 0 and pb.returncode == 0:
        check(open(os.path.join(d, "band.png"), "rb").read() !=
              open(os.path.join(d, "plain.png"), "rb").read(), "bands drawn in the plot")

    # --trial stores the bands as <series>_lo/_hi beside every series they
    # belong to; the report shades them and says so.
    env = dict(os.environ, ARMDYN_DB=os.path.join(d, "store.db"))
    runv = lambda *a: subprocess.run([CLI, *a], capture_output=True, text=True, env=env)
    pid = runv("patient", "add", "--name", "Band Subject", "--birth", "1970-01-01", "--sex",
               "F", "--mass", "65", "--height", "1.74").stdout.strip()
    sid = runv("session", "add", "--patient", pid, "--date", "2024-06-01").stdout.strip()
    tid = runv("trial", "add", "--session", sid, "--kind", "dynamic", "--rate", "60").stdout.strip()
    p = runv("analyse", "--markers", os.path.join(d, "dyn.trc"), "--static",
             os.path.join(d, "static.trc"), "--mass", "65", "--height", "1.74",
             "--anthropometry", "paper", "--out", os.path.join(d, "t.csv"),
             "--uncertainty", "30", "--trial", tid)
    check(p.returncode == 0, "analyse --trial --uncertainty: " + p.stderr)
    db = sqlite3.connect(env["ARMDYN_DB"])
    names = {n for (n,) in db.execute("SELECT name FROM analysis_series")}
    db.close()
    for base in TORQUES + [m.replace("_Nm", "_moment") for m in MOMENTS] + \
            ["shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion",
             "pronation", "wrist_flexion", "wrist_deviation", "hand_speed"]:
        check(base in names and base + "_lo" in names and base + "_hi" in names,
              "stored band of " + base)
    p = runv("report", "--session", sid, "--out", os.path.join(d, "r.pdf"))
    check(p.returncode == 0, "report with bands: " + p.stderr)
    if p.returncode == 0:
        txt = subprocess.run(["pdftotext", os.path.join(d, "r.pdf"), "-"], capture_output=True,
                             text=True).stdout.replace("\n", " ")
        check("uncertainty band" in txt, "the report explains its uncertainty bands")
        # Once for the trial (under the moments), not again under the hand speed.
        check(txt.count("its uncertainty band (95") == 1,
              "the bands' note printed %d times for one trial" % txt.count("its uncertainty band (95"))
        check("What the uncertainty comes from" in txt and "Anthropometry" in txt,
              "the report has the sensitivity table")
    # The sensitivity table is stored with the analysis: for every banded
    # series the shares of markers, calibration (not run: 3D input), static
    # trial and anthropometry, summing to 1.
    db = sqlite3.connect(env["ARMDYN_DB"])
    (params,) = db.execute("SELECT parameters FROM analyses ORDER BY id DESC LIMIT 1").fetchone()
    db.close()
    shares = {l.split("=")[0][len("uncertainty-share-"):]: l.split("=")[1].split()
              for l in params.splitlines() if l.startswith("uncertainty-share-")}
    check(len(shares) == 22, f"{len(shares)} sensitivity rows stored")
    for name, v in shares.items():
        x = [float(t) for t in v]
        check(len(x) == 4 and x[1] != x[1] and abs(x[0] + x[2] + x[3] - 1) < 0.01,
              f"shares of {name}: {v}")
    check("uncertainty-sources=markers,static,anthropometry" in params, "sources stored")

    for args, what in [(["--uncertainty", "20", "--sources", "calibration"], "calibration"),
                       (["--uncertainty", "20", "--sources", "wind"], "wind"),
                       (["--uncertainty", "1"], "--uncertainty"),
                       (["--marker-noise", "2"], "--uncertainty N"),
                       (["--uncertainty-method", "linear"], "--uncertainty N"),
                       (["--uncertainty", "20", "--uncertainty-method", "taylor"],
                        "--uncertainty-method"),
                       (["--uncertainty", "20", "--marker-noise", "-1"], "--marker-noise")]:
        p = analyse(d, "e.csv", *args)
        check(p.returncode == 2 and what in p.stderr, f"{args}: rc {p.returncode}, {p.stderr!r}")

check.finish()
