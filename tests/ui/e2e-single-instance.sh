#!/usr/bin/env bash
# One instance: a second `armdyn --db OTHER` hands OTHER to the running
# application and exits; the one window then shows OTHER's patients.
# usage: e2e-single-instance.sh ARMDYN DB_PROBE
set -uo pipefail
. "$(dirname "$0")/xdo.sh"
app=$1 probe=$2
e2e_begin
if [ -z "${DBUS_SESSION_BUS_ADDRESS:-}" ]; then echo "SKIP: no D-Bus session bus (run under dbus-run-session)"; exit 77; fi

"$app" --db "$tmp/first.db" &
pid=$!
win=$(find_window '^Patients$')
[ -n "$win" ] || fail "the first instance shows no window"
"$probe" demo "$tmp/second.db" || fail "cannot make the demo store"
timeout 15 "$app" --db "$tmp/second.db"; rc=$?
[ "$rc" -eq 0 ] || fail "the second armdyn exited with status $rc"
kill -0 "$pid" 2>/dev/null || fail "the first instance is gone"
sleep 1
n=$(xdotool search --onlyvisible --name '^Patients$' | wc -l)
[ "$n" -eq 1 ] || fail "$n windows, expected one"
# The demo patients are in the one window now: the search finds one.
xdotool windowfocus --sync "$win"
xdotool key ctrl+f; xdotool type --delay 25 'giulia'; xdotool key Return
for i in $(seq 50); do
  [ "$(xdotool getwindowname "$win")" = "Demo Giulia Ferrari" ] && break; sleep 0.1
done
[ "$(xdotool getwindowname "$win")" = "Demo Giulia Ferrari" ] ||
  fail "the window did not switch to the second database ($(xdotool getwindowname "$win"))"
xdotool key ctrl+q
for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid"; rc=$?; pid=
[ "$rc" -eq 0 ] || fail "the application exited with status $rc"
echo "ok: the second start went to the running window"
