"""e2e_whole_steps.py — e2e-whole.py's steps, one function each, in the
walk's order: the new session, the calibration, the two trials added, a
trial digitised, Analyse, the report exported and read, and the CLI chain
the stored torques are compared with. e2e-whole.py runs them and prints
the figures.

`w` is the walk's state (e2e-whole.py): the application and its window on
the bus (app, win) and its X window (wid), db-probe, the CLI and the store
(probe, cli, db), the session, the counts of clicks and keys, key(),
click_at(), shot(), step_done(), store_rows(), the private and artefacts
folders (tmp, artefacts, shots) and the application's process (proc).
"""
import csv
import math
import os
import re
import time

import e2e_util as e2e
from e2e_util import fail, run, wait_for, xdo
from e2e_words import T, number
import e2e_recording as recording
import e2e_technician as technician

CUBE_FRAME = 10  # the cube frame chosen on each card (the card opens on frame 0)


# ---------------------------------------------------------------- 0. the session
def new_session(w):
    """A new session of the demo patient (New Session, Ctrl+Shift+N on her
    page), whose every step works on the two recordings cam1.mp4 and
    cam2.mp4; sets w.session."""
    win = w.win
    t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
    before = {r[0] for r in w.store_rows("SELECT id FROM sessions")}
    patient = wait_for(lambda: win.child(name="Demo Giulia Ferrari", roleName="table cell",
                                         retry=False), "the demo patient in the list")
    w.shot("00-patients")
    e2e.activate(patient)
    days = ("2025-09-22", "22/09/2025")  # (ISO; the Italian window's day)
    wait_for(lambda: [r for r in e2e.list_items(win) if any(d in (r.name or "") for d in days)],
             "the patient's sessions")
    w.shot("00-patient")
    xdo("windowfocus", "--sync", w.wid)
    w.key("ctrl+shift+n")
    wait_for(lambda: e2e.x_windows("--name", "^%s$" % T("New Session")), "the New Session dialog")
    time.sleep(0.5)
    xdo("type", "--delay", "15", "whole session from one recording per camera")
    w.counts["keys"] += 1
    w.key("Return")
    w.session = wait_for(lambda: [i for (i,) in w.store_rows("SELECT id FROM sessions")
                                  if i not in before], "the new session in the store")[0]
    wait_for(lambda: [r for r in e2e.list_items(win)
                      if (r.name or "").startswith(T("Calibration") + ":")],
             "the new session's steps")
    w.shot("01-session")
    w.step_done("new session", t0, c0, k0)


# ---------------------------------------------------------------- 1. calibration
def calibrate(w):
    """Each camera's recording chosen in the file chooser (its name typed,
    as a technician whose chooser preselects the cube take's own file
    does), the cube's frame chosen on the card's frame number, then each
    point. Sets w.takes, w.truth (the recordings' takes and truth) and
    w.cal (db-probe calib's rows)."""
    win = w.win
    t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
    e2e.show_step(win, T("Calibration"))
    wait_for(lambda: win.child(name=T("Camera %d cube frame") % 1, retry=False),
             "the calibration cards")
    w.takes, w.truth = recording.recordings(w.videos)
    for c in (1, 2):
        recording.choose_file(w, lambda: win.child(name=T("Choose the cube video of camera %d") % c,
                                                   roleName="push button", retry=False),
                              T("Choose the Cube Video"), "cam%d.mp4" % c, "camera %d's card" % c)
        wait_for(lambda: c - 1 in recording.drafts(w) and
                 recording.drafts(w)[c - 1][0].endswith("/cam%d.mp4" % c),
                 "camera %d's recording in the store" % c)
        spin = wait_for(lambda: [n for n in win.findChildren(
            lambda n: n.name == T("Cube frame number") and n.showing)][c - 1],
            "camera %d's cube frame number" % c)
        spin.grabFocus()
        w.key("ctrl+a")
        xdo("type", "--delay", "15", str(CUBE_FRAME))
        w.counts["keys"] += 1
        w.key("Tab")
        # (stored with the first point placed on it)
        wait_for(lambda: int(spin.queryValue().currentValue) == CUBE_FRAME,
                 "camera %d's cube frame %d" % (c, CUBE_FRAME))
    w.shot("02-cube-frames")

    rings, cal_wait = [0, 0], 0.0  # rings accepted, of them undone and clicked; the card's answers
    for c in (1, 2):
        got = recording.place_points(w, c, w.truth[c - 1][CUBE_FRAME], CUBE_FRAME)
        rings = [rings[0] + got[0], rings[1] + got[1]]
        cal_wait += got[2]
    xdo("mousemove", 5, 995)
    w.cal = [l.split("|") for l in run(w.probe, "calib", w.db, str(w.session)).splitlines()
             if l.startswith("camera")]
    if len(w.cal) != 2:
        fail("after the clicks the store holds %d calibrated cameras for the session"
             % len(w.cal))
    e3d = float(w.cal[0][8])
    print("calibration on cam1.mp4/cam2.mp4 frame %d: 3D error %.2f mm, RMS %s / %s px; %d rings "
          "accepted by Enter (%d of them undone and clicked)"
          % (CUBE_FRAME, e3d, w.cal[0][7], w.cal[1][7], rings[0], rings[1]))
    if not e3d < 5.0:
        fail("3D error %.2f mm with the true points clicked or accepted" % e3d)
    w.shot("03-calibrated")
    w.step_done("calibration", t0, c0, k0, cal_wait)


