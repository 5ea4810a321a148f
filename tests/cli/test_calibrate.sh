#!/bin/sh
# calibrate / reconstruct / synth-cameras end to end: the virtual lab's
# tracks reconstructed through a calibration made from its noisy cube
# views must match the 3D truth within what 0.5 px of noise allows, the
# occlusion must stay a gap, and bad input must give exit 1 with
# "armdyn-cli CMD: file:line: reason", usage errors exit 2.
# Usage: test_calibrate.sh ARMDYN_CLI SOURCE_DIR
set -u
cli=$1
src=$2
dir=$(mktemp -d /tmp/armdyn-cli-cal-XXXXXX)
trap 'rm -rf "$dir"' EXIT
fails=0
checks=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
check() { checks=$((checks + 1)); }

# expect CODE NEEDLE CMD... : exit status CODE and NEEDLE on stderr
expect() {
  code=$1; needle=$2; shift 2
  check
  "$@" >"$dir/out" 2>"$dir/err"
  got=$?
  if [ "$got" != "$code" ]; then fail "exit $got (want $code): $*"; cat "$dir/err"; return; fi
  if ! grep -qF -- "$needle" "$dir/err"; then fail "stderr lacks '$needle': $*"; cat "$dir/err"; fi
}

# 1. The whole chain, at both resolutions, with and without lens distortion.
for res in 640x480 1920x1080; do
  for dist in "" "--distortion"; do
    d="$dir/lab-$res$dist"
    check
    "$cli" synth-cameras --out "$d" --resolution "$res" --noise 0.5 --seed 7 $dist >"$dir/out" 2>&1 \
      || { fail "synth-cameras $res $dist"; cat "$dir/out"; continue; }
    check
    "$cli" calibrate --cube "$d/cube.csv" --view "$d/cam1.csv" --view "$d/cam2.csv" \
      --out "$d/calib.ini" $dist >"$dir/cal" 2>&1 || { fail "calibrate $res $dist"; cat "$dir/cal"; continue; }
    grep -q "^camera 1 (.*): 26 points, RMS 0\.[4-7][0-9] px" "$dir/cal" || fail "camera 1 RMS line: $(cat "$dir/cal")"
    grep -q "^3D error of the 26 control points: RMS [0-9.]* mm" "$dir/cal" || fail "3D error line: $(cat "$dir/cal")"
    check
    "$cli" reconstruct --calib "$d/calib.ini" --track "$d/track1.csv" --track "$d/track2.csv" \
      --out "$d/markers.trc" >"$dir/rec" 2>&1 || { fail "reconstruct $res $dist"; cat "$dir/rec"; continue; }
    grep -q "^3 markers, 240 frames at 60 Hz: 700 of 720 marker-frames reconstructed, 20 gaps" "$dir/rec" \
      || fail "reconstruct summary: $(cat "$dir/rec")"
    set -- $(python3 "$src/tests/cli/trc_rms.py" "$d/markers.trc" "$d/truth.trc")
    rms=$1; gaps=$2
    check
    [ "$gaps" = 20 ] || fail "$gaps gaps in markers.trc, want the 20 occluded frames"
    # 0.5 px at 640x480, 4 m away: about 3.5 mm (DESIGN §6); 1920x1080: about 1.5 mm.
    limit=5.0; [ "$res" = 1920x1080 ] && limit=2.5
    check
    python3 -c "import sys; sys.exit(0 if float('$rms') < $limit else 1)" \
      || fail "$res $dist: reconstruction RMS $rms mm > $limit mm"
    echo "$res ${dist:-no-distortion}: 3D RMS vs truth $rms mm; $(grep '^3D error' "$dir/cal")"
  done
done
# Without the distortion terms, a distorted lens costs accuracy (seen when
# the noise is small: at 0.5 px it hides the lens).
d="$dir/lab-low-noise"
check
"$cli" synth-cameras --out "$d" --noise 0.1 --distortion >/dev/null 2>&1 \
  && "$cli" calibrate --cube "$d/cube.csv" --view "$d/cam1.csv" --view "$d/cam2.csv" --out "$d/calib.ini" --distortion >/dev/null 2>&1 \
  && "$cli" reconstruct --calib "$d/calib.ini" --track "$d/track1.csv" --track "$d/track2.csv" --out "$d/markers.trc" >/dev/null 2>&1 \
  || fail "the low-noise distorted lab"
check
"$cli" calibrate --cube "$d/cube.csv" --view "$d/cam1.csv" --view "$d/cam2.csv" --out "$d/plain.ini" >/dev/null 2>&1 \
  && "$cli" reconstruct --calib "$d/plain.ini" --track "$d/track1.csv" --track "$d/track2.csv" --out "$d/plain.trc" >/dev/null 2>&1 \
  || fail "calibrate without distortion terms"
set -- $(python3 "$src/tests/cli/trc_rms.py" "$d/plain.trc" "$d/truth.trc"); plain=$1
set -- $(python3 "$src/tests/cli/trc_rms.py" "$d/markers.trc" "$d/truth.trc"); with=$1
check
python3 -c "import sys; sys.exit(0 if $with < $plain else 1)" || fail "distortion terms: $with mm, without $plain mm"
echo "distorted 640x480: with distortion terms $with mm, without $plain mm"

# 2. Exclusions and the per-point table.
d="$dir/lab-640x480"
check
"$cli" calibrate --cube "$d/cube.csv" --view "$d/cam1.csv" --view "$d/cam2.csv" --out "$d/x.ini" \
  --exclude 3 --exclude 2:14 --points >"$dir/out" 2>&1 || fail "calibrate --exclude"
