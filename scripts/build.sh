#!/usr/bin/env bash
# Configures (once) and builds one build folder: scripts/build.sh DIR [meson options…]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$1; shift
cd "$top"
if [ ! -f "$dir/build.ninja" ]; then
  # The conformance data: $ARMDYN_CONFORMANCE_DATA, else ../shared/data if it
  # exists (a path that does not exist would make the tests fail, not skip).
  data=${ARMDYN_CONFORMANCE_DATA:-}
  [ -n "$data" ] || [ ! -d "$top/../shared/data" ] || data=$(cd "$top/../shared/data" && pwd)
  meson setup "$dir" -Dconformance_data="$data" "$@"
fi
# ARMDYN_JOBS caps the compile jobs (ninja's default is the CPU count + 2).
ninja -C "$dir" ${ARMDYN_JOBS:+-j "$ARMDYN_JOBS"}
