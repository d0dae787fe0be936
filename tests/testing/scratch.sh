# Shared by the shell tests that start background processes: a scratch folder $tmp, and the
# array pids of what they started (append to it; `start` does). When the script exits, every
# pid is killed, then extra_cleanup runs if the script defines one, then $tmp goes.
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  if declare -F extra_cleanup >/dev/null; then extra_cleanup; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# start NAME ARGS...: runs "$rilo" ARGS in the background, output to $tmp/NAME.log; its pid in
# $started and in pids.
start() {
  local name=$1
  shift
  "$rilo" "$@" >"$tmp/$name.log" 2>&1 &
  started=$!
  pids+=("$started")
}