# ---------------------------------------------------------------- 1b. the trials
def add_trials(w):
    """Each trial added from the two recordings: Find from the Sound for
    the offset, First and Last chosen on the preview (its frame number
    typed, Set as First / Set as Last): the frames the first session's
    trial of that kind has in its take, so that its points are the
    technician's reference. Sets w.trial_ids {kind: id}."""
    w.trial_ids = {}
    for kind, step, label in (("static", T("Static trial"), "static, arm hanging"),
                              ("dynamic", T("Dynamic trials"), "lift forward to horizontal")):
        t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
        w.trial_ids[kind] = recording.add_trial(w, w.takes, kind, step, label)
        w.shot("04-%s-added" % kind)
        w.step_done("add the %s trial" % kind, t0, c0, k0)


# ---------------------------------------------------------------- 2. digitising
def digitise(w, kind, step, deadline):
    """The trial of that kind digitised by bench-digitiser's technician
    (e2e_technician.py); the stored measured points checked against the
    reference. Returns the trial's id; for the static trial sets
    w.static_full (its frames holding every marker in both cameras)."""
    win = w.win
    size = (int(w.cal[0][2]), int(w.cal[0][3]))
    t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
    first_trial = e2e.probe_trials(w.probe, w.db, kind, sessions=(1,))[1]
    ref = e2e.probe_points(w.probe, w.db, first_trial[0])
    trial, nf = w.trial_ids[kind], first_trial[1]
    frame_re = technician.frame_re()
    e2e.show_step(win, step)
    e2e.click_until(lambda: [b for b in win.findChildren(
        lambda n: n.roleName == "push button" and n.showing)
        if (b.name or "").startswith(T("Digitise %s").split("%")[0])][0],
        "the trial's Digitise button",
        lambda: [n for n in win.findChildren(lambda n: n.roleName == "label" and n.showing)
                 if frame_re.match(n.name or "")], "the digitiser", seconds=40)
    w.counts["clicks"] += 1
    xdo("windowfocus", "--sync", w.wid)
    w.shot("05-%s-opened" % kind)
    tech = technician.Technician(win, w.probe, w.db, trial, nf, ref, size, w.counts,
                                 debug=bool(os.environ.get("E2E_WHOLE_DEBUG")))
    pts, unsure = tech.digitise(kind, deadline, t0)
    tech.close()
    w.step_done("%s trial (%d tracking runs, %d reviews, %d store reads after a review, %d "
                "snapped clicks undone and Shift+clicked, %d hidden markers placed)"
                % (kind, tech.runs, tech.reviews, tech.rereads, tech.unsnapped, tech.estimated),
                t0, c0, k0, tech.job_s)
    if unsure:
        fail("%s trial: %d positions still to review" % (kind, len(unsure)))
    # Against the virtual lab's truth (the takes' <video>-truth.csv, at the
    # recording's frame: trial frame + the trial's first frame in it): every
    # measured point.
    # (the markers of the first session's trial: the same protocol, and the
    # new session's dynamic trial has none before it is digitised)
    labels = {int(x.split(":")[0]): x.split(":")[1]
              for x in [l for l in run(w.probe, "trial-markers", w.db, "1").splitlines()
                        if l.split("|")[1] == str(first_trial[0])][0].split("|")[5].split(",")}
    truth = {}
    for line in run(w.probe, "videos", w.db, str(trial)).splitlines():
        _, c, offset, path = line.split("|", 3)
        if not path.endswith("/cam%d.mp4" % (int(c) + 1)):
            fail("%s trial: camera %d's video is %s, not the recording" % (kind, int(c) + 1, path))
        for f, by_name in w.truth[int(c)].items():
            for name, t in by_name.items():
                truth[(int(c), name, f - int(offset))] = t
    off = sorted(((math.hypot(x[0] - t[0], x[1] - t[1]), k, x[2]) for k, x in pts.items()
                  if not x[3] for t in [truth.get((k[0], labels[k[1]], k[2]))] if t and t[2]),
                 reverse=True)
    rms = math.sqrt(sum(d * d for d, _, _ in off) / len(off))
    print("%s trial: %d points stored, %d of them measured and visible: RMS %.2f px from the "
          "virtual lab's truth, the farthest %.2f px; %d more than 3 px off%s"
          % (kind, len(pts), len(off), rms, off[0][0], sum(d > 3.0 for d, _, _ in off),
             "".join("\n  %.2f px: camera %d, %s, frame %d (%s)"
                     % (d, k[0] + 1, labels[k[1]], k[2] + 1, src)
                     for d, k, src in off if d > 3.0)))
    if off[0][0] > 3.0:
        fail("%s trial: a stored point is %.2f px from the truth" % (kind, off[0][0]))
    if kind == "static":
        # H holds the markers placed by hand where the arm hides them (ELM,
        # WRU, MC5 in camera 2) too: the frames where every marker placed
        # on frame 1 has a point in both cameras are the static posture
        # analysed (one frame on the code before: the report warned).
        placed = {k for (c, k, f) in pts if f == 0}
        full = sum(all((c, k, f) in pts for c in (0, 1) for k in placed) for f in range(nf))
        print("static trial: %d of its %d frames hold every marker placed on frame 1 in both "
              "cameras" % (full, nf))
        w.static_full = full
    e2e.shoot(os.path.join(w.artefacts, "whole-%s.png" % kind))
    w.shot("05-%s-digitised" % kind)
    return trial


