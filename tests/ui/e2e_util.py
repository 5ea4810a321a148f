"""e2e_util.py — what the Python end-to-end tests of the real window
(e2e-a11y.py, e2e-analyse.py, e2e-calibration.py, e2e-digitiser.py,
e2e-drop.py) share: skipping (exit 77) without an X display, a session bus,
xdotool or dogtail; the AT-SPI bus and dogtail set up; private XDG folders
and a private runtime folder; waiting for a condition; failing with a
screenshot and the application killed; finding the application on the bus;
xdotool and the few moves every test makes on the window; the trials and
points of a store as tests/ui/db-probe lists them.

Each script imports it from its own folder (see the sys.path line at its
top), so it runs the same from meson, from the source tree or by hand.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

procs = []         # the application processes fail() kills
tree = None        # dogtail's tree module, once dogtail() imported it
screenshot = None  # where fail() saves the screen (None: no screenshot)
timeout = 20       # wait_for's default, seconds
poll = 0.1         # seconds between two tries of wait_for


def skip(why):
    print("SKIP: " + why)
    sys.exit(77)


def require_desktop(xdotool=True):
    """Skips without an X display or a D-Bus session bus (or xdotool), and
    makes GTK load its AT-SPI bridge (what dogtail checks for)."""
    if not os.environ.get("DISPLAY"):
        skip("no X display (run under xvfb-run)")
    if not os.environ.get("DBUS_SESSION_BUS_ADDRESS"):
        skip("no D-Bus session bus (run under dbus-run-session)")
    if xdotool and not shutil.which("xdotool"):
        skip("xdotool is not installed")
    os.environ.pop("NO_AT_BRIDGE", None)
    os.environ["GTK_MODULES"] = "gail:atk-bridge"


def forget_stale_bus():
    """Removes the address a bus that went away may have left on the root
    window: without it, clients ask the session bus for the live one."""
    if shutil.which("xprop"):
        subprocess.run(["xprop", "-root", "-remove", "AT_SPI_BUS"], capture_output=True)


def wait_for_bus():
    """The accessibility bus is started on demand and may still be going
    away after the previous test (importing dogtail then aborts the
    process): tries it in a child process until it connects."""
    for _ in range(40):
        forget_stale_bus()
        if subprocess.run([sys.executable, "-c",
                           "import pyatspi; pyatspi.Registry.getDesktop(0)"],
                          capture_output=True, env=os.environ, timeout=30).returncode == 0:
            break
        time.sleep(0.5)


def dogtail(delay=0.05):
    """Imports dogtail (skips without it), configured for these tests;
    returns its `tree` module."""
    try:
        from dogtail import config, tree
    except ImportError:
        skip("python3-dogtail is not installed")
    config.config.searchShowingOnly = True
    config.config.defaultDelay = delay
    config.config.searchCutoffCount = 50
    config.config.logDebugToFile = False
    globals()["tree"] = tree
    return tree


def italian_locale(env):
    """Puts env on the real Italian locale (it_IT.UTF-8: LC_NUMERIC has a
    decimal comma) besides the Italian catalogue; skips when the machine
    has not generated that locale (scripts/deps.sh does)."""
    have = subprocess.run(["locale", "-a"], capture_output=True, text=True).stdout.split()
    if not any(l.lower().replace("-", "") == "it_it.utf8" for l in have):
        skip("the it_IT.UTF-8 locale is not generated (locale -a); scripts/deps.sh generates it")
    env["LANGUAGE"] = "it"
    env["LANG"] = env["LC_ALL"] = "it_IT.UTF-8"
    return env


def private_dirs():
    """A fresh temporary folder, holding XDG_DATA_HOME and XDG_CONFIG_HOME
    (no settings or recent files from the user); returns it."""
    tmp = tempfile.mkdtemp()
    os.environ["XDG_DATA_HOME"] = os.path.join(tmp, "data")
    os.environ["XDG_CONFIG_HOME"] = os.path.join(tmp, "config")
    return tmp


def private_runtime(prefix):
    """A private XDG_RUNTIME_DIR, given to the session bus's activation
    environment too: the accessibility bus's socket lives there (else in
    the shared ~/.cache/at-spi), and the bus launcher is started from the
    session bus, so other tests' buses cannot take ours over. Returns it."""
    runtime = tempfile.mkdtemp(prefix=prefix)
    os.chmod(runtime, 0o700)
    os.environ["XDG_RUNTIME_DIR"] = runtime
    subprocess.run(["dbus-update-activation-environment", "XDG_RUNTIME_DIR=" + runtime],
                   check=False)
    return runtime


