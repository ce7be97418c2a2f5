#!/usr/bin/env bash
# Runs the CLI commands on the bundled examples with two builds of rotafold-cli and compares
# what they print and write, number by number: a speed-up must not change a result (issue 23:
# identical to 1e-9 mm). Text must match exactly; numbers within TOLERANCE, relative to their
# size above 1 (a count or an index that differs at all is reported).
#   bench/compare-cli-results.sh BEFORE_CLI AFTER_CLI [TOLERANCE]   (default 1e-9)
# KEEP_OUTPUTS=1 keeps both sides' outputs for a closer look.
# EXAMPLES=DIR takes the examples from DIR (e.g. the old build's, when the examples changed too).
# Prints one line per output with the largest difference; exit code 1 when any exceeds the
# tolerance or the text differs.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 BEFORE_CLI AFTER_CLI [TOLERANCE]" >&2; exit 2; }
before=$(realpath "$1")
after=$(realpath "$2")
tolerance=${3:-1e-9}
work=$(mktemp -d)
if [ -n "${KEEP_OUTPUTS:-}" ]; then
  echo "outputs kept in $work"
else
  trap 'rm -rf "$work"' EXIT
fi

# run NAME CLI ARGS...: the command's standard output in $work/<side>/NAME.out and what it wrote
# into $work/<side>/ (the example is copied there first: some commands write it back).
run() {
  local side=$1 cli=$2 name=$3 example=$4
  shift 4
  mkdir -p "$work/$side"
  cp "$example" "$work/$side/$name.rfold"
  (cd "$work/$side" && "$cli" "$@" >"$name.out" 2>"$name.err") || echo "exit $?" >>"$work/$side/$name.out"
}

commands() {
  local side=$1 cli=$2
  for example in "${EXAMPLES:-resources/examples}"/*.rfold; do
    local base
    base=$(basename "$example" .rfold)
    run "$side" "$cli" "$base-info" "$example" info "$base-info.rfold"
    run "$side" "$cli" "$base-evaluate" "$example" evaluate "$base-evaluate.rfold" --json --detail
    run "$side" "$cli" "$base-evaluate-keys" "$example" evaluate "$base-evaluate-keys.rfold" \
      --frames keys --samples 161 --json --detail
    run "$side" "$cli" "$base-optimize-pose" "$example" optimize-pose "$base-optimize-pose.rfold"
    run "$side" "$cli" "$base-add-keyframe" "$example" add-keyframe "$base-add-keyframe.rfold" \
      --frame 30
    run "$side" "$cli" "$base-rulings" "$example" rulings "$base-rulings.rfold" --json
    run "$side" "$cli" "$base-fold" "$example" export "$base-fold.rfold" --format fold \
      --output "$base-keys.fold"
    run "$side" "$cli" "$base-metrics" "$example" export "$base-metrics.rfold" \
      --format metrics-csv --output "$base-metrics.csv"
    run "$side" "$cli" "$base-obj" "$example" export "$base-obj.rfold" --frame 60 \
      --format obj --output "$base-60.obj"
    run "$side" "$cli" "$base-svg" "$example" export "$base-svg.rfold" --format svg \
      --output "$base.svg"
  done
  # Generate Motion on one design: the slowest command, and the one most sensitive to a change.
  run "$side" "$cli" "sphere-optimize-motion" "${EXAMPLES:-resources/examples}/origami-sphere-6.rfold" \
    optimize-motion sphere-optimize-motion.rfold
}

commands before "$before"
commands after "$after"

status=0
for file in "$work"/before/*; do
  name=$(basename "$file")
  case "$name" in *.err) continue ;; esac
  other="$work/after/$name"
  if [ ! -e "$other" ]; then
    echo "$name: missing after"; status=1; continue
  fi
  # Token by token: numbers compared within the tolerance, everything else exactly.
  verdict=$(awk -v tolerance="$tolerance" -v name="$name" '
    # The line with its numbers replaced by "#" (compared exactly), and its numbers. Linear in
    # the line: FOLD files hold megabytes on one line.
    function skeleton(line) {
      gsub(/[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?/, "#", line)
      return line
    }
    function numbers(line, list,    parts, n, k, count) {
      n = split(line, parts, /[^-+0-9.eE]+/)
      count = 0
      for (k = 1; k <= n; ++k) {
        if (parts[k] ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/) list[++count] = parts[k]
      }
      return count
    }
    NR == FNR { first[FNR] = $0; firstCount = FNR; next }
    {
      secondCount = FNR
      if (FNR > firstCount) { text = 1; next }
      if (skeleton(first[FNR]) != skeleton($0)) { text = 1; if (!where) where = FNR; next }
      na = numbers(first[FNR], a); nb = numbers($0, b)
      if (na != nb) { text = 1; if (!where) where = FNR; next }
      for (k = 1; k <= na; ++k) {
        x = a[k] + 0; y = b[k] + 0
        d = x - y; if (d < 0) d = -d
        scale = x < 0 ? -x : x; if (scale < 1) scale = 1
        if (d / scale > worst) { worst = d / scale; worstLine = FNR }
      }
      delete a; delete b
    }
    END {
      if (secondCount != firstCount) text = 1
      if (text) printf "%s: TEXT DIFFERS (line %d)\n", name, where
      else if (worst > tolerance) printf "%s: DIFFERS by %.3g (line %d)\n", name, worst, worstLine
      else printf "%s: same (largest difference %.3g)\n", name, worst
    }' "$file" "$other")
  echo "$verdict"
  case "$verdict" in *DIFFERS*) status=1 ;; esac
done
exit $status
