#!/usr/bin/python3
"""End to end through the accessibility tree (AT-SPI with dogtail), as a
screen reader or a test robot sees the window: every widget used here is
found by its accessible name. A patient is created in the New Patient
dialog (a mass of 19 kg is refused first: the reason is announced and Save
is insensitive), found again by a search, and the store is read back.

usage: e2e-a11y.py ARMDYN DB_PROBE   (exit 77 = skipped)
"""
import os
import subprocess
import sys
import tempfile
import time


def skip(why):
    print("SKIP: " + why)
    sys.exit(77)


if not os.environ.get("DISPLAY"):
    skip("no X display (run under xvfb-run)")
if not os.environ.get("DBUS_SESSION_BUS_ADDRESS"):
    skip("no D-Bus session bus (run under dbus-run-session)")
os.environ.pop("NO_AT_BRIDGE", None)
# What dogtail checks for (and what makes GTK load its AT-SPI bridge).
os.environ["GTK_MODULES"] = "gail:atk-bridge"
try:
    from dogtail import config, tree
except ImportError:
    skip("python3-dogtail is not installed")

app_path, probe = sys.argv[1], sys.argv[2]
config.config.searchShowingOnly = True
config.config.defaultDelay = 0.1
config.config.searchCutoffCount = 50
config.config.logDebugToFile = False

tmp = tempfile.mkdtemp()
os.environ["XDG_DATA_HOME"] = os.path.join(tmp, "data")
os.environ["XDG_CONFIG_HOME"] = os.path.join(tmp, "config")
db = os.path.join(tmp, "a11y.db")
subprocess.run([probe, "demo", db], check=True)
proc = subprocess.Popen([app_path, "--db", db])


def fail(msg):
    print("FAIL: " + msg)
    proc.kill()
    sys.exit(1)


def wait_for(cond, what, seconds=15):
    end = time.time() + seconds
    while time.time() < end:
        try:
            value = cond()
            if value:
                return value
        except Exception:
            pass
        time.sleep(0.2)
    fail("timed out waiting for " + what)


app = wait_for(lambda: tree.root.application("armdyn"), "the application on the AT-SPI bus")
win = wait_for(lambda: app.child(name="Patients", roleName="frame", retry=False), "the window")
win.child(name="New Patient", roleName="push button").doActionNamed("click")
dlg = wait_for(lambda: app.child(name="New Patient", roleName="dialog", retry=False),
               "the New Patient dialog")

dlg.child(name="Name", roleName="text").text = "Chiara Conti"
dlg.child(name="Birth date", roleName="text").text = "1985-07-14"
dlg.child(name="Height", roleName="text").text = "1.62"
sex = dlg.child(name="Sex", roleName="combo box")
sex.doActionNamed("press")
wait_for(lambda: sex.child(name="Female", roleName="menu item", retry=False),
         "the sex menu").doActionNamed("click")
mass = dlg.child(name="Body mass", roleName="text")
mass.text = "19"
save = dlg.child(name="Save", roleName="push button")
reason = wait_for(lambda: dlg.child(roleName="label", retry=False,
                                    name="Body mass must be between 20 and 250 kg."),
                  "the reason under the mass field")
if save.sensitive:
    fail("Save is sensitive with a mass of 19 kg")
if "between 20 and 250 kg" not in (mass.description or ""):
    fail("the mass field does not describe its error: %r" % mass.description)
mass.text = "58"
wait_for(lambda: save.sensitive, "Save to become sensitive")
save.doActionNamed("click")
wait_for(lambda: app.child(name="Chiara Conti", roleName="frame", retry=False),
         "the patient page of Chiara Conti")

win = app.child(roleName="frame")
win.child(name="Back", roleName="push button").doActionNamed("click")
wait_for(lambda: app.child(name="Patients", roleName="frame", retry=False), "the Patients level")
win.child(name="Search patients", roleName="text").text = "CONTI"


def names_listed():
    table = win.child(name="Patients", roleName="table", retry=False)
    cells = table.findChildren(lambda n: n.roleName == "table cell" and n.showing)
    return [c.name for c in cells]


def only_conti():
    listed = names_listed()
    return "Chiara Conti" in listed and not any(n.startswith("Demo ") for n in listed)


# The entry searches a moment after the last key: wait for the list to be
# exactly the one match (a search that does not filter never gets there).
wait_for(only_conti, "the list to show Chiara Conti alone")

proc.terminate()
proc.wait(timeout=10)
found = subprocess.run([probe, "find", db, "conti"], check=True, capture_output=True,
                       text=True).stdout.strip()
if found != "Chiara Conti|1985-07-14|F|58.00|1.62|0":
    fail("the store holds %r" % found)
print("ok: created and found through AT-SPI; stored: " + found)
