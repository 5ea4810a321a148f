#!/usr/bin/env bash
# A damaged or foreign file given to `armdyn --db` gives an error dialog
# (not a crash), the window stays usable, the application quits normally
# and the file is left byte for byte as it was.
# usage: e2e-corrupt.sh ARMDYN DB_PROBE
set -uo pipefail
. "$(dirname "$0")/xdo.sh"
app=$1 probe=$2
e2e_begin e2e-corrupt-failure.png

# 1. a real store with pages overwritten in the middle (integrity check);
"$probe" demo "$tmp/damaged.db" || fail "cannot make the demo store"
size=$(stat -c %s "$tmp/damaged.db")
[ "$size" -gt 8192 ] || fail "the demo store is too small to damage ($size bytes)"
head -c 4096 /dev/urandom | dd of="$tmp/damaged.db" bs=4096 seek=1 conv=notrunc status=none
# 2. a file that is not a database at all;
printf 'Patient list exported from another program\n%.0s' $(seq 200) > "$tmp/foreign.db"
# 3. a database of another program (valid SQLite, wrong application id).
"$probe" demo "$tmp/other.db" && printf '\x00\x00\x00\x01' |
  dd of="$tmp/other.db" bs=1 seek=68 conv=notrunc status=none

for f in damaged foreign other; do
  file=$tmp/$f.db
  before=$(sha256sum "$file" | cut -d' ' -f1)
  "$app" --db "$file" &
  pid=$!
  dlg=$(find_window '^Cannot Open the Database$')
  [ -n "$dlg" ] || fail "$f: no error dialog appeared"
  kill -0 "$pid" 2>/dev/null || fail "$f: the application died"
  sleep 0.3
  import -window root "$out/e2e-corrupt-$f.png"
  xdotool windowfocus --sync "$dlg"
  xdotool key Return
  win=$(find_window '^ArmDyn$')
  [ -n "$win" ] || fail "$f: the main window is not on its welcome page after the error"
  xdotool windowfocus --sync "$win"
  xdotool key ctrl+q
  for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && fail "$f: the application did not quit"
  wait "$pid"; rc=$?; pid=
  [ "$rc" -eq 0 ] || fail "$f: the application exited with status $rc"
  after=$(sha256sum "$file" | cut -d' ' -f1)
  [ "$before" = "$after" ] || fail "$f: the file was changed"
  echo "ok: $f file refused with a dialog, file untouched"
done
