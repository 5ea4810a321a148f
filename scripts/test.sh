#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run every test:
#   1. a normal build with warnings as errors, all suites (UI ones under Xvfb);
#   2. a build with AddressSanitizer + UndefinedBehaviorSanitizer, all suites;
#   3. the core suite under valgrind (memcheck, errors fatal);
#   4. the file readers' fuzzers, 8 s each.
# The UI suites run in one lane, the rest beside them in another (see below);
# each lane's output is in build-logs/lane-*.log and is printed at the end.
# The last line printed is "N passed, N failed".
set -uo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
"$top/scripts/deps.sh" || { echo "0 passed, 1 failed"; exit 1; }

# The public conformance data beside the clone (../shared/data). Where it is
# absent the conformance tests skip, as the README says; exporting a path that
# does not exist would make them fail with "cannot open" instead.
if [ -z "${ARMDYN_CONFORMANCE_DATA:-}" ] && [ -d "$top/../shared/data" ]; then
  export ARMDYN_CONFORMANCE_DATA=$(cd "$top/../shared/data" && pwd)
fi
echo "conformance data: ${ARMDYN_CONFORMANCE_DATA:-none (no $(cd "$top/.." && pwd)/shared/data): the conformance tests skip}"
export LC_ALL=C.UTF-8
# A runtime folder of this run's own: the accessibility bus (AT-SPI) of
# the UI tests lives there, so two runs on one machine never share it.
XDG_RUNTIME_DIR=$(mktemp -d "${TMPDIR:-/tmp}/armdyn-ci-runtime.XXXXXX")
export XDG_RUNTIME_DIR
trap 'rm -rf "$XDG_RUNTIME_DIR"' EXIT
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
# Seconds since the run began, and the CPUs' busy and total jiffies so far
# (/proc/stat), for the stages' start times and the last lines' summary.
ci_t0=$(date +%s)
cpu_jiffies() { awk '/^cpu /{t=0; for (i=2; i<=NF; i++) t+=$i; print t-$5-$6, t}' /proc/stat; }
read -r ci_busy0 ci_total0 < <(cpu_jiffies)
export ci_t0
run_suite() { # name builddir [meson test args]
  local name=$1 dir=$2 rc=0; shift 2
  echo "=== $name (from $(( $(date +%s) - ci_t0 )) s)"
  rm -f "$dir/meson-logs/ci-$name".json "$dir/meson-logs/ci-$name"-*.json
  # (each test wrapped in ci-background.sh writes its CPU time there)
  rm -rf "$top/build-logs/cpu-$name" && mkdir -p "$top/build-logs/cpu-$name"
  ARMDYN_CI_CPU_DIR=$top/build-logs/cpu-$name \
    meson test -C "$dir" --no-rebuild --print-errorlogs --logbase "ci-$name" \
    --timeout-multiplier "${timeout_multiplier:-3}" "$@" || rc=1
  # With --wrap, meson names the log after the wrapper too (ci-normal-ci-background.sh.json);
  # so no stage's name may start with another's and a dash (hence ui-normal).
  local f
  for f in "$dir/meson-logs/ci-$name".json "$dir/meson-logs/ci-$name"-*.json; do
    if [ -f "$f" ]; then cp "$f" "$top/build-logs/$name.json"; fi
  done
  return $rc
}
mkdir -p "$top/build-logs"
rm -rf "$top/build-logs/"*.json "$top/build-logs/"lane-*.log "$top/build-logs/"cpu-*

# The normal tree is built first (the benchmarks too, in the normal tree only,
# so that they keep compiling with -Werror); the sanitizer tree is built in
# the background while the normal tree's tests run (at their low priority:
# scripts/ci-background.sh), and the sanitizer stages wait for it
# (asan_ready). The build is CPU-bound, the test stages are not always (the
# UI tests wait for the window, a stage's last test runs alone): the build
# fills those gaps instead of running before them.
# The builds' CPU (their children's: the shell's `times`, as in
# ci-background.sh) goes to build-logs/cpu-builds, printed at the end.
# The normal tree at -g1, as the sanitizer tree below, when this script
# configures it (a clean clone, as in CI; a tree configured before keeps its
# options): valgrind's reports keep file and line, the code is the same;
# 14 % less compile CPU than -g (16 of its files: 11.2 -> 9.6 s).
mkdir -p "$top/build-logs/cpu-builds"
built=1
if ! ( "$top/scripts/build.sh" build -Dwerror=true -Dc_args=-g1 &&
       ninja -C build ${ARMDYN_JOBS:+-j "$ARMDYN_JOBS"} benchmarks
       rc=$?; { times; echo "build.sh build"; } >"$top/build-logs/cpu-builds/normal.txt"; exit $rc ); then
  echo "build failed"; status=1; built=0
