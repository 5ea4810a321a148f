#!/usr/bin/env python3
"""test_report_cli.py — `armdyn-cli report` on the demo database (issue 14).

The independent truths: the store itself (peak values read with Python's
sqlite3 and formatted by the rules the report states: one decimal for N·m,
two for m/s, a true minus sign, the decimal comma in Italian), the A4 page
size in points, poppler's own reading of the PDF (pdfinfo, pdftotext,
pdffonts, pdfimages, pdftoppm), and the page images' pixels.

usage: test_report_cli.py ARMDYN_CLI SOURCE_ROOT [DB_PROBE]
(with DB_PROBE the demo store is db-probe demo's copy of the tests' one,
made once per build: tests/demo_store.h; without it, demo-db's)
"""
import os
import re
import sqlite3
import struct
import subprocess
import sys
import tempfile
import zlib

cli, src = sys.argv[1], sys.argv[2]
probe = sys.argv[3] if len(sys.argv) > 3 else None
failures = 0
checks = 0


def check(what, ok, detail=""):
    global failures, checks
    checks += 1
    if not ok:
        failures += 1
        print(f"FAIL: {what} {detail}", file=sys.stderr)


def run(*args, env=None):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run(list(args), capture_output=True, text=True, env=e)
    return p.returncode, p.stdout, p.stderr


def tool(*args):
    return subprocess.run(list(args), capture_output=True, text=True, check=True).stdout


for t in ("pdfinfo", "pdftotext", "pdffonts", "pdftoppm", "pdfimages"):
    if subprocess.run(["sh", "-c", f"command -v {t}"], capture_output=True).returncode:
        print(f"SKIP: {t} is not installed (poppler-utils)")
        sys.exit(77)

tmp = tempfile.mkdtemp()
db = os.path.join(tmp, "demo.db")
EPOCH = {"SOURCE_DATE_EPOCH": "1767225600"}  # 2026-01-01T00:00:00Z
os.environ["ARMDYN_DATA_DIR"] = os.path.join(src, "data")


def cli_run(*args, env=None):
    return run(cli, "--db", db, *args, env=env)


rc, _, err = run(probe, "demo", db) if probe else run(cli, "demo-db", "--to", db)
assert rc == 0, err

# Before any analysis: a clear error, not an empty report.
rc, out, err = cli_run("report", "--session", "1", "--out", os.path.join(tmp, "none.pdf"))
check("no analysis: exit 1", rc == 1, f"rc={rc}")
check("no analysis: says so", "has no analysis yet" in err, err)
check("no analysis: no file", not os.path.exists(os.path.join(tmp, "none.pdf")))

# Analyse the demo's dynamic trial as tests/cli/test_db_engine.sh does, with
# uncertainty bands as the window's Analyse stores them (8 samples: the
# report's uncertainty and sensitivity tables, its longest pages; 0.4 s CPU).
rc, out, err = cli_run("trial", "list", "--session", "1", "--csv")
rows = [l.split(",") for l in out.strip().splitlines()[1:]]
trial_rows = rows
static_id = next(r[0] for r in rows if r[2] == "static")
dyn_id = next(r[0] for r in rows if r[2] == "dynamic")
for tid, name in ((static_id, "s.trc"), (dyn_id, "d.trc")):
    rc, _, err = cli_run("reconstruct", "--trial", tid, "--out", os.path.join(tmp, name))
    assert rc == 0, err
rc, _, err = cli_run("analyse", "--markers", os.path.join(tmp, "d.trc"), "--static",
                     os.path.join(tmp, "s.trc"), "--mass", "62", "--height", "1.66",
                     "--out", os.path.join(tmp, "t.csv"), "--trial", dyn_id,
                     "--summary", os.path.join(tmp, "summary.json"), "--uncertainty", "8")
assert rc == 0, err
# The movements the metrics found (analyse --summary): the reach figures are
# of the fastest one, and the report says which.
import json
with open(os.path.join(tmp, "summary.json")) as fh:
    summary = json.load(fh)
phases = summary.get("phases", [])
# The shoulder model the CLI says it used (the demo's dynamic trial does not
# follow SHO: fixed, though moving is the default asked for).
shoulder_used = summary.get("shoulder", {}).get("model")
fastest = 1 + max(range(len(phases)), key=lambda k: phases[k]["peak_speed_m_s"]) if phases else 0

con = sqlite3.connect(db)
aid = con.execute("SELECT max(id) FROM analyses WHERE trial_id = ?", (dyn_id,)).fetchone()[0]
cols = [r[1] for r in con.execute("PRAGMA table_info(analysis_peaks)")]
unit_col = next(c for c in cols if c.startswith("unit"))
value_col = next(c for c in cols if c.startswith("value"))
peaks = con.execute(f"SELECT name, {unit_col}, {value_col} FROM analysis_peaks "
                    "WHERE analysis_id = ?", (aid,)).fetchall()
check("the store holds peaks", len(peaks) >= 8, str(peaks))
# The bands of the scalars (issue 16, schema 11): "max <series>",
# "min <series>", "workspace volume" — which one a peak's is, by the rule
# of db ad_analysis_record_peak_band (the largest |value|: the max when
# positive), read here from the store itself.
try:
    stored_bands = {n: (v, lo, hi) for n, v, lo, hi in con.execute(
        "SELECT name, value, lo, hi FROM analysis_bands WHERE analysis_id = ?", (aid,))}
except sqlite3.OperationalError as e:
    stored_bands = {}
    check("the store has the table of the scalars' bands", False, str(e))


