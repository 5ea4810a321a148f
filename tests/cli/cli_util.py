"""Helpers shared by the CLI tests (tests/cli/test_*.py): the tally of
checks, running armdyn-cli, reading the CSV files it writes, and the names
of the torque columns. Test support only: nothing here computes a value a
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
