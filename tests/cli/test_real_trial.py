#!/usr/bin/env python3
"""armdyn-cli analyse on real-trial conditions (issue 10), against numbers
computed here from the files themselves:

- moving shoulder: a synthetic trial whose every marker, and an added SHO
  marker, moves by a known path d(t) (a few cm, 0.3-1.9 Hz): the
  shoulder_x_m.. columns reproduce SHO within 0.1 mm and its speed within
  1 mm/s, the summary says "shoulder: moving"; `--shoulder fixed` says
  fixed; without SHO in the dynamic trial the shoulder stays fixed, said so;
- --hand-load F.csv: a file of zeros changes nothing; a force given at the
  hand end equals the same force given at the hand's own position
  (px_m.. from the torques file, lab frame); a file covering only part of
  the trial leaves the frames outside it exactly as without a load and
  warns with their number; file errors name the file and line (exit 1);
- --hand-mass KG: a 0 kg object changes nothing;
- --up/--forward: the trial rotated into a Y-up lab, and into one where the
  subject faces -X, gives the same torques with the flags (hand and shoulder
  paths in the rotated lab's axes) and a warning without them;
- --from/--to: only the window's rows, their times within it.

usage: test_real_trial.py ARMDYN_CLI
"""
import json
import math
import os
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv

CLI = sys.argv[1]
check = Checks()
run = cli_runner(CLI)


def read_trc(path):
    with open(path) as f:
        lines = f.read().splitlines()
    names = [n for n in lines[3].split("\t")[2:] if n]
    rows = []
    for l in lines[5:]:
        if not l.strip():
            continue
        v = l.split("\t")
        pts = [[float(x) if x else None for x in v[2 + 3 * k:5 + 3 * k]] for k in range(len(names))]
        rows.append((v[0], float(v[1]), pts))
    return lines[2].split("\t"), names, rows


def write_trc(path, head, names, rows):
    head = list(head)
    head[2], head[3] = str(len(rows)), str(len(names))
    with open(path, "w") as f:
        f.write("PathFileType\t4\t(X/Y/Z)\t" + os.path.basename(path) + "\n")
        f.write("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
                "OrigDataStartFrame\tOrigNumFrames\n")
        f.write("\t".join(head) + "\n")
        f.write("Frame#\tTime\t" + "".join(n + "\t\t\t" for n in names) + "\n")
        f.write("\t\t" + "\t".join(f"{c}{k + 1}" for k in range(len(names)) for c in "XYZ") + "\n\n")
        for fr, t, pts in rows:
            f.write(f"{fr}\t{t:.6f}\t" + "\t".join("" if x is None else f"{x:.6f}"
                                                  for p in pts for x in p) + "\n")


def base_path(t):
    """d(t) in mm and its rate in mm/s."""
    amp, freq, ph = (30.0, 20.0, 25.0), (0.3, 1.1, 1.9), (0.0, 0.5, 1.0)
    d = [a * math.sin(2 * math.pi * f * t + p) for a, f, p in zip(amp, freq, ph)]
    v = [a * 2 * math.pi * f * math.cos(2 * math.pi * f * t + p) for a, f, p in zip(amp, freq, ph)]
    return d, v


def rotate_trc(src, dst, rot):
    head, names, rows = read_trc(src)
    out = [(fr, t, [rot(p) if p[0] is not None else p for p in pts]) for fr, t, pts in rows]
    write_trc(dst, head, names, out)


def torques(rows):
    return [[float(r[k]) for k in TORQUES] if r["valid"] == "1" else None for r in rows]


def max_diff(a, b):
    return max(abs(x - y) for ra, rb in zip(a, b) if ra and rb for x, y in zip(ra, rb))


