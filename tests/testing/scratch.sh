# Shared by the shell tests that start background processes: a scratch folder $tmp, and the
# array pids of what they started (append to it). When the script exits, every pid is killed,
# then extra_cleanup runs if the script defines one, then $tmp goes.
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  if declare -F extra_cleanup >/dev/null; then extra_cleanup; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
