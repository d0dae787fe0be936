#!/usr/bin/env bash
# Compares the paths of two policies on the same maps, like with like: on the maps where both
# reached the goal, each one's mean steps. The two files are `rilo eval --paths-out` tables of
# the same maps: the second made with --maps-from the first. (Two evaluations with the same
# --seed share only their first maps: which map comes next depends on when episodes end.)
# E.g. an imitation learner against a learner trained on the dense reward, both sampled as in
# the study's evaluation:
#   rilo eval --policy LEARNER --paths-out a.tsv
#   rilo eval --policy DENSE --maps-from a.tsv --paths-out b.tsv
#   studies/shared_steps.sh a.tsv b.tsv
# (`rilo eval --against` does this for an expert, which it plays greedy, as it records demos.)
set -euo pipefail

usage() {
  cat <<'EOF_USAGE'
usage: studies/shared_steps.sh A.tsv B.tsv
  A.tsv, B.tsv  `rilo eval --paths-out` files of the same maps (each file's first policy is
                compared, episode by episode)
Prints: shared N of M maps: A's mean steps, B's mean steps, and A/B, over the N maps where
both reached the goal. Exit 2 when a file is unreadable or damaged, or the maps differ.
EOF_USAGE
}

case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[ $# -eq 2 ] || { echo "shared_steps.sh: wants two files, got $#" >&2; usage >&2; exit 2; }
for f in "$1" "$2"; do
  [ -r "$f" ] && [ -f "$f" ] || { echo "shared_steps.sh: cannot read $f" >&2; exit 2; }
  grep -qv '^#' "$f" || { echo "shared_steps.sh: $f holds no episodes" >&2; exit 2; }
done

awk -F'\t' -v a="$1" -v b="$2" '
  /^#/ || NF == 0 {next}
  NF != 8 {printf "shared_steps.sh: %s:%d: %d fields, not the 8 of rilo eval --paths-out\n", FILENAME, FNR, NF > "/dev/stderr"; bad = 1; exit}
  $2 !~ /^[0-9]+$/ || $4 !~ /^[0-9]+$/ || ($3 != "goal" && $3 != "trap" && $3 != "timeout") {
    printf "shared_steps.sh: %s:%d: episode %s, outcome %s, steps %s: not an episode line\n", FILENAME, FNR, $2, $3, $4 > "/dev/stderr"; bad = 1; exit
  }
  {
    f = (NR == FNR) ? 0 : 1
    if (first[f] == "") first[f] = $1
    if ($1 != first[f]) next
    start = $8; sub(/,.*/, "", start)
    key[f, $2] = $5 "x" $6 " " $7 " " start
    won[f, $2] = ($3 == "goal")
    steps[f, $2] = $4
    if (f == 0) order[n0++] = $2; else n1++
  }
  END {
    if (bad) exit 2
    if (n0 == 0 || n0 != n1) {printf "shared_steps.sh: %s holds %d episodes, %s %d: not the same evaluation\n", a, n0, b, n1 > "/dev/stderr"; exit 2}
    for (i = 0; i < n0; i++) {
      e = order[i]
      if (!((1, e) in key) || key[0, e] != key[1, e]) {printf "shared_steps.sh: %s and %s differ at episode %s (make the second with --maps-from the first)\n", a, b, e > "/dev/stderr"; exit 2}
      if (won[0, e] && won[1, e]) {both++; sa += steps[0, e]; sb += steps[1, e]}
    }
    if (both == 0) {printf "shared 0 of %d maps: none where both reached the goal\n", n0; exit 0}
    printf "shared %d of %d maps: A %.2f steps, B %.2f steps, A/B %.3f\n", both, n0, sa / both, sb / both, sa / sb
  }' "$1" "$2"
