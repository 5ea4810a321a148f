#!/usr/bin/env bash
# test_db_cli.sh — the database commands of armdyn-cli as a user and a
# script see them: ids printed, exit statuses (0 ok, 1 bad input, 2 usage),
# errors naming the field and the file, accent-insensitive search, CSV
# quoting, --db over ARMDYN_DB over the XDG default, backup/check/restore,
# a damaged file refused and left byte-identical.
set -u
cli=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
checks=0
check() { # description, then a command that must succeed
  local what=$1; shift
  checks=$((checks + 1))
  if ! "$@"; then
    echo "FAIL: $what" >&2
    failures=$((failures + 1))
  fi
}
status_is() { # expected status, command...
  local want=$1; shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [ "$got" -eq "$want" ] || { echo "  status $got, expected $want: $*" >&2; cat "$tmp/err" >&2; return 1; }
}
has() { grep -qF -- "$2" "$1" || { echo "  '$2' not in $1:" >&2; cat "$1" >&2; return 1; }; }

# No umask to hide a too-open mode: 0600/0700 must come from the program.
umask 000
export HOME=$tmp/home XDG_DATA_HOME=$tmp/xdg
unset ARMDYN_DB
db=$tmp/a.db
run() { "$cli" --db "$db" "$@"; }

# reading never creates a store: a mistyped --db is an error, not an empty list
check "list on a missing file refused" status_is 1 "$cli" --db "$tmp/typo.db" patient list
check "  says so" has "$tmp/err" "no database there yet"
check "  and creates nothing" [ ! -e "$tmp/typo.db" ]
check "session list on a missing file refused" status_is 1 "$cli" --db "$tmp/typo.db" session list --patient 1
check "  and creates nothing" [ ! -e "$tmp/typo.db" ]

# add prints the new id
id1=$(run patient add --name "José Müller" --birth 1970-01-02 --sex M --mass 80.5 --height 1.8 \
  --diagnosis 'stroke, "left"' --dominant right --affected left)
check "add prints id 1" [ "$id1" = 1 ]
id2=$(run patient add --name "Zoë Ødegård" --birth 1990-06-15 --sex F --mass 60 --height 1.65 \
  --consent 2024-01-01 --code "R-77")
check "add prints id 2" [ "$id2" = 2 ]
check "file mode 0600" [ "$(stat -c %a "$db")" = 600 ]

# invalid values: exit 1, the field named, nothing stored
check "future birth refused" status_is 1 run patient add --name X --birth 2999-01-01 --sex F --mass 60 --height 1.6
check "  names the field" has "$tmp/err" "Birth date"
check "  names the file" has "$tmp/err" "$db"
check "  writes the days as typed (ISO)" has "$tmp/err" "2999-01-01 is after today, $(date +%Y-%m-%d)"
# In Italian too: the command line types ISO, so the message shows ISO (it
# showed 01/01/2999, the window's format, which no option here accepts).
check "future birth refused in Italian" status_is 1 env LANGUAGE=it \
  ARMDYN_LOCALEDIR="$(dirname "$cli")/../po" "$cli" --db "$db" patient add --name X \
  --birth 2999-01-01 --sex F --mass 60 --height 1.6
check "  writes the days as typed (ISO)" has "$tmp/err" "2999-01-01 è dopo oggi, $(date +%Y-%m-%d)"
check "negative mass refused" status_is 1 run patient add --name X --birth 1999-01-01 --sex F --mass -60 --height 1.6
check "  names the field" has "$tmp/err" "Body mass must be between 20 and 250 kg"
check "bad sex refused" status_is 1 run patient add --name X --birth 1999-01-01 --sex Q --mass 60 --height 1.6
check "  names the field" has "$tmp/err" "Sex"
# usage errors: exit 2
check "missing option" status_is 2 run patient add --name X --birth 1999-01-01 --sex F --mass 60
check "  says which" has "$tmp/err" "--height"
check "not a number" status_is 2 run patient add --name X --birth 1999-01-01 --sex F --mass 60kg --height 1.6
check "unknown option" status_is 2 run patient list --colour
check "unknown subcommand" status_is 2 run patient frobnicate
check "nothing was stored" [ "$(run patient list --csv | wc -l)" = 3 ]

# search: case and accents ignored, every word, or the id
check "search jose" status_is 0 run patient search "JOSE muller"
check "  finds José" has "$tmp/out" "José Müller"
check "search odegard" status_is 0 run patient search odegard --csv
check "  finds Zoë" has "$tmp/out" "2,Zoë Ødegård,R-77,"
check "search by id" status_is 0 run patient search 2 --csv
check "  one row" [ "$(wc -l <"$tmp/out")" = 2 ]
check "search by record number" status_is 0 run patient search r-77 --csv
check "  finds it" has "$tmp/out" "Zoë"
check "search without hit" status_is 0 run patient search nobody
check "  says so" has "$tmp/out" "No patients."

