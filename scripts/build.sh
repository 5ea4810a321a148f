#!/usr/bin/env bash
# Configures (once) and builds one build folder: scripts/build.sh DIR [meson options…]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$1; shift
cd "$top"
if [ ! -f "$dir/build.ninja" ]; then
  meson setup "$dir" -Dconformance_data="$(cd "$top/.." && pwd)/shared/data" "$@"
fi
ninja -C "$dir"