# ---------------------------------------------------------------- 3. Analyse
def analyse(w, dynamic_id):
    """Analyse pressed in the header bar, the analysis awaited in the store
    and the Analysis step shown."""
    win = w.win
    t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
    e2e.show_step(win, T("Dynamic trials"))
    button = wait_for(lambda: win.child(name=T("_Analyse"), roleName="push button", retry=False),
                      "the Analyse button")
    wait_for(lambda: button.sensitive, "Analyse to become sensitive")

    def analysed():
        rows = [l.split("|") for l in run(w.probe, "trials", w.db, str(w.session)).splitlines()]
        return [t[3] for t in rows if t[0] == str(dynamic_id)] == ["1"]

    e2e.click_until(lambda: button, "the Analyse button",
                    lambda: not button.sensitive or analysed(), "the analysis to start")
    w.counts["clicks"] += 1
    wait_for(analysed, "the analysis in the store", 120)
    wait_for(lambda: [r for r in e2e.list_items(win)
                      if (r.name or "").startswith(T("Analysis") + ":") and r.selected],
             "the Analysis step shown", 20)
    w.step_done("analyse", t0, c0, k0)
    xdo("mousemove", 1590, 990)
    e2e.shoot(os.path.join(w.artefacts, "whole.png"))
    w.shot("06-analysis")


# ---------------------------------------------------------------- 4. the report
def export_report(w):
    """Export PDF… on the Report step, the file named in the save dialog by
    keys; then the application ended (its CPU time in w.app_cpu). Returns
    the PDF's path."""
    win = w.win
    t0, c0, k0 = time.time(), w.counts["clicks"], w.counts["keys"]
    e2e.show_step(win, T("Report"))
    export = wait_for(lambda: win.child(name=T("Export the report as PDF"), roleName="push button",
                                        retry=False), "the Report step's Export PDF… button")
    wait_for(lambda: export.sensitive, "the report's pages (Export PDF… sensitive)", 60)
    time.sleep(1.0)  # the step's cross-fade over (the screenshot caught the Results under the pages)
    e2e.shoot(os.path.join(w.artefacts, "whole-report.png"))
    w.shot("07-report")
    title = T("Export the Report")
    e2e.click_until(lambda: export, "Export PDF…", lambda: e2e.x_windows("--name", title),
                    "the export dialog")
    w.counts["clicks"] += 1
    dialog = wait_for(lambda: w.app.child(name=title, retry=False), "the export dialog on the bus")
    e2e.steady(dialog)
    pdf = os.path.join(w.tmp, "report.pdf")
    xdo("key", "ctrl+a")
    xdo("type", "--delay", "15", pdf)
    xdo("key", "Return")
    w.counts["keys"] += len(pdf) + 2
    wait_for(lambda: not e2e.x_windows("--name", title), "the export dialog to close", 30)
    wait_for(lambda: [n for n in win.findChildren(lambda n: n.roleName == "label" and n.showing)
                      if (n.name or "") == T("Report exported to %s") % "report.pdf"],
             "\"%s\"" % (T("Report exported to %s") % "report.pdf"), 60)
    w.step_done("report", t0, c0, k0)
    with open("/proc/%d/stat" % w.proc.pid) as f:  # utime, stime: fields 14, 15 after the name
        w.app_cpu = sum(int(x) for x in f.read().rsplit(")", 1)[1].split()[11:13]) / os.sysconf(
            "SC_CLK_TCK")
    w.proc.terminate()
    w.proc.wait(10)
    return pdf


