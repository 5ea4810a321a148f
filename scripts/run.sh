#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job:
# the application on the demo database (made on first run, under
# $XDG_DATA_HOME/armdyn/demo.db); with no display, the command-line demo.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/deps.sh"
"$top/scripts/build.sh" "$top/build" >/dev/null
if [ -x "$top/build/app/armdyn" ] && [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  # Run from the build tree: its settings schema and its translations.
  export GSETTINGS_SCHEMA_DIR="$top/build/data${GSETTINGS_SCHEMA_DIR:+:$GSETTINGS_SCHEMA_DIR}"
  export ARMDYN_LOCALEDIR="$top/build/po"
  exec "$top/build/app/armdyn" --demo
fi
echo "No display found (DISPLAY and WAYLAND_DISPLAY are unset): running the command-line demo instead of the application."
exec "$top/build/app/armdyn-cli" demo
