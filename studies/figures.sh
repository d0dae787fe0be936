#!/usr/bin/env bash
# Draws a study's figures as PNG from its tables (gnuplot): for each map and expert, a bar
# chart in the manner of the paper's Figure 3 (learners x methods, each method without
# self-exploration light and with it dark, the dense and sparse references grey, error bars
# from the lowest to the highest seed) and the learning curves (training success over env
# steps, the mean over seeds, a line per method) of each learner.
# Reads RUNS/cells.tsv and RUNS/curves.tsv (studies/comparison.sh); needs gnuplot
# (Debian's gnuplot-nox: ./deploy/install_deps.sh --studies).
set -euo pipefail
cd "$(dirname "$0")/.."
source studies/lib.sh

usage() {
  cat <<'EOF_USAGE'
usage: studies/figures.sh [--runs DIR] [--out DIR] [--prefix NAME] [--title TEXT]
  --runs DIR     the study (default runs/comparison): its cells.tsv and curves.tsv
  --out DIR      where the PNG files go (default docs/figures)
  --prefix NAME  start of every file name (default the --runs folder's name)
  --title TEXT   added to every figure's title (e.g. "9x9, 250k env steps")
Writes PREFIX-bars-MAP-EXPERT.png and PREFIX-curves-MAP-EXPERT-LEARNER.png, and lists them.
Relative paths are taken from the repository's root, as studies/comparison.sh takes them.
EOF_USAGE
}

runs=runs/comparison
out=docs/figures
prefix=""
title=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    --title) title=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "figures.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
command -v gnuplot >/dev/null ||
  { echo "figures.sh: needs gnuplot (./deploy/install_deps.sh --studies installs it)" >&2; exit 2; }
cells_tsv="$runs/cells.tsv"
[ -s "$cells_tsv" ] || { echo "figures.sh: $cells_tsv is missing or empty (run studies/comparison.sh)" >&2; exit 2; }
[ -n "$prefix" ] || prefix=$(basename "$runs")
[[ "$prefix" =~ ^[A-Za-z0-9._-]+$ ]] ||
  { echo "figures.sh: --prefix '$prefix': letters, digits, '.', '_' and '-' only" >&2; exit 2; }
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cells_rows "$cells_tsv" >"$work/cells"
columns="csd csd-se ssd ssd-se rtgd rtgd-se atd atd-se dense sparse"
learners="4-way king knight 16-way"
# Light and dark of one hue per method; the references grey.
colours=(
  "#9ecae1" "#08519c" "#a1d99b" "#006d2c" "#fdae6b" "#a63603" "#fa9fb5" "#ae017e" "#bdbdbd" "#636363")

# has_values FILE COLUMN: whether the column holds a number anywhere.
has_values() { awk -v c="$2" '$c != "NaN" {found = 1} END {exit !found}' "$1"; }

