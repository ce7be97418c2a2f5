// Time to generate each bundled design's motion from its flat and final key frames (issue 7),
// with the default options (the acceptance targets, checked at the export sampling). One
// iteration each: a run takes from half a minute to two; the counters report what it reached.
//   ./build/release/bench/rotafold_bench --benchmark_filter=motionGeneration

#include <benchmark/benchmark.h>

#include <string>

#include "rotafold/design_corpus.h"
#include "rotafold/final_state_search.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"
#include "rotafold/repair.h"

namespace {

using namespace rotafold;

// Every benchmark here is one run of seconds to minutes, timed by the clock (the searches use
// both cores).
void oneTimedRun(benchmark::internal::Benchmark* run) {
    run->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
}

// Generate Motion with the defaults, timed, and what it reached as counters.
void generateAndReport(benchmark::State& state, const Project& design) {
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
    state.counters["final_state_open"] =
        generated.stop == MotionGenerationStop::FinalStateOpen ? 1.0 : 0.0;
}

void motionGeneration(benchmark::State& state, const std::string& path) {
    generateAndReport(state, readProjectFile(path));
}

const std::string kExamples = ROTAFOLD_EXAMPLES_DIR;

BENCHMARK_CAPTURE(motionGeneration, origami_sphere_6, kExamples + "/origami-sphere-6.rfold")
    ->Apply(oneTimedRun);
BENCHMARK_CAPTURE(motionGeneration, lamp_shade_5, kExamples + "/lamp-shade-5.rfold")
    ->Apply(oneTimedRun);
BENCHMARK_CAPTURE(motionGeneration, bowl_8, kExamples + "/bowl-8.rfold")->Apply(oneTimedRun);
// The sphere from the closed state of MATH.md §5.7 (its final key before optimisation):
// the start of every measurement before the bundled motion was generated.
BENCHMARK_CAPTURE(motionGeneration, origami_sphere_6_unoptimised_final,
                  std::string(ROTAFOLD_EXAMPLE_FILE))
    ->Apply(oneTimedRun);

// Designs the final state's global searches decide (issue 37), from the seeded corpus: d14
// closes within the band around its asked fold only with a graded fold and torsion; d13 does not
// close at any fold (the whole range is searched before the run says so).
void corpusGeneration(benchmark::State& state, int index) {
    DesignCorpusOptions options;
    options.count = index + 1;
    generateAndReport(state, makeDesignCorpus(options)[static_cast<std::size_t>(index)].project);
}

BENCHMARK_CAPTURE(corpusGeneration, d14_closes_in_its_band, 14)->Apply(oneTimedRun);
BENCHMARK_CAPTURE(corpusGeneration, d13_closes_nowhere, 13)->Apply(oneTimedRun);
// Issue 37 asks a design that can close to be generated within 10 s on two cores: the slowest two
// of seed 1. d03 asks 132° and closes at 112°, after the band's search and the seam-closure levels
// (docs/dev/TESTING.md has every design's seconds); d01 closes in its band.
BENCHMARK_CAPTURE(corpusGeneration, d03_folded_to_where_its_seam_closes, 3)->Apply(oneTimedRun);
BENCHMARK_CAPTURE(corpusGeneration, d01_closes_in_its_band, 1)->Apply(oneTimedRun);

// The closed-state search alone: five segments with straight boundary creases (κ = 0.003 /mm),
// the band 132°–138° (asked 135°), two runs of 4000 evaluations on the cores.
void closedStateSearchInABand(benchmark::State& state) {
    CreasePatternSpec spec;
    spec.segmentCount = 5;
    spec.boundaryCurvature = 0.0;
    spec.rim = RimShape::Arc;
    spec.creaseCurvature = {0.003};
    spec.creaseStartAngle = creaseStartAngleToRimMiddle(spec);
    const CreasePattern pattern(spec);
    const SegmentBuilder search(pattern, searchSampling(editingSampling()));
    const SegmentBuilder verification(pattern, exportSampling());
    ShapeOptimizerOptions shape;
    shape.collisions.contactTolerance = 0.1;
    ClosedStateSearchOptions band;
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    band.lowestMeanFold = 132.0 * kDeg;
    band.highestMeanFold = 138.0 * kDeg;
    band.preferredMeanFold = 135.0 * kDeg;
    band.threads = 0;
    ClosedStateSearch found;
    for (auto _ : state) {
        found = searchClosedState(search, &verification, shape, band);
        benchmark::DoNotOptimize(found.best.fold.foldAngle.data());
    }
    state.counters["closes"] = found.best.closes ? 1.0 : 0.0;
    state.counters["max_gap_mm"] = found.best.maxGap;
    state.counters["evaluations"] = found.evaluations;
}
BENCHMARK(closedStateSearchInABand)->Apply(oneTimedRun);

// Make It Fold with the defaults on the cores (issue 37: at most 60 s), on corpus designs said
// not to close: d15 (repaired by the crease and the boundary creases), d19 (its boundary creases
// made straight), d05 (not repaired: every search runs to its end).
void repairCorpusDesign(benchmark::State& state, int index) {
    DesignCorpusOptions corpus;
    corpus.count = index + 1;
    const Project design = makeDesignCorpus(corpus)[static_cast<std::size_t>(index)].project;
    Repair repair;
    for (auto _ : state) {
        repair = repairDesign(design, RepairOptions{});
        benchmark::DoNotOptimize(repair.alternatives.data());
    }
    state.counters["alternatives"] = static_cast<double>(repair.alternatives.size());
    state.counters["nearest_mm"] =
        repair.alternatives.empty() ? 0.0 : repair.alternatives.front().distance;
    state.counters["evaluations"] = repair.evaluations;
}
BENCHMARK_CAPTURE(repairCorpusDesign, d15, 15)->Apply(oneTimedRun);
BENCHMARK_CAPTURE(repairCorpusDesign, d19, 19)->Apply(oneTimedRun);
BENCHMARK_CAPTURE(repairCorpusDesign, d05_not_repaired, 5)->Apply(oneTimedRun);

}  // namespace
