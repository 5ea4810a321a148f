# xdo.sh — sourced by the GUI end-to-end scripts (e2e-*.sh).
# e2e_begin SHOT: what each script does first. Skips (exit 77) without an
# X display or xdotool; $out is $ARTEFACTS (default: this folder); $tmp a
# private folder holding XDG_DATA_HOME, XDG_CONFIG_HOME and XDG_CACHE_HOME,
# removed at exit, when the application started as $pid is killed too; the
# pointer parked in the screen's bottom right corner (e2e_park_pointer);
# fail MESSAGE prints it, saves the screen to $out/SHOT (no SHOT: none) and
# exits 1.
e2e_begin() {
  e2e_shot=${1:-}
  out=${ARTEFACTS:-$(dirname "$0")}
  if [ -z "${DISPLAY:-}" ]; then echo "SKIP: no X display (run under xvfb-run)"; exit 77; fi
  command -v xdotool >/dev/null || { echo "SKIP: xdotool is not installed"; exit 77; }
  tmp=$(mktemp -d)
  pid=
  trap e2e_cleanup EXIT
  export XDG_DATA_HOME=$tmp/data XDG_CONFIG_HOME=$tmp/config XDG_CACHE_HOME=$tmp/cache
  mkdir -p "$XDG_DATA_HOME"
  e2e_park_pointer
}
# The pointer to the screen's bottom right corner, away from where windows
# open: without a window manager the keyboard goes to the window under the
# pointer whenever X's focus is on the root window, so where the previous
# test left the pointer must not matter.
e2e_park_pointer() {
  local geo
  geo=$(xdotool getdisplaygeometry 2>/dev/null) || return 0
  xdotool mousemove $((${geo% *} - 1)) $((${geo#* } - 1)) 2>/dev/null || :
}
e2e_cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$tmp"; }
fail() {
  echo "FAIL: $*"
  [ -z "$e2e_shot" ] || import -window root "$out/$e2e_shot" 2>/dev/null
  exit 1
}

# find_window REGEX [SECONDS]: prints the id of a visible window whose title
# matches REGEX, waiting up to SECONDS (default 30). Polls instead of
# `xdotool search --sync`, which gives up on an X error when another window
# (a closing dialog) disappears during the search.
find_window() {
  local regex=$1 seconds=${2:-30} id i
  for i in $(seq $((seconds * 5))); do
    id=$(xdotool search --onlyvisible --name "$regex" 2>/dev/null | head -1)
    if [ -n "$id" ]; then echo "$id"; return 0; fi
    sleep 0.2
  done
  return 1
}
