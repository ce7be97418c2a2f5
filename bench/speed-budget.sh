#!/usr/bin/env bash
# Prints the speed budget (issue 23: editing at the export sampling n = 161): each benchmark that
# has a target, measured on this machine, against its target, and the other benchmarks of the
# suite for reference. With --baseline the same benchmarks of another build run in the same
# session, side by side (build the baseline's benchmarks from the same bench/ sources, so that
# it has them all).
#   bench/speed-budget.sh [--baseline BUILD_DIR] [BUILD_DIR]   (default build/release, else build/dev)
# The GUI benchmarks need a display; without one they run under xvfb-run. Exit code 1 when a
# target is missed.
set -euo pipefail
cd "$(dirname "$0")/.."
baseline=
if [ "${1:-}" = "--baseline" ]; then
  baseline=${2:?--baseline needs a build directory}
  shift 2
fi
build=${1:-}
if [ -z "$build" ]; then
  for candidate in build/release build/dev; do
    [ -x "$candidate/bench/rotafold_bench" ] && { build=$candidate; break; }
  done
fi
[ -n "$build" ] && [ -x "$build/bench/rotafold_bench" ] ||
  { echo "speed-budget.sh: no benchmarks built: cmake --preset dev && cmake --build --preset dev" >&2; exit 2; }

core_families=('motionFullEvaluation/n:161/collisions:1/threads:0' 'motionFullEvaluation/n:41/collisions:1/threads:0'
  'motionIncremental/n:161' 'segmentRebuild/n:161/substeps:4$' 'segmentMetrics/161' 'poseOptimisationWarm/frame:./n:161'
  'collisionCheck/frame:./n:161' 'projectLoad' 'projectSave')
gui_families=('Drag/n:161' 'Drag/n:41' 'coldStartToFirstFrame')

