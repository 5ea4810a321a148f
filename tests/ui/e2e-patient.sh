#!/usr/bin/env bash
# End to end through the real window (xdotool on X11): the application
# starts on a store holding the demo patients; a patient is created through
# the New Patient dialog — which first refuses a mass of 500 kg and stays
# open — then found again with an accent- and case-free search, opened, given
# a session; the application quits cleanly and the store, read through the
# db API (db-probe), holds exactly what was typed.
# Screenshots (test artefacts) go to $ARTEFACTS (default: this folder).
# usage: e2e-patient.sh ARMDYN DB_PROBE
set -uo pipefail
. "$(dirname "$0")/xdo.sh"
app=$1 probe=$2
e2e_begin e2e-failure.png
command -v import >/dev/null || { echo "SKIP: imagemagick (import) is not installed"; exit 77; }

db=$tmp/e2e.db
# Waits for a visible window whose title matches the regex $1; prints its id.
wait_window() {
  local id
  id=$(find_window "$1")
  [ -n "$id" ] || fail "no window titled /$1/ appeared"
  echo "$id"
}
title_is() { # window, expected title, what
  local t i
  for i in $(seq 50); do
    t=$(xdotool getwindowname "$1" 2>/dev/null)
    [ "$t" = "$2" ] && return 0
    sleep 0.1
  done
  fail "$3: the window title is '$t', expected '$2'"
}
keys() { xdotool key --delay 40 "$@"; }
# A closed dialog leaves X's input focus on the root window: Xvfb has no
# window manager to give it back to the main window. The keys then go to
# whatever window the pointer is over — the main window if the previous
# test left the pointer there — and GTK drops some of them (seen: Return on
# the list after a search did nothing, 3 runs out of 3, when e2e-patient
# ran after e2e-digitiser-it). Focus the main window as a window manager
# would.
refocus() { xdotool windowfocus --sync "$win"; }
# Return on the patient the search left selected, then the window's title
# must be the patient's: a Return that a busy machine dropped while the
# list was refiltered (seen at load 15: the row selected, nothing opened)
# is pressed again, once, when the window still shows the list after 5 s.
open_match() { # expected title, what
  local i
  keys Return
  for i in $(seq 50); do
    [ "$(xdotool getwindowname "$win" 2>/dev/null)" = "Patients" ] || break
    sleep 0.1
  done
  [ "$(xdotool getwindowname "$win" 2>/dev/null)" = "Patients" ] && keys Return
  title_is "$win" "$1" "$2"
}
type_text() { xdotool type --delay 25 "$1"; }
# A character outside the keyboard's map by GTK's own Unicode entry
# (Ctrl+Shift+U, the hex code, space): `xdotool type` would remap a spare
# key for it, and under load GTK may read the keymap after it was restored
# and drop the character (seen in CI: 'Niccol Rossi').
type_unicode() { keys ctrl+shift+u; xdotool type --delay 40 "$1"; keys space; }

"$probe" demo "$db" || fail "cannot make the demo store"
"$app" --db "$db" &
pid=$!

win=$(wait_window '^Patients$')
xdotool windowfocus --sync "$win"
title_is "$win" "Patients" "start"

keys ctrl+n
dlg=$(wait_window '^New Patient$')
xdotool windowfocus --sync "$dlg"
type_text 'Niccol'; type_unicode f2; type_text ' Rossi'   # Niccolò Rossi
keys alt+b; type_text '1958-03-12'
keys alt+s Down Down            # Female, then Male
keys alt+h; type_text '1.68'
keys alt+m; type_text '500'
keys Return
sleep 0.5
# An invalid mass: Save is insensitive, Enter does nothing, the dialog stays.
xdotool getwindowname "$dlg" >/dev/null 2>&1 || fail "the dialog closed on a mass of 500 kg"
[ "$(xdotool getwindowname "$dlg")" = "New Patient" ] || fail "the dialog is gone after an invalid mass"
import -window "$dlg" "$out/e2e-invalid-mass.png"
keys alt+m ctrl+a; type_text '72.5'
keys Return
# Saved: the dialog closes and the window shows the new patient.
title_is "$win" "Niccolò Rossi" "after saving"
refocus

keys ctrl+shift+n
sdlg=$(wait_window '^New Session$')
xdotool windowfocus --sync "$sdlg"
type_text 'steering with the left arm'
keys alt+v; type_text 'Fiat Panda'
keys Return
title_is "$win" "Niccolò Rossi" "after creating the session"
refocus
sleep 0.5
import -window "$win" "$out/e2e-session.png"

keys alt+Left
title_is "$win" "Niccolò Rossi" "back to the patient"
# The session and the patient pages have the same title, so the check above
# passes at once: give the first step back its page change before the next
# (a second alt+Left sent during it was lost once in 4 runs at load 9, and
# once at load 12 after the wait below). alt+Left again while the title is
# not the list's after 5 s: on the list it does nothing, so a late step
# back cannot take the window past it.
sleep 1
for i in 1 2 3; do
  keys alt+Left
  for j in $(seq 50); do
    [ "$(xdotool getwindowname "$win" 2>/dev/null)" = "Patients" ] && break 2
    sleep 0.1
  done
done
title_is "$win" "Patients" "back to the patients"

# Search without accent and in another case: the list holds 4 patients,
# Enter opens the first match, so a search that does not filter would
# open "Demo Giulia Ferrari" instead.
keys ctrl+f; type_text 'NICCOLO'
sleep 1  # the search filters the list a moment after the last key
import -window "$win" "$out/e2e-search.png"
open_match "Niccolò Rossi" "the search for NICCOLO"
keys alt+Left
title_is "$win" "Patients" "back after the search"
# Down from the search entry goes into the list, Enter opens the row.
keys ctrl+f; type_text 'zoe'
sleep 1
keys Down
sleep 0.3
open_match "Demo Zoë Lindqvist-Ødegård" "Down and Enter on the search for zoe"
keys alt+Left
title_is "$win" "Patients" "back after the second search"
keys ctrl+f; keys Escape
sleep 0.6
import -window root "$out/main-window.png"

keys ctrl+q
for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "the application did not quit on Ctrl+Q"
wait "$pid"; rc=$?; pid=
[ "$rc" -eq 0 ] || fail "the application exited with status $rc"

found=$("$probe" find "$db" niccolo)
expected='Niccolò Rossi|1958-03-12|M|72.50|1.68|1'
[ "$found" = "$expected" ] || fail "the store holds '$found', expected '$expected'"
all=$("$probe" find "$db" "" | wc -l)
[ "$all" -eq 4 ] || fail "the store holds $all patients, expected 3 demo ones + 1"
echo "ok: created, refused 500 kg, found by 'NICCOLO', session added, stored: $found"
