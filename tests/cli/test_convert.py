#!/usr/bin/env python3
"""armdyn-cli convert and the C3D door of analyse (issue 15).

- A virtual-lab trial (synth, noise 0) through C3D: convert the TRC files to
  C3D, read back by a strict C3D reader written here (parameters inside the
  declared blocks, the chain ending with a zero offset, header and
  parameters agreeing, points equal to the TRC's); analyse the C3D files: torques equal to those from the TRC files
  within what float32 millimetres allow (1e-3 of the range at any frame); the truth
  torques of the conformance arm-trial reproduced through C3D (< 0.01 % of
  the range) when ARMDYN_CONFORMANCE_DATA is set.
- --map: markers renamed to a lab's labels in the C3D files, mapped back by
  `analyse --map`: exactly the same torques; a map naming none of a file's
  labels fails naming the file and listing its labels.
- Torque CSV -> .mot/.sto, parsed by the OpenSim Storage rules written
  here (header keys, nRows/nColumns, endheader, labels) and compared value
  by value with the CSV (NaN in excluded frames).
- trial import: the C3D files with a map into a session of a fresh store:
  the trials, their tracks, labels and names in the file as stored; bad
  kind (2), missing file (1), a map naming none of the file's labels (1).
- Errors: unknown extension (2), truncated C3D (1, names the file and the
  section), semicolon TRC (1, names the separator).

usage: test_convert.py ARMDYN_CLI
"""
import math
import os
import shutil
import sqlite3
import struct
import sys
import tempfile

from cli_util import TORQUES, Checks, cli_runner, read_csv

CLI = sys.argv[1]
check = Checks()
run = cli_runner(CLI)


def num(s):
    return float(s) if s not in ("", None) else math.nan


def max_rel_diff(a_path, b_path):
    """Largest |a - b| per torque component relative to its range in b."""
    a, b = read_csv(a_path), read_csv(b_path)
    check(len(a) == len(b), f"{len(a)} vs {len(b)} frames")
    worst = 0.0
    for name in TORQUES:
        vb = [num(r[name]) for r in b if r["valid"] == "1"]
        rng = max(vb) - min(vb) if vb else 1.0
        for ra, rb in zip(a, b):
            if ra["valid"] == "1" and rb["valid"] == "1":
                worst = max(worst, abs(num(ra[name]) - num(rb[name])) / rng)
            else:
                check(ra["valid"] == rb["valid"], f"valid flags differ at t={ra['t']}")
    return worst


def trc_labels(path):
    with open(path) as f:
        lines = f.read().split("\n")
    return [x for x in lines[3].split("\t")[2:] if x.strip()]


def read_storage(path):
    """An OpenSim Storage file: header dict, column labels, rows."""
    with open(path) as f:
        lines = f.read().split("\n")
    check(lines[0].strip() != "" and "=" not in lines[0], f"{path}: first line is a title")
    hdr = {}
    i = 1
    while lines[i].strip() != "endheader":
        k, _, v = lines[i].partition("=")
        hdr[k.strip()] = v.strip()
        i += 1
    labels = lines[i + 1].split("\t")
    rows = [[float(x) for x in ln.split("\t")] for ln in lines[i + 2:] if ln.strip()]
    check(hdr.get("version") == "1", f"{path}: version {hdr.get('version')}")
    check(int(hdr["nRows"]) == len(rows), f"{path}: nRows {hdr['nRows']} vs {len(rows)}")
    check(int(hdr["nColumns"]) == len(labels), f"{path}: nColumns vs labels")
    check(all(len(r) == len(labels) for r in rows), f"{path}: ragged rows")
    check(labels[0] == "time", f"{path}: first label {labels[0]}")
    return hdr, labels, rows


