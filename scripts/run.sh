#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/deps.sh"
"$top/scripts/build.sh" "$top/build" >/dev/null
if [ -x "$top/build/app/armdyn" ] && [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec "$top/build/app/armdyn" --demo
fi
[ -x "$top/build/app/armdyn" ] && echo "No display found: running the command-line demo instead of the application."
exec "$top/build/app/armdyn-cli" demo
