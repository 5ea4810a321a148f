#!/usr/bin/env python3
"""armdyn-cli analyse --summary S.json (issue 13): the keys of the contract
are present and the numbers match an independent computation from the
torques.csv written by the same run (peak hand speed, each clinical moment's
peak and time, phases and movement time from the speed column with the
documented threshold, reach from the static trial's shoulder marker), the
% of norm by hand from REFERENCE §6's figures with the sex and age factors,
and each control's capacity ratio and limiting joint from its demand and the
trial's moments; the store keeps the metrics' peaks (--trial); option errors.

usage: test_summary.py ARMDYN_CLI SOURCE_ROOT
"""
import json
import math
import os
import sqlite3
import sys
import tempfile

from cli_util import Checks, cli_runner, read_csv

CLI, ROOT = sys.argv[1], sys.argv[2]
check = Checks()
run = cli_runner(CLI)
CONTROLS = os.path.join(ROOT, "data", "controls", "compact-car.csv")
MOMENTS = ["shoulder_flexion", "shoulder_abduction", "shoulder_int_rotation", "elbow_flexion",
           "elbow_pronation", "wrist_flexion", "wrist_radial_dev"]


def close(a, b, tol, what):
    check(a is not None and b is not None and abs(a - b) <= tol, f"{what}: {a} vs {b} (tol {tol})")


def shoulder_of(trc):
    """Mean of the SHO marker in a TRC file (mm → m)."""
    with open(trc) as f:
        lines = f.read().splitlines()
    names = lines[3].split("\t")
    col = names.index("SHO")
    xs = [[float(v) for v in l.split("\t")[col:col + 3]] for l in lines[5:] if l.strip()]
    return [sum(p[k] for p in xs) / len(xs) / 1000.0 for k in range(3)]


# Norms by hand (REFERENCE §6, data/norms): magnitude for a moment and sign.
def norm_by_hand(moment, sign, sex, age):
    age_factor = 1.0 if age <= 25 else (0.715 if age >= 75 else 1 - 0.285 * (age - 25) / 50)
    female = 0.57  # men 1.5–2× women: the middle
    table = {("wrist_flexion", 1): 12.2, ("wrist_flexion", -1): 7.1,
             ("wrist_radial_dev", 1): 11.0, ("wrist_radial_dev", -1): 9.5}
    if (moment, sign) in table:  # Delp 1996, men only
        return table[(moment, sign)] * (female if sex == "female" else 1) * age_factor
    if moment == "elbow_pronation":  # both sexes pooled
        return (3.36 if sign > 0 else 3.30) * age_factor
    if moment == "shoulder_abduction":  # each sex measured; abduction = adduction / 2
        add = 48.0 if sex == "male" else 28.8
        return (add if sign < 0 else add / 2) * age_factor
    return None


