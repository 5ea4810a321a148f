"""e2e_technician.py — bench-digitiser's simulated technician (tests/bench/
bench-digitiser.c) driving the real window's digitiser by xdotool keys and
clicks, for e2e-whole.py. The rules are the bench's, in this one place:

 - frame 1: every visible marker clicked at its reference in both views,
   and a marker the first session's technician placed where the arm hides
   it (a "predicted" reference) Shift+clicked there
   (where the click's snap moved it more than 1.5 px — onto a neighbour's
   ball — Ctrl+Z and Shift+click, which is not snapped: the bench's exact
   technician does not snap),
   H (each marker's still run carried), then T (track forward) from there;
 - after each run, every position to review, U from one to the next (in
   frame order from the frame shown, round again to the first: Enter's
   still run is carried forward, as the bench's is): Enter when the
   positions offered in both views are within 1.5 px of the reference,
   else a click on the reference, and H; a right click removes the position where the
   reference says the marker is hidden (the bench's Delete);
 - then the first frame where a visible marker's gap longer than MAX_GAP
   frames starts: when a placed point precedes it and the last run did not
   start there, T from that point; else every visible marker without a
   point in that frame clicked, H, and T from there;
 - until no such gap is left.
The reference is the first session's stored points of the same videos (the
virtual lab's truth + 0.5 px noise).

The window is read through a few accessible nodes found once (the frame
label, the "N points saved" label, Track Forward, the end-of-run banner,
the marker rows), and the store through `db-probe serve`'s `cells` (one
process for the trial, e2e_util.ProbeServer) once per run and once after
each click, Ctrl+Z, H and review: walking the whole window's
tree at every poll (findChildren) took most of a tracking run's time under
load. The technician decides from the store only, as the bench's does:
the "N points saved" count, read through AT-SPI, can lag one edit behind
(a skipped snap check, a still run missed by U). That an edit was stored
is seen from the store's files (WAL: each commit changes the -wal file),
which costs no process; the count is only checked against the store after
each run.
"""
import math
import os
import re
import time

import e2e_util as e2e
from e2e_util import fail, wait_for, xdo
from e2e_words import T, pattern

MAX_GAP = 10  # frames of a gap the smoothing fills (bench-digitiser.c)
NEAR_PX = 1.5  # an offered position this close to the reference is accepted
SNAPPED_PX = 1.5  # a click the snap moved farther is undone and Shift+clicked


def frame_re():
    """The digitiser's "Frame 12 of 150" in the walk's language."""
    return pattern("Frame %d of %d")


def saved_re():
    """Its "N points saved"."""
    return pattern("%zu point saved", "%zu points saved")


def hidden(r):
    """The reference says the marker is not to be seen (bench-digitiser.c)."""
    return r is None or r[3] or r[2] == "predicted"


def estimated(r):
    """The reference is a hidden marker's place estimated by hand."""
    return r is not None and not r[3] and r[2] == "predicted"


def read_cells(store, trial):
    """({(camera, marker, frame): (u, v, source, occluded)} of the measured
    points, {(camera, marker, frame): (u, v)} of the positions to review),
    read through the ProbeServer `store`."""
    pts, unsure = {}, {}
    for line in store.ask("cells", trial):
        f = line.split("|")
        key = (int(f[1]), int(f[2]), int(f[3]))
        if f[0] == "point":
            pts[key] = (float(f[4]), float(f[5]), f[6], f[7] == "1")
        elif f[0] == "uncertain":
            unsure[key] = (float(f[4]), float(f[5]))
    return pts, unsure


def gap_length(pts, ref, c, k, f, nf):
    g = f
    while g < nf and (c, k, g) not in pts and not hidden(ref.get((c, k, g))):
        g += 1
    return g - f


