#!/usr/bin/env python3
"""Issue 10 through the CLI: a 4th hand marker (placed rigidly on the hand
by this script, from the frame of the three others) bridges a 30-frame gap
of HA2 that excludes those frames with the 3-marker protocol; the excluded
frames are explained in stdout, in --summary JSON ("exclusions") and in the
torque CSV's excluded_reason column; a protocol with a hole is refused
naming the file and line; --neutral static reads 0 at the static posture and
the valgus convention is printed; shoulder_method,score finds synth's true
shoulder centre with the acromion marker moved 40 mm (torques at the truth,
the acromion's not) and refuses a motion in one plane.

usage: test_markers.py ARMDYN_CLI DEFAULT_PROTOCOL.csv
"""
import csv
import json
import os
import sys
import tempfile

from cli_util import Checks, cli_runner, read_trc, rigid_point, write_trc

CLI, PROTOCOL = sys.argv[1], sys.argv[2]
check = Checks()
run = cli_runner(CLI)
GAP = range(100, 130)  # 0-based frames where HA2 is blanked


def add_ha4(path_in, path_out, blank_ha2):
    """HA4 = HA1 + 20 mm e1 + 30 mm e2 + 25 mm n in the frame of HA1..HA3."""
    lines, names, rows = read_trc(path_in)
    col = {n: 2 + 3 * k for k, n in enumerate(names)}
    for f, r in enumerate(rows):
        at = lambda n: [float(x) for x in r[col[n]:col[n] + 3]]
        q = rigid_point(at, ("HA1", "HA2", "HA3"), (20, 30, 25))
        r += [f"{x:.6f}" for x in q]
        if blank_ha2 and f in GAP:
            r[col["HA2"]:col["HA2"] + 3] = ["", "", ""]
    write_trc(path_out, lines, names + ["HA4"], rows)


def shift_marker(path_in, path_out, name, dz_mm):
    lines, names, rows = read_trc(path_in)
    c = 2 + 3 * names.index(name) + 2
    for r in rows:
        r[c] = f"{float(r[c]) + dz_mm:.6f}"
    write_trc(path_out, lines, names, rows)


