#!/usr/bin/env bash
# One job across three "hosts" on this machine: network namespaces joined by veth links to a
# bridge (iproute2), with addresses that exist only inside them. The learner and the
# discriminator run in the first, one actor in each of the others (deploy/launch.sh --join),
# over tcp with CURVE. The test checks that the hosts really are apart (the first host's
# address cannot be reached from outside the namespaces, a host without the keys gets
# nothing), that the job reaches its budget with episodes from both actor hosts, and prints
# env states/s with one actor host and with two (docs/deployment.md).
# Exits 77 (skipped, with the reason) where namespaces cannot be made (not root, no ip).
# Every wait has a deadline.
# usage: multihost_test.sh RILO_BINARY
set -u
rilo=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
launch="$here/../deploy/launch.sh"
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# Names and a subnet of this run's own, so that two runs at once do not meet.
tag="rilo$$"
net="10.$((($$ >> 8) % 200 + 20)).$(($$ % 250)).0"
subnet=${net%.0}
switch="$tag-sw"
hosts=("$tag-h1" "$tag-h2" "$tag-h3")
extra_cleanup() {
  local ns p
  for ns in "${hosts[@]}" "$switch"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
}

skip() {
  echo "SKIPPED: no network namespaces here: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "not root"
command -v ip >/dev/null || skip "no ip (apt-get install iproute2)"
ip netns add "$switch" 2>"$tmp/netns.err" || skip "ip netns add: $(cat "$tmp/netns.err")"
ip -n "$switch" link add br0 type bridge 2>"$tmp/netns.err" || skip "no bridge: $(cat "$tmp/netns.err")"
ip -n "$switch" link set br0 up
for i in 0 1 2; do
  ns=${hosts[$i]}
  ip netns add "$ns" || skip "ip netns add $ns failed"
  ip link add "eth$i-$$" netns "$ns" type veth peer name "port$i" netns "$switch" ||
    skip "no veth link"
  ip -n "$switch" link set "port$i" master br0
  ip -n "$switch" link set "port$i" up
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$subnet.$((i + 1))/24" dev "eth$i-$$"
  ip -n "$ns" link set "eth$i-$$" up
done
learner_host="$subnet.1"
echo "hosts ${hosts[*]} on $net/24; learner and discriminator at $learner_host"

# reachable ADDRESS (run inside a namespace): a tcp connection to ADDRESS:9 is answered, even if refused (1 s at most).
reachable() {
  python3 - "$1" <<'PY'
import socket, sys
s = socket.socket()
s.settimeout(1)
try:
    s.connect((sys.argv[1], 9))
except ConnectionRefusedError:
    sys.exit(0)
except OSError:
    sys.exit(1)
PY
}
# The addresses are the namespaces' own: nothing outside reaches them, the hosts reach each
# other (the bridge may need a moment).
ip -o addr show | grep -qF " $learner_host/" && bad "$learner_host is an address outside the namespaces" || ok
ip netns exec "${hosts[1]}" ip -o addr show | grep -qF " $learner_host/" &&
  bad "$learner_host is host 2's own address" || ok
deadline=$((SECONDS + 10))
until ip netns exec "${hosts[2]}" bash -c "$(declare -f reachable); reachable $learner_host"; do
  [ "$SECONDS" -lt "$deadline" ] || break
done
ip netns exec "${hosts[2]}" bash -c "$(declare -f reachable); reachable $learner_host" && ok ||
  bad "host 3 cannot reach $learner_host"

"$rilo" keys "$tmp/keys" >/dev/null || bad "rilo keys failed"
# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"
small_config "$tmp/small.pbtxt"
small_demos "$tmp/demos.tfrecord"
# 15 s without a peer ends a role: the joined actors' end after the budget, and long enough
# for every role of a job to start on a busy machine (5 s was not, beside another test).
job_flags=(--demos "$tmp/demos.tfrecord" --method csd --disc-batch 8 --peer-timeout 15
  --trajectories-endpoint "tcp://$learner_host:5601" --scored-endpoint "tcp://$learner_host:5602"
  --weights-endpoint "tcp://$learner_host:5603" --bind-host "$learner_host"
  --curve-keys "$tmp/keys")

# job NAME STEPS ACTOR_HOSTS...: the learner's launcher on host 1, one joined actor on each
# given host; the learner's states/s in $rate, its launcher's exit code in $code.
job() {
  local name=$1 steps=$2 i=0 host joiner joiners=()
  shift 2
  ip netns exec "${hosts[0]}" "$launch" "$tmp/small.pbtxt" --out "$tmp/$name" --actors 0 \
    --rilo "$rilo" -- --steps "$steps" "${job_flags[@]}" >"$tmp/$name.log" 2>&1 &
  local head_pid=$!
  pids+=("$head_pid")
  for host in "$@"; do
    ip netns exec "$host" "$launch" --join "$tmp/$name" --actors 1 --first-id "$i" --rilo "$rilo" \
      >"$tmp/$name-join-$i.log" 2>&1 &
    joiner=$!
    pids+=("$joiner")
    joiners+=("$joiner")
    i=$((i + 1))
  done
  finishes "$head_pid" 300
  local head_code=$code
  for joiner in "${joiners[@]}"; do finishes "$joiner" 60; done
  code=$head_code
  rate=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) {if ($i == "env_steps") s = i; if ($i == "elapsed_s") t = i}; next}
                  {steps = $s; seconds = $t} END {if (seconds > 0) printf "%.0f", steps / seconds; else print 0}' \
    "$tmp/$name/metrics.csv" 2>/dev/null)
}

