// Speed targets of the geometry core (bench/speed-budget.sh prints them against the measurements;
// they are not asserted in tests). At the export sampling n = 161, which is also the editing
// default: the bundled 120-frame motion re-evaluated with pose re-optimisation and collision
// checks <= 100 ms on 2 cores, the frames one key-frame edit affects <= 50 ms, a segment rebuild
// <= 25 us, a frame's metrics <= 100 us; pose optimisation <= 2 ms.
#include <benchmark/benchmark.h>

#include "rotafold/collision.h"
#include "rotafold/evaluation.h"
#include "rotafold/motion.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"
#include "rotafold/ruling_edit.h"

namespace {

using namespace rotafold;

// The reference project of MATH.md §5.7 (key frames flat, dome, closed): the single-frame numbers
// stay comparable across issues.
const Project& example() {
    static const Project project = readProjectFile(ROTAFOLD_REFERENCE_FILE);
    return project;
}

// The bundled example: a 120-frame motion.
const Project& motion() {
    static const Project project = readProjectFile(ROTAFOLD_EXAMPLE_FILE);
    return project;
}

Sampling samplingWith(int samples) {
    Sampling sampling = example().exportSampling;
    sampling.creaseSamples = samples;
    return sampling;
}

// Rebuild of the closed key frame (fold and torsion vary along the crease): Frenet integration,
// rulings, clipping and faces. The flat 2D crease is cached by the builder, the shape's memory
// reused.
void segmentRebuild(benchmark::State& state) {
    Sampling sampling = samplingWith(static_cast<int>(state.range(0)));
    sampling.integratorSubsteps = static_cast<int>(state.range(1));
    const SegmentBuilder builder = makeBuilder(example(), sampling);
    const FoldParameters& fold = example().keyFrames[2].fold;
    SegmentShape shape;  // reused, as an interactive drag or a motion evaluation does
    for (auto _ : state) {
        builder.build(fold, BuildOptions{}, shape);
        benchmark::DoNotOptimize(shape.vertices3d.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
// Arguments: crease samples n, integrator sub-steps per interval (4 is the default; at n = 1000
// one sub-step is 0.17 mm and already accurate to 1e-12 mm).
BENCHMARK(segmentRebuild)
    ->ArgNames({"n", "substeps"})
    ->Args({41, 4})
    ->Args({161, 4})
    ->Args({250, 4})
    ->Args({1000, 4})
    ->Args({4000, 4})
    ->Args({1000, 1})
    ->Unit(benchmark::kMicrosecond);

// The same with a fresh builder: pattern root finding and the flat crease included.
void segmentRebuildCold(benchmark::State& state) {
    const Sampling sampling = samplingWith(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        const SegmentBuilder builder = makeBuilder(example(), sampling);
        SegmentShape shape = builder.build(example().keyFrames[2].fold);
        benchmark::DoNotOptimize(shape.vertices3d.data());
    }
}
BENCHMARK(segmentRebuildCold)->Arg(1000)->Unit(benchmark::kMicrosecond);

void segmentMetrics(benchmark::State& state) {
    const SegmentBuilder builder =
        makeBuilder(example(), samplingWith(static_cast<int>(state.range(0))));
    const SegmentShape shape = builder.build(example().keyFrames[2].fold);
    for (auto _ : state) {
        SegmentMetrics metrics = measureSegment(shape);
        benchmark::DoNotOptimize(metrics.flatnessMax);
    }
}
BENCHMARK(segmentMetrics)->Arg(161)->Arg(1000)->Unit(benchmark::kMicrosecond);

void gapMetric(benchmark::State& state) {
    const SegmentBuilder builder = makeBuilder(example(), samplingWith(161));
    const SegmentShape shape = builder.build(example().keyFrames[2].fold);
    for (auto _ : state) {
        GapMetrics gap = measureGap(shape, example().keyFrames[2].pose, 6, 100);
        benchmark::DoNotOptimize(gap.mean);
    }
}
BENCHMARK(gapMetric)->Unit(benchmark::kMicrosecond);

// Arguments of the pose and collision benchmarks: key frame (1 dome, 2 closed), crease samples.
void frameArguments(benchmark::internal::Benchmark* b) {
    b->ArgNames({"frame", "n"});
    for (const int frame : {1, 2}) {
        for (const int n : {41, 161}) {
            b->Args({frame, n});
        }
    }
    b->Unit(benchmark::kMicrosecond);
}

// DoNotOptimize() on a double corrupts it with this GCC and Google Benchmark 1.7 (its asm
// constraint puts it in an integer register), so the counters are taken from the whole result.
void reportPose(benchmark::State& state, const PoseOptimization& result) {
    state.counters["gap_mm"] = result.gapAfter;
    state.counters["iterations"] = result.iterations;
}

// Pose optimisation as a motion or a drag uses it: from the key frame's own (previous) pose,
// perturbed by 3° and 2 mm so that there is work to do; only that start.
void poseOptimisationWarm(benchmark::State& state) {
    const int frame = static_cast<int>(state.range(0));
    const SegmentBuilder builder =
        makeBuilder(example(), samplingWith(static_cast<int>(state.range(1))));
    const SegmentShape shape = buildKeyFrame(builder, example(), frame);
    SegmentPose start = example().keyFrames[frame].pose;
    start.rotation =
        Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 1, 1).normalized()) * start.rotation;
    start.translation += Eigen::Vector3d(2, 0, 0);
    PoseOptimizerOptions options;
    options.tryAllStarts = false;
    PoseOptimizer optimizer(options);
    PoseOptimization result;
    for (auto _ : state) {
        result = optimizer.optimize(shape, builder.pattern(), start);
        benchmark::DoNotOptimize(result.iterations);  // an int: see reportPose
    }
    reportPose(state, result);
}
BENCHMARK(poseOptimisationWarm)->Apply(frameArguments);

// "Optimise pose" from nothing: the identity and the screw-axis guess as well (both branches).
void poseOptimisationCold(benchmark::State& state) {
    const int frame = static_cast<int>(state.range(0));
    const SegmentBuilder builder =
        makeBuilder(example(), samplingWith(static_cast<int>(state.range(1))));
    const SegmentShape shape = buildKeyFrame(builder, example(), frame);
    PoseOptimizer optimizer;
    PoseOptimization result;
    for (auto _ : state) {
        result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
        benchmark::DoNotOptimize(result.iterations);
    }
    reportPose(state, result);
}
BENCHMARK(poseOptimisationCold)->Apply(frameArguments);

void collisionCheck(benchmark::State& state) {
    const int frame = static_cast<int>(state.range(0));
    const SegmentBuilder builder =
        makeBuilder(example(), samplingWith(static_cast<int>(state.range(1))));
    const SegmentShape shape = buildKeyFrame(builder, example(), frame);
    int pairs = 0, triangleTests = 0;
    for (auto _ : state) {
        const CollisionReport report = findCollisions(shape, example().keyFrames[frame].pose, 6);
        pairs = report.modelPairCount;
        triangleTests = report.triangleTests;
        benchmark::DoNotOptimize(pairs);
    }
    state.counters["pairs"] = pairs;
    // Exact triangle tests after the boxes: what the broad phase leaves to the narrow one.
    state.counters["triangle_tests"] = triangleTests;
}
BENCHMARK(collisionCheck)->Apply(frameArguments);

// One event of a ruling drag in the crease editor: a key frame of the bundled motion designed
// by its rulings with one handle turned by half a degree back and forth, the fit emphasising it,
// the new shape checked at crease samples n (what Document::setRuling does on the GUI thread).
void rulingDragFit(benchmark::State& state) {
    const Project& project = motion();
    const int frame = 81;
    Sampling sampling = project.editSampling;
    sampling.creaseSamples = static_cast<int>(state.range(0));
    const SegmentBuilder builder(CreasePattern(project.pattern), sampling);
    const RulingHandle handle{1, Side::Left};
    RulingFitOptions options;
    options.emphasised = handle;
    const RulingParameters rulings = frameRulings(project, frame, project.rulingControlCount());
    int iterations = 0, events = 0;
    for (auto _ : state) {
        RulingParameters design = rulings;
        design.leftAngle[handle.index] += (events % 2 == 0 ? 0.5 : 1.0) * 3.14159265358979 / 180.0;
        const RulingEdit edit = designFrameByRulings(project, frame, design, builder, options);
        iterations += edit.fit.iterations;
        ++events;
        benchmark::DoNotOptimize(edit.key.fold.torsion.data());
    }
    state.counters["fit_iterations"] = static_cast<double>(iterations) / std::max(events, 1);
}
BENCHMARK(rulingDragFit)->ArgName("n")->Arg(161)->Unit(benchmark::kMicrosecond);

void projectLoad(benchmark::State& state) {
    const std::string text = serializeProject(example());
    for (auto _ : state) {
        Project project = parseProject(text);
        benchmark::DoNotOptimize(project.keyFrames.data());
    }
}
BENCHMARK(projectLoad)->Unit(benchmark::kMicrosecond);

}  // namespace

// Every frame of the bundled motion from scratch, as after opening the file: build, metrics,
// pose re-optimisation of the interpolated frames, gaps, collisions; on all cores.
void motionFullEvaluation(benchmark::State& state) {
    MotionEvaluationOptions options;
    options.sampling = motion().editSampling;
    options.sampling.creaseSamples = static_cast<int>(state.range(0));
    options.measureCollisions = state.range(1) != 0;
    options.threads = static_cast<int>(state.range(2));
    int recomputed = 0;
    for (auto _ : state) {
        MotionEvaluator evaluator;
        recomputed = evaluator.evaluate(motion(), options).framesRecomputed;
        benchmark::DoNotOptimize(recomputed);
    }
    state.counters["frames"] = recomputed;
}
BENCHMARK(motionFullEvaluation)
    ->ArgNames({"n", "collisions", "threads"})
    ->Args({41, 1, 0})
    ->Args({41, 0, 0})
    ->Args({41, 1, 1})
    ->Args({161, 1, 0})
    ->Args({161, 0, 0})
    ->Args({161, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// After an edit of one key frame: only the frames up to its neighbouring keys are recomputed
// (with pose re-optimisation and collisions), at crease samples n.
void motionIncremental(benchmark::State& state) {
    MotionEvaluationOptions options;
    options.sampling = motion().editSampling;
    options.sampling.creaseSamples = static_cast<int>(state.range(0));
    MotionEvaluator evaluator;
    evaluator.evaluate(motion(), options);
    Project edited = motion();
    int recomputed = 0;
    for (auto _ : state) {
        edited.keyFrames[3].fold.torsion[2] += 1e-7;
        recomputed = evaluator.evaluate(edited, options).framesRecomputed;
        benchmark::DoNotOptimize(recomputed);
    }
    state.counters["frames"] = recomputed;
}
BENCHMARK(motionIncremental)
    ->ArgName("n")
    ->Arg(41)
    ->Arg(161)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Saving the motion project (serialise, write, fsync, rename).
void projectSave(benchmark::State& state) {
    const std::string path = "/tmp/rotafold-bench-save.rfold";
    for (auto _ : state) {
        writeProjectFile(path, motion());
    }
}
BENCHMARK(projectSave)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
