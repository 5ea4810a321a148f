"""Helpers shared by the CLI tests (tests/cli/test_*.py): the tally of
checks, running armdyn-cli, reading the CSV and PGM/PPM files it writes, and
the names of the torque columns. Test support only: nothing here computes a value a
test compares against (the truths stay in each test)."""
import csv
import subprocess
import sys

# The torque columns of analyse's CSV, in the paper's order.
TORQUES = ["T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"]


class Checks:
    """check(cond, what) counts a check and prints what failed; summary()
    prints the tally and returns the exit status (1 when a check failed or
    none ran); finish() exits with it."""

    def __init__(self):
        self.checks = 0
        self.failures = 0

    def __call__(self, cond, what):
        self.checks += 1
        if not cond:
            self.failures += 1
            print("FAIL:", what)

    def summary(self):
        print(f"{self.checks} checks, {self.failures} failed")
        return 1 if self.failures or not self.checks else 0

    def finish(self):
        sys.exit(self.summary())


def cli_runner(cli):
    """run(*args, env=None): armdyn-cli with those arguments, output captured
    as text (a subprocess.CompletedProcess)."""
    def run(*args, env=None):
        return subprocess.run([cli, *args], capture_output=True, text=True, env=env)
    return run


def read_csv(path):
    """The rows of a CSV file with a header line, as dicts; lines starting
    with '#' (analyse's comments) are passed over."""
    with open(path, newline="") as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def read_pnm(path):
    """(magic, width, height, pixel bytes) of a binary PGM (P5) or PPM (P6)
    file with a one-byte maxval, such as `video frame` and ffmpeg write."""
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    pos += 1
    return fields[0], int(fields[1]), int(fields[2]), data[pos:]


# ---- TRC files edited by the tests (tab-separated, as armdyn-cli writes) ----

def read_trc(path):
    """(lines, marker names, data rows split at tabs) of a TRC file."""
    with open(path) as f:
        lines = [l.rstrip("\r\n") for l in f]
    names = [n for n in lines[3].split("\t")[2:] if n]
    rows = [l.split("\t") for l in lines[6:] if l.strip()]
    return lines, names, rows


def write_trc(path, lines, names, rows):
    """Writes what read_trc gave, with the marker names and rows changed."""
    keys = lines[1].split("\t")
    vals = lines[2].split("\t")
    vals[keys.index("NumMarkers")] = str(len(names))
    out = [lines[0], lines[1], "\t".join(vals),
           "Frame#\tTime\t" + "\t".join(n + "\t\t" for n in names),
           "\t\t" + "\t".join(f"X{k + 1}\tY{k + 1}\tZ{k + 1}" for k in range(len(names))), ""]
    out += ["\t".join(r) for r in rows]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    n = sum(x * x for x in a) ** 0.5
    return [x / n for x in a]


def rigid_point(rows_point, names, offset_mm):
    """A point fixed to three markers (names[0..2], their coordinates by
    rows_point(name)): names[0] + offset along e1 (to names[1]), e2 and n
    (normal to the three), in the file's units."""
    p = [rows_point(n) for n in names]
    e1 = unit(sub(p[1], p[0]))
    n = unit(cross(e1, sub(p[2], p[0])))
    e2 = cross(n, e1)
    return [p[0][i] + offset_mm[0] * e1[i] + offset_mm[1] * e2[i] + offset_mm[2] * n[i]
            for i in range(3)]
