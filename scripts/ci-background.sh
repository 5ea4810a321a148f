#!/bin/sh
# ci-background.sh COMMAND…: runs COMMAND at a low CPU priority (scripts/test.sh
# wraps the non-UI tests in it, beside the UI lane). nice alone is not
# enough: meson test starts every test in a session of its own (setsid), and
# with autogroup scheduling (Linux's default, sched(7)) CPU time is shared
# between sessions whatever the processes' nice values; so the session's
# autogroup is given nice 10 as well.
echo 10 >/proc/self/autogroup 2>/dev/null || true
exec nice -n 10 "$@"
