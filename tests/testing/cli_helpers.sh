# Shared by the shell tests: counters, ok / bad, expect_ok / expect_fail against "$rilo", and
# flip_byte, finishes. Source it after setting rilo=PATH; end with `finish`.
passed=0
failed=0

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

# flip_byte FILE OFFSET: inverts every bit of one byte, so the file always changes (writing a
# fixed byte left it as it was whenever the byte there was already that value).
flip_byte() {
  local byte
  byte=$(od -An -tu1 -j "$2" -N 1 "$1" | tr -d ' ')
  printf "\\$(printf '%03o' $((byte ^ 255)))" | dd of="$1" bs=1 seek="$2" conv=notrunc status=none
}

# expect_fail NEEDLE ARGS...: the command must exit non-zero and say NEEDLE on stderr/stdout.
expect_fail() {
  local needle=$1
  shift
  local out
  if out=$("$rilo" "$@" 2>&1); then
    bad "rilo $* exited 0"
  elif ! grep -qF -- "$needle" <<<"$out"; then
    bad "rilo $*: message lacks '$needle': $out"
  else
    ok
  fi
}

expect_ok() {
  local out
  if ! out=$("$rilo" "$@" 2>&1); then bad "rilo $* failed: $out"; else ok; fi
}

# finishes PID SECONDS: waits for PID to end within SECONDS; its exit code in $code (124 if not).
finishes() {
  local pid=$1 deadline=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      code=124
      return
    fi
    sleep 0.1
  done
  wait "$pid"
  code=$?
}

# Prints the tally and fails the script when anything failed.
finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
