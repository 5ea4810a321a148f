#!/usr/bin/env bash
# db-probe serve (the e2e technician's one store reader): a request answered
# as the one-shot call answers it, then end|0; a patient added by another
# process (armdyn-cli, while the reader stays open) found by the next
# request (the WAL's latest state, no read transaction left open); a
# request that is not one: end|2, and the reader goes on.
# usage: check-probe-serve.sh DB_PROBE ARMDYN_CLI
set -uo pipefail
probe=$1 cli=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
db=$tmp/serve.db
fail() { echo "FAIL: $*"; exit 1; }
add() { "$cli" --db "$db" patient add --name "$1" --birth 1970-01-02 --sex F --mass 60 \
          --height 1.6 >/dev/null || fail "armdyn-cli patient add $1"; }
add "Anna Primo"
coproc SERVE { "$probe" serve "$db"; }
# One request: its answer's lines (without end|…) in $answer, its status in $status.
ask() {
  local line
  answer="" status=""
  echo "$*" >&"${SERVE[1]}"
  while IFS= read -r -t 20 line <&"${SERVE[0]}"; do
    case $line in
      end\|*) status=${line#end|}; return 0 ;;
      *) answer+="$line"$'\n' ;;
    esac
  done
  fail "no answer to '$*'"
}
once=$("$probe" find "$db" Primo) || fail "db-probe find"
ask find Primo
[ "$status" = 0 ] && [ "$answer" = "$once"$'\n' ] && [ -n "$once" ] ||
  fail "find Primo: served '$answer' (end|$status), one-shot '$once'"
ask find Secondo
[ "$status" = 0 ] && [ -z "$answer" ] || fail "find Secondo before it was added: '$answer'"
add "Bruno Secondo"
ask find Secondo
[ "$status" = 0 ] && [ "$(printf '%s' "$answer" | grep -c '^Bruno Secondo|')" = 1 ] ||
  fail "a patient added while the reader was open: served '$answer' (end|$status)"
ask nonsense 1
[ "$status" = 2 ] || fail "a request that is not one: end|$status"
ask find Secondo
[ -n "$answer" ] && [ "$status" = 0 ] || fail "the reader stopped after a bad request"
exec {SERVE[1]}>&-
wait "$SERVE_PID" || fail "db-probe serve exited $?"
echo "ok: db-probe serve answers as the one-shot call, sees another process's commit, goes on after a bad request"
