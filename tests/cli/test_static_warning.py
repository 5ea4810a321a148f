#!/usr/bin/env python3
"""armdyn-cli analyse warns when the static trial is short (issue 9): under
2 s of frames averaged (AD_STATIC_MIN_S) its noise turns the arm's axes and
moves abduction moment into shoulder flexion. Checked on synth's trial
(exact markers, a static trial of 150 frames at 60 Hz = 2.5 s), with the
static file cut or with a marker left out of some of its frames; the
lengths are worked out here from the rows written:

- 150 rows (2.5 s) and 120 rows (2.0 s): no warning, S.json's "warnings"
  empty, lab_checks.static_s = rows / 60;
- 30 rows (0.5 s) and 119 rows (1.98 s): "warning: the static trial is
  0.50 s long (30 frames)" on stderr and stdout, "static_trial_short" in
  S.json's warnings, static_s = 0.5;
- 150 rows with ELL blank in the first 60: 90 frames averaged, 1.50 s,
  warned;
- the warning changes no number: the exact static trial's 30 rows give the
  same torques as its 150 (1e-6 N m: the default kinematics, rts, stops its
  likelihood search and per-frame fits at a tolerance, so the two averages,
  equal to about 1e-16 m, gave 2.6e-8 N m; the consistent path 1e-9).

usage: test_static_warning.py ARMDYN_CLI
"""
import json
import os
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv

CLI = sys.argv[1]
check = Checks()
run = cli_runner(CLI)


def cut_trc(src, dst, n, blank=None, n_blank=0):
    """The first n frame rows of src into dst (header's NumFrames set); with
    blank, that marker's three fields emptied in the first n_blank rows."""
    with open(src) as f:
        lines = f.read().splitlines()
    names = [x for x in lines[3].split("\t")[2:] if x]
    head = lines[2].split("\t")
    head[2] = str(n)
    body = [l for l in lines[5:] if l.strip()][:n]
    if blank:
        k = names.index(blank)
        out = []
        for i, l in enumerate(body):
            v = l.split("\t")
            if i < n_blank:
                v[2 + 3 * k:5 + 3 * k] = ["", "", ""]
            out.append("\t".join(v))
        body = out
    with open(dst, "w") as f:
        f.write("\n".join(lines[:2] + ["\t".join(head)] + lines[3:5] + body) + "\n")
    return len(body)


def main(tmp):
    lab = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "reach", "--noise", "0", "--duration", "2", "--out", lab)
    check(r.returncode == 0, "synth: " + r.stderr)
    stat, dyn = os.path.join(lab, "truth_static.trc"), os.path.join(lab, "truth_dyn.trc")
    rows_full = cut_trc(stat, os.path.join(tmp, "full.trc"), 10 ** 6)
    check(rows_full == 150, f"synth's static trial has 150 frames (2.5 s at 60 Hz): {rows_full}")
    torq = {}
    for name, n, blank, n_blank, frames in (("full", 150, None, 0, 150), ("s120", 120, None, 0, 120),
                                            ("s119", 119, None, 0, 119), ("s30", 30, None, 0, 30),
                                            ("gap", 150, "ELL", 60, 90)):
        st = os.path.join(tmp, name + ".trc")
        cut_trc(stat, st, n, blank, n_blank)
        sj, out = os.path.join(tmp, name + ".json"), os.path.join(tmp, name + ".csv")
        r = run("analyse", "--static", st, "--markers", dyn, "--mass", "65", "--height", "1.74",
                "--anthropometry", "paper", "--out", out, "--summary", sj)
        check(r.returncode == 0, f"{name}: analyse: {r.stderr}")
        if r.returncode != 0:
            continue
        with open(sj) as f:
            s = json.load(f)
        seconds = frames / 60.0
        short = seconds < 2.0
        check(abs(s["lab_checks"]["static_s"] - seconds) < 1e-12,
              f"{name}: static_s {s['lab_checks']['static_s']} (want {seconds})")
        check(s["warnings"] == (["static_trial_short"] if short else []),
              f"{name}: S.json warnings {s['warnings']}")
        said = f"warning: the static trial is {seconds:.2f} s long ({frames} frames)"
        for stream, text in (("stderr", r.stderr), ("stdout", r.stdout)):
            check((said in text) == short, f"{name}: {stream} {'has' if short else 'lacks'} "
                  f"{said!r}: {text[-400:]!r}")
        torq[name] = [[float(x[k]) for k in TORQUES] for x in read_csv(out) if x["valid"] == "1"]
        print(f"{name}: {frames} static frames, {seconds:.3f} s, warnings {s['warnings']}")
    if "full" in torq and "s30" in torq:
        d = max(abs(a - b) for ra, rb in zip(torq["full"], torq["s30"]) for a, b in zip(ra, rb))
        check(len(torq["full"]) == len(torq["s30"]) and d < 1e-6,
              f"the exact static's 30 rows give the 150 rows' torques ({d} N m)")
    return check.summary()


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        sys.exit(main(tmp))