def band_of_peak(name, value):
    if name == "workspace volume":
        key = name
    elif name == "peak hand speed":
        key = ("max " if value >= 0 else "min ") + "hand_speed"
    elif name.startswith("peak "):
        key = ("max " if value >= 0 else "min ") + name[5:]
    else:
        return None
    b = stored_bands.get(key)
    return b if b and abs(b[0] - value) <= 1e-6 * max(1.0, abs(value)) else None


banded_peaks = [(n, u, v, band_of_peak(n, v)) for n, u, v in peaks if band_of_peak(n, v)]
check("the peaks of the moments, torques, hand speed and workspace volume have bands",
      len(banded_peaks) >= 16, str(len(banded_peaks)))
patient = con.execute("SELECT name FROM patients WHERE id = 1").fetchone()[0]
con.close()


def fmt(value, decimals, comma):
    r = round(value, decimals)
    s = f"{abs(r):.{decimals}f}"
    if comma:
        s = s.replace(".", ",")
    return ("−" + s) if r < 0 and float(s.replace(",", ".")) != 0 else s


def printed(name, unit, value, comma):
    """How the report says it prints a stored peak (ad-report-format.h)."""
    rules = {"N.m": ("N·m", 1, 1), "m/s": ("m/s", 1, 2), "s": ("s", 1, 2), "%": ("%", 1, 0),
             "m3": ("cm³", 1e6, 0), "m": ("cm", 100, 1)}
    if unit in rules:
        shown, scale, dec = rules[unit]
        return f"{fmt(value * scale, dec, comma)} {shown}"
    if unit in ("1", ""):
        return fmt(value, 0 if name.endswith("peaks") else 2, comma)
    return f"{fmt(value, 2, comma)} {unit}"


def printed_band(unit, band, comma, neg_form):
    """A peak's band as the report prints it after the value: "(lo–hi)", or
    neg_form ("({lo} to {hi})") when a limit is negative; up to two more
    decimals (at most 3) where both limits would print as one number."""
    rules = {"N.m": (1, 1), "m/s": (1, 2), "s": (1, 2), "%": (1, 0), "m3": (1e6, 0),
             "m": (100, 1)}
    scale, dec = rules.get(unit, (1, 2))
    lo, hi = band[1] * scale, band[2] * scale
    a, b = fmt(lo, dec, comma), fmt(hi, dec, comma)
    more = 1
    while more <= 2 and dec + more <= 3 and a == b and lo < hi:
        a, b = fmt(lo, dec + more, comma), fmt(hi, dec + more, comma)
        more += 1
    if a.startswith(("-", "\u2212")) or b.startswith(("-", "\u2212")):
        return neg_form.format(lo=a, hi=b)
    return f"({a}–{b})"


def text_of(pdf, layout=False):
    args = ["pdftotext"] + (["-layout"] if layout else []) + [pdf, "-"]
    return tool(*args)


def pdf_pages(pdf):
    return int(re.search(r"^Pages:\s+(\d+)", tool("pdfinfo", pdf), re.M).group(1))


n_controls = 0
lib = os.path.join(src, "data", "controls", "compact-car.csv")
if os.path.exists(lib):
    with open(lib) as fh:
        lines = [l for l in fh if l.strip() and not l.startswith("#")]
    n_controls = len(lines) - 1

words = {
    "en": {"title": "Arm function report", "verdicts": ["out of reach", "can be used",
                                                         "too heavy", "within reach",
                                                         "not reached", "arm: not measured"],
           "page": "Page {k} of {n}", "comma": False, "band_neg": "({lo} to {hi})"},
    "it": {"title": "Referto sulla funzione del braccio",
           "verdicts": ["fuori portata", "utilizzabile", "troppo pesante", "a portata",
                        "non raggiunto", "braccio sinistro: non misurato"],
           "page": "Pagina {k} di {n}", "comma": True, "band_neg": "(da {lo} a {hi})"},
}

