#!/usr/bin/python3
"""Real marker trials in the window (issue 10): the demo session's dynamic
trial's Analysis Settings… opened by a real click on its trials screen, the
angles' zero set to the static trial's posture and the shoulder centre to
the acromion marker by real clicks in the dialog's combo boxes (AT-SPI
finds them by their accessible names), Save; the store then holds exactly
those (trial_settings.neutral = 'static', shoulder_centre = 'acromion').
A click on Analyse stores an analysis made with them (its parameters say
--neutral=static and shoulder-centre=acromion), and the Results screen
shows it with its "Frames not analysed" table, whose row says why the
frames where UA1 and UA2 were hidden (30 frames, set so in the store
beforehand) were left out: "upper arm: UA1, UA2 missing (1 of 3 markers seen) …".
Screenshots trial-settings-real.png, results-real.png.

usage: e2e-real.py ARMDYN DB_PROBE   (exit 77 = skipped)
"""
import os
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

app_path, probe = sys.argv[1:3]
tmp = e2e.private_dirs()
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "real-failed.png")
db = os.path.join(tmp, "demo.db")

run(probe, "demo", db)
trials = [l.split("|") for l in run(probe, "trials", db, "1").splitlines()]
dynamic_id = [t[0] for t in trials if t[1] == "dynamic"][0]
if any(t[3] != "0" for t in trials):
    skip("the demo session already holds an analysis")

# UA1 and UA2 (markers 0, 1) hidden in frames 100–129 of both cameras: one
# of the upper arm's 3 markers left, so those frames cannot be analysed (the
# default joint-space smoother fits a segment that lost only one marker, and
# bridges no gap longer than max_gap), and the Results say why.
con = sqlite3.connect(db)
con.execute("UPDATE points SET occluded = 1, u_px = NULL, v_px = NULL, uncertain = 0"
            " WHERE trial_id = ? AND marker_index IN (0, 1) AND frame BETWEEN 100 AND 129",
            (int(dynamic_id),))
con.commit()
con.close()

e2e.forget_stale_bus()
proc = subprocess.Popen([app_path, "--db", db])
e2e.procs.append(proc)
app = wait_for(lambda: tree.root.application("armdyn"), "the application on the AT-SPI bus")
win = wait_for(lambda: app.child(roleName="frame", retry=False), "the window")
e2e.place_window()
e2e.open_session(win, "Demo Giulia Ferrari", ["2025"])

e2e.show_step(win, "Dynamic trials")
dialog = e2e.click_until(
    lambda: [b for b in win.findChildren(
        lambda n: n.roleName == "push button" and (n.name or "").startswith("Analysis settings of"))
        if b.showing][0], "the trial's Analysis Settings… button",
    lambda: app.child(name="Analysis Settings", roleName="dialog", retry=False),
    "the Analysis Settings dialog", seconds=60)


def choose(combo_name, item_name):
    """A real click on the combo box, then on its item."""
    def combo():
        return dialog.child(name=combo_name, roleName="combo box", retry=False)
    def item():
        return [m for m in combo().findChildren(
            lambda n: n.roleName == "menu item" and n.name == item_name) if m.showing][0]
    e2e.click_until(combo, "the combo box " + combo_name, item, "the item " + item_name)
    # The list closes on the item's click (what was chosen is checked in
    # the store after Save); a click lost on the list still opening is repeated.
    e2e.click_until(item, "the item " + item_name, lambda: not e2e.try_value(item),
                    "the list of %s to close" % combo_name)


choose("Angles measured from", "The static trial's posture")
choose("Shoulder centre method", "The acromion marker")
time.sleep(0.5)
xdo("mousemove", 1590, 990)
e2e.shoot(os.path.join(artefacts, "trial-settings-real.png"))
e2e.click_until(lambda: dialog.child(name="Save", roleName="push button", retry=False),
                "the Save button", lambda: e2e.gone(dialog), "the dialog to close after Save")


def stored():
    con = sqlite3.connect(db)
    row = con.execute("SELECT neutral, shoulder_centre FROM trial_settings WHERE trial_id = ?",
                      (int(dynamic_id),)).fetchone()
    con.close()
    return row


row = wait_for(stored, "the settings in the store", 10)
if row != ("static", "acromion"):
    fail("the store holds %r, not ('static', 'acromion')" % (row,))


def parameters():
    con = sqlite3.connect(db)
    row = con.execute("SELECT parameters FROM analyses WHERE trial_id = ? ORDER BY id DESC",
                      (int(dynamic_id),)).fetchone()
    con.close()
    return row[0] if row else None


analyse = wait_for(lambda: win.child(name="Analyse", roleName="push button", retry=False),
                   "the Analyse button")
wait_for(lambda: analyse.sensitive, "Analyse to become sensitive")
# Analyse is insensitive while its job runs: a click that started nothing
# (fallen on a screen still moving) is repeated, one that did is not.
e2e.click_until(lambda: analyse, "the Analyse button",
                lambda: not analyse.sensitive or parameters(), "the analysis to start")

params = wait_for(parameters, "the analysis in the store", 90)
if "--neutral=static\n" not in params or "shoulder-centre=acromion\n" not in params:
    fail("the analysis was not made with the settings:\n" + params)
table = wait_for(lambda: [t for t in win.findChildren(
    lambda n: n.roleName in ("table", "tree table") and n.name == "Frames not analysed")][0],
    "the Results screen's Frames not analysed table")
cause = wait_for(lambda: [c for c in table.findChildren(
    lambda n: n.roleName == "table cell" and "UA1" in (n.name or "") and "missing" in (n.name or ""))][0],
    "UA1's gap as the cause of the frames left out")
print("cause shown: " + cause.name)
# scroll the Results down to the section, then the screenshot
(x, y), (w, h) = win.position, win.size
xdo("mousemove", x + w // 2, y + h // 2)
for _ in range(12):
    xdo("click", 5)
time.sleep(1.0)
xdo("mousemove", 1590, 990)
e2e.shoot(os.path.join(artefacts, "results-real.png"))
print("settings stored %r; analysis parameters hold them" % (row,))
proc.terminate()
proc.wait(10)
