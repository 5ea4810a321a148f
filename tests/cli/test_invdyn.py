#!/usr/bin/env python3
"""armdyn-cli invdyn end to end.

usage: test_invdyn.py CLI golden|errors

golden: runs invdyn (both solvers) on the public golden vectors
(ARMDYN_CONFORMANCE_DATA/vectors) and compares every torque with
invdyn-torques.csv to 1e-9 relative (skips with 77 when the variable is unset).
errors: bad K.csv files (missing column, non-number, NaN, non-unit Euler
parameters) and usage errors give the documented exit status and a message
naming file:line (column).
"""
import csv
import os
import subprocess
import sys
import tempfile

from cli_util import TORQUES, Checks

NAMES = ["x", "y", "z", "e0", "e1", "e2", "e3"]
check = Checks()


def run(cli, *args):
    p = subprocess.run([cli, "invdyn", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def header():
    cols = ["t"]
    for suffix in ["", "d", "dd"]:
        for b in (1, 2, 3):
            cols += [f"{n}{suffix}_{b}" for n in NAMES]
    return cols


def good_row(t):
    row = {"t": t}
    for c in header()[1:]:
        row[c] = 1.0 if c.startswith("e0_") else 0.0
    return row


def write(path, cols, rows):
    with open(path, "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(str(r.get(c, 0.0)) for c in cols) + "\n")


def golden(cli):
    data = os.environ.get("ARMDYN_CONFORMANCE_DATA")
    if not data:
        print("SKIP: ARMDYN_CONFORMANCE_DATA is not set; golden vectors not checked")
        sys.exit(77)
    kin = os.path.join(data, "vectors", "invdyn-kinematics.csv")
    with open(os.path.join(data, "vectors", "invdyn-torques.csv")) as f:
        ref = list(csv.DictReader(f))
    with tempfile.TemporaryDirectory() as d:
        for solver in ("dense", "fast"):
            out = os.path.join(d, f"T-{solver}.csv")
            rc, so, se = run(cli, "--kinematics", kin, "--solver", solver, "--out", out)
            check(rc == 0, f"{solver}: exit {rc}: {se}")
            if rc != 0:
                continue
            with open(out) as f:
                reader = csv.DictReader(f)
                hdr = reader.fieldnames
                got = list(reader)
            expect = ["t"] + TORQUES + ["rcond"] + [f"lambda{i}" for i in range(1, 15)]
            check(hdr == expect, f"{solver}: header {hdr}")
            check(len(got) == len(ref) == 20, f"{solver}: {len(got)} rows")
            worst = 0.0
            for g, r in zip(got, ref):
                check(abs(float(g["t"]) - float(r["t"])) <= 1e-15, "time column")
                for n in TORQUES:
                    # each component against its own size (1e-12 N·m floor)
                    a, b = float(g[n]), float(r[n])
                    rel = abs(a - b) / max(abs(b), 1e-12)
                    worst = max(worst, rel)
                    check(rel <= 1e-9, f"{solver} t={r['t']} {n}: {a} vs {b}")
                check(0 < float(g["rcond"]) <= 1, "rcond in (0, 1]")
            print(f"{solver}: worst relative torque difference {worst:.3g}")


def errors(cli):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "T.csv")
        cols = header()
        ok = os.path.join(d, "ok.csv")
        write(ok, cols, [good_row(0.0), good_row(0.1)])
        rc, so, se = run(cli, "--kinematics", ok, "--out", out)
        check(rc == 0, f"good file: exit {rc} {se}")
        if rc == 0:
            with open(out) as f:
                rows = list(csv.DictReader(f))
            # at rest, each body hanging from nothing in particular: the
            # shoulder force carries the whole weight, 3.29 kg x 9.81
            check(abs(float(rows[0]["lambda3"]) - 3.29 * 9.81) < 1e-9, "shoulder force at rest")

        # wrist flexion 89.9 deg (hand turned about the forearm's y axis):
        # near the one singular pose, flagged on stderr, still written
        import math
        r = good_row(0.0)
        h = math.radians(89.9) / 2
        r["e0_3"], r["e2_3"] = math.cos(h), math.sin(h)
        sing = os.path.join(d, "singular.csv")
        write(sing, cols, [good_row(0.0), r])
        for solver in ("dense", "fast"):
            rc, so, se = run(cli, "--kinematics", sing, "--solver", solver, "--out", out)
            check(rc == 0, f"near-singular {solver}: exit {rc} {se}")
            check(f"{sing}:3: warning: frame 1 is near-singular" in se, f"{solver}: {se!r}")
            check(f"{sing}:2:" not in se, f"{solver}: frame 0 flagged: {se!r}")
            check("1 near-singular" in so, f"{solver}: summary {so!r}")

        def bad(name, cols_, rows, expect_in, status=1):
            path = os.path.join(d, name)
            write(path, cols_, rows)
            rc, so, se = run(cli, "--kinematics", path, "--out", out)
            check(rc == status, f"{name}: exit {rc}, expected {status}")
            check(se.startswith("armdyn-cli invdyn: "), f"{name}: message prefix: {se!r}")
            check(expect_in.replace("FILE", path) in se, f"{name}: {se!r} lacks {expect_in!r}")

        bad("missing.csv", [c for c in cols if c != "zdd_2"], [good_row(0.0)],
            "FILE:1: missing column 'zdd_2'")
        r = good_row(0.1)
        r["y_3"] = "abc"
        bad("nonnumber.csv", cols, [good_row(0.0), r], f"FILE:3: column {cols.index('y_3') + 1} (y_3)")
        r = good_row(0.1)
        r["e1d_1"] = "nan"
        bad("nan.csv", cols, [good_row(0.0), good_row(0.05), r],
            f"FILE:4: column {cols.index('e1d_1') + 1} (e1d_1)")
        r = good_row(0.1)
        r["e0_2"] = 1.01
        bad("norm.csv", cols, [r], f"FILE:2: column {cols.index('e0_2') + 1} (e0_2)")
        rc, so, se = run(cli, "--kinematics", os.path.join(d, "absent.csv"), "--out", out)
        check(rc == 1 and "absent.csv" in se, f"absent file: {rc} {se!r}")
        # usage errors
        rc, so, se = run(cli, "--kinematics", ok)
        check(rc == 2, f"missing --out: exit {rc}")
        rc, so, se = run(cli, "--kinematics", ok, "--out", out, "--solver", "lu")
        check(rc == 2 and "lu" in se, f"bad solver: exit {rc} {se!r}")
        rc, so, se = run(cli, "--kinematics", ok, "--out", out, "--model", "other")
        check(rc == 2, f"bad model: exit {rc}")
        rc, so, se = run(cli, "--bogus")
        check(rc == 2, f"unknown option: exit {rc}")
        rc, so, se = run(cli, "--help")
        check(rc == 0 and "--kinematics" in so, "help")


def main():
    cli, mode = sys.argv[1], sys.argv[2]
    golden(cli) if mode == "golden" else errors(cli)
    check.finish()


main()
