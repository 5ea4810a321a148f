#!/bin/sh
# ci-background.sh COMMAND…: runs COMMAND at a low CPU priority (scripts/test.sh
# wraps the non-UI tests in it, beside the UI lane). nice alone is not
# enough: meson test starts every test in a session of its own (setsid), and
# with autogroup scheduling (Linux's default, sched(7)) CPU time is shared
# between sessions whatever the processes' nice values; so the session's
# autogroup is given nice 10 as well. With ARMDYN_CI_NICE=0 (the UI lane's
# tests, which must not wait behind the other lane) the priority is left as
# it is: only the CPU is logged.
# With $ARMDYN_CI_CPU_DIR set (scripts/test.sh: build-logs/cpu-STAGE), the
# command's CPU time (user and system, its children's included: the shell's
# `times`) and its command line go to a file of its own there, for the
# run's ranking of the tests by CPU (the load of the machine moves their
# wall times, not their CPU).
line="$*"
if [ "${ARMDYN_CI_NICE:-10}" != 0 ]; then
  echo 10 >/proc/self/autogroup 2>/dev/null || true
  set -- nice -n 10 "$@"
fi
if [ -z "${ARMDYN_CI_CPU_DIR:-}" ]; then
  exec "$@"
fi
"$@"
rc=$?
{ times; printf '%s\n' "$line"; } >"$ARMDYN_CI_CPU_DIR/$$.txt" 2>/dev/null || true
# A test killed by a signal (ASan's abort, a crash): the same signal here, so
# that meson reports it as the signal it was, as with exec.
if [ $rc -gt 128 ] && [ $rc -lt 160 ]; then
  kill -$((rc - 128)) $$
fi
exit $rc