for lang in ("en", "it"):
    w = words[lang]
    pdf = os.path.join(tmp, f"report-{lang}.pdf")
    rc, out, err = cli_run("report", "--session", "1", "--out", pdf, "--lang", lang, env=EPOCH)
    check(f"{lang}: exit 0", rc == 0, err)
    if rc:
        continue
    info = tool("pdfinfo", pdf)
    check(f"{lang}: A4", re.search(r"Page size:\s+595\.28 x 841\.89 pts \(A4\)", info) is not None,
          info)
    n = pdf_pages(pdf)
    check(f"{lang}: several pages", 3 <= n <= 8, f"{n} pages")
    pages_of = globals().setdefault("pages_of", {})
    pages_of[lang] = n
    if lang == "it":
        # The Italian words are longer; the report keeps the English one's
        # pages (it was 6 against 5: wrapped table cells pushed §4 over).
        # Only the uncertainty analysis shows it: without its tables the
        # Italian report was 5 pages before look9's fix as well.
        check("it: as many pages as in English", n == pages_of.get("en"), str(pages_of))
    check(f"{lang}: says it wrote {n} pages", f"({n} " in out, out)
    check(f"{lang}: creator", re.search(r"Creator:\s+ArmDyn", info) is not None, info)
    check(f"{lang}: author is the workshop",
          re.search(r"Author:\s+Officina Mobilità Torino", info) is not None, info)
    check(f"{lang}: title names the patient", re.search(rf"Title:\s+.*{patient}", info) is not None,
          info)
    text = text_of(pdf)
    check(f"{lang}: title", w["title"] in text)
    check(f"{lang}: patient's name", patient in text)
    pages = text.split("\f")
    for k in range(1, n + 1):
        check(f"{lang}: page {k} says '{w['page'].format(k=k, n=n)}'",
              w["page"].format(k=k, n=n) in pages[k - 1])
        check(f"{lang}: page {k} has the patient's name in its header", patient in pages[k - 1])
    for name, unit, value in peaks:
        want = printed(name, unit, value, w["comma"])
        check(f"{lang}: peak {name} printed as '{want}'", want in text)
    # Each banded peak with its band after it (a cell may wrap: white space
    # made one space).
    flat_text = " ".join(text.split())
    for name, unit, value, band in banded_peaks:
        want = printed(name, unit, value, w["comma"]) + " " + printed_band(unit, band, w["comma"], w["band_neg"])
        check(f"{lang}: peak {name} printed with its band '{want}'", want in flat_text)
    if n_controls:
        # A verdict of two words may wrap inside its narrow cell: the text in
        # reading order with every run of white space made one space.
        flat = " ".join(text.split())
        found = sum(flat.count(v) for v in w["verdicts"])
        # The table's verdict column and the sentence of each control.
        check(f"{lang}: a verdict per control ({n_controls})", found >= n_controls,
              f"{found} verdicts")
    if lang == "en":
        flat = " ".join(text.split())
        # A moment never produced is "—" with one note, not an "∞" per row;
        # the controls not reached share one sentence.
        check("en: no '∞' in the controls table", "∞" not in flat)
        check("en: the 'never produced' note at most once",
              flat.count("there is no capacity to compare the demand with") <= 1)
        if len(phases) > 1:
            which = f"{fastest} of {len(phases)} (the fastest)"
            # movement time, time to peak, speed peaks, SPARC
            check(f"en: the reach figures say '{which}'", flat.count(which) == 4,
                  f"{flat.count(which)} times")
            # ... under a heading of their own (the column had none).
            check("en: the reach table's third column has a heading",
                  "Reach and workspace Value Movement" in flat,
                  flat[flat.find("Reach and workspace"):][:80])
        # The reach rows in reading order: the movement, then the space
        # (they came in the store's order: SPARC first).
        order = ["Movement time", "Time to peak hand speed", "Peaks of hand speed",
                 "Smoothness of the movement (SPARC)", "Longest reach from the shoulder",
                 "Volume of the workspace"]
        at = [flat.find(o, flat.find("Reach and workspace")) for o in order]
        check("en: the reach rows in order", all(a >= 0 for a in at) and at == sorted(at),
              str(list(zip(order, at))))
        # The hand speed plot marks the movements the metrics found (S.json),
        # as the Results screen does.
        for k in range(1, len(phases) + 1):
            check(f"en: the hand speed plot marks movement {k}", f"Movement {k}" in flat)
        check(f"en: no movement {len(phases) + 1} marked", f"Movement {len(phases) + 1}" not in flat)
        # A peak moment under 0.05 N·m (noise level) has no % of norm: "below
        # the measurable floor", never "0 %".
        tiny = [n for n, u, v in peaks if u == "N.m" and n.endswith("_moment") and abs(v) < 0.05]
        if tiny:
            check(f"en: peaks under the floor said so ({len(tiny)})",
                  flat.count("below the measurable floor") == len(tiny),
                  f"{flat.count('below the measurable floor')} of {tiny}")
            check("en: no '0 %' in the peak table", " 0 % " not in
                  flat[flat.find("Peak values"):flat.find("% of norm: the peak")], "")
        # The methods say which shoulder model the numbers came from, as the
        # CLI's summary does (the stored options say what was asked).
        said = {"fixed": "shoulder: fixed at its centre in the static trial (the paper's model), "
                         "not moving as asked",
                "moving": "shoulder: moving with its marker"}.get(shoulder_used, "?")
        check(f"en: the shoulder model used ({shoulder_used}) said", said in flat,
              flat[flat.find("shoulder:"):][:200])
        # The time axes reach the trial's end (240 frames at 60 Hz: 4 s) with a
        # tick there: the moment plots ended at 3.983 s with their last tick at 3.
        trial_s = 240 / 60
        res = flat[flat.find("Net joint moments"):flat.find("Workspace of the hand")]
        ticks = [float(x) for x in re.findall(r"(?<![\d.])(\d+(?:\.\d+)?)(?= )", res)]
        check("en: a time tick at the trial's end (4 s)", any(abs(t - trial_s) < 1e-9
                                                              for t in ticks), res[:400])
        # The torque components are signed along the segments' axes, the peaks
        # by the movement: a reader sees the same torque with both signs
        # (shoulder flexion 5.6 against T10y1 -5.6), so the page says why.
        if "Torque component" in flat:
            check("en: the torque components' signs explained",
                  "can have the opposite sign of the same joint's moment in Peak values" in flat)
        unreached = flat.count("was not reached in the recorded movements")
        check(f"en: one sentence for the controls not reached ({unreached} single ones)",
              unreached <= 1)
        # That sentence counts them and names none (the table does: listing
        # 11 labels again in bold made a paragraph of names, look6's tour).
        # The library's labels: a control not reached is in the table only,
        # every other one in the table and in its own sentence.
        m = re.search(r"(\d+) of (\d+) controls not reached in the recorded movements", flat)
        if n_controls and (m or unreached == 0):
            with open(lib) as fh:
                rows = [l for l in fh if l.strip() and not l.startswith("#")]
            col = rows[0].strip().split(",").index("label")
            import csv
            labels = [r[col] for r in csv.reader(rows[1:])]
            # The other hand's controls (the library's labels name the hand;
            # the demo analyses the right arm) are in the table only too.
            once = sum(1 for l in labels if flat.count(l) == 1 and "left hand" not in l)
            check("en: the controls not reached counted, not listed",
                  m is not None and int(m.group(1)) == once and int(m.group(2)) ==
                  n_controls - sum(1 for l in labels if "left hand" in l),
                  f"{m.group(0) if m else 'no count'}; {once} labels printed once")
            check("en: the old list of controls not reached gone",
                  "distance beyond the furthest the hand went" not in flat)
        # A control for the other hand is not scored against this arm: "not
        # measured" in the table and one sentence, never "not reached"
        # (look11: the left hand's grips at −327 mm, "not reached").
        if n_controls:
            import csv
            with open(lib) as fh:
                lrows = list(csv.DictReader(l for l in fh if l.strip() and not l.startswith("#")))
            left = sum(1 for r in lrows if "left hand" in r["label"])
            check(f"en: the {left} left-hand controls not measured",
                  left == 4 and flat.count("left arm: not measured") == left and
                  f"{left} controls are for the left hand: the left arm was not measured" in flat,
                  f"{flat.count('left arm: not measured')} of {left}")
        # The session's goal names the arm measured (look12: the demo's goal
        # was "steering with the left arm", its analysed arm the right, so
        # the report said its own goal's arm was not measured).
        goal = re.search(r"Goal\s+(.*?)\s+Vehicle", flat)
        goal_arm = re.search(r"\b(left|right) arm\b", goal.group(1)) if goal else None
        check("en: the goal names an arm", goal_arm is not None, goal.group(0) if goal else flat[:300])
        check("en: the goal's arm is the one measured", goal_arm is not None and
              f"the {goal_arm.group(1)} arm was not measured" not in flat and
              f"{goal_arm.group(1)} arm: not measured" not in flat,
              goal.group(0) if goal else "")
        # Trials as the window shows them: by kind and place in the session
        # (the trial list's order), never by the store's id.
        kinds = [r[2] for r in sorted(trial_rows, key=lambda r: int(r[0]))]
        check("en: the dynamic trial is 'Dynamic trial 1'", "Dynamic trial 1: " in flat and
              kinds.count("dynamic") >= 1)
        check("en: the static trial is 'Static trial'", ("Static trial: " in flat) ==
              (kinds.count("static") == 1))
        check("en: no trial named by its store id", re.search(r"\bTrial \d+", flat)
              is None, str(re.findall(r".{30}Trial \d+.{20}", flat)[:3]))
        raw = open(pdf, "rb").read()
        for k, sec in enumerate(["Patient and session", "Measurement quality", "Results",
                                 "Car controls", "Comparison with earlier sessions",
                                 "Recommendations"], 1):
            check(f"outline entry '{sec}'", f"/Title ({k}  {sec})".encode() in raw)
    if lang == "it":
        flat = " ".join(text.split())
        # The data files' texts (control labels, norm sources) in Italian
        # too, and one word per term: "seduta", "referto".
        for en_word in ("Steering rim", "Push/pull", "Parking brake", "spread not given",
                        "age of the sample", "linear from 25 y"):
            check(f"it: no '{en_word}' from the data files", en_word not in flat)
        if n_controls:
            check("it: control labels in Italian", "Volante" in flat)
        for wrong in ("sessione", "Sessione", "relazione", "Relazione"):
            check(f"it: no '{wrong}'", wrong not in flat)
    fonts = tool("pdffonts", pdf).splitlines()[2:]
    check(f"{lang}: fonts listed", len(fonts) >= 2, str(fonts))
    for f in fonts:
        check(f"{lang}: font embedded: {f.split()[0]}", f.split()[-5] == "yes", f)

