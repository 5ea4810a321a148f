"""e2e_words.py — the window's words in the language a test runs it in,
for the Python end-to-end tests that walk it in Italian (e2e-whole.py):
T() gives a source string (its msgid, as in the C code, with or without
its mnemonic's underscore) as the window shows it, read from the build's
catalogue (ARMDYN_LOCALEDIR/it/LC_MESSAGES/armdyn.mo); pattern() a regular
expression of a whole translated message with its numbers and names as
groups; number() a number as the window writes it (a decimal comma on the
it_IT.UTF-8 locale).

In Italian a msgid the catalogue does not hold fails the test: the walk
then finds an untranslated string rather than English words on an Italian
window.
"""
import gettext
import os
import re

lang = ""          # "" English, "it" the Italian catalogue, "it_IT" also the comma locale
_catalog = None    # msgid (underscores dropped) → msgstr (underscores dropped)
_plural = None     # the catalogue itself, for ngettext


def use(language):
    """The language of the walk: "", "it" or "it_IT"; reads the catalogue."""
    global lang, _catalog, _plural
    lang = language
    if not lang:
        return
    path = os.path.join(os.environ["ARMDYN_LOCALEDIR"], "it", "LC_MESSAGES", "armdyn.mo")
    with open(path, "rb") as f:
        _plural = gettext.GNUTranslations(f)
    _catalog = {}
    for key, text in _plural._catalog.items():  # (msgid, n) keys: plural forms, via ngettext
        if isinstance(key, str) and key:
            msgid = key.split("\x04", 1)[-1].replace("_", "")
            _catalog.setdefault(msgid, text.replace("_", ""))


def T(msgid, plural=None, n=1):
    """msgid as the window shows it (mnemonics' underscores dropped)."""
    if not lang:
        return (msgid if plural is None or n == 1 else plural).replace("_", "")
    if plural is not None:
        text = _plural.ngettext(msgid, plural, n)
        if text in (msgid, plural):
            raise KeyError("no Italian for \"%s\"" % msgid)
        return text.replace("_", "")
    key = msgid.replace("_", "")
    if key not in _catalog:
        raise KeyError("no Italian for \"%s\"" % msgid)
    return _catalog[key]


_FORMAT = re.compile(r"%(?:\.[0-9]+)?(?:z|l)?[sduf]")


def pattern(msgid, plural=None, whole=True):
    """A regular expression of the translated message (both plural forms
    when plural is given): each %d, %zu, %u a group of digits, %s a group
    of anything, %.2f a number with a point or a comma."""
    texts = [T(msgid)] if plural is None else [T(msgid, plural, 1), T(msgid, plural, 2)]
    alts = []
    for text in texts:
        out, at = [], 0
        for m in _FORMAT.finditer(text):
            out.append(re.escape(text[at:m.start()]))
            spec = m.group(0)
            out.append(r"(.+?)" if spec.endswith("s") else
                       r"([0-9]+[.,][0-9]+)" if spec.endswith("f") else r"([0-9]+)")
            at = m.end()
        out.append(re.escape(text[at:]))
        alts.append("".join(out))
    body = "|".join("(?:%s)" % a for a in alts) if len(alts) > 1 else alts[0]
    return re.compile(("^(?:%s)$" if whole else "(?:%s)") % body)


def number(text):
    """A number as the window writes it in the walk's locale."""
    return text.replace(".", ",") if lang == "it_IT" else text