fi
echo "normal tree built at $(( $(date +%s) - ci_t0 )) s"
low=$top/scripts/ci-background.sh
rm -f "$top/build-logs/build-asan.rc"
# (setsid: in a session of its own, so that ci-background.sh lowers the
# priority of the build's session, not that of this script, Xvfb included.)
# -g1 (line tables only: the sanitizers' reports keep file and line, the
# variables' locations are dropped): 21 % less compile CPU than -g, measured
# on 100 of its files (101.7 -> 80.8 s), about a sixth of the run's CPU.
# (Set when the tree is configured: on a clean clone, as in CI.)
( ARMDYN_CI_CPU_DIR=$top/build-logs/cpu-builds setsid -w "$low" "$top/scripts/build.sh" build-asan -Db_sanitize=address,undefined -Db_lundef=false -Dwerror=true \
    -Dc_args=-g1 \
    >"$top/build-logs/build-asan.log" 2>&1
  rc=$?  # (the build's status, before the echo below replaces $?)
  echo "sanitizer tree built at $(( $(date +%s) - ci_t0 )) s" >>"$top/build-logs/build-asan.log"
  echo $rc >"$top/build-logs/build-asan.rc.tmp" && mv "$top/build-logs/build-asan.rc.tmp" "$top/build-logs/build-asan.rc" ) &
asan_build_pid=$!
# asan_ready: waits for the sanitizer tree's build; true if it built.
asan_ready() {
  while [ ! -f "$top/build-logs/build-asan.rc" ]; do sleep 2; done
  [ "$(cat "$top/build-logs/build-asan.rc")" = 0 ]
}
# GTK and fontconfig keep caches for the life of the process: leaks are
# checked by valgrind on the core instead.
asan_options=detect_leaks=0:abort_on_error=1
export top