def score(tmp, p, proto):
    """shoulder_method,score: the acromion marker 40 mm above the true centre."""
    r = run("synth", "--motion", "random", "--noise", "0", "--out", p("labr"))
    check(r.returncode == 0, "synth random: " + r.stderr)
    shift_marker(p("labr/truth_static.trc"), p("static_acro.trc"), "SHO", 40.0)
    with open(p("ps.csv"), "w") as f:
        f.write(proto + "shoulder_method,score\n")
    out = {}
    for method in ("acromion", "score"):
        args = ["analyse", "--static", p("static_acro.trc"), "--markers", p("labr/truth_dyn.trc"),
                "--mass", "65", "--height", "1.74", "--anthropometry", "paper",
                "--out", p(method + ".csv"), "--summary", p(method + ".json")]
        if method == "score":
            args += ["--protocol", p("ps.csv")]
        r = run(*args)
        check(r.returncode == 0, method + ": " + r.stderr)
        out[method] = r.stdout
        with open(p(method + ".json")) as f:
            out[method + "_json"] = json.load(f)["static_trial"]
    st = out["score_json"]
    true_centre = [0.3, 0.5, 0.9]  # synth's shoulder (lab frame, m)
    off = max(abs(a - b) for a, b in zip(st["shoulder_centre_lab_m"], true_centre))
    check(st["shoulder_method"] == "score" and st["score_parent"] == "lab" and off < 1e-6,
          f"SCoRE centre {st}")
    check("SCoRE (Ehrig et al. 2006) relative to the lab" in out["score"] and
          "40.0 mm from the acromion marker SHO" in out["score"], "SCoRE line: " + out["score"])
    check(out["acromion_json"]["shoulder_method"] == "acromion" and
          abs(out["acromion_json"]["shoulder_centre_lab_m"][2] - 0.94) < 1e-9,
          f"acromion centre {out['acromion_json']}")
    # Torques against the truth: SCoRE right, the acromion 40 mm off wrong.
    with open(p("labr/truth_torques.csv"), newline="") as f:
        truth = list(csv.DictReader(f))
    err = {}
    for method in ("acromion", "score"):
        with open(p(method + ".csv"), newline="") as f:
            got = list(csv.DictReader(f))
        worst = 0.0
        for name in ("T10x1", "T10y1", "T12y1", "T32y2"):
            span = max(float(r[name]) for r in truth) - min(float(r[name]) for r in truth)
            for g, t in zip(got[30:-30], truth[30:-30]):
                e = abs(float(g[name]) - float(t[name])) if g["valid"] == "1" else float("inf")
                worst = max(worst, e / span)
        err[method] = worst
    check(err["score"] < 0.01 and err["acromion"] > 0.05,
          f"worst torque error / range: score {err['score']}, acromion {err['acromion']}")
    # A motion in one plane cannot locate the centre: refused, naming the file.
    r = run("analyse", "--static", p("lab/truth_static.trc"), "--markers", p("lab/truth_dyn.trc"),
            "--mass", "65", "--height", "1.74", "--protocol", p("ps.csv"), "--out", p("x.csv"))
    check(r.returncode == 1 and "truth_dyn.trc: SCoRE: the arm does not turn enough" in r.stderr,
          "one-plane motion: " + r.stderr)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        p = lambda n: os.path.join(tmp, n)
        r = run("synth", "--motion", "reach", "--noise", "0", "--out", p("lab"))
        check(r.returncode == 0, "synth: " + r.stderr)
        add_ha4(p("lab/truth_static.trc"), p("static4.trc"), False)
        add_ha4(p("lab/truth_dyn.trc"), p("dyn4.trc"), True)
        with open(PROTOCOL) as f:
            proto = f.read()
        with open(p("p4.csv"), "w") as f:
            f.write(proto + "hand_4,HA4\n")
        base = ["analyse", "--static", p("static4.trc"), "--markers", p("dyn4.trc"),
                "--mass", "65", "--height", "1.74"]
        # 3 markers, the default kinematics (rts): each frame is fitted to the
        # markers present while every segment keeps 2 of its 3: no exclusion.
        r = run(*base, "--out", p("t3r.csv"))
        check(r.returncode == 0, "analyse, 3 markers, rts: " + r.stderr)
        with open(p("t3r.csv"), newline="") as f:
            check(all(row["valid"] == "1" for row in csv.DictReader(f)),
                  "3 markers, rts: every frame analysed")
        # 3 markers, the consistent path: the gap excludes frames and says why.
        r = run(*base, "--kinematics", "consistent", "--out", p("t3.csv"), "--summary",
                p("s3.json"))
        check(r.returncode == 0, "analyse, 3 markers: " + r.stderr)
        with open(p("t3.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        check("excluded_reason" in rows[0], "the excluded_reason column")
        bad = [i for i, row in enumerate(rows) if row["valid"] == "0"]
        check(bad == list(GAP), f"3 markers excluded frames {bad[:3]}…{bad[-3:]}")
        check(all(rows[i]["excluded_reason"] == "gap hand: HA2 missing (2 of 3 seen)"
                  for i in GAP), "reason in the CSV: " + rows[GAP[0]]["excluded_reason"])
        check(all(rows[i]["excluded_reason"] == "" for i in range(len(rows)) if i not in GAP),
              "no reason on analysed frames")
        check("excluded frames 101–130" in r.stdout and "HA2" in r.stdout,
              "stdout names the stretch: " + r.stdout)
        with open(p("s3.json")) as f:
            ex = json.load(f)["exclusions"]
        check(len(ex) == 1 and ex[0]["reason"] == "gap" and ex[0]["segment"] == "hand" and
              ex[0]["markers_missing"] == ["HA2"] and ex[0]["first_frame"] == 101 and
              ex[0]["last_frame"] == 130 and ex[0]["n_frames"] == 30 and ex[0]["min_seen"] == 2,
              f"JSON exclusions {ex}")
        # 4 markers: HA4 bridges the gap.
        r = run(*base, "--protocol", p("p4.csv"), "--out", p("t4.csv"), "--summary", p("s4.json"))
        check(r.returncode == 0, "analyse, 4 markers: " + r.stderr)
        with open(p("t4.csv"), newline="") as f:
            rows4 = list(csv.DictReader(f))
        check(all(row["valid"] == "1" for row in rows4), "4 markers: every frame analysed")
        with open(p("s4.json")) as f:
            check(json.load(f)["exclusions"] == [], "4 markers: no exclusions")
        # HA4 60 mm off in frames 200-209: left out, said so, frames analysed.
        lines, names, trows = read_trc(p("dyn4.trc"))
        c = 2 + 3 * names.index("HA4")
        for f in range(200, 210):
            trows[f][c] = f"{float(trows[f][c]) + 60.0:.6f}"
        write_trc(p("dyn4o.trc"), lines, names, trows)
        r = run("analyse", "--static", p("static4.trc"), "--markers", p("dyn4o.trc"), "--mass",
                "65", "--height", "1.74", "--protocol", p("p4.csv"), "--out", p("t4o.csv"),
                "--summary", p("s4o.json"))
        check(r.returncode == 0 and "marker HA4 (hand) left out as an outlier in 10 frames" in
              r.stdout, "outlier line: " + r.stdout + r.stderr)
        with open(p("s4o.json")) as f:
            js = json.load(f)
        check(js["outliers"] == [{"marker": "HA4", "segment": "hand", "n_frames": 10}] and
              js["exclusions"] == [], f"outliers in JSON: {js.get('outliers')}")
        # Away from the gap the two protocols agree (noise-free, rigid HA4).
        worst = max(abs(float(a["T32y2"]) - float(b["T32y2"]))
                    for i, (a, b) in enumerate(zip(rows, rows4)) if 30 < i < 90)
        check(worst < 1e-3, f"3 and 4 markers differ by {worst} N m before the gap")
        # --neutral static: the static trial analysed as a dynamic one reads 0.
        r = run("analyse", "--static", p("static4.trc"), "--markers", p("static4.trc"),
                "--mass", "65", "--height", "1.74", "--neutral", "static", "--out", p("t0.csv"))
        check(r.returncode == 0, "neutral static: " + r.stderr)
        with open(p("t0.csv"), newline="") as f:
            rows0 = list(csv.DictReader(f))
        angles = [k for k in rows0[0] if k.endswith("_deg")]
        worst = max(abs(float(row[k])) for row in rows0 for k in angles)
        check(len(angles) == 7 and all(row["valid"] == "1" for row in rows0) and worst < 0.01,
              f"neutral static at the static posture: {worst} deg")
        check("relative to the static posture" in r.stdout and "elbow flexion 10.0°" in r.stdout,
              "neutral static says so: " + r.stdout)
        # The valgus angle's convention in words: the virtual subject's α = 95°.
        check("valgus angle 95.0°: between the elbow's flexion axis" in r.stdout and
              "carrying angle of 5.0° varus" in r.stdout, "valgus convention: " + r.stdout)
        r = run(*base, "--neutral", "upright", "--out", p("t6.csv"))
        check(r.returncode == 2 and "--neutral" in r.stderr, "bad --neutral: " + r.stderr)
        # A protocol with a hole is refused naming the file and line.
        with open(p("hole.csv"), "w") as f:
            f.write(proto + "hand_5,HA4\n")
        r = run(*base, "--protocol", p("hole.csv"), "--out", p("t5.csv"))
        check(r.returncode == 1 and "hole.csv:" in r.stderr and "'hand_5' given without 'hand_4'"
              in r.stderr, "hole: " + r.stderr)
        score(tmp, p, proto)
    return check.summary()


sys.exit(main())
