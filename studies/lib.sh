# Shell helpers the studies share (sourced, not run).

# The last value of a metrics.csv column, by name: last_metric RUN_DIR COLUMN.
last_metric() {
  awk -F, -v name="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == name) c = i; next}
                        END {print $c}' "$1/metrics.csv"
}

# Fields of `rilo eval` output on stdin, as "success outcomes mean optimum ratio outside":
# success rate, "goal G, trap T, timeout O" with spaces replaced by _, mean steps on success,
# the planner's optimum on the same maps, their ratio, the share of moves outside the expert's
# set ("-" where the output has none).
eval_fields() {
  awk '
    /^success rate/ {s = $3; o = $0; sub(/^[^(]*\(/, "", o); sub(/\)$/, "", o); gsub(/ /, "_", o)}
    /^mean steps on success/ {m = $5; p = $8; r = $NF; gsub(/,/, "", m); gsub(/,/, "", p)}
    /^moves outside the/ {x = $6}
    END {printf "%s %s %s %s %s %s\n", s, o, (m == "" ? "-" : m), (p == "" ? "-" : p),
                (r == "" ? "-" : r), (x == "" ? "-" : x)}'
}