def run(*args):
    """Runs a program; its standard output (an error fails the test)."""
    return subprocess.run(list(args), check=True, capture_output=True, text=True).stdout


class ProbeServer:
    """`db-probe serve` on the store `db`: one process answering every read
    (each sees the store's latest committed state), instead of one process
    a read. close() ends it (and waits, so that its CPU time is counted in
    os.times()' children)."""

    def __init__(self, probe, db):
        self.proc = subprocess.Popen([probe, "serve", db], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, text=True, bufsize=1)

    def ask(self, *words):
        """The answer's lines to the request `words` ("cells", "3"); an
        error fails the test."""
        request = " ".join(str(w) for w in words)
        self.proc.stdin.write(request + "\n")
        self.proc.stdin.flush()
        lines = []
        for line in self.proc.stdout:
            if line.startswith("end|"):
                if line.strip() != "end|0":
                    fail("db-probe serve: %s: %s" % (request, line.strip()))
                return lines
            lines.append(line.rstrip("\n"))
        fail("db-probe serve ended (exit %s) during %s" % (self.proc.wait(), request))

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.close()
            self.proc.wait()


def probe_points(probe, db, trial):
    """{(camera, marker, frame): (u, v, source, occluded)} of a trial in the
    store `db`, as db-probe's `points` lists them."""
    out = {}
    for line in run(probe, "points", db, str(trial)).splitlines():
        f = line.split("|")
        out[(int(f[1]), int(f[2]), int(f[3]))] = (float(f[4]), float(f[5]), f[6], f[7] == "1")
    return out


def probe_trials(probe, db, kind, sessions=(1, 2)):
    """{session: (trial id, frames, label)} of each session's trial of that
    kind ("static", "dynamic") in the store `db` (db-probe's trial-markers)."""
    out = {}
    for s in sessions:
        for line in run(probe, "trial-markers", db, str(s)).splitlines():
            f = line.split("|")
            if f[2] == kind:
                out[s] = (int(f[1]), int(f[3]), f[4])
    return out


def shoot(path):
    """Saves a screenshot of the whole screen to `path`."""
    subprocess.run(["import", "-window", "root", path])


def fail(msg):
    print("FAIL: " + msg)
    if screenshot:
        shoot(screenshot)
    for p in procs:
        p.kill()
    sys.exit(1)


def wait_for(cond, what, seconds=None, give_up=True):
    """cond()'s first true value within `seconds` (exceptions count as
    not yet); after that fails the test, or returns None when not give_up."""
    end = time.time() + (timeout if seconds is None else seconds)
    while time.time() < end:
        try:
            value = cond()
            if value:
                return value
        except Exception:
            pass
        time.sleep(poll)
    if give_up:
        fail("timed out waiting for " + what)
    return None


def find_app(pid=None, seconds=None, give_up=True):
    """The application "armdyn" on the AT-SPI bus: the one of process `pid`,
    else the last one registered; waits as wait_for does."""
    return wait_for(lambda: [a for a in tree.root.applications() if a.name == "armdyn" and
                             (pid is None or a.get_process_id() == pid)][-1],
                    "the application on the AT-SPI bus", seconds, give_up)


def main_window(app):
    """The application's window (its frame) in the accessibility tree."""
    return wait_for(lambda: app.child(roleName="frame", retry=False), "the window")


def xdo(*args):
    subprocess.run(["xdotool"] + [str(a) for a in args], check=True)


def x_windows(*search):
    """The ids of the visible X windows matching xdotool search's `search`."""
    return subprocess.run(["xdotool", "search", "--onlyvisible"] + list(search),
                          capture_output=True, text=True).stdout.split()


def place_window(*search):
    """Waits for the application's X window, makes it 1600×1000 at the top
    left of the screen; returns its id."""
    wid = wait_for(lambda: x_windows(*(search + ("--name", ".")))[-1], "the X window")
    xdo("windowsize", wid, 1600, 1000)
    xdo("windowmove", wid, 0, 0)
    time.sleep(0.5)
    return wid