# Byte for byte: two runs with the same date printed are the same file.
a, b = os.path.join(tmp, "a.pdf"), os.path.join(tmp, "b.pdf")
cli_run("report", "--session", "1", "--out", a, env=EPOCH)
cli_run("report", "--session", "1", "--out", b, env=EPOCH)
check("same PDF byte for byte", open(a, "rb").read() == open(b, "rb").read())
# Without SOURCE_DATE_EPOCH only the creation date differs (same day).
c, d = os.path.join(tmp, "c.pdf"), os.path.join(tmp, "d.pdf")
cli_run("report", "--session", "1", "--out", c)
import time
time.sleep(1.1)
cli_run("report", "--session", "1", "--out", d)
strip = lambda p: re.sub(rb"/(CreationDate|ModDate) \([^)]*\)", b"", open(p, "rb").read())
check("same PDF apart from the creation date", strip(c) == strip(d))

# Every page rendered: not blank, nothing in the margins.
prefix = os.path.join(tmp, "page")
subprocess.run(["pdftoppm", "-r", "60", a, prefix], check=True)
ppms = sorted(f for f in os.listdir(tmp) if f.startswith("page") and f.endswith(".ppm"))
check("every page rendered", len(ppms) == pdf_pages(a), str(ppms))
for f in ppms:
    data = open(os.path.join(tmp, f), "rb").read()
    m = re.match(rb"P6\s+(\d+)\s+(\d+)\s+255\s", data)
    wpx, hpx = int(m.group(1)), int(m.group(2))
    px = data[m.end():]
    check(f"{f}: A4 at 60 dpi", wpx in (496, 497) and hpx in (701, 702), f"{wpx}x{hpx}")
    dark = lambda x, y: sum(px[3 * (y * wpx + x):3 * (y * wpx + x) + 3]) < 720
    inked = sum(1 for y in range(0, hpx, 3) for x in range(0, wpx, 3) if dark(x, y))
    check(f"{f}: not blank", inked > 300, f"{inked} inked samples")
    # 48 pt side margins = 40 px; header from 34 pt (28 px); footer ends ~ 822 pt (685 px)
    margin = [(x, y) for y in range(hpx) for x in list(range(0, 36)) + list(range(wpx - 36, wpx))
              if dark(x, y)]
    margin += [(x, y) for y in list(range(0, 24)) + list(range(hpx - 12, hpx)) for x in range(wpx)
               if dark(x, y)]
    check(f"{f}: margins empty", not margin, str(margin[:5]))