# Two actor hosts to the budget.
job two 12000 "${hosts[1]}" "${hosts[2]}"
[ "$code" -eq 0 ] && ok || bad "the two-host job exited $code: $(tail -5 "$tmp/two.log")"
rate_two=$rate
for id in 0 1; do
  grep -q "trajectories to tcp://$learner_host:5601" "$tmp/two/logs/actor-$id.log" && ok ||
    bad "actor $id did not send to $learner_host"
  # The status the actor left: its episodes sent and weight updates applied.
  line=$("$rilo" status "$tmp/two" | grep "^actor $id ")
  sent=$(grep -o "episodes_sent [0-9]*" <<<"$line" | awk '{print $2}')
  applied=$(grep -o "updates_applied [0-9]*" <<<"$line" | awk '{print $2}')
  [ "${sent:-0}" -gt 0 ] && [ "${applied:-0}" -gt 0 ] && ok ||
    bad "actor $id (host $((id + 2))) exchanged nothing: $line"
done

# A host whose client key is not on the job's list (it trusts the job's server key) gets
# nothing in and nothing out.
"$rilo" keys "$tmp/other-keys" >/dev/null
cp "$tmp/keys/server.pub" "$tmp/other-keys/server.pub"
ip netns exec "${hosts[0]}" "$launch" "$tmp/small.pbtxt" --out "$tmp/guarded" --actors 0 \
  --rilo "$rilo" -- --steps 100000000 "${job_flags[@]}" >"$tmp/guarded.log" 2>&1 &
guarded=$!
pids+=("$guarded")
deadline=$((SECONDS + 60))
until grep -qs "trajectories at" "$tmp/guarded/logs/learner.log" || [ "$SECONDS" -ge "$deadline" ]; do sleep 0.2; done
ip netns exec "${hosts[2]}" "$rilo" actor --out "$tmp/stranger-run" --config "$tmp/guarded/config.pbtxt" \
  --curve-keys "$tmp/other-keys" --peer-timeout 4 --id 9 >"$tmp/stranger.log" 2>&1
stranger_code=$?
[ "$stranger_code" -eq 3 ] && ok || bad "the actor without the keys exited $stranger_code: $(tail -2 "$tmp/stranger.log")"
grep -q "gave up waiting for the learner's weights" "$tmp/stranger.log" && ok ||
  bad "the stranger got weights: $(tail -2 "$tmp/stranger.log")"
kill -TERM "$guarded"
finishes "$guarded" 60

# One actor host, for the per-host figure.
job one 12000 "${hosts[1]}"
[ "$code" -eq 0 ] && ok || bad "the one-host job exited $code: $(tail -5 "$tmp/one.log")"
echo "env states/s over tcp between namespaces (2 cores, 1 actor per host): 1 actor host $rate," \
  "2 actor hosts $rate_two"

finish
