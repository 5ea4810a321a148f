#!/usr/bin/env bash
# The language follows the system: with Italian asked for (LANGUAGE=it) the
# window, the patient form and the store's validation message are Italian.
# Writes main-window-it.png and dialog-it.png.
# usage: e2e-italian.sh ARMDYN DB_PROBE
set -uo pipefail
. "$(dirname "$0")/xdo.sh"
app=$1 probe=$2
e2e_begin e2e-italian-failure.png
[ -f "${ARMDYN_LOCALEDIR:-}/it/LC_MESSAGES/armdyn.mo" ] ||
  { echo "SKIP: the Italian catalogue is not built (ARMDYN_LOCALEDIR)"; exit 77; }
"$probe" demo "$tmp/demo.db" || fail "cannot make the demo store"
LANGUAGE=it "$app" --db "$tmp/demo.db" &
pid=$!
win=$(find_window '^Pazienti$')
[ -n "$win" ] || fail "no window titled 'Pazienti'"
sleep 0.5
import -window "$win" "$out/main-window-it.png"
xdotool windowfocus --sync "$win"
xdotool key ctrl+n
dlg=$(find_window '^Nuovo paziente$')
[ -n "$dlg" ] || fail "no dialog titled 'Nuovo paziente'"
xdotool windowfocus --sync "$dlg"
xdotool key alt+m; xdotool type --delay 25 '500'
sleep 0.5
import -window "$dlg" "$out/dialog-it.png"
xdotool key Escape
xdotool windowfocus --sync "$win"
xdotool key ctrl+q
for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid"; rc=$?; pid=
[ "$rc" -eq 0 ] || fail "the application exited with status $rc"
echo "ok: Italian window and form"
