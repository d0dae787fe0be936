#!/usr/bin/env bash
# Draws a strip of maps with the paths several policies took on them, as PNG (gnuplot): a
# panel per map, traps and walls dark, the goal green, the start circled, each policy's path a
# coloured line. The policies' paths come from `rilo eval --paths-out` files made on the same
# maps (the first with --episodes, the others with --maps-from it), e.g. an expert and two
# learners:
#   rilo eval --policy EXPERT --greedy --episodes 8 --paths-out e.tsv
#   rilo eval --policy LEARNER --maps-from e.tsv --paths-out l.tsv
#   studies/path_strip.sh --paths "expert=e.tsv learner=l.tsv" --out strip.png
# Needs gnuplot (./deploy/install_deps.sh --studies).
set -euo pipefail

usage() {
  cat <<'EOF_USAGE'
usage: studies/path_strip.sh --paths "LABEL=FILE ..." --out PNG [--maps K] [--title TEXT]
  --paths LIST  label=file pairs, `rilo eval --paths-out` files of the same maps (each
                file's first policy is drawn)
  --out PNG     the picture to write
  --maps K      how many maps, from the first (default 4)
  --title TEXT  the strip's title
EOF_USAGE
}

paths="" out="" maps=4 title=""
while [ $# -gt 0 ]; do
  case "$1" in
    --paths) paths=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --maps) maps=$2; shift 2 ;;
    --title) title=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "path_strip.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ -n "$paths" ] && [ -n "$out" ] || { echo "path_strip.sh: --paths and --out are required" >&2; usage >&2; exit 2; }
[[ "$maps" =~ ^[1-9][0-9]*$ ]] || { echo "path_strip.sh: --maps '$maps' is not a count of at least 1" >&2; exit 2; }
command -v gnuplot >/dev/null ||
  { echo "path_strip.sh: needs gnuplot (./deploy/install_deps.sh --studies installs it)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

labels=() files=()
for pair in $paths; do
  [[ "$pair" == *=* ]] || { echo "path_strip.sh: --paths '$pair' is not LABEL=FILE" >&2; exit 2; }
  labels+=("${pair%%=*}")
  files+=("${pair#*=}")
  [ -r "${files[-1]}" ] || { echo "path_strip.sh: cannot read ${files[-1]}" >&2; exit 2; }
done

# Each file's first policy's first K episodes: a cells file per map (from the first file) and
# a path file per (policy, map); the maps must agree across the files.
for i in "${!files[@]}"; do
  awk -F'\t' -v k="$maps" -v dir="$work" -v p="$i" -v file="${files[i]}" '
    /^#/ || NF == 0 {next}
    NF != 8 {printf "path_strip.sh: %s:%d: %d fields, not the 8 of rilo eval --paths-out\n", file, FNR, NF > "/dev/stderr"; bad = 1; exit}
    first == "" {first = $1}
    $1 != first || $2 >= k {next}
    {
      w = $5; h = $6; m = $2
      print $7 > (dir "/key-" p "-" m)
      if (p == 0) {
        for (r = 0; r < h; r++) { line = ""; for (c = 0; c < w; c++) line = line (c ? " " : "") substr($7, r * w + c + 1, 1); print line > (dir "/cells-" m) }
        print w > (dir "/width")
      }
      n = split($8, pos, ",")
      for (j = 1; j <= n; j++) print (pos[j] % w), int(pos[j] / w) > (dir "/path-" p "-" m)
      print $3, $4 > (dir "/end-" p "-" m)
      count++
    }
    END {if (!bad && count < k) {printf "path_strip.sh: %s holds %d of the %d maps asked for\n", file, count, k > "/dev/stderr"; exit 1} exit bad}' \
    "${files[i]}"
done
for i in "${!files[@]}"; do
  for ((m = 0; m < maps; m++)); do
    cmp -s "$work/key-0-$m" "$work/key-$i-$m" ||
      { echo "path_strip.sh: ${files[i]} and ${files[0]} differ at map $m (make the others with --maps-from ${files[0]})" >&2; exit 2; }
  done
done

width=$(head -1 "$work/width")
colours=("#1f77b4" "#d62728" "#2ca02c" "#9467bd" "#ff7f0e" "#8c564b")
{
  echo "set terminal pngcairo size $((320 * maps)),$((400 + 14 * ${#labels[@]})) font 'sans,9'"
  echo "set output '$out'"
  echo "set multiplot layout 1,$maps title \"${title:-paths on the same maps}\""
  echo "set palette defined (0 'white', 1 '#404040', 2 '#41ab5d')"
  echo "set cbrange [0:2]"
  echo "unset colorbox"
  echo "set size ratio -1"
  echo "set xrange [-0.5:$width - 0.5]"
  echo "set yrange [$width - 0.5:-0.5]"
  echo "unset xtics; unset ytics"
  echo "set key below"
  for ((m = 0; m < maps; m++)); do
    ends=""
    for i in "${!labels[@]}"; do
      read -r outcome steps <"$work/end-$i-$m"
      ends="$ends${ends:+\\n}${labels[i]}: $outcome in $steps"
    done
    echo "set title \"map $((m + 1))\\n$ends\" font 'sans,8'"
    printf "plot '%s' matrix with image notitle" "$work/cells-$m"
    first=$(head -1 "$work/path-0-$m")
    printf ", '-' using 1:2 with points pt 6 ps 2.5 lc rgb 'black' notitle"
    for i in "${!labels[@]}"; do
      # Each policy's path shifted a little, so that paths on the same cells stay visible.
      off=$(awk -v i="$i" -v n="${#labels[@]}" 'BEGIN {print (i - (n - 1) / 2) * 0.12}')
      printf ", '%s' using (\$1 + %s):(\$2 + %s) with linespoints lw 2 pt 7 ps 0.6 lc rgb '%s' title '%s'" \
        "$work/path-$i-$m" "$off" "$off" "${colours[i % ${#colours[@]}]}" "${labels[i]}"
    done
    echo
    echo "$first"
    echo "e"
  done
  echo "unset multiplot"
} >"$work/strip.gp"
gnuplot "$work/strip.gp"
echo "path_strip.sh: wrote $out"
