#!/usr/bin/env python3
"""Issue 10 through the CLI: `trial add|import --protocol FILE` with a
12-marker upper-arm cluster (more than the old limit of 8).

- Markers UA4 … UA12 are placed rigidly on the upper arm by this script (in
  the frame of synth's UA1..UA3), and in the dynamic trial half of the 12
  are blanked at any time (each for 60 frames, UA1..UA3 included).
  `analyse --protocol p12.csv` analyses every frame, with torques at
  synth's truth; the default protocol on the same files loses frames.
  With only UA2 and UA4 seen for 12 frames, those frames are one gap
  stretch naming the 10 missing markers (CSV, --summary JSON, stdout).
- `trial import --protocol p12.csv` (static and dynamic) and `trial add
  --protocol p12.csv` store the file once as protocol "p12"; its
  protocol_markers rows (label, analysis_role, read with sqlite3) hold
  exactly the file's (role, marker) pairs.
- Bad files (arm_40 beyond the limit of 32, a hole arm_6 without arm_5, an
  unknown role) are refused by both commands with status 1, naming the file
  and the line; no trial and no protocol is stored.

usage: test_trial_protocol.py ARMDYN_CLI DEFAULT_PROTOCOL.csv
"""
import json
import os
import sqlite3
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv, read_trc, rigid_point, write_trc

CLI, PROTOCOL = sys.argv[1], sys.argv[2]
check = Checks()
run = cli_runner(CLI)
N = 12
FEW = range(300, 312)  # 0-based frames with only 2 of the 12 seen (add_cluster's few)


def offset(k):
    """UA(k+1) in the frame of UA1..UA3 (mm): no three of the 12 on a line."""
    return [-40.0 + 13.0 * k, 25.0 * ((k * 7) % 5) - 50.0, 10.0 + 6.0 * ((k * 3) % 4)]