# The tests run in two lanes at once, each with its own log. The timeouts
# are tripled (valgrind: ×20): they catch a hang, and the lanes share the
# two cores. The UI tests
# are is_parallel: false (one X display and accessibility bus), so a single
# `meson test` runs each of them alone and leaves the second core idle for
# half of the run; here the other lane (core, db, cli, render of both
# trees, then the core under valgrind) fills it.
# Lane 1: the ui suite of the normal tree (under Xvfb, a D-Bus session of
# its own), the fuzzers, then the ui suite of the sanitizer tree. (xvfb-run is a dash script: dash drops exported
# bash functions, so run_suite goes in the command itself.)
# Each UI test is wrapped in ci-background.sh at its own priority
# (ARMDYN_CI_NICE=0), for its CPU: the test's and its children's (the
# window, db-probe, xdotool), not Xvfb's nor the buses'.
lane_ui() {
  local rc=0 x=(dbus-run-session -- xvfb-run -a -s "-screen 0 1600x1000x24 -noreset" bash -c)
  local ui_wrap="--wrap '$low'"
  export ARMDYN_CI_NICE=0
  if [ $built = 1 ]; then
    "${x[@]}" "$(declare -f run_suite); run_suite ui-normal build --suite ui --num-processes 2 $ui_wrap" || rc=1
  fi
  # formats (issue 15): the file readers fuzzed on the seed corpus, 8 s each
  # (libFuzzer, clang, ASan + UBSan; under a minute). The long run is
  # `scripts/fuzz.sh long`. (Before the sanitizer stage: it needs no
  # sanitizer tree.)
  echo "=== fuzz (from $(( $(date +%s) - ci_t0 )) s)"
  ARMDYN_CI_NICE=0 ARMDYN_CI_CPU_DIR=$top/build-logs/cpu-builds "$low" "$top/scripts/fuzz.sh" ci 8 || rc=1
  if asan_ready; then
    ASAN_OPTIONS=$asan_options \
      "${x[@]}" "$(declare -f run_suite); run_suite ui-sanitizers build-asan --suite ui --num-processes 2 $ui_wrap" || rc=1
  fi
  return $rc
}
# Lane 2: every other suite, two tests at a time (no display: they need
# none), each at a low priority (scripts/ci-background.sh) so that the UI
# tests, which mostly wait for the window, get the CPU as soon as they ask:
# measured on the machine at load 7, six UI tests took 101 s alone, 112 s
# beside this lane, 161 s beside it with plain nice.
# Valgrind 3.19 refuses RDTSCP where the CPU's CPUID does not list it (some
# virtual machines hide it while the instruction still runs natively), and
# Debian's libavcodec loads libhwy (through libjxl), whose start-up runs it:
# there every test that links libavcodec dies with SIGILL before its main.
# The probe runs armdyn-cli (which links it) under valgrind; where that dies,
# the tests linking libavcodec are left out of the valgrind stage, named in
# the log and counted as skipped (they still run in the normal and sanitizer
# builds). valgrind_libav_probe DIR ARRAY: ARRAY gets the test names to run
# (empty: all).
valgrind_libav_probe() {
  local dir=$1; local -n names=$2
  sh -c 'valgrind -q "$0" --help >/dev/null 2>&1' "$dir/app/armdyn-cli" 2>/dev/null
  [ $? -ne 132 ] && return 0
  echo "valgrind: armdyn-cli dies with SIGILL under valgrind on this CPU (libhwy's RDTSCP, hidden by CPUID);"
  echo "valgrind: the core tests that link libavcodec are left out of the valgrind stage (skipped):"
  mapfile -t names < <(meson introspect "$dir" --tests | python3 -c '
import json, subprocess, sys
skipped = open(sys.argv[1], "w")
for t in json.load(sys.stdin):
    suites = [s.split(":")[-1] for s in t["suite"]]
    if "core" not in suites or "slow" in suites:
        continue
    libs = subprocess.run(["ldd", t["cmd"][0]], capture_output=True, text=True).stdout
    if "libavcodec" in libs:
        print("valgrind:   " + t["name"], file=sys.stderr)
        skipped.write(json.dumps({"name": t["name"], "result": "SKIP"}) + "\n")
    else:
        print(t["name"])
' "$top/build-logs/valgrind-libav-skipped.json")
  [ ${#names[@]} -gt 0 ]
}
lane_other() {
  local rc=0
  unset DISPLAY WAYLAND_DISPLAY
  # Suite slow-part: a test that runs the same program on the same data as
  # one in suite slow (core-media-other-*: one file of core-media-matrix
  # each); where slow runs it is left out, the valgrind stage runs it.
  if [ $built = 1 ]; then
    run_suite normal build --no-suite ui --no-suite slow-part --num-processes 2 --wrap "$low" || rc=1
  fi
  # The tracker's full matrix and the accuracy comparison (suite slow) take
  # many minutes under valgrind: they run in the normal build above (the
  # sanitizers below: the short scenes); here the tracker runs its short scene.
  if [ $built = 1 ]; then
    local only=()
    valgrind_libav_probe build only || rc=1
    ARMDYN_TRACK_QUICK=1 timeout_multiplier=20 run_suite valgrind build --suite core --no-suite slow --num-processes 2 \
      --wrap "$low valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite -q" \
      "${only[@]}" || rc=1
  fi
  # Under the sanitizers the bands' coverage matrix (core-unc-coverage) and
  # the static part's check (core-unc-static) run their quick variants
  # (ARMDYN_UNC_QUICK: the same code paths on 2 realisations of 20 samples,
  # and 8 static trials, no calibration bar; ASan checks memory): the normal
  # build above checks the calibration (before: random 7 at 1 mm, 16
  # realisations, 49 s).
  # Suite whole-matrix runs in the normal build only: the media matrices
  # (core-media-matrix, 56 files, 182 s under ASan, and
  # core-media-opengop-all), the pixel input's coverage matrix
  # (core-unc-coverage-2d, 96 s; db-analysis-bands runs the same Monte Carlo
  # on clicked pixels here) and other systems' marker files through the CLI
  # (cli-conformance-markers, 41 s; their readers read them whole here in
  # core-io-c3d_conformance and core-io-trc_conformance). Here the matrix's files that each led to a fix run one by one
  # (suite slow-part, core-media-other-*), and core-media-opengop its quick
  # part: the same code of ours, most of the matrix's time being libav's
  # own decoding, which ASan does not instrument.
  # The media tests read each file's frames in 4 of their 6 orders (each read
  # path once, ARMDYN_MEDIA_QUICK_READS; core-media-matrix: 61 -> 50 s CPU
  # in the normal build, most of it in libav, which ASan does not see).
  # (After the valgrind stage, which needs only the normal tree: the
  # sanitizer tree is built meanwhile.)
  if asan_ready; then
    ARMDYN_MEDIA_QUICK_READS=1 ARMDYN_UNC_QUICK=1 ASAN_OPTIONS=$asan_options \
      run_suite sanitizers build-asan \
      --no-suite ui --no-suite whole-matrix --no-suite quick-sanitizers --num-processes 2 \
      --wrap "$low" || rc=1
    # The tracker's scene matrices (suite quick-sanitizers: core-track-tracker,
    # tracker_pair, _joint, _confirm; 168 s of ASan CPU, the stage's largest)
    # run their short scenes here (ARMDYN_TRACK_QUICK, as under valgrind;
    # 22 s); the normal build above checks the whole matrices.
    ARMDYN_TRACK_QUICK=1 ASAN_OPTIONS=$asan_options run_suite quick-sanitizers build-asan \
      --suite quick-sanitizers --num-processes 2 --wrap "$low" || rc=1
  fi
  return $rc
}
lane_ui >"$top/build-logs/lane-ui.log" 2>&1 &
ui_pid=$!
lane_other >"$top/build-logs/lane-other.log" 2>&1 &
other_pid=$!
wait $ui_pid || status=1
wait $other_pid || status=1
wait $asan_build_pid
echo "=== sanitizer build (build-asan)"
cat "$top/build-logs/build-asan.log"
asan_ready || { echo "sanitizer build failed"; status=1; }
cat "$top/build-logs/lane-other.log" "$top/build-logs/lane-ui.log"
# The stages' CPU (the tests wrapped in ci-background.sh: all but the UI
# suites): each stage's sum and its dearest tests.
python3 - "$top/build-logs" <<'PY'
import pathlib, sys
def secs(t):  # the shell's `times`: 1m2.500000s
    m, s = t.rstrip("s").split("m")
    return 60 * float(m) + float(s)
for d in sorted(pathlib.Path(sys.argv[1]).glob("cpu-*"), key=lambda d: (d.name != "cpu-builds", d.name)):
    rows = []
    for f in d.glob("*.txt"):
        lines = f.read_text().splitlines()
        if len(lines) < 3:
            continue
        user, system = (secs(t) for t in lines[1].split())
        words = [pathlib.Path(w).name for w in lines[2].split() if not w.startswith("-")]
        name = " ".join(w for w in words if w not in ("valgrind", "python3", "sh", "bash", "xvfb-run"))
        rows.append((user + system, name[:48]))
    if not rows:
        continue
    rows.sort(reverse=True)
    print("CPU %s: %d %s, %.0f s; dearest: %s" % (d.name[4:], len(rows),
          "trees" if d.name == "cpu-builds" else "tests", sum(r[0] for r in rows),
          ", ".join("%s %.1f" % (n, c) for c, n in rows[:12])))
PY
read -r ci_busy1 ci_total1 < <(cpu_jiffies)
# The CPU time of the run's own processes (the shell's `times`: its
# children's, every one waited for), which the machine's other load does not
# move as it moves the wall time.
times >"$top/build-logs/times.txt"  # (in this shell: in a pipe it would be a subshell's)
ci_cpu=$(tail -1 "$top/build-logs/times.txt" | awk '{ t = 0; for (i = 1; i <= 2; i++) { split($i, a, "m"); t += 60 * a[1] + a[2] } printf "%.0f", t }')
echo "run: $(( $(date +%s) - ci_t0 )) s wall on $(nproc) CPUs, busy $(( 100 * (ci_busy1 - ci_busy0) / (ci_total1 - ci_total0 + 1) )) % of it; the run's own processes: $ci_cpu s CPU"

python3 - "$top/build-logs" "$status" <<'PY'
import json, sys, pathlib
passed = failed = skipped = 0
for f in sorted(pathlib.Path(sys.argv[1]).glob("*.json")):
    for line in f.read_text().splitlines():
        if not line.strip():
            continue
        r = json.loads(line)["result"]
        if r in ("OK", "EXPECTEDFAIL"):
            passed += 1
        elif r == "SKIP":
            skipped += 1
        else:
            failed += 1
if passed + failed == 0 or sys.argv[2] != "0" and failed == 0:
    failed += 1  # no test ran, or a build failed
print(f"{passed} passed, {failed} failed, {skipped} skipped")
sys.exit(1 if failed else 0)
PY
