# xdo.sh — sourced by the GUI end-to-end scripts.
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