def missing(f, k):
    """Marker k (0-based) blanked in frame f: half of them, 60 frames each."""
    return (f // 10 + k) % N < 6


def add_cluster(path_in, path_out, blank, few=False):
    """UA4 … UA12 added; blank: the pattern of missing(); few: also only
    UA2 and UA4 seen in frames FEW (both seen there by the pattern)."""
    lines, names, rows = read_trc(path_in)
    col = {n: 2 + 3 * k for k, n in enumerate(names)}
    for f, r in enumerate(rows):
        at = lambda n: [float(x) for x in r[col[n]:col[n] + 3]]
        for k in range(3, N):
            r += [f"{x:.6f}" for x in rigid_point(at, ("UA1", "UA2", "UA3"), offset(k))]
        if blank:
            for k in range(N):
                if missing(f, k) or (few and f in FEW and k not in (1, 3)):
                    c = col["UA%d" % (k + 1)] if k < 3 else len(r) - 3 * (N - k)
                    r[c:c + 3] = ["", "", ""]
    write_trc(path_out, lines, names + ["UA%d" % (k + 1) for k in range(3, N)], rows)


def file_pairs(path):
    """The (role, marker) rows of a protocol file, as a sorted list."""
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    return sorted(tuple(l.split(",")) for l in lines[1:])


def stored_pairs(db, trial_id):
    """The stored protocol of a trial: its name and the (role, label) pairs
    of its markers' analysis_role (two roles separated by a space)."""
    con = sqlite3.connect(db)
    try:
        name, pid = con.execute("SELECT p.name, p.id FROM trials t JOIN marker_protocols p"
                                " ON p.id = t.protocol_id WHERE t.id = ?", (trial_id,)).fetchone()
        pairs = []
        for label, role in con.execute("SELECT label, analysis_role FROM protocol_markers"
                                       " WHERE protocol_id = ?", (pid,)):
            pairs += [(r, label) for r in (role or "").split(" ") if r]
        return name, pid, sorted(pairs)
    finally:
        con.close()


def count(db, sql):
    con = sqlite3.connect(db)
    try:
        return con.execute(sql).fetchone()[0]
    finally:
        con.close()


def analyse_files(p):
    base = ["analyse", "--static", p("static12.trc"), "--markers", p("dyn12.trc"),
            "--mass", "65", "--height", "1.74", "--anthropometry", "paper"]
    r = run(*base, "--protocol", p("p12.csv"), "--out", p("t12.csv"))
    check(r.returncode == 0, "analyse, 12 markers: " + r.stderr)
    r3 = run(*base, "--out", p("t3.csv"))
    check(r3.returncode == 0, "analyse, 3 markers: " + r3.stderr)
    if r.returncode or r3.returncode:
        return
    got, got3 = read_csv(p("t12.csv")), read_csv(p("t3.csv"))
    truth = read_csv(p("lab/truth_torques.csv"))
    n_valid = sum(row["valid"] == "1" for row in got)
    n_valid3 = sum(row["valid"] == "1" for row in got3)
    worst = 0.0
    for name in TORQUES:
        span = max(float(t[name]) for t in truth) - min(float(t[name]) for t in truth)
        for g, t in zip(got[30:-30], truth[30:-30]):
            e = abs(float(g[name]) - float(t[name])) if g["valid"] == "1" else float("inf")
            worst = max(worst, e / span)
    print(f"12 markers, 6 seen per frame: {n_valid} of {len(got)} frames analysed "
          f"(3 markers: {n_valid3}), worst torque error {100 * worst:.4f} % of range")
    check(n_valid == len(got), f"12 markers: {n_valid} of {len(got)} frames analysed")
    check(worst < 0.005, f"12 markers: worst torque error {100 * worst:.4f} % of range")
    check(n_valid3 < len(got) // 2, f"3 markers: {n_valid3} frames analysed")
    # 2 of 12 seen: one stretch, the 10 missing markers named (CSV, JSON, stdout).
    r = run("analyse", "--static", p("static12.trc"), "--markers", p("dyn12few.trc"),
            "--mass", "65", "--height", "1.74", "--protocol", p("p12.csv"),
            "--out", p("t12few.csv"), "--summary", p("s12few.json"))
    check(r.returncode == 0, "analyse, 2 of 12 seen: " + r.stderr)
    if r.returncode:
        return
    gone = [f"UA{k + 1}" for k in range(N) if k not in (1, 3)]
    rows = read_csv(p("t12few.csv"))
    bad = [i for i, row in enumerate(rows) if row["valid"] == "0"]
    want = "gap arm: " + " ".join(gone) + " missing (2 of 12 seen)"
    check(bad == list(FEW) and all(rows[i]["excluded_reason"] == want for i in FEW),
          f"2 of 12 seen: excluded {bad}, reason {rows[FEW[0]]['excluded_reason']!r}")
    with open(p("s12few.json")) as f:
        ex = json.load(f)["exclusions"]
    check(len(ex) == 1 and ex[0]["markers_missing"] == gone and ex[0]["n_markers"] == 12 and
          ex[0]["min_seen"] == 2 and ex[0]["first_frame"] == FEW[0] + 1, f"JSON {ex}")
    check(" ".join(gone) + " missing (2 of 12 markers seen)" in r.stdout, "stdout: " + r.stdout)


def store(p, db):
    g = ["--db", db]
    r = run(*g, "patient", "add", "--name", "Cluster Person", "--birth", "1980-01-02",
            "--sex", "F", "--mass", "65", "--height", "1.74")
    check(r.returncode == 0, "patient add: " + r.stderr)
    r = run(*g, "session", "add", "--patient", r.stdout.strip(), "--date", "2026-12-01")
    check(r.returncode == 0, "session add: " + r.stderr)
    sid = r.stdout.strip()
    want = file_pairs(p("p12.csv"))
    ids = []
    for kind, trc in (("static", "static12.trc"), ("dynamic", "dyn12.trc")):
        r = run(*g, "trial", "import", "--session", sid, "--kind", kind, "--markers", p(trc),
                "--protocol", p("p12.csv"))
        check(r.returncode == 0, f"trial import {kind}: " + r.stderr)
        ids.append(r.stdout.strip())
    r = run(*g, "trial", "add", "--session", sid, "--kind", "dynamic", "--rate", "60",
            "--protocol", p("p12.csv"))
    check(r.returncode == 0, "trial add: " + r.stderr)
    ids.append(r.stdout.strip())
    pids = set()
    for tid in ids:
        if not tid.isdigit():
            continue
        name, pid, pairs = stored_pairs(db, int(tid))
        pids.add(pid)
        check(name == "p12", f"trial {tid}: protocol {name}")
        check(pairs == want, f"trial {tid}: stored roles {pairs} against the file's {want}")
    check(len(want) == 25 and len(pids) == 1, f"{len(want)} rows, protocols {pids}")
    n_trials = count(db, "SELECT count(*) FROM trials")
    n_protocols = count(db, "SELECT count(*) FROM marker_protocols")
    # Bad files: refused with the file and line, nothing stored.
    with open(PROTOCOL) as f:
        proto = f.read()
    at = proto.count("\n") + 2  # the line of the second row appended
    bad = {"beyond.csv": ("arm_4,UA4\narm_40,UA40\n", f":{at}: role 'arm_40' is beyond the limit "
                          "of 32 markers per segment"),
           "hole.csv": ("arm_4,UA4\narm_6,UA6\n", f":{at}: role 'arm_6' given without 'arm_5'"),
           "unknown.csv": ("arm_4,UA4\narm_4x,UA5\n", f":{at}: unknown marker role 'arm_4x'")}
    for fname, (tail, needle) in bad.items():
        with open(p(fname), "w") as f:
            f.write(proto + tail)
        for how in (["import", "--session", sid, "--kind", "dynamic", "--markers", p("dyn12.trc")],
                    ["add", "--session", sid, "--kind", "dynamic", "--rate", "60"]):
            r = run(*g, "trial", *how, "--protocol", p(fname))
            check(r.returncode == 1 and p(fname) + needle in r.stderr,
                  f"trial {how[0]} --protocol {fname}: status {r.returncode}, {r.stderr}")
    check(count(db, "SELECT count(*) FROM trials") == n_trials and
          count(db, "SELECT count(*) FROM marker_protocols") == n_protocols,
          "a refused protocol stores no trial and no protocol")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        p = lambda n: os.path.join(tmp, n)
        r = run("synth", "--motion", "random", "--noise", "0", "--out", p("lab"))
        check(r.returncode == 0, "synth: " + r.stderr)
        if r.returncode:
            check.finish()
        add_cluster(p("lab/truth_static.trc"), p("static12.trc"), False)
        add_cluster(p("lab/truth_dyn.trc"), p("dyn12.trc"), True)
        add_cluster(p("lab/truth_dyn.trc"), p("dyn12few.trc"), True, few=True)
        with open(PROTOCOL) as f:
            proto = f.read()
        with open(p("p12.csv"), "w") as f:
            f.write(proto + "".join(f"arm_{k},UA{k}\n" for k in range(4, N + 1)))
        analyse_files(p)
        store(p, p("store.db"))
    check.finish()


main()