written=()
for map in $(cut -f2 "$work/cells" | sort -u); do
  for expert in $(awk -F'\t' -v m="$map" '$2 == m && $12 != "-" {print $12}' "$work/cells" | sort -u); do
    tag="${expert//:/-}"
    # bars: a row per learner, three columns (mean, min, max in %) per method; NaN where a
    # cell has not run.
    awk -F'\t' -v map="$map" -v expert="$expert" -v columns="$columns" -v learners="$learners" '
      BEGIN { nc = split(columns, cols, " "); nl = split(learners, ls, " ") }
      $2 == map && ($12 == expert || $12 == "-") {
        k = $3 FS $4 ($5 == "on" ? "-se" : ""); n[k]++; s[k] += $7
        if (!(k in lo) || $7 < lo[k]) lo[k] = $7; if (!(k in hi) || $7 > hi[k]) hi[k] = $7
        seen[$3] = 1
      }
      END {
        # The fewest and most seeds behind one bar, for the title (before the table reads n[]
        # for the cells that have not run, which adds them).
        few = 0; most = 0
        for (k in n) { if (few == 0 || n[k] < few) few = n[k]; if (n[k] > most) most = n[k] }
        print few, most >seeds_file
        for (l = 1; l <= nl; l++) {
          if (!(ls[l] in seen)) continue
          line = ls[l]
          for (c = 1; c <= nc; c++) {
            k = ls[l] FS cols[c]
            line = line (n[k] > 0 ? sprintf(" %.2f %.2f %.2f", 100 * s[k] / n[k], 100 * lo[k], 100 * hi[k]) : " NaN NaN NaN")
          }
          print line
        }
      }' seeds_file="$work/seeds" "$work/cells" >"$work/bars"
    read -r few most <"$work/seeds"
    seeds="$most seed(s) per bar"
    [ "$few" = "$most" ] || seeds="$few to $most seeds per bar"
    png="$out/$prefix-bars-$map-$tag.png"
    {
      echo "set terminal pngcairo size 1300,420 font 'sans,10'"
      echo "set output '$png'"
      echo "set title \"$map, ${expert/:/ } expert${title:+, $title}: evaluation success (bars: mean over seeds, $seeds; error bars: lowest to highest seed)\""
      echo "set style data histograms"
      echo "set style histogram errorbars gap 2 lw 1"
      echo "set style fill solid 1.0 border rgb '#333333'"
      echo "set boxwidth 0.9"
      echo "set yrange [0:105]"
      echo "set ylabel 'success (%)'"
      echo "set xlabel 'learner'"
      echo "set key outside right top vertical"
      echo "set grid ytics"
      # Only the methods that have run (gnuplot refuses a column without a value); each keeps
      # its colour.
      printf "plot "
      i=0
      first=1
      for c in $columns; do
        if has_values "$work/bars" $((2 + 3 * i)); then
          [ $first -eq 1 ] || printf ", "
          printf "'%s' using %d:%d:%d%s title '%s' lc rgb '%s'" "$work/bars" $((2 + 3 * i)) \
            $((3 + 3 * i)) $((4 + 3 * i)) "$([ $first -eq 1 ] && echo ':xtic(1)')" "$c" "${colours[i]}"
          first=0
        fi
        i=$((i + 1))
      done
      echo
    } >"$work/bars.gp"
    gnuplot "$work/bars.gp"
    written+=("$png")

    # curves: per learner, a line per method (mean over the seeds' curves, span by span).
    [ -s "$runs/curves.tsv" ] || continue
    for learner in $learners; do
      # name -> column of the cells of this map, expert (or a reference) and learner
      awk -F'\t' -v map="$map" -v expert="$expert" -v learner="$learner" '
        $2 == map && $3 == learner && ($12 == expert || $12 == "-") {print $1 "\t" $4 ($5 == "on" ? "-se" : "")}' \
        "$work/cells" >"$work/names"
      [ -s "$work/names" ] || continue
      awk -F'\t' -v columns="$columns" '
        BEGIN { nc = split(columns, cols, " ") }
        NR == FNR { col[$1] = $2; next }
        ($1 in col) { k = $2 FS col[$1]; s[k] += $3; n[k]++; steps[$2] = 1 }
        END {
          m = 0; for (x in steps) xs[++m] = x + 0
          for (i = 2; i <= m; i++) { v = xs[i]; j = i - 1; while (j > 0 && xs[j] > v) { xs[j + 1] = xs[j]; j-- } xs[j + 1] = v }
          for (i = 1; i <= m; i++) {
            line = xs[i]
            for (c = 1; c <= nc; c++) { k = xs[i] FS cols[c]; line = line (n[k] > 0 ? sprintf(" %.2f", 100 * s[k] / n[k]) : " NaN") }
            print line
          }
        }' "$work/names" "$runs/curves.tsv" >"$work/curves"
      [ -s "$work/curves" ] || continue
      png="$out/$prefix-curves-$map-$tag-$learner.png"
      {
        echo "set terminal pngcairo size 1000,420 font 'sans,10'"
        echo "set output '$png'"
        echo "set title \"$map, ${expert/:/ } expert, $learner learner${title:+, $title}: training success (mean over seeds)\""
        echo "set datafile missing 'NaN'"
        echo "set yrange [0:105]"
        echo "set ylabel 'training success (%)'"
        echo "set xlabel 'env steps'"
        echo "set format x '%.1s%c'"
        echo "set key outside right top vertical"
        echo "set grid"
        printf "plot "
        i=0
        first=1
        for c in $columns; do
          if has_values "$work/curves" $((2 + i)); then
            [ $first -eq 1 ] || printf ", "
            printf "'%s' using 1:%d with lines lw 2 lc rgb '%s' title '%s'" "$work/curves" $((2 + i)) \
              "${colours[i]}" "$c"
            first=0
          fi
          i=$((i + 1))
        done
        echo
      } >"$work/curves.gp"
      gnuplot "$work/curves.gp"
      written+=("$png")
    done
  done
done
printf 'figures.sh: wrote %s\n' "${written[@]}"
