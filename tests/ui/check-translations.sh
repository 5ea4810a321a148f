#!/usr/bin/env bash
# The Italian catalogue compiles (msgfmt --check) and covers every string:
# a .pot made now from po/POTFILES.in with the keywords of meson's glib
# preset, merged into po/it.po, leaves no untranslated and no fuzzy entry.
# usage: check-translations.sh SOURCE_ROOT
set -uo pipefail
src=$1
for t in xgettext msgmerge msgfmt msgattrib; do
  command -v $t >/dev/null || { echo "SKIP: $t is not installed (gettext)"; exit 77; }
done
tmp=${KEEP_POT_DIR:-$(mktemp -d)}; [ -n "${KEEP_POT_DIR:-}" ] || trap 'rm -rf "$tmp"' EXIT
cd "$src" || exit 1
grep -v '^\s*#' po/POTFILES.in | sed '/^\s*$/d' > "$tmp/files"
while read -r f; do [ -f "$f" ] || { echo "FAIL: po/POTFILES.in lists $f, which does not exist"; exit 1; }; done < "$tmp/files"
# Every source file that marks strings is listed.
missing=$(grep -lE '\b(N?_|ngettext)\(' app/*/*.c ui/*.c ui/*/*.c db/src/*.c 2>/dev/null | sort | comm -23 - <(sort "$tmp/files"))
[ -z "$missing" ] || { echo "FAIL: files with translatable strings missing from po/POTFILES.in:"; echo "$missing"; exit 1; }

xgettext --package-name=armdyn --from-code=UTF-8 --add-comments \
  --keyword=_ --keyword=N_ --keyword=C_:1c,2 --keyword=NC_:1c,2 \
  --keyword=g_dcgettext:2 --keyword=g_dngettext:2,3 --keyword=g_dpgettext2:2c,3 \
  --flag=N_:1:pass-c-format --flag=C_:2:pass-c-format --flag=NC_:2:pass-c-format \
  --flag=g_dngettext:2:pass-c-format --flag=g_strdup_printf:1:c-format \
  --flag=g_string_printf:2:c-format --flag=g_string_append_printf:2:c-format \
  --flag=g_error_new:3:c-format --flag=g_set_error:4:c-format \
  --flag=g_printerr:1:c-format --flag=g_print:1:c-format \
  -f "$tmp/files" -o "$tmp/armdyn.pot" || { echo "FAIL: xgettext"; exit 1; }
msgfmt --check -o /dev/null po/it.po || { echo "FAIL: po/it.po does not compile"; exit 1; }
msgmerge --quiet --no-fuzzy-matching -o "$tmp/it.po" po/it.po "$tmp/armdyn.pot" || exit 1
msgfmt --check -o /dev/null "$tmp/it.po" || { echo "FAIL: merged catalogue does not compile"; exit 1; }
untranslated=$(msgattrib --untranslated --no-obsolete "$tmp/it.po" | grep -c '^msgid ' )
fuzzy=$(msgattrib --only-fuzzy --no-obsolete "$tmp/it.po" | grep -c '^msgid ')
total=$(grep -c '^msgid ' "$tmp/armdyn.pot")
# msgattrib prints the header entry (msgid "") when anything is listed.
[ "$untranslated" -gt 0 ] && untranslated=$((untranslated - 1))
[ "$fuzzy" -gt 0 ] && fuzzy=$((fuzzy - 1))
if [ "$untranslated" -ne 0 ] || [ "$fuzzy" -ne 0 ]; then
  echo "FAIL: po/it.po: $untranslated untranslated, $fuzzy fuzzy of $((total - 1)) strings:"
  msgattrib --untranslated --no-obsolete "$tmp/it.po" | grep -A1 '^msgid ' | head -40
  exit 1
fi
# One Italian word for each clinical term, everywhere (the window, the CLI,
# the report): a session is a "seduta", a report a "referto"; in the window
# and the report a marker is a "marcatore". Checked where
# the English says "session" or "report", so that "in relazione a" stays free.
python3 - "$tmp/it.po" <<'PY' || exit 1
import re, sys
terms = [(r"\bsessions?\b", r"\bsession[ei]\b", "seduta/sedute"),
         (r"\breports?\b", r"\brelazion[ei]\b", "referto/referti")]
bad = 0
for entry in open(sys.argv[1], encoding="utf-8").read().split("\n\n"):
    if entry.lstrip().startswith("#~"):
        continue
    refs = " ".join(l for l in entry.splitlines() if l.startswith("#:"))
    ids, strs, cur = [], [], None
    for line in entry.splitlines():
        if line.startswith("msgid"): cur = ids
        elif line.startswith("msgstr"): cur = strs
        elif line.startswith(("#", "msgctxt")): cur = None
        if cur is not None and '"' in line:
            cur.append(line[line.index('"') + 1:line.rindex('"')])
    msgid, msgstr = "".join(ids), "".join(strs)
    # The window and the report say "marcatore", as the digitiser's list
    # does (the command-line help may keep the technical "marker").
    window = "ui/" in refs or "data/" in refs
    for en, it, want in terms + ([(r"\bmarkers?\b", r"\bmarker\b", "marcatore/marcatori")]
                                 if window else []):
        if re.search(en, msgid, re.I) and re.search(it, msgstr, re.I):
            print(f"FAIL: po/it.po says {re.search(it, msgstr, re.I).group(0)!r} for {msgid[:60]!r}: use {want}")
            bad += 1
sys.exit(1 if bad else 0)
PY
# The shipped data files' texts for people (car controls' labels, norms'
# sources) are in the catalogue: ui/render/ad-report-data-texts.c lists them.
python3 - "$tmp/armdyn.pot" <<'PY' || exit 1
import csv, glob, re, sys
ids, cur = set(), None
for line in open(sys.argv[1], encoding="utf-8"):
    if line.startswith("msgid "): cur = [line[6:].strip()[1:-1]]
    elif line.startswith('"') and cur is not None: cur.append(line.strip()[1:-1])
    else:
        if cur is not None: ids.add(re.sub(r'\\(.)', r'\1', "".join(cur)))
        cur = None
want = [(f, "label") for f in sorted(glob.glob("data/controls/*.csv"))]
want += [(f, "source") for f in ("data/norms/isometric.csv", "data/norms/factors.csv")]
bad = 0
for f, col in want:
    rows = [l for l in open(f, encoding="utf-8") if not l.startswith("#")]
    for r in csv.DictReader(rows):
        if r[col] not in ids:
            print(f"FAIL: {f}: {col} {r[col][:60]!r} is not in ui/render/ad-report-data-texts.c")
            bad += 1
sys.exit(1 if bad else 0)
PY
echo "ok: po/it.po translates all $((total - 1)) strings"
