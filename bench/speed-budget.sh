#!/usr/bin/env bash
# Prints the speed budget of issue 8: each benchmark that has a target, measured on this
# machine, against its target, plus the other benchmarks of the suite for reference.
#   bench/speed-budget.sh [BUILD_DIR]     (default build/release, else build/dev)
# The GUI benchmarks need a display; without one they run under xvfb-run. Exit code 1 when a
# target is missed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-}
if [ -z "$build" ]; then
  for candidate in build/release build/dev; do
    [ -x "$candidate/bench/rotafold_bench" ] && { build=$candidate; break; }
  done
fi
[ -n "$build" ] && [ -x "$build/bench/rotafold_bench" ] ||
  { echo "speed-budget.sh: no benchmarks built: cmake --preset dev && cmake --build --preset dev" >&2; exit 2; }

# One run per benchmark family: the CSV reporter needs the same counters in every row.
core_families=('segmentRebuild/n:1000/substeps:4$' 'poseOptimisationWarm' 'collisionCheck'
  'motionFullEvaluation/n:41/collisions:1/threads:0' 'projectLoad' 'projectSave')
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for family in "${core_families[@]}"; do
  "$build/bench/rotafold_bench" --benchmark_filter="$family" --benchmark_format=csv \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null >>"$results"
done
for family in 'poseDragToRepaint/41' 'coldStartToFirstFrame'; do
  gui=("$build/bench/rotafold_gui_bench" --benchmark_filter="$family" --benchmark_format=csv)
  if [ -n "${DISPLAY:-}" ]; then "${gui[@]}" 2>/dev/null >>"$results"
  else xvfb-run -a -s "-screen 0 1600x1000x24" "${gui[@]}" 2>/dev/null >>"$results"; fi
done

echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
echo "Build: $build"
echo
# CSV: name,iterations,real_time,cpu_time,time_unit,... ; with repetitions the median row counts.
awk -F, '
  function ms(t, unit) { return unit == "ns" ? t / 1e6 : unit == "us" ? t / 1e3 : unit == "s" ? t * 1e3 : t }
  function report(what, name, target,    value, shown) {
    if (!(name in time)) { printf "%-44s %12s %12s  %s\n", what, "not run", target ? sprintf("%.3f ms", target) : "-", "MISSING"; missing++; return }
    value = time[name]
    shown = value < 1 ? sprintf("%.1f us", value * 1e3) : sprintf("%.2f ms", value)
    if (target == 0) { printf "%-44s %12s %12s\n", what, shown, "-"; return }
    printf "%-44s %12s %12s  %s\n", what, shown, target < 1 ? sprintf("%.0f us", target * 1e3) : sprintf("%.0f ms", target), value <= target ? "ok" : "MISSED"
    if (value > target) missed++
  }
  $1 ~ /^"/ {
    name = $1; gsub(/"/, "", name)
    if (name ~ /_(mean|stddev|cv)$/) next
    sub(/_median$/, "", name)
    time[name] = ms($3, $5)
  }
  END {
    printf "%-44s %12s %12s\n", "benchmark", "measured", "target"
    report("segment rebuild, n = 1000", "segmentRebuild/n:1000/substeps:4", 0.050)
    report("pose optimisation, dome, n = 161 (warm)", "poseOptimisationWarm/frame:1/n:161", 2)
    report("pose optimisation, closed, n = 161 (warm)", "poseOptimisationWarm/frame:2/n:161", 2)
    report("120-frame motion evaluation, n = 41", "motionFullEvaluation/n:41/collisions:1/threads:0/real_time", 100)
    report("GUI drag to repainted frame, n = 41", "poseDragToRepaint/41", 16)
    report("cold start to first frame", "coldStartToFirstFrame/iterations:5/real_time", 1000)
    report("collision check, closed, n = 161", "collisionCheck/frame:2/n:161", 0)
    report("project load", "projectLoad", 0)
    report("project save (write, fsync, rename)", "projectSave", 0)
    exit (missed + missing > 0) ? 1 : 0
  }' "$results"