def long_gap(pts, ref, nf, nm):
    """(frame, camera, marker) of the first frame starting a gap longer than
    MAX_GAP frames of a visible marker, or None (the bench's first_long_gap)."""
    for f in range(nf):
        for c in (0, 1):
            for k in range(nm):
                starts = f == 0 or (c, k, f - 1) in pts or hidden(ref.get((c, k, f - 1)))
                if starts and gap_length(pts, ref, c, k, f, nf) > MAX_GAP:
                    return f, c, k
    return None


def placed_before(pts, ref, f, nf, nm):
    """Some long gap starting at frame f follows a placed point at f − 1."""
    return any((c, k, f - 1) in pts and not pts[(c, k, f - 1)][3] and (c, k, f) not in pts
               and gap_length(pts, ref, c, k, f, nf) > MAX_GAP
               for c in (0, 1) for k in range(nm))


class Technician:
    """The digitiser of one trial, open in the window `win`; `counts` is
    the caller's {"clicks": n, "keys": n}, `size` the videos' (w, h).
    close() ends its store reader."""

    def __init__(self, win, probe, db, trial, nf, ref, size, counts, debug=False):
        self.win, self.db, self.trial, self.nf = win, db, trial, nf
        self.store = e2e.ProbeServer(probe, db)
        self.ref, self.size, self.counts, self.debug = ref, size, counts, debug
        self.frame_re = frame_re()
        self.views = [wait_for(lambda c=c: win.child(name=T("Camera %d video") % c, retry=False),
                               "camera %d's view" % c) for c in (1, 2)]
        for v in self.views:
            e2e.steady(v)
        labels = win.findChildren(lambda n: n.roleName == "label" and n.showing)
        self.frame_label = [n for n in labels if self.frame_re.match(n.name or "")][0]
        self.saved_label = [n for n in labels if saved_re().match(n.name or "")][0]
        self.track = win.child(name=T("_Track Forward"), roleName="push button")
        # Every row of the marker list shown, those scrolled out of sight too
        # (at 1366 × 768 the static trial's list shows 8 of its 16 rows: the
        # walk read only those and never placed SHO, look18).
        marker_list = [n for n in win.findChildren(lambda n: n.name == T("Markers") and
                                                   n.roleName == "list box" and n.showing)][0]
        self.rows = [n for n in marker_list.children if n.roleName == "list item" and
                     re.match(r"^\S+: .+ · ", n.name or "")]
        self.nm = len(self.rows)
        self.banner_label = None
        # "Tracking finished: …", "Tracking cancelled: …"'s first word(s)
        self.finished = T("Tracking finished: %zu point saved in all (%d by this run), %d positions "
                          "left for review; frames to review: %u.",
                          "Tracking finished: %zu points saved in all (%d by this run), %d "
                          "positions left for review; frames to review: %u.", 2).split(":")[0]
        self.tracking = os.path.commonprefix([self.finished, T("Tracking: saved up to frame %d")])
        self.runs = self.reviews = self.rereads = self.unsnapped = self.estimated = 0
        self.job_s = 0.0  # wall time from a key to the end of the job it started

    def close(self):
        self.store.close()

    def cells(self):
        """The store's (points, positions to review) of the trial now."""
        return read_cells(self.store, self.trial)

    # ------------------------------------------------------------ the window
    def log(self, text):
        """E2E_WHOLE_DEBUG=1: each decision printed (two runs diffed)."""
        if self.debug:
            print("  " + text, flush=True)

    def key(self, *names):
        if names:
            xdo("key", *names)
            self.counts["keys"] += len(names)

    def frame(self):
        # (read again when AT-SPI answers nothing for a moment, on a loaded machine)
        m = wait_for(lambda: self.frame_re.match(self.frame_label.name or ""), "the frame label", 10)
        return int(m.group(1)) - 1

    def saved(self):
        return self.saved_label.name

    def mark(self):
        """The store's files' (mtime, size): a committed edit changes them
        (WAL); db-probe's reads do not."""
        out = []
        for path in (self.db, self.db + "-wal"):
            try:
                st = os.stat(path)
                out.append((st.st_mtime_ns, st.st_size))
            except OSError:
                out.append(None)
        return tuple(out)

    def written(self, mark):
        """Some edit was stored since mark() gave `mark`."""
        return self.mark() != mark

    def banner(self):
        """The "Tracking finished …" banner's text, or None while hidden."""
        if self.banner_label is None:
            found = [n for n in self.win.findChildren(lambda n: n.roleName == "label" and
                                                      n.showing)
                     if (n.name or "").startswith(self.finished)]
            if not found:
                return None
            self.banner_label = found[0]
        n = self.banner_label
        return n.name if n.showing and (n.name or "").startswith(self.tracking) else None

    def idle(self):
        return self.track.sensitive

    def wait_job(self, done, what, started=lambda: False, quiet=0.6, seconds=180, settle=0.0):
        """After a key: until done() holds with no job running (Track Forward
        sensitive again), and the window stayed idle `settle` s more (Enter
        stores its accepted point before its still run's job starts, and
        the job's busy state, read through AT-SPI, can arrive after the
        store shows that point). A job seen running (or started() seen)
        that ended without done() (H that carried nothing) counts as done
        once the window stayed idle 0.3 s; a key whose job could not be
        seen to start (it changed nothing the test reads) after `quiet` s."""
        t0 = time.time()
        seen, idle_since, done_at = False, t0, None
        while time.time() - t0 < seconds:
            idle = e2e.try_value(self.idle)
            now = time.time()
            if idle is False or e2e.try_value(started):
                seen, idle_since, done_at = True, now, None
            if idle and done_at is None and e2e.try_value(done):
                done_at = now
            if idle and (done_at is not None and now - done_at >= settle or
                         now - idle_since > (0.3 if seen else quiet)):
                self.job_s += time.time() - t0
                return
            time.sleep(0.03)
        fail("%s: the digitiser still busy after %d s" % (what, seconds))

    def go_to(self, f, then=()):
        """The frame shown moved to f by keys (Home, Shift+→, →), then the
        keys `then` in the same xdotool call (the window takes them in order)."""
        cur = self.frame()
        keys = []
        if f < cur:
            keys.append("Home")
            cur = 0
        n10, n1 = divmod(f - cur, 10)
        self.key(*(keys + ["shift+Right"] * n10 + ["Right"] * n1 + list(then)))
        if not then:
            wait_for(lambda: self.frame() == f, "frame %d shown" % (f + 1), 10)

    def select_marker(self, k):
        row = self.rows[k]
        if not row.selected and not row.showing:
            # out of sight in the list: Tab / Shift+Tab to it (the list
            # scrolls to the current marker)
            cur = [i for i, r in enumerate(self.rows) if r.selected]
            d = k - (cur[0] if cur else 0)
            self.key(*(["Tab"] * d if d > 0 else ["shift+Tab"] * -d))
            wait_for(lambda: row.selected, "marker %d's row selected by Tab" % (k + 1), 20)
        if not row.selected:
            e2e.click_until(lambda: row, "marker %d's row" % (k + 1), lambda: row.selected,
                            "marker %d's row selected" % (k + 1), seconds=20)
            self.counts["clicks"] += 1

    def mouse_to(self, c, u, v):
        """The pointer over pixel (u, v) of camera c's view (the image scaled
        to fit, centred; read at each move: the banner above the views
        moves them)."""
        (x, y), (w, h) = self.views[c].position, self.views[c].size
        width, height = self.size
        s = min(w / float(width), h / float(height))
        ox, oy = (w - width * s) / 2, (h - height * s) / 2
        xdo("mousemove", int(round(x + ox + u * s)), int(round(y + oy + v * s)))
        time.sleep(0.03)

    def remove(self, c, k, f, uv):
        """The position to review of (c, k, f) removed by a right click on it
        (the bench's Delete, where the reference says the marker is hidden)."""
        self.mouse_to(c, uv[0], uv[1])
        xdo("click", 3)
        self.counts["clicks"] += 1
        wait_for(lambda: (c, k, f) not in self.cells()[1],
                 "(%d, %d, %d) removed" % (c, k, f), 10)

    def stored(self, c, k, f):
        """The store's measured point of (c, k, f), or None."""
        return self.cells()[0].get((c, k, f))

    def place(self, c, k, f, r):
        """The reference r of (c, k, f) clicked; waits until the store has it."""
        got = self.click(c, k, f, r, False)
        d = math.hypot(got[0] - r[0], got[1] - r[1])
        self.log("click (%d, %d, %d) at (%.2f, %.2f): stored (%.2f, %.2f), %.2f px%s"
                 % (c, k, f, r[0], r[1], got[0], got[1], d, ", undone" if d > SNAPPED_PX else ""))
        if d > SNAPPED_PX:
            # The point jumped onto another ball (the snap): undone, and
            # Shift+click, which places it where clicked.
            mark = self.mark()
            self.key("ctrl+z")
            wait_for(lambda: self.written(mark), "Ctrl+Z of the snapped click stored", 10,
                     give_up=False)
            wait_for(lambda: self.stored(c, k, f) is None, "Ctrl+Z of the snapped click", 10)
            self.select_marker(k)  # the click had moved on to the next marker
            self.click(c, k, f, r, True)
            self.unsnapped += 1

    def click(self, c, k, f, r, shift):
        """A click at r on (c, k, f), a cell with no measured point; returns
        the store's point once it holds one. The saved count is not enough:
        read through AT-SPI it can lag one edit behind, so that it changed
        before this click was stored (the store then did not have the point
        yet, and the snap check of place() was skipped: SHO of the static
        trial stored 280.95 in one run, Shift+clicked at 282.86 in another)."""
        mark = self.mark()
        self.mouse_to(c, r[0], r[1])
        if shift:  # Shift is not counted as a key
            xdo("keydown", "shift", "click", "1", "keyup", "shift")
        else:
            xdo("click", "1")
        self.counts["clicks"] += 1
        # the store's files first (no process), then the store
        wait_for(lambda: self.written(mark), "(%d, %d, %d) saved" % (c, k, f), 5,
                 give_up=False)
        return wait_for(lambda: self.stored(c, k, f), "(%d, %d, %d) in the store" % (c, k, f), 15)

    def hold(self):
        """H, until its job ended (its still runs are stored when it ends)."""
        mark = self.mark()
        self.key("h")
        self.wait_job(lambda: self.written(mark), "H", quiet=1.0)

    def click_gaps(self, pts, f):
        """Every visible marker without a position in frame f clicked, then H.
        On frame 1 also a marker the arm hides in one view whose place the
        first session's technician estimated (a "predicted" reference: the
        static trial's ELM, WRU and MC5 in camera 2, without which the
        static trial cannot be analysed), by Shift+click at that place."""
        self.go_to(f)
        clicked = False
        for k in range(self.nm):
            refs = [self.ref.get((c, k, f)) for c in (0, 1)]
            todo = [c for c in (0, 1) if (c, k, f) not in pts and
                    (not hidden(refs[c]) or estimated(refs[c]) and f == 0)]
            if todo:
                self.select_marker(k)
            for c in todo:
                if hidden(refs[c]):
                    self.click(c, k, f, refs[c], True)
                    self.estimated += 1
                else:
                    self.place(c, k, f, refs[c])
                clicked = True
        if clicked:
            self.hold()

    def track_forward(self, f):
        before = self.banner()
        self.go_to(f, ["t"])
        self.runs += 1
        # The banner hides when the run starts, and shows its counts at the end.
        self.wait_job(lambda: self.banner() not in (None, before), "T from frame %d" % (f + 1),
                      started=(lambda: self.banner() is None) if before else (lambda: False),
                      quiet=2.0)

    # ------------------------------------------------------------ the rules
    def review(self, pts, unsure):
        """Every position to review, U from one to the next (Enter, or clicks
        and H); returns the cells after them. The store is read again after
        each (one db-probe call): Enter's and H's still runs carry points
        and positions to review the test cannot foresee."""
        while unsure:
            cur = self.frame()
            frames = sorted({f for (_, _, f) in unsure})
            # U: the next frame to review, round again to the first (Enter
            # then carries forward all the same, the way U reviews).
            target = ([f for f in frames if f > cur] or frames)[0]
            k = min(k for (_, k, f) in unsure if f == target)
            self.reviews += 1
            cams = [c for c in (0, 1) if (c, k, target) in unsure]
            ref = [self.ref.get((c, k, target)) for c in (0, 1)]
            off = [c for c in cams if hidden(ref[c]) or
                   math.hypot(unsure[(c, k, target)][0] - ref[c][0],
                              unsure[(c, k, target)][1] - ref[c][1]) >= NEAR_PX]
            self.log("review frame %d marker %d from frame %d: %s" % (
                target + 1, k, cur + 1, "Enter" if not off else
                " ".join("camera %d %s" % (c + 1, "removed" if hidden(ref[c]) else "clicked")
                         for c in off)))
            if not off:
                # U and Enter in one go (the window takes them in order).
                mark = self.mark()
                self.key("u", "Return")
                self.wait_job(lambda: self.written(mark), "Enter at frame %d" % (target + 1),
                              settle=0.1)
                if self.frame() != target:
                    fail("U from frame %d went to frame %d, not %d"
                         % (cur + 1, self.frame() + 1, target + 1))
            else:
                self.key("u")
                wait_for(lambda: self.frame() == target, "U to frame %d" % (target + 1), 10)
                for c in off:
                    uv = unsure.pop((c, k, target))
                    if hidden(ref[c]):
                        self.remove(c, k, target, uv)
                    else:
                        self.place(c, k, target, ref[c])
                if any(not hidden(ref[c]) for c in off):
                    self.hold()
            # The store, not the saved count (read through AT-SPI it can lag
            # behind a hold: a still run over a later position to review,
            # then U went past it).
            pts, unsure = self.cells()
            self.rereads += 1
            self.log("  %d points, %d to review" % (len(pts), len(unsure)))
        return pts, unsure

    def count(self):
        """The measured points the digitiser says the store holds."""
        return int(self.saved().split()[0])

    def digitise(self, kind, deadline, t0):
        """The whole trial; returns the store's (points, positions to review)."""
        self.click_gaps({}, 0)
        start = 0
        while time.time() < deadline:
            self.track_forward(start)
            pts, unsure = self.cells()
            # (the count read through AT-SPI may lag a moment behind the store)
            if not wait_for(lambda: self.count() == len(pts), "the saved count", 5,
                            give_up=False):
                fail("the digitiser says \"%s\", the store holds %d points"
                     % (self.saved(), len(pts)))
            if unsure:
                pts, unsure = self.review(pts, unsure)
            gap = long_gap(pts, self.ref, self.nf, self.nm)
            if self.debug or not gap or self.runs % 10 == 0:
                print("%s trial: run %d from frame %d: %d points, first long gap %s (%.0f s)"
                      % (kind, self.runs, start + 1, len(pts),
                         "at frame %d (camera %d, marker %d)" % (gap[0] + 1, gap[1] + 1, gap[2])
                         if gap else "none", time.time() - t0), flush=True)
            if not gap:
                return self.cells()
            nxt = gap[0]
            # A gap right after a point: T from that point first, a click
            # only if the last run started there already.
            if nxt > 0 and nxt - 1 != start and placed_before(pts, self.ref, nxt, self.nf,
                                                              self.nm):
                start = nxt - 1
                continue
            self.click_gaps(pts, nxt)
            start = nxt
        pts, unsure = self.cells()
        gap = long_gap(pts, self.ref, self.nf, self.nm)
        fail("%s trial: the time ran out with long gaps left (first at frame %d of %d, %d points "
             "stored, %d to review, %d tracking runs)"
             % (kind, gap[0] + 1 if gap else 0, self.nf, len(pts), len(unsure), self.runs))