def summary(tmp):
    lab = os.path.join(tmp, "lab")
    r = run("synth", "--motion", "reach", "--noise", "0", "--out", lab)
    check(r.returncode == 0, "synth: " + r.stderr)
    p = lambda n: os.path.join(lab, n)
    for sex, age in [("female", 60), ("male", 30), ("male", None)]:
        out, sj = p(f"t-{sex}.csv"), p(f"S-{sex}-{age}.json")
        args = ["analyse", "--markers", p("truth_dyn.trc"), "--static", p("truth_static.trc"),
                "--mass", "65", "--height", "1.74", "--anthropometry", "paper", "--out", out,
                "--summary", sj, "--controls", CONTROLS, "--sex", sex]
        if age is not None:
            args += ["--age", str(age)]
        r = run(*args)
        check(r.returncode == 0, "analyse --summary: " + r.stderr)
        check("metrics written to" in r.stdout, "says where the metrics went")
        with open(sj) as f:
            s = json.load(f)
        for key in ["phases", "peak_hand_speed_m_s", "movement_time_s", "time_to_peak_speed_s",
                    "workspace_volume_cm3", "reach_max_m", "peaks", "controls"]:
            check(key in s, "S.json has " + key)
        rows = [x for x in read_csv(out) if x["valid"] == "1"]
        t = [float(x["t"]) for x in rows]
        v = [float(x["hand_speed_m_s"]) for x in rows]
        vmax = max(v)
        close(s["peak_hand_speed_m_s"], vmax, 2e-6, "peak hand speed")
        # Phases: runs above max(5 % of peak, 0.02 m/s), crossings interpolated.
        thr = max(0.05 * vmax, 0.02)
        runs, i = [], 0
        while i < len(v):
            if v[i] > thr:
                a = i
                while i + 1 < len(v) and v[i + 1] > thr:
                    i += 1
                b = i
                t0 = t[a] if a == 0 else t[a - 1] + (thr - v[a - 1]) / (v[a] - v[a - 1]) * (t[a] - t[a - 1])
                t1 = t[b] if b + 1 == len(v) else t[b] + (v[b] - thr) / (v[b] - v[b + 1]) * (t[b + 1] - t[b])
                runs.append((t0, t1, max(v[a:b + 1]), t[a + v[a:b + 1].index(max(v[a:b + 1]))]))
            i += 1
        check(len(s["phases"]) == len(runs), f"{len(s['phases'])} phases, {len(runs)} by hand")
        for ph, rr in zip(s["phases"], runs):
            close(ph["start_s"], rr[0], 1e-4, "phase start")
            close(ph["end_s"], rr[1], 1e-4, "phase end")
        # The primary phase holds the peak speed (the synthetic reach and
        # return tie to the CSV's precision: accept the one S.json names).
        k = s["primary_phase"]
        check(k is not None and runs[k][2] >= vmax - 1e-6, "primary phase holds the peak")
        prim = runs[k]
        close(s["movement_time_s"], prim[1] - prim[0], 2e-4, "movement time")
        close(s["time_to_peak_speed_s"], prim[3] - prim[0], 2e-4, "time to peak")
        # Reach: distance of the hand from the static shoulder marker.
        sh = shoulder_of(p("truth_static.trc"))
        reach = max(math.dist(sh, [float(x["hand_x_m"]), float(x["hand_y_m"]),
                                   float(x["hand_z_m"])]) for x in rows)
        close(s["reach_max_m"], reach, 2e-6, "reach max")
        check(s["workspace_volume_cm3"] > 0, "workspace volume")
        check(all(abs(a - b) < 1e-9 for a, b in zip(s["shoulder_lab_m"], sh)), "shoulder_lab_m")
        # Peaks of the clinical moments and % of norm.
        for m in MOMENTS:
            col = [float(x[m + "_Nm"]) for x in rows]
            k = max(range(len(col)), key=lambda j: abs(col[j]))
            pk = s["peaks"][m]
            close(abs(pk["value_Nm"]), abs(col[k]), 1e-7, "peak " + m)
            # At the time named, the moment is the peak (ties of a symmetric
            # motion may name another frame than the first).
            at = min(range(len(t)), key=lambda j: abs(t[j] - pk["time_s"]))
            close(col[at], pk["value_Nm"], 1e-7, "moment at the peak's time " + m)
            nrm = norm_by_hand(m, 1 if col[k] >= 0 else -1, sex, age if age is not None else 25)
            if nrm is None:
                check(pk["percent_of_norm"] is None and pk["norm_source"] == "no norm",
                      m + ": no norm")
            else:
                close(pk["percent_of_norm"], 100 * abs(col[k]) / nrm, 1e-6, "% of norm " + m)
                check(len(pk["norm_source"]) > 10, m + " names the source")
        # Controls: one per row, ratio and limiting joint from demand and capacity.
        names = [x["name"] for x in read_csv(CONTROLS)]
        check([c["name"] for c in s["controls"]] == names, "every control, in file order")
        # A control for the other hand (the library's "arm"; the labels name
        # the hand) is not scored for this right arm: no verdict at all.
        other = [c for c in s["controls"] if "left hand" in c["label"]]
        check(len(other) == 4, f"the library's 4 left-hand grips ({len(other)})")
        for c in s["controls"]:
            if "left hand" in c["label"]:
                check(c.get("arm") == "left" and c.get("measured") is False and "reachable" not in c,
                      c["name"] + ": the left hand's, not measured")
                continue
            check(c.get("measured") is True, c["name"] + ": measured")
            for key in ["reachable", "margin_mm", "demand_Nm", "capacity_ratio", "limiting_joint"]:
                check(key in c, c["name"] + " has " + key)
            check(c["reachable"] == (c["margin_mm"] >= 0), c["name"] + ": reachable ⇔ margin ≥ 0")
            # In the arm's range: no farther than the arm is long (0.9 m bounds
            # any adult arm from the shoulder centre to the hand end).
            check(isinstance(c["in_arm_range"], bool), c["name"] + ": in_arm_range")
            if c["distance_m"] > 0.9:
                check(not c["in_arm_range"], c["name"] + ": beyond any arm, not in range")
            d = c["direction"]
            check(d in s["reach_by_direction_m"], c["name"] + ": a direction")
            check(c["reach_in_direction_m"] == s["reach_by_direction_m"][d], c["name"] + ": its reach")
            best, lim, never = -1.0, None, []
            for m in MOMENTS:
                d = c["demand_Nm"][m]
                if abs(d) < 0.05:
                    continue
                col = [float(x[m + "_Nm"]) for x in rows]
                cap = max(col) if d >= 0 else -min(col)
                ratio = abs(d) / cap if cap >= 0.05 else math.inf
                if math.isinf(ratio):
                    never.append(m)
                if ratio > best or (math.isinf(ratio) and math.isinf(best) and
                                    abs(d) > abs(c["demand_Nm"][lim])):
                    best, lim = ratio, m
            check(c["never_produced"] == never, f"{c['name']}: never produced {c['never_produced']}")
            check(c["limiting_joint"] == lim, f"{c['name']}: limiting {c['limiting_joint']} vs {lim}")
            if math.isinf(best):
                check(c["capacity_ratio"] is None and c["limiting_never_produced"],
                      c["name"] + ": never produced → null")
            else:
                close(c["capacity_ratio"], best, 1e-6 * max(1, best), c["name"] + " ratio")
    return p