def strict_c3d(path):
    """An independent, strict C3D reader (c3d.org user guide, Intel only):
    every parameter record inside the block count the section declares, the
    chain ending with a zero offset, the data where DATA_START says, of the
    size the header says. Returns (labels, rate, frames as [[(x,y,z)|None]])."""
    with open(path, "rb") as f:
        b = f.read()
    check(len(b) % 512 == 0, f"{path}: not whole blocks")
    pblock, magic = b[0], b[1]
    check(magic == 0x50, f"{path}: byte 2 is {magic:#x}")
    p0 = (pblock - 1) * 512
    nblocks, proc = b[p0 + 2], b[p0 + 3]
    check(proc == 84, f"{path}: processor {proc}")
    end = p0 + nblocks * 512
    pos, groups, params = p0 + 4, {}, {}
    while True:
        nlen = struct.unpack_from("b", b, pos)[0]
        gid = struct.unpack_from("b", b, pos + 1)[0]
        check(nlen != 0 and pos < end, f"{path}: parameter chain leaves its blocks at {pos}")
        if nlen == 0 or pos >= end:
            break
        name = b[pos + 2:pos + 2 + abs(nlen)].decode("ascii")
        op = pos + 2 + abs(nlen)
        off = struct.unpack_from("<H", b, op)[0]
        body = op + 2
        if gid < 0:
            groups[-gid] = name
        else:
            typ = struct.unpack_from("b", b, body)[0]
            nd = b[body + 1]
            dims = list(b[body + 2:body + 2 + nd])
            data = body + 2 + nd
            size = abs(typ) * math.prod(dims) if nd else abs(typ)
            check(data + size <= end, f"{path}: {name} runs past the section")
            raw = b[data:data + size]
            if typ == -1:
                w = dims[0] if dims else 1
                val = [raw[i:i + w].decode("ascii").strip() for i in range(0, len(raw), w)]
            elif typ == 2:
                val = list(struct.unpack("<%dh" % (size // 2), raw))
            elif typ == 4:
                val = list(struct.unpack("<%df" % (size // 4), raw))
            else:
                val = list(raw)
            params[(gid, name)] = val
        if off == 0:
            break
        pos = op + off
    P = {(groups.get(g, "?"), n): v for (g, n), v in params.items()}
    hdr = struct.unpack_from("<BBHHHHHfHHf", b, 0)
    n_points, first, last, scale, data_start, rate = hdr[2], hdr[4], hdr[5], hdr[7], hdr[8], hdr[10]
    check(P[("POINT", "USED")][0] == n_points, f"{path}: POINT:USED vs header")
    check(P[("POINT", "DATA_START")][0] == data_start, f"{path}: DATA_START vs header")
    check(scale < 0 and P[("POINT", "SCALE")][0] < 0, f"{path}: float data")
    check(abs(P[("POINT", "RATE")][0] - rate) < 1e-6, f"{path}: rate")
    check(P[("POINT", "UNITS")][0] == "mm", f"{path}: units")
    check(data_start == pblock + nblocks, f"{path}: data right after the parameters")
    n = last - first + 1
    check((data_start - 1) * 512 + n * n_points * 16 <= len(b), f"{path}: data fits")
    frames = []
    for fr in range(n):
        row = []
        for m in range(n_points):
            x, y, z, w = struct.unpack_from("<4f", b, (data_start - 1) * 512 + (fr * n_points + m) * 16)
            row.append(None if w < 0 else (x, y, z))
        frames.append(row)
    return P[("POINT", "LABELS")][:n_points], rate, frames


def read_trc_mm(path):
    with open(path) as f:
        lines = f.read().split("\n")
    names = trc_labels(path)
    rows = []
    for ln in lines[5:]:
        if not ln.strip() or not ln.split("\t")[0].strip().isdigit():
            continue
        v = ln.split("\t")[2:]
        row = []
        for m in range(len(names)):
            c = v[3 * m:3 * m + 3]
            row.append(None if len(c) < 3 or "" in [x.strip() for x in c]
                       else tuple(float(x) for x in c))
        rows.append(row)
    return names, rows


def main():
    tmp = tempfile.mkdtemp(prefix="armdyn-convert-")
    try:
        lab = os.path.join(tmp, "lab")
        r = run("synth", "--motion", "lift", "--noise", "0", "--duration", "3", "--out", lab)
        check(r.returncode == 0, "synth: " + r.stderr)
        st, dy = os.path.join(lab, "truth_static.trc"), os.path.join(lab, "truth_dyn.trc")
        st_c3d, dy_c3d = os.path.join(tmp, "static.c3d"), os.path.join(tmp, "dyn.c3d")
        for src, dst in ((st, st_c3d), (dy, dy_c3d)):
            r = run("convert", "--in", src, "--out", dst)
            check(r.returncode == 0 and "written to" in r.stdout, f"convert {src}: {r.stderr}")
        # The written C3D through a strict reader written here: labels, rate,
        # every point equal to the TRC's within float32, gaps where it has them.
        names, rows = read_trc_mm(dy)
        labels, rate, frames = strict_c3d(dy_c3d)
        check(labels == names and len(frames) == len(rows), f"C3D labels/frames: {labels[:3]}")
        bad = 0
        for fr, tr in zip(frames, rows):
            for p, q in zip(fr, tr):
                bad += (p is None) != (q is None) or (
                    p is not None and any(abs(a - c) > 1e-6 * max(1.0, abs(c)) + 1e-4
                                          for a, c in zip(p, q)))
        check(bad == 0, f"strict reader: {bad} points differ from the TRC")
        base = ["--mass", "65", "--height", "1.74"]
        o_trc, o_c3d = os.path.join(tmp, "trc.csv"), os.path.join(tmp, "c3d.csv")
        r = run("analyse", "--markers", dy, "--static", st, *base, "--out", o_trc)
        check(r.returncode == 0, "analyse TRC: " + r.stderr)
        r = run("analyse", "--markers", dy_c3d, "--static", st_c3d, *base, "--out", o_c3d)
        check(r.returncode == 0, "analyse C3D: " + r.stderr)
        if os.path.exists(o_c3d) and os.path.exists(o_trc):
            d = max_rel_diff(o_c3d, o_trc)
            print(f"C3D vs TRC torques: max difference {d:.2e} of the range")
            # float32 mm (6e-8 relative, ~5e-5 mm) differentiated twice at 60 Hz.
            check(d < 1e-3, f"C3D path differs from TRC path by {d} of the range")

        # Lab labels in the C3D files, mapped back by analyse --map (one map
        # for both files: the dynamic file lacks the static-only markers).
        snames = trc_labels(st)
        to_lab, back = os.path.join(tmp, "to_lab.csv"), os.path.join(tmp, "map.csv")
        with open(to_lab, "w") as f:
            f.writelines(f"{n},LAB_{n}\n" for n in snames)
        with open(back, "w") as f:
            f.write("name_in_file,protocol_marker\n")
            f.writelines(f"LAB_{n},{n}\n" for n in snames)
        lab_st, lab_dy = os.path.join(tmp, "lab_static.c3d"), os.path.join(tmp, "lab_dyn.c3d")
        for src, dst in ((st, lab_st), (dy, lab_dy)):
            r = run("convert", "--in", src, "--out", dst, "--map", to_lab)
            check(r.returncode == 0, f"convert --map {src}: {r.stderr}")
        o_map = os.path.join(tmp, "mapped.csv")
        r = run("analyse", "--markers", lab_dy, "--static", lab_st, *base, "--out", o_map)
        check(r.returncode == 1 and "lab_static.c3d" in r.stderr,
              "lab labels without a map: " + r.stderr)
        r = run("analyse", "--markers", lab_dy, "--static", lab_st, *base, "--map", back,
                "--out", o_map)
        check(r.returncode == 0, "analyse --map: " + r.stderr)
        if r.returncode == 0:
            d = max_rel_diff(o_map, o_c3d)
            check(d == 0.0, f"mapped C3D differs from C3D by {d}")
        bad_map = os.path.join(tmp, "bad_map.csv")
        with open(bad_map, "w") as f:
            f.write("NOPE,UA1\n")
        r = run("analyse", "--markers", lab_dy, "--static", lab_st, *base, "--map", bad_map,
                "--out", o_map)
        check(r.returncode == 1 and "'NOPE'" in r.stderr and "LAB_" in r.stderr,
              "map naming no label of the file: " + r.stderr)

        # Results to OpenSim.
        if os.path.exists(o_trc):
            rows = read_csv(o_trc)
            for ext, cols, deg in ((".mot", lambda h: h.endswith("_deg"), "yes"),
                                   (".sto", lambda h: h in TORQUES or h.endswith("_Nm"), "no")):
                out = os.path.join(tmp, "res" + ext)
                r = run("convert", "--in", o_trc, "--out", out)
                check(r.returncode == 0, f"convert to {ext}: {r.stderr}")
                if r.returncode != 0:
                    continue
                hdr, labels, data = read_storage(out)
                check(hdr.get("inDegrees") == deg, f"{ext}: inDegrees {hdr.get('inDegrees')}")
                want = [h for h in rows[0].keys() if cols(h)]
                check(labels[1:] == want, f"{ext}: labels {labels[1:]} vs {want}")
                bad = 0
                for rr, dd in zip(rows, data):
                    bad += abs(dd[0] - float(rr["t"])) > 1e-8
                    for j, h in enumerate(want):
                        v = num(rr[h])
                        bad += not ((math.isnan(v) and math.isnan(dd[j + 1])) or
                                    abs(dd[j + 1] - v) <= 1e-9 * max(1.0, abs(v)))
                check(bad == 0 and len(data) == len(rows), f"{ext}: {bad} values differ")

        # Conformance arm-trial through C3D.
        conf = os.environ.get("ARMDYN_CONFORMANCE_DATA")
        if conf:
            # A C3D's events survive C3D -> C3D (BTK sample01: RIC, RHS, RTO).
            ev = os.path.join(tmp, "events.c3d")
            r = run("convert", "--in", os.path.join(conf, "c3d", "btk", "sample01", "Eb015vr.c3d"),
                    "--out", ev)
            check(r.returncode == 0 and "450 frames of 26 markers and 3 events" in r.stdout,
                  "C3D events kept: " + r.stdout + r.stderr)
            with open(ev, "rb") as f:
                hb = f.read(512)
            check(struct.unpack_from("<H", hb, 300)[0] == 3 and hb[396:408] == b"RIC RHS RTO ",
                  "header events of the written C3D")
            check(abs(struct.unpack_from("<f", hb, 308)[0] - 5.40) < 1e-5, "RHS at 5.40 s")
            d = os.path.join(conf, "vectors", "arm-trial")
            ac_st, ac_dy = os.path.join(tmp, "arm_st.c3d"), os.path.join(tmp, "arm_dy.c3d")
            run("convert", "--in", os.path.join(d, "static.trc"), "--out", ac_st)
            run("convert", "--in", os.path.join(d, "dyn.trc"), "--out", ac_dy)
            out = os.path.join(tmp, "arm.csv")
            r = run("analyse", "--markers", ac_dy, "--static", ac_st, *base, "--anthropometry",
                    "paper", "--out", out)
            check(r.returncode == 0, "analyse arm-trial C3D: " + r.stderr)
            if r.returncode == 0:
                got, truth = read_csv(out), read_csv(os.path.join(d, "truth_torques.csv"))
                t_end = float(truth[-1]["t"])
                worst = 0.0
                for name in TORQUES:
                    tv = [float(x[name]) for x in truth]
                    rng = max(tv) - min(tv)
                    e = [(num(g[name]) - float(t[name])) ** 2 for g, t in zip(got, truth)
                         if 0.5 <= float(t["t"]) <= t_end - 0.5 and g["valid"] == "1"]
                    worst = max(worst, 100 * math.sqrt(sum(e) / len(e)) / rng)
                print(f"arm-trial through C3D: worst torque RMS {worst:.4f} % of range")
                check(worst < 0.01, f"arm-trial through C3D: {worst} %")
        else:
            print("SKIP (part): ARMDYN_CONFORMANCE_DATA is not set; arm-trial through C3D")

        # trial import: the lab-labelled C3D files into a session, mapped.
        db = os.path.join(tmp, "store.db")
        r = run("--db", db, "patient", "add", "--name", "Ivo Import", "--birth", "1970-01-02",
                "--sex", "M", "--mass", "65", "--height", "1.74")
        check(r.returncode == 0, "patient add: " + r.stderr)
        r = run("--db", db, "session", "add", "--patient", r.stdout.strip(), "--date",
                "2024-01-01")
        sid = r.stdout.strip()
        ids = {}
        for kind, f in (("static", lab_st), ("dynamic", lab_dy)):
            r = run("--db", db, "trial", "import", "--session", sid, "--kind", kind, "--markers",
                    f, "--map", back, "--label", kind + " import")
            check(r.returncode == 0 and r.stdout.strip().isdigit(), f"import {kind}: {r.stderr}")
            ids[kind] = r.stdout.strip()
        con = sqlite3.connect(db)
        rows = con.execute("SELECT t.kind, t.frame_count, m.source_format, m.rate_hz,"
                           " (SELECT count(*) FROM trial_marker_tracks k WHERE"
                           "  k.trial_id = t.id) FROM trials t JOIN trial_markers m"
                           " ON m.trial_id = t.id ORDER BY t.id").fetchall()
        with open(dy) as f:
            n_dyn = int(f.read().split("\n")[2].split("\t")[2])
        check(len(rows) == 2 and rows[0][0] == "static" and rows[1][1] == n_dyn and
              rows[1][2] == "c3d" and rows[1][4] == len(trc_labels(dy)),
              f"stored trials: {rows}")
        pairs = con.execute("SELECT name_in_file, label FROM trial_marker_tracks WHERE"
                            " trial_id = ? ORDER BY marker_index", (ids["dynamic"],)).fetchall()
        check(pairs == [("LAB_" + n, n) for n in trc_labels(dy)], f"names: {pairs[:3]}")
        con.close()
        r = run("--db", db, "trial", "import", "--session", sid, "--kind", "moving",
                "--markers", lab_dy)
        check(r.returncode == 2 and "moving" in r.stderr, "import bad kind: " + r.stderr)
        r = run("--db", db, "trial", "import", "--session", sid, "--kind", "static",
                "--markers", os.path.join(tmp, "none.c3d"))
        check(r.returncode == 1 and "none.c3d" in r.stderr, "import missing file: " + r.stderr)
        r = run("--db", db, "trial", "import", "--session", sid, "--kind", "static",
                "--markers", lab_dy, "--map", bad_map)
        check(r.returncode == 1 and "'NOPE'" in r.stderr, "import bad map: " + r.stderr)

        # Errors.
        r = run("convert", "--in", dy, "--out", os.path.join(tmp, "x.xyz"))
        check(r.returncode == 2 and ".c3d or .trc" in r.stderr, "bad extension: " + r.stderr)
        r = run("convert", "--in", os.path.join(tmp, "none.c3d"), "--out", "x.trc")
        check(r.returncode == 1 and "none.c3d" in r.stderr, "missing input: " + r.stderr)
        cut = os.path.join(tmp, "cut.c3d")
        with open(dy_c3d, "rb") as f, open(cut, "wb") as g:
            g.write(f.read(2000))
        r = run("convert", "--in", cut, "--out", os.path.join(tmp, "cut.trc"))
        check(r.returncode == 1 and "cut.c3d" in r.stderr and "C3D data section" in r.stderr,
              "truncated C3D: " + r.stderr)
        semi = os.path.join(tmp, "semi.trc")
        with open(dy) as f, open(semi, "w") as g:
            g.write(f.read().replace("\t", ";"))
        r = run("analyse", "--markers", semi, "--static", st, *base, "--out", o_map)
        check(r.returncode == 1 and "';'" in r.stderr and "semi.trc" in r.stderr,
              "semicolon TRC: " + r.stderr)
    finally:
        shutil.rmtree(tmp)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main())
