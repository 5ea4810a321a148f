#!/usr/bin/python3
"""The Analyse button end to end on the real window: the demo session
(cameras calibrated, static and dynamic trials digitised in the store) is
analysed by a real click on Analyse in the header bar; the analysis is then
in the store, and its torques equal those of the command-line chain on the
same stored points (`armdyn-cli reconstruct --trial` for both trials, then
`armdyn-cli analyse`) — an independent path: the CLI reconstructs through
its own code and a TRC file. The analysis stored by the window also holds
the metrics' figures (movement time, time to peak, speed peaks, SPARC,
workspace volume, reach) equal to those of the CLI's `--summary` S.json on
the same points. Then the Results cursor and the digitiser's frame, both
ways, in the window: a click in the moments plot moves the digitiser to
frame round(t × rate); → in the digitiser moves the cursor to frame / rate.
Screenshot analyse.png (analyse-it.png; analyse-it_IT.png on the real
Italian locale, it_IT.UTF-8, whose numbers must be stored the same).

usage: e2e-analyse.py ARMDYN ARMDYN_CLI DB_PROBE [it|it_IT]   (exit 77 = skipped)
"""
import csv
import json
import math
import os
import re
import sqlite3
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, run, skip, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402

e2e.require_desktop()
e2e.wait_for_bus()
tree = e2e.dogtail()
e2e.timeout = 30

app_path, cli, probe = sys.argv[1:4]
lang = sys.argv[4] if len(sys.argv) > 4 else ""
italian = lang in ("it", "it_IT")
real_locale = lang == "it_IT"  # it_IT.UTF-8: a decimal comma in LC_NUMERIC
tmp = e2e.private_dirs()
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "analyse-failed.png")
db = os.path.join(tmp, "demo.db")

run(probe, "demo", db)
trials = [l.split("|") for l in run(probe, "trials", db, "1").splitlines()]
static_id = [t[0] for t in trials if t[1] == "static"][0]
dynamic_id = [t[0] for t in trials if t[1] == "dynamic"][0]
if any(t[3] != "0" for t in trials):
    skip("the demo session already holds an analysis")

env = dict(os.environ)
# The bands' Monte Carlo with 20 samples instead of 200 (ARMDYN_UNC_SAMPLES):
# this test checks the torques; db-analysis-bands checks the window's bands,
# e2e-whole the whole Analyse at its real cost.
env["ARMDYN_UNC_SAMPLES"] = "20"
if italian:
    env["LANGUAGE"] = "it"
if real_locale:
    e2e.italian_locale(env)
e2e.forget_stale_bus()  # the application finds the live bus
proc = subprocess.Popen([app_path, "--db", db], env=env)
e2e.procs.append(proc)

app = wait_for(lambda: tree.root.application("armdyn"), "the application on the AT-SPI bus")
win = wait_for(lambda: app.child(roleName="frame", retry=False), "the window")
e2e.place_window()
# The first session (10 March 2025) is the oldest: the last row.
e2e.open_session(win, "Demo Giulia Ferrari", ["2025"])


def show_step(prefix, png):
    """Selects the step's row in the sidebar (keyboard), waits until it is
    shown, and takes a screenshot."""
    e2e.show_step(win, prefix)
    xdo("mousemove", 1590, 990)
    time.sleep(1.0)  # for the screenshot only: the cube video opens, the videos are checked
    e2e.shoot(os.path.join(artefacts, png))


suffix = "-" + lang if lang else ""
show_step("Calibration" if not italian else "Calibrazione", "window-calibration%s.png" % suffix)
show_step("Static trial" if not italian else "Prova statica", "window-static%s.png" % suffix)
show_step("Dynamic trials" if not italian else "Prove dinamiche", "window-dynamic%s.png" % suffix)
button = wait_for(lambda: win.child(name="Analyse" if not italian else "Analizza",
                                    roleName="push button", retry=False), "the Analyse button")
wait_for(lambda: button.sensitive, "Analyse to become sensitive")


def analysed():
    rows = [l.split("|") for l in run(probe, "trials", db, "1").splitlines()]
    return [t[3] for t in rows if t[0] == dynamic_id] == ["1"]


# Analyse is insensitive while its job runs: a click that started nothing
# (fallen on a screen still moving) is repeated, one that did is not.
t0 = time.time()
e2e.click_until(lambda: button, "the Analyse button",
                lambda: not button.sensitive or analysed(), "the analysis to start")

