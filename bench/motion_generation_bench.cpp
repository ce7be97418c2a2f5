// Time to generate each bundled design's motion from its flat and final key frames (issue 7),
// with the default options (the acceptance targets, checked at the export sampling). One
// iteration each: a run takes from half a minute to two; the counters report what it reached.
//   ./build/release/bench/rotafold_bench --benchmark_filter=motionGeneration

#include <benchmark/benchmark.h>

#include <string>

#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"

namespace {

using namespace rotafold;

void motionGeneration(benchmark::State& state, const std::string& path) {
    const Project design = readProjectFile(path);
    MotionGeneration generated;
    for (auto _ : state) {
        generated = generateMotion(design, MotionGenerationOptions{});
        // Not on a double: DoNotOptimize() corrupts one here (see segment_bench.cpp).
        benchmark::DoNotOptimize(generated.project.keyFrames.data());
    }
    state.counters["key_frames"] = static_cast<double>(generated.project.keyFrames.size());
    state.counters["worst_mean_gap_mm"] = generated.worstMeanGap;
    state.counters["worst_max_gap_mm"] = generated.worstMaxGap;
    state.counters["colliding_frames"] = generated.collidingFrames;
    state.counters["within_tolerance"] =
        generated.stop == MotionGenerationStop::WithinTolerance ? 1.0 : 0.0;
}

const std::string kExamples = ROTAFOLD_EXAMPLES_DIR;

BENCHMARK_CAPTURE(motionGeneration, origami_sphere_6, kExamples + "/origami-sphere-6.rfold")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(motionGeneration, lamp_shade_5, kExamples + "/lamp-shade-5.rfold")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(motionGeneration, bowl_8, kExamples + "/bowl-8.rfold")
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
// The sphere from the closed state of MATH.md §5.7 (its final key before optimisation):
// the start of every measurement before the bundled motion was generated.
BENCHMARK_CAPTURE(motionGeneration, origami_sphere_6_unoptimised_final,
                  std::string(ROTAFOLD_EXAMPLE_FILE))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