# CSV quoting and exact values
run patient list --csv >"$tmp/list.csv"
check "csv header" has "$tmp/list.csv" "id,name,code,birth_date,sex,mass_kg,height_m,"
check "csv quotes commas and quotes" has "$tmp/list.csv" '"stroke, ""left"""'
check "csv numbers" has "$tmp/list.csv" ",M,80.5,1.8,right,left,"

# show and edit
check "edit" status_is 0 run patient edit 1 --mass 81.25 --notes "it's fine"
check "show" status_is 0 run patient show 1
check "  new mass" has "$tmp/out" "81.2 kg"
check "  notes" has "$tmp/out" "it's fine"
check "edit invalid" status_is 1 run patient edit 1 --height 178
check "  names the field" has "$tmp/err" "Height"
check "show unknown" status_is 1 run patient show 99
check "  says so" has "$tmp/err" "no patient 99"

# sessions
sid=$(run session add --patient 1 --date 2024-02-03 --goal "steering, left arm" --vehicle Panda)
check "session add prints id" [ "$sid" = 1 ]
check "session before birth" status_is 1 run session add --patient 1 --date 1960-01-01
check "session of unknown patient" status_is 1 run session add --patient 42
check "session list" status_is 0 run session list --patient 1 --csv
check "  row" has "$tmp/out" '1,1,2024-02-03,,,Panda,"steering, left arm",'
check "session list needs --patient" status_is 2 run session list
check "delete needs --yes" status_is 1 run patient delete 1
check "  names what goes" has "$tmp/err" "1 session"

# session delete, audit log
s2=$(run session add --patient 2 --date 2024-03-03 --goal "to delete")
check "session delete needs --yes" status_is 1 run session delete "$s2"
check "session delete" status_is 0 run session delete "$s2" --yes
check "  gone" status_is 1 run session show "$s2"
check "audit" status_is 0 run audit --entity session --id "$s2" --csv
check "  insert and delete, by whom" grep -q ",$(id -un),delete,session,$s2," "$tmp/out"
check "  both" [ "$(wc -l <"$tmp/out")" = 3 ]
check "audit without entries" status_is 0 run audit --entity patient --id 999
check "  says so" has "$tmp/out" "No entries."
check "audit of a patient edit" status_is 0 run audit --entity patient --id 1
check "  names the fields" has "$tmp/out" "mass_kg,notes"

# backup, check, restore
check "check" status_is 0 run check
check "  ok" has "$tmp/out" "ok"
check "backup" status_is 0 run backup --to "$tmp/b.db"
check "backup never overwrites" status_is 1 run backup --to "$tmp/b.db"
check "backup checks out" status_is 0 "$cli" --db "$tmp/b.db" check
check "delete with --yes" status_is 0 run patient delete 1 --yes
check "  gone" status_is 1 run patient show 1
check "restore" status_is 0 run restore --from "$tmp/b.db"
check "  back" status_is 0 run patient show 1

# --db over ARMDYN_DB over the XDG default
ARMDYN_DB=$tmp/env.db "$cli" patient add --name Env --birth 1980-01-01 --sex F --mass 60 --height 1.6 >/dev/null
check "ARMDYN_DB used" [ -f "$tmp/env.db" ]
ARMDYN_DB=$tmp/env.db "$cli" --db "$tmp/opt.db" patient add --name Opt --birth 1980-01-01 --sex F --mass 60 --height 1.6 >/dev/null
check "--db wins" [ -f "$tmp/opt.db" ]
check "  env file untouched" [ "$(ARMDYN_DB=$tmp/env.db "$cli" patient list --csv | wc -l)" = 2 ]
"$cli" patient add --name Xdg --birth 1980-01-01 --sex F --mass 60 --height 1.6 >/dev/null
check "XDG default" [ -f "$XDG_DATA_HOME/armdyn/armdyn.db" ]
check "  folder 0700" [ "$(stat -c %a "$XDG_DATA_HOME/armdyn")" = 700 ]

# a damaged file: refused, exit 1, left byte-identical
cp "$tmp/b.db" "$tmp/bad.db"
size=$(stat -c %s "$tmp/bad.db")
dd if=/dev/urandom of="$tmp/bad.db" bs=1 seek=$((size / 2)) count=3000 conv=notrunc 2>/dev/null
cp "$tmp/bad.db" "$tmp/bad.copy"
check "damaged refused" status_is 1 "$cli" --db "$tmp/bad.db" check
check "  says damaged" has "$tmp/err" "damaged"
check "damaged refused by patient list" status_is 1 "$cli" --db "$tmp/bad.db" patient list
check "  byte-identical" cmp -s "$tmp/bad.db" "$tmp/bad.copy"
echo "not a database" >"$tmp/notes.txt"
check "foreign refused" status_is 1 "$cli" --db "$tmp/notes.txt" patient list
check "  says so" has "$tmp/err" "not an ArmDyn database"
check "  untouched" [ "$(cat "$tmp/notes.txt")" = "not a database" ]

echo "$checks checks, $failures failed"
[ "$failures" -eq 0 ]