wait_for(analysed, "the analysis in the store", 60)
step = "Analysis" if not italian else "Analisi"
wait_for(lambda: [r for r in e2e.list_items(win)
                  if (r.name or "").startswith(step + ":") and r.selected],
         "the Analysis step shown", 10)
elapsed = time.time() - t0
time.sleep(0.5)
e2e.shoot(os.path.join(artefacts, "analyse%s.png" % suffix))

# The Results cursor and the digitiser's frame move together (issue 13,
# ui/shell/ad-cursor-link.c): the trial opened in the digitiser; a real
# click in the moments plot → the digitiser shows frame round(t × rate) of
# the plot's cursor t (its accessible description says where it is); →
# in the digitiser → the cursor at frame / rate.
con = sqlite3.connect(db)
rate, n_frames = con.execute("SELECT frame_rate_hz, frame_count FROM trials WHERE id = ?",
                             (int(dynamic_id),)).fetchone()
con.close()
cursor_re = re.compile(r"([0-9]+[.,][0-9]+) s")
frame_re = re.compile(r"^(?:Frame|Fotogramma) ([0-9]+) (?:of|di) ([0-9]+)$")


def frame_shown():
    labels = [l for l in win.findChildren(lambda n: n.roleName == "label" and n.showing)
              if frame_re.match(l.name or "")]
    return int(frame_re.match(labels[0].name).group(1)) - 1 if labels else None


def plot_cursor(plot):
    m = cursor_re.search(plot.description or "")
    return float(m.group(1).replace(",", ".")) if m else None


show_step("Dynamic trials" if not italian else "Prove dinamiche", "window-dynamic2%s.png" % suffix)
digitise = wait_for(lambda: [b for b in win.findChildren(lambda n: n.roleName == "push button")
                             if (b.name or "").startswith("Digitise " if not italian
                                                          else "Digitalizza ")][-1],
                    "the dynamic trial's Digitise button")
digitise.grabFocus()
xdo("key", "Return")
wait_for(lambda: frame_shown() == 0, "the digitiser on frame 1", 20)
show_step(step, "window-results-cursor%s.png" % suffix)
plot = wait_for(lambda: win.child(name="Net joint moments plot" if not italian
                                  else "Grafico dei momenti articolari netti", retry=False),
                "the moments plot")
if plot_cursor(plot) != 0.0:
    fail("opening the trial in the digitiser (frame 1) did not put the cursor at 0 s: %r"
         % plot.description)
t_click = e2e.click_until(lambda: plot, "the moments plot", lambda: plot_cursor(plot) or None,
                          "the cursor moved by the click", seconds=20, at=(0.55, 0.35))
want = round(t_click * rate)
show_step("Dynamic trials" if not italian else "Prove dinamiche", "window-digitiser-linked%s.png" % suffix)
got = wait_for(lambda: frame_shown(), "the digitiser's frame label", 10)
# The description rounds t to 1 ms: at most 0.001 × rate frames off.
if abs(got - t_click * rate) > 0.5 + 1e-3 * rate:
    fail("cursor at %.3f s (%.0f Hz) → the digitiser shows frame %d, want %d"
         % (t_click, rate, got, want))
xdo("mousemove", 1590, 990)
xdo("key", "Right")
wait_for(lambda: frame_shown() == got + 1, "→ to move the digitiser a frame", 5)
show_step(step, "window-results-cursor2%s.png" % suffix)
t_back = wait_for(lambda: plot_cursor(plot), "the plot's cursor", 5)
if abs(t_back - (got + 1) / rate) > 6e-4:
    fail("digitiser on frame %d (%.0f Hz) → cursor at %.3f s, want %.4f s"
         % (got + 2, rate, t_back, (got + 1) / rate))
print("ok: cursor %.3f s → digitiser frame %d; → frame %d → cursor %.3f s (%.0f Hz)"
      % (t_click, got + 1, got + 2, t_back, rate))
proc.terminate()
proc.wait(10)

trials = [l.split("|") for l in run(probe, "trials", db, "1").splitlines()]
if [t[3] for t in trials if t[0] == dynamic_id] != ["1"]:
    fail("expected one analysis of the dynamic trial in the store, got %s" % trials)
# The analysis's parameters (options, model, lab checks, uncertainty) are
# text the CLI reads back: numbers with a decimal point in every locale (on
# it_IT.UTF-8 the window once stored "--height=1,6599…" and "model=1,736 …").
params = sqlite3.connect(db).execute(
    "SELECT parameters FROM analyses WHERE trial_id = ?", (int(dynamic_id),)).fetchone()[0]
