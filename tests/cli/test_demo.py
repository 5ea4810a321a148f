#!/usr/bin/env python3
"""armdyn-cli demo: runs the worked example and checks its numbers against a
hand calculation made here from the paper's Table II.

At the top of the lift-and-lower (arm horizontal forward, forearm and hand
vertical, at rest) the trunk must hold
    M = g (m1 a1 + (m2 + m3) L1) = 9.81 (1.85 * 0.118 + 1.44 * 0.269) N·m
about the lateral axis, and nothing at the elbow. The movement is slow, so
the peak shoulder flexion moment is that static moment projected on the
arm's flexion axis (rolled by 90° − α = −5°): M cos 5° ≤ peak ≤ M.
The demo must also be quick (< 1 s) and reject unknown options (status 2).

usage: test_demo.py CLI
"""
import math
import re
import subprocess
import sys
import time

from cli_util import Checks

cli = sys.argv[1]
check = Checks()


def number(pattern, text):
    m = re.search(pattern, text)
    check(m is not None, "output has " + pattern)
    return float(m.group(1)) if m else float("nan")


start = time.monotonic()
run = subprocess.run([cli, "demo"], capture_output=True, text=True)
elapsed = time.monotonic() - start
check(run.returncode == 0, "demo exits 0 (%d: %s)" % (run.returncode, run.stderr))
check(elapsed < 1.0, "demo runs in %.2f s < 1 s" % elapsed)
out = run.stdout

# Table II as the paper prints it.
m1, a1, b1 = 1.85, 0.118, 0.151
m2, m3 = 1.05, 0.39
L1 = a1 + b1
g = 9.81
M = g * (m1 * a1 + (m2 + m3) * L1)
roll = math.radians(5.0)

peak = number(r"peak shoulder flexion moment: ([-+0-9.]+) N·m", out)
lateral = number(r"shoulder moment of ([-+0-9.]+) N·m about the lateral axis", out)
elbow_top = number(r"and ([-+0-9.]+) N·m\s+at the elbow", out)
check(abs(lateral - M) <= 1.5e-3, "static shoulder moment %.4f vs hand calculation %.4f N·m" % (lateral, M))
check(abs(elbow_top) <= 1e-3, "elbow moment at the top %.4f N·m is zero" % elbow_top)
check(M * math.cos(roll) - 1.5e-3 <= peak <= M + 1.5e-3,
      "peak shoulder flexion %.4f N·m within [M cos 5°, M] = [%.4f, %.4f]" % (peak, M * math.cos(roll), M))
check("1 arm" in out and "0.118" in out and "1.400e-02" in out, "the model table is printed")
for name in ["T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"]:
    check(re.search(name + r"\s+[-+0-9.]+ N·m at t = [0-9.]+ s", out) is not None, "peak of " + name)
check("0 frames flagged" in out, "no near-singular frame in the lift-and-lower")

bad = subprocess.run([cli, "demo", "--bogus"], capture_output=True, text=True)
check(bad.returncode == 2, "unknown option exits 2 (got %d)" % bad.returncode)
check("armdyn-cli demo:" in bad.stderr, "usage error names the command")

print("demo: peak shoulder flexion %.3f N·m, static hand calculation %.3f N·m, %.3f s" % (peak, M, elapsed))
check.finish()
