# Shell helpers the studies share (sourced, not run).

# The last value of a metrics.csv column, by name: last_metric RUN_DIR COLUMN.
last_metric() {
  awk -F, -v name="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == name) c = i; next}
                        END {print $c}' "$1/metrics.csv"
}

# The CPU seconds a run has used over all its sessions (metrics.csv's cpu_s: every thread of
# the training process), rounded; "-" for a run from before the column, and for one resumed
# from such a run (its older rows have "nan": those sessions' CPU is not known):
# cpu_seconds RUN_DIR.
cpu_seconds() {
  awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "cpu_s") c = i; next}
           c && ($c == "nan" || $c == "-nan") {unknown = 1}
           {last = $c}
           END {if (!c || unknown || last == "") print "-"; else printf "%.0f\n", last}' "$1/metrics.csv"
}

# A top-level field of a run's config.pbtxt, a string without its quotes ("" when the field
# or the file is not there): config_field RUN_DIR FIELD.
config_field() {
  sed -n "s/^$2: \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p" "$1/config.pbtxt" 2>/dev/null || true
}

# Whether a study's cells.tsv holds a row for the cell: has_row CELLS_TSV NAME.
has_row() { awk -F'\t' -v n="$2" '$1 == n {found = 1} END {exit !found}' "$1"; }

# Fields of `rilo eval` output on stdin, as "success outcomes mean optimum ratio outside both
# mine theirs": success rate, "goal G, trap T, timeout O" with spaces replaced by _, mean steps
# on success, the planner's optimum on the same maps, their ratio, the share of moves outside
# the expert's set; with --against, the maps both policies solved and the mean steps of each
# there ("-" where the output has none).
eval_fields() {
  awk '
    /^success rate/ {s = $3; o = $0; sub(/^[^(]*\(/, "", o); sub(/\)$/, "", o); gsub(/ /, "_", o)}
    /^mean steps on success/ {m = $5; p = $8; r = $NF; gsub(/,/, "", m); gsub(/,/, "", p)}
    /^moves outside the/ {x = $6}
    /^against .* on the same [0-9]+ maps: both solved/ {b = $0; sub(/^.*: both solved /, "", b); sub(/,.*$/, "", b)}
    /^mean steps where both solved:/ {mine = $6; theirs = $8; gsub(/,/, "", theirs)}
    END {printf "%s %s %s %s %s %s %s %s %s\n", s, o, (m == "" ? "-" : m), (p == "" ? "-" : p),
                (r == "" ? "-" : r), (x == "" ? "-" : x), (b == "" ? "-" : b),
                (mine == "" ? "-" : mine), (theirs == "" ? "-" : theirs)}'
}

# A run's learning curve in BINS equal spans of env steps up to STEPS, as "NAME<TAB>env steps at
# the span's end<TAB>mean training success over the span" lines (spans without a row are
# left out): curve_rows RUN_DIR NAME STEPS BINS. Small enough to keep with a study's table.
curve_rows() {
  awk -F, -v name="$2" -v steps="$3" -v bins="$4" '
    NR == 1 {for (i = 1; i <= NF; i++) {if ($i == "env_steps") e = i; if ($i == "success") c = i}; next}
    $c != "nan" {b = int($e * bins / steps); if (b >= bins) b = bins - 1; s[b] += $c; n[b]++}
    END {for (b = 0; b < bins; b++) if (n[b] > 0) printf "%s\t%d\t%.4f\n", name, (b + 1) * steps / bins, s[b] / n[b]}' \
    "$1/metrics.csv"
}

# window_gain RUN W: the mean training success (in points) over the run's last W env steps less
# the mean over the W before.
window_gain() {
  awk -F, -v w="$2" '
    NR == 1 {for (i = 1; i <= NF; i++) {if ($i == "env_steps") e = i; if ($i == "success") c = i}; next}
    $c != "nan" {steps[++n] = $e; value[n] = $c}
    END {
      last = steps[n]
      for (i = 1; i <= n; i++) {
        if (steps[i] > last - w) {a += value[i]; na++} else if (steps[i] > last - 2 * w) {b += value[i]; nb++}
      }
      printf "%.3f\n", (na > 0 && nb > 0) ? 100 * (a / na - b / nb) : 100
    }' "$1/metrics.csv"
}

# A study's cells.tsv with every row's expert (column 12) filled in: the 4-way planner where it
# is missing (rows from before the column existed): cells_rows CELLS_TSV.
cells_rows() { awk -F'\t' -v OFS='\t' '{ if (NF < 12) $12 = "planner:4-way"; print }' "$1"; }