# The logo: a PNG is drawn in the header; a missing one is named and left out.
logo = os.path.join(tmp, "logo.png")
raw = b"".join(b"\x00" + bytes([(x * 4) % 256, 90, 160]) * 64 for x in range(32))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
with open(logo, "wb") as fh:
    fh.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 32, 8, 2, 0, 0, 0))
             + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
e = os.path.join(tmp, "logo.pdf")
rc, out, err = cli_run("report", "--session", "1", "--out", e, "--logo", logo, "--workshop",
                       "Guida Libera S.r.l.", "--address", "Via Roma 1\n10100 Torino")
check("logo: exit 0", rc == 0, err)
images = tool("pdfimages", "-list", e).splitlines()[2:]
check("logo: one image per page", len(images) == pdf_pages(e), str(images))
text = text_of(e)
check("logo: workshop in the header", text.count("Guida Libera S.r.l.") >= pdf_pages(e))
check("logo: address in the header", "10100 Torino" in text)
check("logo: author", "Guida Libera S.r.l." in tool("pdfinfo", e))
missing = os.path.join(tmp, "no-such-logo.png")
f2 = os.path.join(tmp, "nologo.pdf")
rc, out, err = cli_run("report", "--session", "1", "--out", f2, "--logo", missing)
check("missing logo: still made", rc == 0 and os.path.exists(f2), err)
check("missing logo: named", missing in err and "warning" in err, err)
check("missing logo: no image", len(tool("pdfimages", "-list", f2).splitlines()) == 2)

# Recorded in the store with the file's SHA-256.
import hashlib
con = sqlite3.connect(db)
cols = [r[1] for r in con.execute("PRAGMA table_info(reports)")]
path_col = next(c for c in cols if "path" in c)
sha_col = next(c for c in cols if "sha" in c)
row = con.execute(f"SELECT {path_col}, {sha_col} FROM reports WHERE {path_col} = ? "
                  "ORDER BY id DESC", (f2,)).fetchone()
con.close()
check("report recorded", row is not None)
if row:
    check("its SHA-256", row[1] == hashlib.sha256(open(f2, "rb").read()).hexdigest())

# Comparison with an earlier session: the same trial kind (its name) analysed
# in the patient's later session 2 lists session 1's peaks beside its own.
rc, out, err = cli_run("trial", "add", "--session", "2", "--kind", "dynamic", "--rate", "60",
                       "--frames", "240", "--label", "lift forward to horizontal")
check("trial in session 2", rc == 0, err)
later = out.strip()
rc, _, err = cli_run("analyse", "--markers", os.path.join(tmp, "d.trc"), "--static",
                     os.path.join(tmp, "s.trc"), "--mass", "62", "--height", "1.66",
                     "--out", os.path.join(tmp, "t2.csv"), "--trial", later)
check("analysis in session 2", rc == 0, err)
g = os.path.join(tmp, "later.pdf")
rc, _, err = cli_run("report", "--session", "2", "--out", g, env=EPOCH)
check("report of session 2", rc == 0, err)
if rc == 0:
    layout = text_of(g, layout=True)
    comp = layout[layout.find("Comparison with earlier sessions"):]
    check("comparison names the earlier session", "10 March 2025" in comp[:3000], comp[:600])
    check("comparison: this session", "This session" in comp[:3000])
    elbow = next((v for n, u, v in peaks if n == "peak elbow_flexion moment"), None)
    if elbow is not None:
        want = printed("peak elbow_flexion moment", "N.m", elbow, False)
        line = next((l for l in comp.splitlines() if l.strip().startswith("Elbow flexion moment")),
                    "")
        # The same data analysed twice: the same peak in both sessions, no change.
        check("comparison: the elbow's peak in both sessions",
              line.count(want) == 2 and re.search(r"\s0 ?%", line) is not None, line)

# A long text breaks across pages, within a paragraph too.
n_before = pdf_pages(a)
words_long = " ".join(f"word{i:04d}" for i in range(1800))
rc, _, err = cli_run("session", "edit", "1", "--recommendations",
                     "First paragraph, short.\n" + words_long + " THE-END")