comma = re.search(r"[0-9],[0-9]", params)
if comma or "--height=1.6" not in params or "model=" not in params:
    fail("the stored parameters are not in the C notation: %r" % params[:400])
print("ok: the stored parameters use a decimal point (%d lines)" % len(params.splitlines()))
if italian and not real_locale:
    # The analysis does not depend on the language of the window: the
    # English run compares its numbers with the CLI chain's (and so does
    # the run on it_IT.UTF-8, where a printf or strtod of the window's
    # process would see a decimal comma).
    print("ok: analysed through the Analyse button in %.1f s (Italian window)" % elapsed)
    sys.exit(0)

# The CLI chain on the same stored points.
s_trc, d_trc, out, summary = (os.path.join(tmp, n)
                              for n in ("static.trc", "dynamic.trc", "torques.csv", "S.json"))
run(cli, "--db", db, "reconstruct", "--trial", static_id, "--out", s_trc)
run(cli, "--db", db, "reconstruct", "--trial", dynamic_id, "--out", d_trc)
run(cli, "analyse", "--markers", d_trc, "--static", s_trc, "--mass", "62", "--height", "1.66",
    "--sex", "female", "--side", "right", "--out", out, "--summary", summary)
rows = list(csv.DictReader(open(out)))
worst = 0.0
for name in ("T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"):
    stored = [float(x) for x in run(probe, "series", db, dynamic_id, name).split()]
    ref = [float(r[name]) if r[name] else float("nan") for r in rows]
    if len(stored) != len(ref):
        fail("%s: %d stored samples, %d from the CLI" % (name, len(stored), len(ref)))
    finite = [(a, b) for a, b in zip(stored, ref) if not (math.isnan(a) and math.isnan(b))]
    if any(math.isnan(a) != math.isnan(b) for a, b in finite):
        fail("%s: the valid frames differ" % name)
    span = max(b for a, b in finite) - min(b for a, b in finite)
    # The CLI's markers go through a TRC file (mm with a few decimals): the
    # two paths differ by that rounding only, far below 0.1 % of the range.
    for k, (a, b) in enumerate(finite):
        worst = max(worst, abs(a - b) / max(span, 1e-9))
        if abs(a - b) > 1e-3 * max(span, 1.0):
            fail("%s frame %d: stored %.9g N·m, CLI %.9g N·m (range %.3g)" % (name, k, a, b, span))

# The metrics' figures the window stored (db ad_analysis_record_from_run)
# against the CLI's summary of the same points (issue 13: one computation
# for both). Tolerances cover the TRC file's rounding of the markers.
with open(summary) as f:
    sj = json.load(f)
con = sqlite3.connect(db)
peaks = {n: v for n, v in con.execute(
    "SELECT p.name, p.value FROM analysis_peaks p JOIN analyses a ON a.id = p.analysis_id "
    "WHERE a.trial_id = ?", (int(dynamic_id),))}
con.close()
expect = [("movement time", sj["movement_time_s"], 2e-3),
          ("time to peak hand speed", sj["time_to_peak_speed_s"], 2e-3),
          ("hand speed peaks", sj["n_speed_peaks"], 0),
          ("SPARC smoothness", sj["sparc"], 1e-2 * abs(sj["sparc"] or 1)),
          ("workspace volume", sj["workspace_volume_cm3"] * 1e-6, 1e-2 * sj["workspace_volume_cm3"] * 1e-6),
          ("reach max", sj["reach_max_m"], 1e-3)]
for name, ref, tol in expect:
    if ref is None:
        fail("the CLI summary has no %s" % name)
    if name not in peaks:
        fail("the analysis stored by the window has no '%s' (has %s)" % (name, sorted(peaks)))
    if abs(peaks[name] - ref) > tol:
        fail("%s: stored by the window %.9g, CLI summary %.9g" % (name, peaks[name], ref))
print("ok: analysed through the Analyse button in %.1f s; 7 torques equal to the CLI chain's "
      "(largest difference %.2g of the range); movement time %.3f s, SPARC %.3f, workspace "
      "%.0f cm3 as the CLI's summary" % (elapsed, worst, peaks["movement time"],
                                       peaks["SPARC smoothness"], peaks["workspace volume"] * 1e6))