grep -q "^camera 1 (.*): 25 points" "$dir/out" || fail "--exclude 3: $(head -2 "$dir/out")"
grep -q "^camera 2 (.*): 24 points" "$dir/out" || fail "--exclude 2:14: $(head -2 "$dir/out")"
grep -q "^14	[0-9.]*	-	-$" "$dir/out" || fail "point 14 row: $(grep '^14	' "$dir/out")"
grep -q "^points = 24$" "$d/x.ini" || fail "calib.ini points of camera 2"

# 3. Usage errors: exit 2.
expect 2 "are required" "$cli" calibrate --cube "$d/cube.csv" --out "$dir/c.ini"
expect 2 "unknown option --frobnicate" "$cli" calibrate --frobnicate
expect 2 "--radial 7" "$cli" calibrate --radial 7
expect 2 "--exclude 3:14: there are only 2 views" "$cli" calibrate --cube "$d/cube.csv" --view "$d/cam1.csv" --view "$d/cam2.csv" --out "$dir/c.ini" --exclude 3:14
expect 2 "--rate abc" "$cli" reconstruct --calib "$d/calib.ini" --track a --track b --out x --rate abc
expect 2 "at least two --track" "$cli" reconstruct --calib "$d/calib.ini" --track a --out x
expect 2 "--resolution 800x600" "$cli" synth-cameras --out "$dir/z" --resolution 800x600
expect 2 "option --out needs a value" "$cli" synth-cameras --out
expect 2 "--seed 1e30: a whole number" "$cli" synth-cameras --out "$dir/z" --seed 1e30

# 4. Bad input: exit 1 with the file, line and reason.
expect 1 "armdyn-cli calibrate: /nonexistent.csv: cannot open" "$cli" calibrate --cube /nonexistent.csv --view "$d/cam1.csv" --out "$dir/c.ini"
printf 'id,X,Y,Z\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,1,1,0\n5,0.5,0.5,0\n6,0.2,0.7,0\n7,0.9,0.1,0\n' >"$dir/flat.csv"
printf 'id,u,v\n1,10,10\n2,100,12\n3,12,100\n4,110,105\n5,60,55\n6,30,80\n7,95,20\n' >"$dir/flatview.csv"
expect 1 "armdyn-cli calibrate: $dir/flatview.csv: the control points are coplanar" "$cli" calibrate --cube "$dir/flat.csv" --view "$dir/flatview.csv" --out "$dir/c.ini"
head -6 "$d/cam1.csv" >"$dir/five.csv"
expect 1 "5 control points: the DLT needs at least 6" "$cli" calibrate --cube "$d/cube.csv" --view "$dir/five.csv" --out "$dir/c.ini"
{ cat "$d/cam1.csv"; echo "99,1,2"; } >"$dir/unknown.csv"
expect 1 "armdyn-cli calibrate: $dir/unknown.csv:28: point '99' is not in the cube" "$cli" calibrate --cube "$d/cube.csv" --view "$dir/unknown.csv" --out "$dir/c.ini"
{ cat "$d/cam1.csv"; sed -n 4p "$d/cam1.csv"; } >"$dir/dup.csv"
expect 1 "$dir/dup.csv:28: point id '3' is used twice (also line 4)" "$cli" calibrate --cube "$d/cube.csv" --view "$dir/dup.csv" --out "$dir/c.ini"
# Every click one id late (started at the wrong corner): no camera fits.
awk -F, 'NR == 1 { print; next } { id[NR] = $1; uv[NR] = $2 "," $3 }
  END { for (i = 2; i <= NR; i++) print id[i] "," uv[i == NR ? 2 : i + 1] }' "$d/cam1.csv" >"$dir/late.csv"
expect 1 "armdyn-cli calibrate: $dir/late.csv: the image points do not fit a view of these control points" "$cli" calibrate --cube "$d/cube.csv" --view "$dir/late.csv" --out "$dir/c.ini"
{ cat "$d/cube.csv"; echo "5,3,3,3"; } >"$dir/dupcube.csv"
expect 1 "point id '5' is used twice" "$cli" calibrate --cube "$dir/dupcube.csv" --view "$d/cam1.csv" --out "$dir/c.ini"
expect 1 "2 cameras are calibrated but 3 tracks" "$cli" reconstruct --calib "$d/calib.ini" --track "$d/track1.csv" --track "$d/track2.csv" --track "$d/track2.csv" --out "$dir/m.trc"
printf '[calibration]\ncameras = 2\n[camera 1]\nL1 = x\n' >"$dir/bad.ini"
expect 1 "armdyn-cli reconstruct: $dir/bad.ini:4: L1 = 'x' is not a finite number" "$cli" reconstruct --calib "$dir/bad.ini" --track "$d/track1.csv" --track "$d/track2.csv" --out "$dir/m.trc"
{ cat "$d/track1.csv"; echo "0,P1,1,2"; } >"$dir/duptrack.csv"
expect 1 "marker 'P1' in frame 0 is given twice (also line 2)" "$cli" reconstruct --calib "$d/calib.ini" --track "$dir/duptrack.csv" --track "$d/track2.csv" --out "$dir/m.trc"
expect 1 "cannot create" "$cli" reconstruct --calib "$d/calib.ini" --track "$d/track1.csv" --track "$d/track2.csv" --out /nonexistent/dir/m.trc

echo "$checks checks, $fails failed"
[ "$checks" -gt 0 ] && [ "$fails" = 0 ]