check("long recommendations stored", rc == 0, err)
h = os.path.join(tmp, "long.pdf")
rc, _, err = cli_run("report", "--session", "1", "--out", h, env=EPOCH)
check("long text: exit 0", rc == 0, err)
if rc == 0:
    n_long = pdf_pages(h)
    check("long text: more pages", n_long >= n_before + 2, f"{n_before} → {n_long}")
    pages_long = text_of(h).split("\f")
    joined = " ".join(pages_long)
    check("long text: first and last words printed",
          "word0000" in joined and "word1799" in joined and "THE-END" in joined)
    spread = [k for k, pg in enumerate(pages_long) if re.search(r"word\d{4}", pg)]
    check("long text: one paragraph over several pages", len(spread) >= 2, str(spread))
    missing_words = [i for i in range(1800) if f"word{i:04d}" not in joined]
    check("long text: no word lost at a page break", not missing_words, str(missing_words[:5]))
    last = pages_long[n_long - 1]
    check("long text: signature lines on the last page with text", "signature" in last and
          ("word" in last or "THE-END" in last), last[:300])
    for k in range(1, n_long + 1):
        check(f"long text: page {k} of {n_long} numbered", f"Page {k} of {n_long}" in
              pages_long[k - 1])

# Measurement quality in words: the README's bars (<= 2 mm good, <= 5 mm
# acceptable, more: recalibrate), set straight in the store.
def set_errors(e1, e2):
    con = sqlite3.connect(db)
    for cam, e in ((1, e1), (2, e2)):
        con.execute("UPDATE calibrations SET error_3d_mm = ? WHERE camera_id = "
                    "(SELECT id FROM cameras WHERE session_id = 1 AND camera_index = ?)",
                    (e, cam - 1))
    con.commit()
    con.close()


q = os.path.join(tmp, "quality.pdf")
PAIR = "3D error of the control points, for the pair of cameras:"


def pair_line(text):
    """The pair's 3D error: one line under the cameras' table, as the
    Calibration step says it; never on each camera's row."""
    flat = " ".join(text.split())
    at = flat.find(PAIR)
    cam_rows = [l for l in text.splitlines() if re.match(r"\s*Camera [12]\s", l)]
    return flat.count(PAIR), flat[at:at + 160] if at >= 0 else "", cam_rows


# Calibrated together (the Calibration step stores the pair's error on
# both cameras): said once (look11: "3.65 mm" on each camera's row).
set_errors(1.2, 1.2)
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = text_of(q, layout=True)
n, line, cam_rows = pair_line(quality)
check("quality: the pair's 3D error once", n == 1 and "1.20 mm — good." in line, line)
check("quality: no 3D error on the cameras' rows", len(cam_rows) == 2 and
      not any(" mm" in l for l in cam_rows), cam_rows)
check("quality: 1.20 mm printed once", " ".join(quality.split()).count("1.20 mm") == 1)
# Calibrated apart: the larger is judged, both are named.
set_errors(1.2, 3.4)
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = text_of(q, layout=True)
n, line, _ = pair_line(quality)
check("quality: the larger judged: acceptable", n == 1 and line.startswith(PAIR + " 3.40 mm — "
      "acceptable") and "1.20 mm and 3.40 mm" in line, line)
check("quality: within the bars", "Quality within the bars" in quality and
      "below the bars" not in quality)
set_errors(1.2, 6.1)
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = text_of(q, layout=True)
n, line, _ = pair_line(quality)
check("quality: 6.10 mm recalibrate", n == 1 and "6.10 mm — recalibrate" in line, line)
flatq = " ".join(quality.split())
check("quality: warning block", "Warning: the quality is below the bars" in flatq and
      flatq.count("above the 5 mm bar") == 1 and "Quality within the bars" not in flatq)
# Just past the bar: printed with the Calibration step's two decimals, so the
# number and its verdict agree (one decimal printed "5.0 mm  recalibrate").
set_errors(5.04, 5.04)
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = text_of(q, layout=True)
n, line, _ = pair_line(quality)
check("quality: 5.04 mm recalibrate", n == 1 and "5.04 mm — recalibrate" in line, line)
# An unnamed trial: its kind and place in the heading too, never the store's
# id ("3.1  Trial 2"). The label is put back after.
con = sqlite3.connect(db)
old_label = con.execute("SELECT label FROM trials WHERE id = ?", (dyn_id,)).fetchone()[0]
con.execute("UPDATE trials SET label = '' WHERE id = ?", (dyn_id,))
con.commit()
rc, _, err = cli_run("report", "--session", "1", "--out", q)
flatq = " ".join(text_of(q).split())
check("unnamed trial: '3.1 Dynamic trial 1'", "3.1 Dynamic trial 1 Dynamic trial 1: " in flatq and
      re.search(r"\bTrial \d+", flatq) is None, str(re.findall(r".{20}Trial \d+.{20}", flatq)[:3]))
con.execute("UPDATE trials SET label = ? WHERE id = ?", (old_label, dyn_id))
con.commit()
con.close()
set_errors(5.0, 2.0)  # the bars themselves are inside
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = text_of(q, layout=True)
check("quality: 5.0 mm acceptable, 2.0 mm good", "Quality within the bars" in quality, quality[:0])

# Issue 9: a static trial under 2 s is a quality warning (its noise turns the
# arm's axes). The demo's is 150 frames at 60 Hz (2.5 s: within the bars
# above); cut to 30 frames in the store it is 0.50 s, in English and Italian.
con = sqlite3.connect(db)
st_frames, st_rate = con.execute("SELECT frame_count, frame_rate_hz FROM trials "
                                 "WHERE session_id = 1 AND kind = 'static'").fetchone()