def activate(node):
    """Gives `node` (a list row) the keyboard and presses Return."""
    node.grabFocus()
    xdo("key", "Return")


def click_centre(node, at=(0.5, 0.5)):
    """A real click in the middle of `node` (or at the fractions `at` of
    its width and height)."""
    (x, y), (w, h) = node.position, node.size
    xdo("mousemove", x + int(w * at[0]), y + int(h * at[1]))
    xdo("click", 1)


def geometry(node):
    """`node`'s position and size on the screen, as one comparable value."""
    return (tuple(node.position), tuple(node.size))


def steady(node, seconds=5):
    """Waits until `node` stops moving (a screen sliding in, a dialog
    growing to its size): its position and size twice the same 0.2 s apart."""
    end = time.time() + seconds
    last = None
    while time.time() < end:
        now = geometry(node)
        if now == last:
            return
        last = now
        time.sleep(0.2)


def changed(node, before, seconds=5):
    """Waits until `node`'s geometry differs from `before` (a view made
    larger by a key, its screen slid in), then until it stands still: a
    position read between the key and the change would be the old one."""
    wait_for(lambda: geometry(node) != before, "a change of size", seconds, give_up=False)
    steady(node)


def gone(node):
    """True once `node` (a dialog) is no longer showing, or no longer on the bus."""
    try:
        return not node.showing
    except Exception:
        return True


def try_value(f):
    try:
        return f()
    except Exception:
        return None


def click_until(find, node_what, cond, what, tries=4, seconds=None, at=(0.5, 0.5)):
    """A real click on the node find() returns (at the fractions `at` of
    it), repeated (the node found again, once it stands still) until
    cond() is true: a click that a busy machine let fall on a screen still
    moving into place is not the test's failure. When the node is gone
    before a repeat, cond() is waited for instead (the last click did its
    work, late: a dialog closed). Returns cond()'s value; fails after
    `tries` clicks."""
    each = (timeout if seconds is None else seconds) / float(tries)
    for k in range(tries):
        def either():
            value = try_value(cond) if k else None
            if value:
                return ("done", value)
            node = try_value(find)
            return ("node", node) if node else None
        kind, value = wait_for(either, node_what)
        if kind == "done":
            return value
        steady(value)
        click_centre(value, at)
        value = wait_for(cond, what, each, give_up=False)
        if value:
            return value
    fail("timed out waiting for %s (%s clicked %d times)" % (what, node_what, tries))


def click_image(view, u, v, width=640, height=480):
    """A real click on pixel (u, v) of the width × height image a view shows
    scaled to fit, centred."""
    (vx, vy), (vw, vh) = view.position, view.size
    s = min(vw / float(width), vh / float(height))
    ox, oy = (vw - width * s) / 2, (vh - height * s) / 2
    xdo("mousemove", int(round(vx + ox + u * s)), int(round(vy + oy + v * s)))
    time.sleep(0.05)
    xdo("click", 1)


def list_items(win):
    return win.findChildren(lambda n: n.roleName == "list item")


def open_session(win, patient, dates, last=True):
    """Opens the patient's page from the list (keyboard), then the session
    whose row names one of `dates`: the last such row (the oldest), or the
    first when not `last`."""
    activate(wait_for(lambda: win.child(name=patient, roleName="table cell", retry=False),
                      "the patient %s in the list" % patient))
    activate(wait_for(lambda: [r for r in list_items(win)
                               if any(d in (r.name or "") for d in dates)][-1 if last else 0],
                      "the session row (%s)" % " or ".join(dates)))


def show_step(win, prefix, tries=3):
    """Shows the session's step whose sidebar row's name starts with
    `prefix` + ":" (the row given the keyboard, Space), and waits until the
    row is selected; returns the row. Space again when it was not."""
    for k in range(tries):
        row = wait_for(lambda: [r for r in list_items(win)
                                if (r.name or "").startswith(prefix + ":")][0],
                       "the step " + prefix)
        if k == 0 or not row.selected:
            row.grabFocus()
            xdo("key", "space")
        if wait_for(lambda: row.selected, "the step %s shown" % prefix, 10, give_up=k == tries - 1):
            return row