# measure BUILD OUT: every family, one run each (the CSV reporter needs the same counters in
# every row of a run), as "name<TAB>ms<TAB>gui_ms<TAB>mesa_ms" lines (the drags' counters: the
# GUI thread's own work, and Mesa's software rasteriser on the GUI thread).
measure() {
  local dir=$1 out=$2 csv
  csv=$(mktemp)
  for family in "${core_families[@]}"; do
    "$dir/bench/rotafold_bench" --benchmark_filter="$family" --benchmark_format=csv \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null >>"$csv" || true
  done
  if [ -x "$dir/bench/rotafold_gui_bench" ]; then
    for family in "${gui_families[@]}"; do
      local gui=("$dir/bench/rotafold_gui_bench" --benchmark_filter="$family" --benchmark_format=csv)
      if [ -n "${DISPLAY:-}" ]; then "${gui[@]}" 2>/dev/null >>"$csv" || true
      else xvfb-run -a -s "-screen 0 1600x1000x24" "${gui[@]}" 2>/dev/null >>"$csv" || true; fi
    done
  fi
  # CSV: a header per run (name,iterations,real_time,cpu_time,time_unit,…,counters); with
  # repetitions the median row counts.
  awk -F, '
    function ms(t, unit) { return unit == "ns" ? t / 1e6 : unit == "us" ? t / 1e3 : unit == "s" ? t * 1e3 : t }
    $1 == "name" { for (k = 1; k <= NF; ++k) { field = $k; gsub(/"/, "", field); column[field] = k }; next }
    $1 ~ /^"/ {
      name = $1; gsub(/"/, "", name)
      if (name ~ /_(mean|stddev|cv)$/) next
      sub(/_median$/, "", name)
      g = ("gui_ms" in column) ? $column["gui_ms"] : ""
      r = ("mesa_ms" in column) ? $column["mesa_ms"] : ""
      printf "%s\t%s\t%s\t%s\n", name, ms($3, $5), g, r
    }' "$csv" >"$out"
  rm -f "$csv"
}

now=$(mktemp)
before=$(mktemp)
trap 'rm -f "$now" "$before"' EXIT
measure "$build" "$now"
[ -n "$baseline" ] && measure "$baseline" "$before"

echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
echo "Build: $build${baseline:+ (baseline: $baseline)}"
echo
awk -F'\t' -v withBaseline="${baseline:+1}" '
  function shown(value) {
    if (value == "") return "-"
    return value < 1 ? sprintf("%.1f us", value * 1e3) : sprintf("%.2f ms", value)
  }
  FNR == NR && FILENAME == ARGV[1] { now[$1] = $2; gui_[$1] = $3; render[$1] = $4; next }
  { was[$1] = $2; wasGui[$1] = $3; wasRender[$1] = $4 }
  # report(what, benchmark, target [ms], 0: time, 1: the own work of the GUI thread per drag
  #        event, 2: the software rasteriser (Mesa) on the GUI thread per drag event)
  function report(what, name, target, gui,    value, old, verdict) {
    if (gui == 1) {
      value = (name in now) ? gui_[name] : ""
      old = (name in was) ? wasGui[name] : ""
    } else if (gui == 2) {
      value = (name in now) ? render[name] : ""
      old = (name in was) ? wasRender[name] : ""
    } else {
      value = (name in now) ? now[name] : ""
      old = (name in was) ? was[name] : ""
    }
    verdict = ""
    if (value == "") { verdict = target ? "MISSING" : ""; missing += target ? 1 : 0 }
    else if (target) { verdict = value <= target ? "ok" : "MISSED"; missed += value > target }
    if (withBaseline) printf "%-52s %11s %11s %9s  %s\n", what, shown(old), shown(value), target ? shown(target) : "-", verdict
    else printf "%-52s %11s %9s  %s\n", what, shown(value), target ? shown(target) : "-", verdict
  }
  END {
    if (withBaseline) printf "%-52s %11s %11s %9s\n", "benchmark", "before", "now", "target"
    else printf "%-52s %11s %9s\n", "benchmark", "measured", "target"
    report("120-frame motion evaluation, n = 161 (2 cores)", "motionFullEvaluation/n:161/collisions:1/threads:0/real_time", 100, 0)
    report("frames of one key-frame edit, n = 161", "motionIncremental/n:161/real_time", 50, 0)
    report("segment rebuild, n = 161", "segmentRebuild/n:161/substeps:4", 0.025, 0)
    report("frame metrics, n = 161", "segmentMetrics/161", 0.1, 0)
    split("poseDrag graphPointDrag creasePointDrag rulingDrag", drags, " ")
    for (k = 1; k <= 4; ++k) {
      report(drags[k] ", n = 161: GUI thread per event", drags[k] "/n:161", 8, 1)
    }
    for (k = 1; k <= 4; ++k) {
      report("  " drags[k] ", n = 161: + llvmpipe on the GUI thread", drags[k] "/n:161", 0, 2)
    }
    report("pose optimisation, dome, n = 161 (warm)", "poseOptimisationWarm/frame:1/n:161", 2, 0)
    report("pose optimisation, closed, n = 161 (warm)", "poseOptimisationWarm/frame:2/n:161", 2, 0)
    report("cold start to first frame", "coldStartToFirstFrame/iterations:5/real_time", 1000, 0)
    report("120-frame motion evaluation, n = 41", "motionFullEvaluation/n:41/collisions:1/threads:0/real_time", 0, 0)
    for (k = 1; k <= 4; ++k) report(drags[k] ", n = 41: GUI thread per event", drags[k] "/n:41", 0, 1)
    report("collision check, dome, n = 161", "collisionCheck/frame:1/n:161", 0, 0)
    report("collision check, closed, n = 161", "collisionCheck/frame:2/n:161", 0, 0)
    report("project load", "projectLoad", 0, 0)
    report("project save (write, fsync, rename)", "projectSave", 0, 0)
    exit (missed + missing > 0) ? 1 : 0
  }' "$now" "$before"