check("demo static trial: 2.5 s", st_frames == 150 and st_rate == 60, (st_frames, st_rate))
con.execute("UPDATE trials SET frame_count = 30 WHERE session_id = 1 AND kind = 'static'")
con.commit()
con.close()
rc, _, err = cli_run("report", "--session", "1", "--out", q)
quality = " ".join(text_of(q).split())
check("quality: short static trial warned", rc == 0 and "Warning: the quality is below the bars"
      in quality and "the static trial is 0.50 s long (30 frames), under the 2 s advised"
      in quality, quality[:3000])
rc, _, err = cli_run("report", "--session", "1", "--out", q, "--lang", "it")
quality = " ".join(text_of(q).split())
check("quality: short static trial warned in Italian", rc == 0 and
      "la prova statica dura 0,50 s (30 fotogrammi)" in quality, quality[:3000])
con = sqlite3.connect(db)
con.execute("UPDATE trials SET frame_count = ? WHERE session_id = 1 AND kind = 'static'",
            (st_frames,))
con.commit()
con.close()
# The frames averaged are those where every marker is seen by both cameras:
# one marker hidden from camera 1 after frame 59 leaves 60 (1.00 s), as the
# analysis of the reconstructed static trial counts them too (S.json).
import shutil
db2 = os.path.join(tmp, "demo-hidden.db")
shutil.copy(db, db2)
con = sqlite3.connect(db2)
cam1 = con.execute("SELECT id FROM cameras WHERE session_id = 1 ORDER BY camera_index").fetchone()[0]
con.execute("UPDATE points SET occluded = 1, u_px = NULL, v_px = NULL, uncertain = 0 "
            "WHERE trial_id = ? AND camera_id = ? AND marker_index = 2 AND frame >= 60",
            (static_id, cam1))
con.commit()
con.close()
rc, _, err = run(cli, "--db", db2, "report", "--session", "1", "--out", q)
quality = " ".join(text_of(q).split())
check("quality: static trial with 60 frames seen by both cameras warned", rc == 0 and
      "the static trial is 1.00 s long (60 frames)" in quality, quality[:3000])
s2 = os.path.join(tmp, "s2.trc")
rc, _, err = run(cli, "--db", db2, "reconstruct", "--trial", static_id, "--out", s2)
rc2, _, err2 = cli_run("analyse", "--markers", os.path.join(tmp, "d.trc"), "--static", s2,
                       "--mass", "62", "--height", "1.66", "--out", os.path.join(tmp, "t2.csv"),
                       "--summary", os.path.join(tmp, "s2.json"))
with open(os.path.join(tmp, "s2.json")) as f:
    s2j = json.load(f)
check("the analysis counts the same 60 frames", rc == 0 and rc2 == 0 and
      abs(s2j["lab_checks"]["static_s"] - 1.0) < 1e-12 and "static_trial_short" in s2j["warnings"],
      f"{err} {err2} {s2j.get('lab_checks')}")

# Bad requests.
rc, _, err = cli_run("report", "--session", "3", "--out", os.path.join(tmp, "x.pdf"))
check("session without analysis: exit 1", rc == 1 and "Session 3 has no analysis yet" in err, err)
rc, _, err = cli_run("report", "--session", "99", "--out", os.path.join(tmp, "x.pdf"))
check("unknown session: exit 1", rc == 1 and "99" in err, err)
rc, _, err = cli_run("report", "--session", "1", "--trial", static_id, "--out",
                     os.path.join(tmp, "x.pdf"))
check("static trial: exit 1", rc == 1 and "static" in err, err)
rc, out, _ = cli_run("trial", "add", "--session", "1", "--kind", "dynamic", "--rate", "60",
                     "--label", "not analysed")
rc, _, err = cli_run("report", "--session", "1", "--trial", out.strip(), "--out",
                     os.path.join(tmp, "x.pdf"))
check("trial without analysis: exit 1", rc == 1 and f"Trial {out.strip()} has no analysis yet"
      in err, err)
rc, _, err = cli_run("report", "--session", "1", "--trial", "999", "--out",
                     os.path.join(tmp, "x.pdf"))
check("unknown trial: exit 1", rc == 1 and "999" in err, err)
rc, _, err = cli_run("report", "--session", "2", "--trial", dyn_id, "--out",
                     os.path.join(tmp, "x.pdf"))
check("trial of another session: exit 1", rc == 1 and "not a trial of session 2" in err, err)
# The session's other (unanalysed) trial is left out of the report of all trials.
rc, _, err = cli_run("report", "--session", "1", "--out", os.path.join(tmp, "y.pdf"))
check("unanalysed trial left out", rc == 0 and "not analysed" not in text_of(
    os.path.join(tmp, "y.pdf")), err)
rc, _, err = cli_run("report", "--session", "1", "--lang", "fr", "--out",
                     os.path.join(tmp, "x.pdf"))
check("--lang fr: usage error", rc == 2 and "--lang" in err, err)
rc, _, err = cli_run("report", "--session", "1", "--lang", "it", "--out",
                     os.path.join(tmp, "noit.pdf"), env={"ARMDYN_LOCALEDIR": "/nonexistent"})
check("--lang it without the catalogue: made, with a warning",
      rc == 0 and "Italian catalogue is not installed" in err, err)
rc, _, err = cli_run("report", "--out", os.path.join(tmp, "x.pdf"))
check("no --session: usage error", rc == 2, err)
rc, _, err = cli_run("report", "--session", "1", "--out", os.path.join(tmp, "no", "dir", "x.pdf"))
check("unwritable --out: exit 1 naming it", rc == 1 and "x.pdf" in err, err)