def check_report(w, pdf):
    """The exported PDF: pdfinfo's pages, pdftotext's patient name and
    torque table, no short-static-trial warning; its pages as PNG in
    w.shots."""
    info = run("pdfinfo", pdf)
    pages = int(re.search(r"^Pages:\s+([0-9]+)", info, re.M).group(1))
    text = " ".join(run("pdftotext", pdf, "-").split())
    for want in ("Demo Giulia Ferrari", T("Peak values"), T("Torque component"),
                 T("Elbow flexion–extension torque (T12y1)")):
        if want not in text:
            fail("the exported report (%d pages) does not say \"%s\"" % (pages, want))
    if pages < 1:
        fail("the exported report has no page")
    short = re.split(r"%\S", T("%s: the static trial is %s s long (%d frames), under the %.0f s "
                               "advised: its noise turns the arm's axes, which moves some of the "
                               "abduction moment into shoulder flexion. Record the static posture "
                               "for at least %.0f s."))[1].strip(" :")  # "the static trial is"
    if short in text:
        fail("the exported report warns that the static trial is short (%d frames with every "
             "marker): \"%s\"" % (w.static_full, text[text.find(short) - 40:][:160]))
    print("report: %s, %d pages, with the patient's name and the torque table" % (pdf, pages))
    if w.shots:  # every page, to look at
        run("pdftoppm", "-png", "-r", "60", pdf, os.path.join(w.shots, "08-report-page"))


# ---------------------------------------------------------------- 5. the CLI chain
def cli_chain(w, static_id, dynamic_id):
    """The stored analysis' torques against the CLI chain's on the points
    the store holds (`armdyn-cli reconstruct --trial` ×2 + `analyse`)."""
    s_trc, d_trc, out = (os.path.join(w.tmp, n) for n in ("static.trc", "dynamic.trc",
                                                            "torques.csv"))
    run(w.cli, "--db", w.db, "reconstruct", "--trial", str(static_id), "--out", s_trc)
    run(w.cli, "--db", w.db, "reconstruct", "--trial", str(dynamic_id), "--out", d_trc)
    run(w.cli, "analyse", "--markers", d_trc, "--static", s_trc, "--mass", "62", "--height",
        "1.66", "--sex", "female", "--side", "right", "--out", out)
    rows = list(csv.DictReader(open(out)))
    worst = 0.0
    for name in ("T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"):
        stored = [float(x) for x in run(w.probe, "series", w.db, str(dynamic_id), name).split()]
        want = [float(r[name]) if r[name] else float("nan") for r in rows]
        if len(stored) != len(want):
            fail("%s: %d stored samples, %d from the CLI" % (name, len(stored), len(want)))
        both = [(a, b) for a, b in zip(stored, want) if not (math.isnan(a) and math.isnan(b))]
        if not both or any(math.isnan(a) != math.isnan(b) for a, b in both):
            fail("%s: the valid frames differ (or none)" % name)
        span = max(b for a, b in both) - min(b for a, b in both)
        # The CLI's markers go through a TRC file (mm, a few decimals).
        for k, (a, b) in enumerate(both):
            worst = max(worst, abs(a - b) / max(span, 1e-9))
            if abs(a - b) > 1e-3 * max(span, 1.0):
                fail("%s frame %d: stored %.9g N·m, CLI %.9g N·m (range %.3g)"
                     % (name, k, a, b, span))
    print("ok: 7 torques stored by the window equal the CLI chain's (largest difference %.2g of "
          "the range)" % worst)