def main(tmp):
    lab = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "reach", "--noise", "0", "--out", lab)
    check(r.returncode == 0, "synth: " + r.stderr)
    p = lambda n: os.path.join(lab, n)
    stat, dyn = p("truth_static.trc"), p("truth_dyn.trc")
    _, snames, srows = read_trc(stat)
    sho = [sum(r[2][snames.index("SHO")][k] for r in srows) / len(srows) for k in range(3)]
    # The moving shoulder: every marker and SHO moved by d(t).
    head, names, rows = read_trc(dyn)
    moved = []
    for fr, t, pts in rows:
        d, _ = base_path(t)
        moved.append((fr, t, [[x + dk for x, dk in zip(q, d)] for q in pts] +
                      [[s + dk for s, dk in zip(sho, d)]]))
    mdyn = p("moving.trc")
    write_trc(mdyn, head, names + ["SHO"], moved)
    base = ["analyse", "--static", stat, "--mass", "65", "--height", "1.74",
            "--anthropometry", "paper"]
    r = run(*base, "--markers", mdyn, "--out", p("moving.csv"), "--summary", p("moving.json"))
    check(r.returncode == 0, "moving: " + r.stderr)
    with open(p("moving.json")) as f:
        sj = json.load(f)
    want_exc = max(math.sqrt(sum(x * x for x in base_path(t)[0])) for _, t, _ in moved) / 1e3
    check(sj["shoulder"]["model"] == "moving" and sj["warnings"] == [] and
          abs(sj["shoulder"]["excursion_m"] - want_exc) < 2e-4,
          f"S.json shoulder {sj['shoulder']} (excursion {want_exc})")
    check("shoulder: moving with marker SHO" in r.stdout, "summary says moving: " + r.stdout)
    mv = read_csv(p("moving.csv"))
    ep = ev = 0.0
    n = 0
    for row, (_, t, _) in zip(mv, moved):
        if row["valid"] != "1" or t < 0.5 or t > rows[-1][1] - 0.5:
            continue
        d, v = base_path(t)
        got = [float(row[k]) * 1e3 for k in ["shoulder_x_m", "shoulder_y_m", "shoulder_z_m"]]
        ep = max(ep, max(abs(g - s - dk) for g, s, dk in zip(got, sho, d)))
        ev = max(ev, abs(float(row["shoulder_speed_m_s"]) * 1e3 - math.sqrt(sum(x * x for x in v))))
        n += 1
    print(f"moving shoulder: {n} frames, path within {ep:.4f} mm, speed within {ev:.4f} mm/s")
    check(n > 200 and ep < 0.1 and ev < 1.0, f"shoulder path {ep} mm, speed {ev} mm/s")
    r = run(*base, "--markers", mdyn, "--out", p("fixed.csv"), "--shoulder", "fixed")
    check(r.returncode == 0 and "shoulder: fixed (--shoulder fixed" in r.stdout,
          "--shoulder fixed: " + r.stdout + r.stderr)
    fx = read_csv(p("fixed.csv"))
    check(max_diff(torques(fx), torques(mv)) > 0.05, "fixed differs from moving")
    r = run(*base, "--markers", dyn, "--out", p("plain.csv"))
    check(r.returncode == 0 and "SHO is not followed in the dynamic trial" in r.stdout, "no SHO: " + r.stdout)
    r = run(*base, "--markers", dyn, "--out", p("x.csv"), "--shoulder", "wobbly")
    check(r.returncode == 2 and "--shoulder" in r.stderr, "--shoulder wobbly: " + r.stderr)
    plain = read_csv(p("plain.csv"))
    t0 = torques(plain)
    # Hand load files.
    times = [float(x["t"]) for x in plain]

    def load_file(name, rowf, cols="t,Fx_N,Fy_N,Fz_N"):
        with open(p(name), "w") as f:
            f.write(cols + "\n")
            for i, t in enumerate(times):
                v = rowf(i, t)
                if v is not None:
                    f.write(",".join(f"{x:.9g}" for x in [t] + v) + "\n")
        return p(name)

    zero = load_file("zero.csv", lambda i, t: [0, 0, 0])
    r = run(*base, "--markers", dyn, "--out", p("z.csv"), "--hand-load", zero)
    check(r.returncode == 0 and max_diff(torques(read_csv(p("z.csv"))), t0) == 0.0,
          "zero load = no load: " + r.stderr)
    force = lambda t: [4 * math.sin(t), -3.0, -20 + 5 * math.cos(2 * t)]
    at_end = load_file("end.csv", lambda i, t: force(t))
    at_pt = load_file("pt.csv", lambda i, t: force(t) + [float(plain[i]["hand_x_m"]),
                                                       float(plain[i]["hand_y_m"]),
                                                       float(plain[i]["hand_z_m"])],
                      "t,Fx_N,Fy_N,Fz_N,px_m,py_m,pz_m")
    r1 = run(*base, "--markers", dyn, "--out", p("e.csv"), "--hand-load", at_end)
    r2 = run(*base, "--markers", dyn, "--out", p("p.csv"), "--hand-load", at_pt)
    check(r1.returncode == 0 and r2.returncode == 0, "loads: " + r1.stderr + r2.stderr)
    te, tp = torques(read_csv(p("e.csv"))), torques(read_csv(p("p.csv")))
    check(max_diff(te, t0) > 1.0, "a 20 N load matters")
    # px.. are written with 6 decimals (1 µm): 20 N × 1e-6 m
    check(max_diff(te, tp) < 1e-4, f"at the hand end = at the hand's position: {max_diff(te, tp)}")
    half = load_file("half.csv", lambda i, t: force(t) if t <= times[len(times) // 2] else None)
    r = run(*base, "--markers", dyn, "--out", p("h.csv"), "--hand-load", half)
    outside = len(times) - len(times) // 2 - 1
    check(r.returncode == 0 and f"{outside} analysed frames lie outside" in r.stderr,
          "half-span warning: " + r.stderr)
    th = torques(read_csv(p("h.csv")))
    check(all(a == b for a, b in zip(th[len(times) // 2 + 1:], t0[len(times) // 2 + 1:])),
          "no load outside the span")
    check(max_diff(th[:len(times) // 2], te[:len(times) // 2]) == 0.0, "the load inside it")
    bad = p("bad.csv")
    for text, what in [("t,Fx_N,Fy_N\n0,1,2\n1,1,2\n", "Fz_N"),
                       ("t,Fx_N,Fy_N,Fz_N\n0,1,2,3\n1,1,zz,3\n", "bad.csv:3"),
                       ("t,Fx_N,Fy_N,Fz_N\n1,1,2,3\n0,1,2,3\n", "bad.csv:3")]:
        with open(bad, "w") as f:
            f.write(text)
        r = run(*base, "--markers", dyn, "--out", p("b.csv"), "--hand-load", bad)
        check(r.returncode == 1 and what in r.stderr, f"bad load file ({what}): " + r.stderr)
    r = run(*base, "--markers", dyn, "--out", p("m0.csv"), "--hand-mass", "0")
    check(r.returncode == 0 and max_diff(torques(read_csv(p("m0.csv"))), t0) == 0.0, "0 kg")
    # Lab axes: (x, y, z) in ArmDyn's axes is (x, z, -y) in a Y-up lab (forward +x) and
    # (-x, -y, z) in a lab the subject faces -X in.
    for up, fw, rot in [("+y", "+x", lambda q: [q[0], q[2], -q[1]]),
                        ("+z", "-x", lambda q: [-q[0], -q[1], q[2]])]:
        rs, rd = p(f"s{up}{fw}.trc"), p(f"d{up}{fw}.trc")
        rotate_trc(stat, rs, rot)
        rotate_trc(mdyn, rd, rot)
        args = ["analyse", "--static", rs, "--markers", rd, "--mass", "65", "--height", "1.74",
                "--anthropometry", "paper"]
        r = run(*args, "--out", p("r.csv"), "--up", up, "--forward", fw)
        check(r.returncode == 0 and "warning" not in r.stderr, f"--up {up} --forward {fw}: " + r.stderr)
        rr = read_csv(p("r.csv"))
        check(max_diff(torques(rr), torques(mv)) < 1e-6, f"{up}/{fw}: same torques")
        eh = 0.0
        for a, b in zip(rr, mv):
            if a["valid"] != "1":
                continue
            want = rot([float(b[c]) for c in ["hand_x_m", "hand_y_m", "hand_z_m"]])
            got = [float(a[c]) for c in ["hand_x_m", "hand_y_m", "hand_z_m"]]
            eh = max(eh, max(abs(g - w) for g, w in zip(got, want)))
        check(eh < 2e-6, f"{up}/{fw}: hand path in the lab's axes ({eh} m)")
        r = run(*args, "--out", p("r2.csv"), "--summary", p("r2.json"))
        check(r.returncode == 0 and "warning" in r.stderr and "warning" in r.stdout,
              f"{up}/{fw} without the flags warns: " + r.stderr)
        with open(p("r2.json")) as f:
            w = json.load(f)["warnings"]
        check(w == (["arm_not_hanging"] if up == "+y" else ["medial_contradicts_side"]),
              f"{up}/{fw}: S.json warnings {w}")
        print(f"--up {up} --forward {fw}: same torques; without them: {r.stderr.strip()}")
    r = run(*base, "--markers", dyn, "--out", p("x.csv"), "--up", "+x", "--forward", "-x")
    check(r.returncode == 1 and "parallel" in r.stderr, "parallel axes: " + r.stderr)
    r = run(*base, "--markers", dyn, "--out", p("x.csv"), "--up", "up")
    check(r.returncode == 2 and "--up" in r.stderr, "--up up: " + r.stderr)
    # Time window.
    r = run(*base, "--markers", dyn, "--out", p("w.csv"), "--from", "1.0", "--to", "3.5")
    w = read_csv(p("w.csv"))
    check(r.returncode == 0 and "time window: 1.000 to 3.500 s" in r.stdout, "window: " + r.stdout)
    check(len(w) == sum(1 for t in times if 1.0 - 1e-9 <= t <= 3.5 + 1e-9) and
          all(1.0 - 1e-9 <= float(x["t"]) <= 3.5 + 1e-9 for x in w), "window rows")
    r = run(*base, "--markers", dyn, "--out", p("w.csv"), "--from", "50", "--to", "60")
    check(r.returncode == 1 and "window" in r.stderr, "empty window: " + r.stderr)


with tempfile.TemporaryDirectory() as tmp:
    main(tmp)
check.finish()
