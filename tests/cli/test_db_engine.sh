#!/usr/bin/env bash
# test_db_engine.sh — the engine commands with the store (issue 5):
# calibrate --session saves the cameras and calibrations, reconstruct
# --trial saves the tracks as digitised points and can reconstruct from the
# store alone (points and calibrations), analyse --trial saves the results.
# The independent truth: the file chain (calib.ini, track files) and the
# store chain must give byte-identical torques, because the store keeps
# every number exactly.
set -u
cli=$1
probe=${2:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
checks=0
check() {
  local what=$1; shift
  checks=$((checks + 1))
  "$@" || { echo "FAIL: $what" >&2; failures=$((failures + 1)); }
}
status_is() {
  local want=$1; shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [ "$got" -eq "$want" ] || { echo "  status $got, expected $want: $*" >&2; cat "$tmp/err" >&2; return 1; }
}
has() { grep -qF -- "$2" "$1" || { echo "  '$2' not in $1:" >&2; cat "$1" >&2; return 1; }; }

export ARMDYN_DB=$tmp/store.db
lab=$tmp/lab
"$cli" synth --motion lift --noise 0.5 --duration 1.5 --out "$lab" >/dev/null || { echo "synth failed"; exit 1; }
pid=$("$cli" patient add --name "Lab Subject" --birth 1980-01-01 --sex M --mass 65 --height 1.74)
sid=$("$cli" session add --patient "$pid" --date 2024-06-01)

check "calibrate --session" status_is 0 "$cli" calibrate --cube "$lab/cube.csv" --view "$lab/cam1.csv" \
  --view "$lab/cam2.csv" --out "$tmp/calib.ini" --session "$sid"
check "  says saved" has "$tmp/out" "saved in session $sid"
check "session holds them" status_is 0 "$cli" session show "$sid"
check "  2 calibrations" has "$tmp/out" "2 calibrations"
check "calibrate --session unknown" status_is 1 "$cli" calibrate --cube "$lab/cube.csv" \
  --view "$lab/cam1.csv" --view "$lab/cam2.csv" --out "$tmp/calib2.ini" --session 999
check "  says so" has "$tmp/err" "no session 999"

st=$("$cli" trial add --session "$sid" --kind static --rate 60 --label static)
dt=$("$cli" trial add --session "$sid" --kind dynamic --rate 60 --frames 90 --label lift \
  --video "$lab/cam1.csv" --video "$lab/cam2.csv@3")
check "trial ids" [ -n "$st" ] && [ -n "$dt" ] && [ "$st" != "$dt" ]
check "trial add needs --kind" status_is 2 "$cli" trial add --session "$sid" --rate 60
check "trial list of an unknown session" status_is 1 "$cli" trial list --session 999
check "  says so" has "$tmp/err" "no session 999"
# --frames is a whole number of frames: no silent truncation, no overflow
for bad in 2.5 1e12 -3 nan 90x; do
  check "trial add --frames $bad refused" status_is 2 "$cli" trial add --session "$sid" \
    --kind static --rate 60 --frames "$bad"
  check "  names the option" has "$tmp/err" "--frames"
done

# File chain.
for t in static dyn; do
  check "reconstruct $t from files" status_is 0 "$cli" reconstruct --calib "$tmp/calib.ini" \
    --track "$lab/${t}_cam1.csv" --track "$lab/${t}_cam2.csv" --out "$tmp/$t-file.trc" \
    --trial "$([ $t = static ] && echo "$st" || echo "$dt")"
  check "  points saved" has "$tmp/out" "digitised points saved"
done
check "analyse from files" status_is 0 "$cli" analyse --markers "$tmp/dyn-file.trc" \
  --static "$tmp/static-file.trc" --mass 65 --height 1.74 --anthropometry paper \
  --out "$tmp/torques-file.csv" --trial "$dt"
check "  results saved" has "$tmp/out" "saved with trial $dt"

# Store chain: points and calibrations read back from the database only.
for t in static dyn; do
  check "reconstruct $t from the store" status_is 0 "$cli" reconstruct \
    --out "$tmp/$t-db.trc" --trial "$([ $t = static ] && echo "$st" || echo "$dt")"
done
check "analyse the store's reconstruction" status_is 0 "$cli" analyse --markers "$tmp/dyn-db.trc" \
  --static "$tmp/static-db.trc" --mass 65 --height 1.74 --anthropometry paper \
  --out "$tmp/torques-db.csv"
check "identical torques through the store" cmp -s "$tmp/torques-file.csv" "$tmp/torques-db.csv"

# analyse --trial --static-trial: the trials straight from the store, the
# same torques as through the TRC files; with --uncertainty every source a
# digitised session allows, the calibration's error too (which a TRC cannot
# carry), and that source alone gives bands of its own.
check "analyse the stored trials" status_is 0 "$cli" analyse --trial "$dt" --static-trial "$st" \
  --mass 65 --height 1.74 --anthropometry paper --out "$tmp/torques-stored.csv"
# (the TRC files hold 0.0001 mm: every cell within 0.001 of the file chain's)
check "  the same torques as through the TRC files" awk -F, '
  NR == FNR { for (i = 1; i <= NF; i++) a[FNR, i] = $i; n = FNR; next }
  { for (i = 1; i <= NF; i++) { d = a[FNR, i] - $i; if ((a[FNR, i] == "") != ($i == "") ||
      d > 1e-3 || d < -1e-3) bad++ } m = FNR }
  END { exit !(m == n && n > 80 && bad == 0) }' "$tmp/torques-db.csv" "$tmp/torques-stored.csv"
check "stored trials with bands" status_is 0 "$cli" analyse --trial "$dt" --static-trial "$st" \
  --mass 65 --height 1.74 --anthropometry paper --out "$tmp/bands.csv" --uncertainty 12
check "  all four sources" has "$tmp/out" "sources markers, calibration, static, anthropometry"
# the synth's pixel noise is 0.5 px: measured on the points' reprojection residual,
# one figure for the two cameras (each point's one degree of freedom is shared)
check "  the pixel noise measured, 0.4-0.6 px, pooled" awk '/^pixel noise:/ { n++; if ($3 >= 0.4 && $3 <= 0.6 && / pooled over the cameras /) ok++ }
  END { exit !(n == 1 && ok == 1) }' "$tmp/out"
check "  the calibration's column in the sensitivity table" grep -q "^  result .*calibration" "$tmp/out"
check "calibration alone" status_is 0 "$cli" analyse --trial "$dt" --static-trial "$st" \
  --mass 65 --height 1.74 --anthropometry paper --out "$tmp/bands-cal.csv" --uncertainty 12 \
  --sources calibration
check "  banded" has "$tmp/out" "sources calibration;"
# T10y1's band has a width and holds its value in the frames that have one
check "  T10y1's band holds it, not zero wide" awk -F, '
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  $(col["T10y1_lo"]) != "" { n++; v = $(col["T10y1"]); lo = $(col["T10y1_lo"]); hi = $(col["T10y1_hi"])
    if (lo <= v && v <= hi) inside++; if (hi - lo > 1e-4) wide++ }
  END { exit !(n > 50 && inside == n && wide == n) }' "$tmp/bands-cal.csv"
check "--static-trial with --markers refused" status_is 2 "$cli" analyse --trial "$dt" \
  --static-trial "$st" --markers "$tmp/dyn-db.trc" --mass 65 --height 1.74 --out "$tmp/x.csv"
check "a dynamic trial as --static-trial refused" status_is 1 "$cli" analyse --trial "$dt" \
  --static-trial "$dt" --mass 65 --height 1.74 --out "$tmp/x.csv"
check "  says so" has "$tmp/err" "is not a static trial"
check "markers alone: the same pixel-noise model" status_is 0 "$cli" analyse --trial "$dt" \
  --static-trial "$st" --mass 65 --height 1.74 --out "$tmp/bands-m.csv" --uncertainty 4 --sources markers
check "  says pixel noise" has "$tmp/out" "pixel noise:"
check "--marker-noise for digitised trials refused" status_is 2 "$cli" analyse --trial "$dt" \
  --static-trial "$st" --mass 65 --height 1.74 --out "$tmp/x.csv" --uncertainty 4 --marker-noise 2

# Read from the store, the trial's own frame rate is used.
t50=$("$cli" trial add --session "$sid" --kind dynamic --rate 50 --label "at 50 Hz")
check "tracks into a 50 Hz trial" status_is 0 "$cli" reconstruct --calib "$tmp/calib.ini" \
  --track "$lab/dyn_cam1.csv" --track "$lab/dyn_cam2.csv" --out "$tmp/t50-file.trc" --trial "$t50"
check "reconstruct it from the store" status_is 0 "$cli" reconstruct --trial "$t50" --out "$tmp/t50.trc"
check "  at 50 Hz" grep -q "^50	50	" "$tmp/t50.trc"

check "trial list" status_is 0 "$cli" trial list --session "$sid" --csv
check "  dynamic trial with its points and analyses" grep -q "^$dt,$sid,dynamic,lift,60,90,[1-9][0-9]*,5," "$tmp/out"
check "analyse --trial unknown" status_is 1 "$cli" analyse --markers "$tmp/dyn-file.trc" \
  --static "$tmp/static-file.trc" --mass 65 --height 1.74 --out "$tmp/t3.csv" --trial 999
check "  says so" has "$tmp/err" "no trial 999"
# A session without calibrations cannot reconstruct from the store.
s2=$("$cli" session add --patient "$pid" --date 2024-06-02)
t2=$("$cli" trial add --session "$s2" --kind dynamic --rate 60)
check "reconstruct without calibration" status_is 1 "$cli" reconstruct --out "$tmp/x.trc" --trial "$t2"
check "  says why" has "$tmp/err" "calibrat"
check "store sound" status_is 0 "$cli" check

# The demo database is ready to reconstruct and analyse. With db-probe (the
# second argument) it is a copy of the tests' demo store, made once per build
# by the same ad_db_create_demo (tests/demo_store.h; cli-demo-videos checks
# demo-db's own); without it, demo-db's.
if [ -n "$probe" ]; then
  check "demo store (db-probe demo)" status_is 0 "$probe" demo "$tmp/demo.db"
else
  check "demo-db" status_is 0 "$cli" demo-db --to "$tmp/demo.db"
fi
check "demo-db never overwrites" status_is 1 "$cli" demo-db --to "$tmp/demo.db"
check "demo trials" status_is 0 "$cli" --db "$tmp/demo.db" trial list --session 1 --csv
read -r dst ddy < <(awk -F, 'NR > 1 { printf "%s ", $1 }' "$tmp/out")
check "  static and dynamic" [ -n "$dst" ] && [ -n "$ddy" ]
check "demo static from the store" status_is 0 "$cli" --db "$tmp/demo.db" reconstruct --trial "$dst" \
  --out "$tmp/demo-static.trc"
check "demo dynamic from the store" status_is 0 "$cli" --db "$tmp/demo.db" reconstruct --trial "$ddy" \
  --out "$tmp/demo-dyn.trc"
check "demo analysis" status_is 0 "$cli" --db "$tmp/demo.db" analyse --markers "$tmp/demo-dyn.trc" \
  --static "$tmp/demo-static.trc" --mass 62 --height 1.66 --anthropometry paper \
  --out "$tmp/demo-torques.csv" --trial "$ddy"
check "  frames analysed" grep -q "of 240 frames analysed" "$tmp/out"
check "  saved" has "$tmp/out" "saved with trial $ddy"

echo "$checks checks, $failures failed"
[ "$failures" -eq 0 ]