def store(tmp, p):
    env = dict(os.environ, ARMDYN_DB=os.path.join(tmp, "store.db"))
    pid = run("patient", "add", "--name", "Summary Subject", "--birth", "1970-01-01", "--sex", "F",
              "--mass", "65", "--height", "1.74", env=env).stdout.strip()
    sid = run("session", "add", "--patient", pid, "--date", "2024-06-01", env=env).stdout.strip()
    tid = run("trial", "add", "--session", sid, "--kind", "dynamic", "--rate", "60",
              env=env).stdout.strip()
    r = run("analyse", "--markers", p("truth_dyn.trc"), "--static", p("truth_static.trc"),
            "--mass", "65", "--height", "1.74", "--anthropometry", "paper", "--out",
            p("t-db.csv"), "--sex", "female", "--summary", p("S-db.json"), "--age", "60",
            "--trial", tid, env=env)
    check(r.returncode == 0, "analyse --trial --summary: " + r.stderr)
    with open(p("S-db.json")) as f:
        s = json.load(f)
    db = sqlite3.connect(env["ARMDYN_DB"])
    got = {n: (u, v, a) for n, u, v, a in db.execute("SELECT name, unit, value, at_s FROM analysis_peaks")}
    db.close()
    for m in MOMENTS:
        row = got.get(f"peak {m}_moment")
        check(row is not None, f"store has the peak of {m}")
        if row:
            close(abs(row[1]), abs(s["peaks"][m]["value_Nm"]), 1e-9, "stored peak " + m)
            check(row[0] == "N.m", "unit N.m")
    close(got.get("movement time", (0, None))[1], s["movement_time_s"], 1e-9, "stored movement time")
    close(got.get("workspace volume", (0, None))[1], s["workspace_volume_cm3"] * 1e-6, 1e-15,
          "stored workspace volume (m3)")
    close(got.get("reach max", (0, None))[1], s["reach_max_m"], 1e-12, "stored reach")
    close(got.get("SPARC smoothness", (0, None))[1], s["sparc"], 1e-12, "stored SPARC")