# The analysis' options are told in words in the footer, in the report's
# language ("--sex female --side right" stood in English in the Italian
# report, look6's tour); the options as typed only on their own line of
# the quality section (to run the same analysis again). The norms' sources
# cite no internal document ("REFERENCE §6").
rc, _, err = cli_run("analyse", "--markers", os.path.join(tmp, "d.trc"), "--static",
                     os.path.join(tmp, "s.trc"), "--mass", "62", "--height", "1.66",
                     "--sex", "female", "--kinematics", "raw", "--max-gap", "5",
                     "--out", os.path.join(tmp, "t2.csv"), "--trial", dyn_id)
check("analyse with options: exit 0", rc == 0, err)
settings = {"en": ("analysis: armdyn", ["sex: female", "kinematics: marker by marker",
                                        "longest gap filled (frames): 5"],
                   "Analysis options (armdyn-cli analyse):"),
            "it": ("analisi: armdyn", ["sesso: femmina", "cinematica: marcatore per marcatore",
                                       "lacuna più lunga colmata (fotogrammi): 5"],
                   "Opzioni dell'analisi (armdyn-cli analyse):")}
for lang, (foot, words_, opt_line) in settings.items():
    pdf = os.path.join(tmp, f"options-{lang}.pdf")
    rc, _, err = cli_run("report", "--session", "1", "--out", pdf, "--lang", lang)
    check(f"{lang} options: exit 0", rc == 0, err)
    if rc:
        continue
    text = text_of(pdf)
    flat = " ".join(text.split())
    feet = [p[p.index(foot):] for p in text.split("\f") if foot in p]
    check(f"{lang} options: a footer on every page", len(feet) == pdf_pages(pdf), str(len(feet)))
    for f in feet[:1]:
        f = " ".join(f.split())
        for w_ in words_:
            check(f"{lang} options: the footer says '{w_}'", w_ in f, f)
        check(f"{lang} options: no command-line option in the footer", "--" not in f, f)
    check(f"{lang} options: the exact options once, in the quality section",
          flat.count(opt_line) == 1 and "--sex female" in flat and
          flat.count("--sex female") == 1, flat[flat.find(opt_line):][:120])
    check(f"{lang}: no internal 'REFERENCE §' cited", "REFERENCE" not in flat,
          flat[max(0, flat.find("REFERENCE") - 60):][:120])
    # The spline's smoothing in words, without a second colon ("smoothing:
    # automatic: quintic spline").
    spline = {"en": "smoothing: quintic spline, cut-off chosen automatically from the data",
              "it": "lisciamento: spline quintica, frequenza di taglio scelta automaticamente "
                    "dai dati"}[lang]
    check(f"{lang} options: '{spline}'", spline in flat, flat[flat.find("— "):][:160])

# The kinematics left to the default (rts since 2026-12-17): the stored
# options say which ran, so the footer and the smoothing line name it.
rc, _, err = cli_run("analyse", "--markers", os.path.join(tmp, "d.trc"), "--static",
                     os.path.join(tmp, "s.trc"), "--mass", "62", "--height", "1.66",
                     "--out", os.path.join(tmp, "t3.csv"), "--trial", dyn_id)
check("analyse, default kinematics: exit 0", rc == 0, err)
pdf = os.path.join(tmp, "default-kinematics.pdf")
rc, _, err = cli_run("report", "--session", "1", "--out", pdf, "--lang", "en")
check("default kinematics report: exit 0", rc == 0, err)
if rc == 0:
    flat = " ".join(text_of(pdf).split())
    check("default kinematics: the footer says 'kinematics: joint-space smoothing'",
          "kinematics: joint-space smoothing" in flat, flat[-400:])
    check("default kinematics: the smoothing is the joint-space Kalman smoother",
          "smoothing: joint-space Kalman smoother, cut-offs chosen automatically from the data"
          in flat and "smoothing: automatic:" not in flat,
          flat[flat.find("smoothing:"):][:160])
    # Its cut-offs are one per joint coordinate (the lowest, 0.2 Hz, of a
    # joint that hardly moved): said so, not "the effective cut-off 0.2 Hz".
    check("default kinematics: the cut-offs are those of the joint coordinates",
          "equivalent cut-off of each joint coordinate between" in flat and
          "effective cut-off" not in flat, flat[flat.find("smoothing:"):][:240])
# In Italian one word for smoothing, the one of the smoothing line
# ("lisciamento"): the footer said "smussamento" (bevelling).
pdf = os.path.join(tmp, "default-kinematics-it.pdf")
rc, _, err = cli_run("report", "--session", "1", "--out", pdf, "--lang", "it")
check("default kinematics report (it): exit 0", rc == 0, err)
if rc == 0:
    flat = " ".join(text_of(pdf).split())
    check("default kinematics (it): the footer says 'cinematica: lisciamento articolare'",
          "cinematica: lisciamento articolare" in flat, flat[-400:])
    check("default kinematics (it): the smoothing line says 'lisciamento'",
          "lisciamento: filtro di Kalman nello spazio articolare, frequenze di taglio scelte "
          "automaticamente dai dati" in flat,
          flat[flat.find("lisciamento:"):][:160])
    check("default kinematics (it): the cut-offs of the joint coordinates",
          "frequenza di taglio equivalente di ciascuna coordinata articolare tra" in flat,
          flat[flat.find("lisciamento:"):][:240])
    check("default kinematics (it): no 'smussamento'", "smussament" not in flat,
          flat[max(0, flat.find("smussament") - 60):][:120])

print(f"{checks} checks, {failures} failed")
sys.exit(1 if failures else 0)