def hand_load(tmp, p):
    """--hand-mass KG (issue 10; was --hand-load KG) reaches eq. 30: 0 kg changes nothing; 1 kg held forward
    of the shoulder needs more shoulder flexion moment in every frame."""
    base = ["analyse", "--markers", p("truth_dyn.trc"), "--static", p("truth_static.trc"),
            "--mass", "65", "--height", "1.74", "--anthropometry", "paper"]
    outs = {}
    for kg in ["0", "1"]:
        r = run(*base, "--out", p(f"load{kg}.csv"), "--hand-mass", kg)
        check(r.returncode == 0, "--hand-mass " + kg + ": " + r.stderr)
        outs[kg] = read_csv(p(f"load{kg}.csv"))
    r = run(*base, "--out", p("plain.csv"))
    plain = read_csv(p("plain.csv"))
    check(all(a["T10y1"] == b["T10y1"] for a, b in zip(plain, outs["0"])), "0 kg = no load")
    sh = shoulder_of(p("truth_static.trc"))
    more = 0
    for a, b in zip(plain, outs["1"]):
        if a["valid"] != "1":
            continue
        d = float(b["shoulder_flexion_Nm"]) - float(a["shoulder_flexion_Nm"])
        forward = float(a["hand_x_m"]) - sh[0]
        more += d > 0 if forward > 0.05 else 1
    check(more == sum(1 for a in plain if a["valid"] == "1"), "1 kg: more shoulder flexion moment")
    r = run(*base, "--out", p("bad.csv"), "--hand-mass", "-1")
    check(r.returncode == 2 and "--hand-mass" in r.stderr, "--hand-mass -1: " + r.stderr)


def errors(tmp, p):
    base = ["analyse", "--markers", p("truth_dyn.trc"), "--static", p("truth_static.trc"),
            "--mass", "65", "--height", "1.74", "--out", p("e.csv")]
    r = run(*base, "--age", "50")
    check(r.returncode == 2 and "--summary" in r.stderr, "--age without --summary: " + r.stderr)
    for bad in ["-3", "abc", "200"]:
        r = run(*base, "--summary", p("e.json"), "--age", bad)
        check(r.returncode == 2 and "--age" in r.stderr, "--age " + bad + ": " + r.stderr)
    r = run(*base, "--summary", p("e.json"), "--controls", p("missing.csv"))
    check(r.returncode == 1 and "missing.csv" in r.stderr, "missing controls file: " + r.stderr)
    with open(p("bad.csv"), "w") as f:
        f.write("name,label,x_mm,y_mm,z_mm,force_N,dir_x,dir_y,dir_z,moment_Nm,axis_x,axis_y,"
                "axis_z,estimate,source\nwheel,w,1,2,3,10,0,0,0,0,0,0,0,1,src\n")
    r = run(*base, "--summary", p("e.json"), "--controls", p("bad.csv"))
    check(r.returncode == 1 and "bad.csv:2:" in r.stderr, "bad controls file: " + r.stderr)
    r = run(*base, "--summary", p("e.json"), "--norms", p("nowhere"))
    check(r.returncode == 1 and "nowhere" in r.stderr, "missing norms: " + r.stderr)
    r = run(*base, "--summary", os.path.join(tmp, "no", "dir", "S.json"))
    check(r.returncode == 1 and "S.json" in r.stderr, "unwritable S.json: " + r.stderr)


with tempfile.TemporaryDirectory() as tmp:
    p = summary(tmp)
    store(tmp, p)
    hand_load(tmp, p)
    errors(tmp, p)
check.finish()
