// The motion (MATH.md §6): interpolation between key frames, the evaluation of every frame
// (parallel, cancellable, incremental) and the bundled example's motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/fold_format.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

const Project& example() {
    static const Project project = readProjectFile(test::handMadeSpherePath());
    return project;
}

std::vector<SegmentPose> storedPoses(const Project& project) {
    std::vector<SegmentPose> poses;
    for (const KeyFrame& key : project.keyFrames) {
        poses.push_back(key.pose);
    }
    return poses;
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return a.angularDistance(b);
}

// A random project with `keys` key frames on a `frames`-frame motion.
Project randomMotion(std::mt19937& random, int keys, int frames) {
    std::uniform_real_distribution<double> rho(-2.5, 2.5), tau(-0.01, 0.01), unit(-1.0, 1.0);
    Project project = example();
    project.motion.frameCount = frames;
    project.keyFrames.clear();
    std::vector<int> positions(frames);
    for (int f = 0; f < frames; ++f) {
        positions[f] = f;
    }
    std::shuffle(positions.begin(), positions.end(), random);
    positions.resize(keys);
    std::sort(positions.begin(), positions.end());
    for (int frame : positions) {
        KeyFrame key;
        key.frame = frame;
        key.fold.foldAngle.clear();
        key.fold.torsion.clear();
        for (int j = 0; j < 5; ++j) {
            key.fold.foldAngle.push_back(rho(random));
            key.fold.torsion.push_back(tau(random));
        }
        key.pose.rotation =
            Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized();
        key.pose.translation = Eigen::Vector3d(unit(random), unit(random), unit(random)) * 10.0;
        project.keyFrames.push_back(key);
    }
    return project;
}

TEST(MotionInterpolation, KeyFramesAreReproducedExactly) {
    std::mt19937 random(7);
    for (int trial = 0; trial < 20; ++trial) {
        const Project project = randomMotion(random, 2 + trial % 5, 60);
        const MotionInterpolator interpolator(project, storedPoses(project));
        for (Interpolation mode : {Interpolation::Linear, Interpolation::MonotoneCubic}) {
            for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
                const KeyFrame& key = project.keyFrames[k];
                const FrameState state = interpolator.frame(key.frame, mode);
                EXPECT_EQ(state.keyIndex, k);
                EXPECT_FALSE(state.interpolated());
                EXPECT_EQ(state.fold, key.fold);
                EXPECT_EQ(state.pose, key.pose);
            }
        }
    }
}

TEST(MotionInterpolation, FramesOutsideTheKeysHoldTheNearestKey) {
    Project project = example();
    project.keyFrames.erase(project.keyFrames.begin());  // the first key is now the dome
    const MotionInterpolator interpolator(project, storedPoses(project));
    const FrameState before = interpolator.frame(3, Interpolation::Linear);
    EXPECT_EQ(before.keyIndex, -1);
    EXPECT_FALSE(before.interpolated());
    EXPECT_EQ(before.fold, project.keyFrames.front().fold);
    EXPECT_THROW(interpolator.frame(120, Interpolation::Linear), InvalidInputError);
    EXPECT_THROW(interpolator.frame(-1, Interpolation::Linear), InvalidInputError);
}

TEST(MotionInterpolation, MonotoneCubicNeverLeavesTheRangeOfItsNeighbours) {
    std::mt19937 random(11);
    for (int trial = 0; trial < 40; ++trial) {
        const Project project = randomMotion(random, 3 + trial % 6, 80);
        const MotionInterpolator interpolator(project, storedPoses(project));
        for (int f = 0; f < 80; ++f) {
            const FrameState state = interpolator.frame(f, Interpolation::MonotoneCubic);
            if (!state.interpolated()) {
                continue;
            }
            const FoldParameters& a = project.keyFrames[state.previousKey].fold;
            const FoldParameters& b = project.keyFrames[state.nextKey].fold;
            for (int j = 0; j < 5; ++j) {
                EXPECT_GE(state.fold.foldAngle[j],
                          std::min(a.foldAngle[j], b.foldAngle[j]) - 1e-12);
                EXPECT_LE(state.fold.foldAngle[j],
                          std::max(a.foldAngle[j], b.foldAngle[j]) + 1e-12);
                EXPECT_GE(state.fold.torsion[j], std::min(a.torsion[j], b.torsion[j]) - 1e-15);
                EXPECT_LE(state.fold.torsion[j], std::max(a.torsion[j], b.torsion[j]) + 1e-15);
            }
            EXPECT_NEAR(state.pose.rotation.norm(), 1.0, 1e-12);
        }
    }
}

TEST(MotionInterpolation, MonotoneCubicDiffersFromLinearAndIsSmoothAtKeys) {
    const MotionInterpolator interpolator(example(), storedPoses(example()));
    // Around the dome key (frame 60) the linear rate of ρ jumps; the cubic's does not.
    auto rho = [&](int f, Interpolation mode) {
        return interpolator.frame(f, mode).fold.foldAngle[2];
    };
    const Interpolation cubic = Interpolation::MonotoneCubic;
    const double linearJump = (rho(61, Interpolation::Linear) - rho(60, Interpolation::Linear)) -
                              (rho(60, Interpolation::Linear) - rho(59, Interpolation::Linear));
    const double cubicJump = (rho(61, cubic) - rho(60, cubic)) - (rho(60, cubic) - rho(59, cubic));
    EXPECT_GT(std::abs(linearJump), 10.0 * std::abs(cubicJump));
    EXPECT_NE(rho(30, cubic), rho(30, Interpolation::Linear));
}

TEST(MotionInterpolation, PoseSlerpIsUnitAndConstantSpeed) {
    const Project& project = example();
    const MotionInterpolator interpolator(project, storedPoses(project));
    for (std::size_t k = 0; k + 1 < project.keyFrames.size(); ++k) {
        const int first = project.keyFrames[k].frame;
        const int last = project.keyFrames[k + 1].frame;
        const double total = angleBetween(project.keyFrames[k].pose.rotation,
                                          project.keyFrames[k + 1].pose.rotation);
        Eigen::Quaterniond previous = project.keyFrames[k].pose.rotation;
        for (int f = first + 1; f <= last; ++f) {
            const Eigen::Quaterniond q = interpolator.frame(f, Interpolation::Linear).pose.rotation;
            EXPECT_NEAR(q.norm(), 1.0, 1e-14);
            // Every step turns by the same angle: the total over the number of steps.
            EXPECT_NEAR(angleBetween(previous, q), total / (last - first), 1e-9)
                << "frames " << first << " … " << last << ", frame " << f;
            previous = q;
        }
    }
}

TEST(MotionInterpolation, FlatKeyTakesItsRulingsFromThePathTangent) {
    const MotionInterpolator interpolator(example(), storedPoses(example()));
    const FrameState flat = interpolator.frame(0, Interpolation::Linear);
    ASSERT_TRUE(flat.flatLimitDirection.has_value());
    EXPECT_EQ(*flat.flatLimitDirection, example().keyFrames[1].fold);
    EXPECT_FALSE(interpolator.frame(1, Interpolation::Linear).flatLimitDirection.has_value());
}

// The editing sampling; collisions are left out where a test is not about them (they are a
// fifth of the evaluation time, and these tests run under the sanitizers too).
MotionEvaluationOptions quickOptions() {
    MotionEvaluationOptions options;
    options.sampling = example().editSampling;
    options.measureCollisions = false;
    return options;
}

TEST(MotionEvaluation, AnEditRecomputesOnlyTheFramesBetweenItsNeighbouringKeys) {
    MotionEvaluator evaluator;
    const MotionEvaluationReport first = evaluator.evaluate(example(), quickOptions());
    EXPECT_EQ(first.framesRecomputed, 120);
    EXPECT_TRUE(evaluator.complete());
    EXPECT_EQ(evaluator.evaluate(example(), quickOptions()).framesRecomputed, 0);

    Project edited = example();
    const int index = 3;  // between the keys at frames 70 and 98
    ASSERT_EQ(edited.keyFrames[index].frame, 81);
    edited.keyFrames[index].fold.torsion[2] += 1e-4;
    const std::vector<FrameResult> before = evaluator.frames();
    const MotionEvaluationReport second = evaluator.evaluate(edited, quickOptions());
    EXPECT_EQ(second.framesRecomputed, 97 - 71 + 1);
    for (int f = 0; f < 120; ++f) {
        const bool affected = f > 70 && f < 98;
        EXPECT_EQ(evaluator.frames()[f].state == before[f].state, !affected) << "frame " << f;
    }
    // The result is the same as evaluating the edited project from scratch.
    MotionEvaluator fresh;
    fresh.evaluate(edited, quickOptions());
    for (int f = 0; f < 120; ++f) {
        EXPECT_EQ(fresh.frames()[f].state, evaluator.frames()[f].state);
        EXPECT_EQ(fresh.frames()[f].evaluation.gap.mean, evaluator.frames()[f].evaluation.gap.mean);
    }
}

// The motion generator keeps one evaluator while it adds and removes key frames: what it reads
// must be what a fresh evaluation of each motion gives.
TEST(MotionEvaluation, RemovingAndAddingAKeyFrameGivesTheFramesOfAFreshEvaluation) {
    MotionEvaluationOptions options = quickOptions();
    options.measureCollisions = true;  // the generator judges collisions too
    MotionEvaluator kept;
    const Project full = example();
    kept.evaluate(full, options);
    Project without = full;
    without.keyFrames.erase(without.keyFrames.begin() + 3);  // the key at frame 81
    for (const Project* project : std::initializer_list<const Project*>{&without, &full}) {
        const MotionEvaluationReport report = kept.evaluate(*project, options);
        EXPECT_LT(report.framesRecomputed, 120);
        MotionEvaluator fresh;
        fresh.evaluate(*project, options);
        for (int f = 0; f < 120; ++f) {
            const FrameResult& a = kept.frames()[f];
            const FrameResult& b = fresh.frames()[f];
            EXPECT_EQ(a.state, b.state) << "frame " << f;
            EXPECT_EQ(a.pose, b.pose) << "frame " << f;
            EXPECT_EQ(a.evaluation.gap.mean, b.evaluation.gap.mean) << "frame " << f;
            EXPECT_EQ(a.evaluation.gap.max, b.evaluation.gap.max) << "frame " << f;
            EXPECT_EQ(a.evaluation.collisions.collisions.size(),
                      b.evaluation.collisions.collisions.size())
                << "frame " << f;
            EXPECT_EQ(a.valid(), b.valid()) << "frame " << f;
        }
    }
}

TEST(MotionEvaluation, ParallelAndSerialGiveTheSameFrames) {
    MotionEvaluationOptions serial = quickOptions();
    serial.threads = 1;
    MotionEvaluationOptions parallel = quickOptions();
    parallel.threads = 3;
    MotionEvaluator a, b;
    a.evaluate(example(), serial);
    b.evaluate(example(), parallel);
    for (int f = 0; f < 120; ++f) {
        EXPECT_EQ(a.frames()[f].evaluation.gap.mean, b.frames()[f].evaluation.gap.mean) << f;
        EXPECT_EQ(a.frames()[f].pose, b.frames()[f].pose) << f;
    }
}

TEST(MotionEvaluation, CancelKeepsFinishedFramesAndTheNextCallCompletes) {
    MotionEvaluator evaluator;
    std::atomic<bool> cancel{false};
    // The progress callback runs on the worker threads, concurrently: the counter is atomic.
    std::atomic<int> reports{0};
    const MotionEvaluationReport cancelled =
        evaluator.evaluate(example(), quickOptions(), &cancel, [&](int done, int total) {
            EXPECT_EQ(total, 120);
            ++reports;
            if (done >= 10) {
                cancel = true;
            }
        });
    EXPECT_TRUE(cancelled.cancelled);
    EXPECT_FALSE(evaluator.complete());
    EXPECT_GE(cancelled.framesRecomputed, 10);
    EXPECT_LT(cancelled.framesRecomputed, 120);
    EXPECT_EQ(reports.load(), cancelled.framesRecomputed);
    const MotionEvaluationReport resumed = evaluator.evaluate(example(), quickOptions());
    EXPECT_FALSE(resumed.cancelled);
    EXPECT_EQ(resumed.framesRecomputed, 120 - cancelled.framesRecomputed);
    EXPECT_TRUE(evaluator.complete());
}

TEST(MotionEvaluation, OnlyTheFramesAskedFor) {
    MotionEvaluator evaluator;
    MotionEvaluationOptions options = quickOptions();
    options.onlyFrames = {5, 90};
    EXPECT_EQ(evaluator.evaluate(example(), options).framesRecomputed, 2);
    EXPECT_TRUE(evaluator.upToDate(5));
    EXPECT_TRUE(evaluator.upToDate(90));
    EXPECT_FALSE(evaluator.upToDate(6));
    options.onlyFrames = {500};
    EXPECT_THROW(evaluator.evaluate(example(), options), InvalidInputError);
}

TEST(MotionEvaluation, KeyFramesKeepTheirPoseAndInterpolatedFramesAreReoptimised) {
    MotionEvaluator evaluator;
    evaluator.evaluate(example(), quickOptions());
    for (int f = 0; f < 120; ++f) {
        const FrameResult& frame = evaluator.frames()[f];
        EXPECT_EQ(frame.poseOptimization.has_value(), frame.state.keyIndex < 0) << f;
        if (frame.poseOptimization) {
            // Never worse than the interpolated pose it started from.
            EXPECT_LE(frame.poseOptimization->gapAfter, frame.poseOptimization->gapBefore + 1e-12);
        }
    }
    MotionEvaluationOptions interpolatedOnly = quickOptions();
    interpolatedOnly.optimisePose = false;
    MotionEvaluator plain;
    plain.evaluate(example(), interpolatedOnly);
    for (int f = 0; f < 120; ++f) {
        EXPECT_FALSE(plain.frames()[f].poseOptimization.has_value());
        EXPECT_EQ(plain.frames()[f].pose, plain.frames()[f].state.pose);
    }
}

// The acceptance criterion for the bundled example: every frame, with its pose
// re-optimised, has a mean gap (K = 100) of at most 0.5 mm and no crossing rulings — at the
// editing and at the export sampling.
class ExampleMotion : public ::testing::TestWithParam<int> {};

TEST_P(ExampleMotion, EveryFrameClosesToHalfAMillimetreWithoutCrossings) {
    MotionEvaluationOptions options;
    options.sampling = test::samplingWith(GetParam());
    options.measureCollisions = false;
    MotionEvaluator evaluator;
    evaluator.evaluate(example(), options);
    ASSERT_TRUE(evaluator.complete());
    double worst = 0.0;
    for (int f = 0; f < 120; ++f) {
        const FrameResult& frame = evaluator.frames()[f];
        EXPECT_LE(frame.evaluation.gap.mean, 0.5) << "frame " << f;
        EXPECT_EQ(frame.evaluation.metrics.rulingCrossingCount(), 0) << "frame " << f;
        EXPECT_TRUE(frame.valid()) << "frame " << f;
        worst = std::max(worst, frame.evaluation.gap.mean);
    }
    EXPECT_NEAR(worst, 0.452, 0.005);  // frame 64, next to the dome
}

INSTANTIATE_TEST_SUITE_P(Sampling, ExampleMotion, ::testing::Values(41, 161));

}  // namespace
}  // namespace rotafold

namespace rotafold {
namespace {

TEST(PoseOnlyKeyFrames, AKeyFrameMadeFromItsInterpolatedShapeIsPoseOnlyUntilItsShapeChanges) {
    Project project = example();
    // The example's key frames all carry their own shapes (found by shape optimisation).
    for (bool poseOnly : poseOnlyKeyFrames(project)) {
        EXPECT_FALSE(poseOnly);
    }
    const KeyFrame made = keyFrameFromFrame(project, 64, project.editSampling);
    const int index = project.keyFrameInsertionIndex(64);
    project.keyFrames.insert(project.keyFrames.begin() + index, made);
    std::vector<bool> poseOnly = poseOnlyKeyFrames(project);
    ASSERT_EQ(poseOnly.size(), project.keyFrames.size());
    EXPECT_TRUE(poseOnly[index]);
    EXPECT_FALSE(poseOnly[index - 1]);
    EXPECT_FALSE(poseOnly[index + 1]);
    // Moving the pose keeps it pose-only; a change of 1e-6 rad in one fold angle does not.
    project.keyFrames[index].pose.translation.x() += 3.0;
    EXPECT_TRUE(poseOnlyKeyFrames(project)[index]);
    project.keyFrames[index].fold.foldAngle[1] += 1e-6;
    EXPECT_FALSE(poseOnlyKeyFrames(project)[index]);
    // The first and last key frames always count as shape key frames.
    EXPECT_FALSE(poseOnlyKeyFrames(project).front());
    EXPECT_FALSE(poseOnlyKeyFrames(project).back());
}

TEST(OptimiseKeyFramePoses, EachKeyFrameGetsItsOptimisedPoseAndCancelLeavesTheRest) {
    Project project = example();
    const int dome = project.keyFrameAt(60);
    project.keyFrames[dome].pose.translation.x() += 2.0;
    std::atomic<int> reported{0};
    const auto results =
        optimiseKeyFramePoses(project, project.editSampling, nullptr, [&](int, int total) {
            EXPECT_EQ(total, 8);
            ++reported;
        });
    ASSERT_EQ(results.size(), project.keyFrames.size());
    EXPECT_EQ(reported.load(), 8);
    for (const auto& result : results) {
        ASSERT_TRUE(result.has_value());
        EXPECT_LE(result->gapAfter, result->gapBefore + 1e-12);
    }
    // The disturbed dome closes again to its reference gap (0.4378 mm at n = 41, K = 100).
    EXPECT_GT(results[dome]->gapBefore, 0.6);
    EXPECT_NEAR(results[dome]->gapAfter, 0.4378, 0.01);
    // The same as one optimiser run by hand: the result does not depend on threading.
    PoseOptimizerOptions options = reproduciblePoseOptions();
    options.gapSamples = project.editSampling.gapSamples;
    PoseOptimizer optimizer(options);
    const SegmentBuilder builder = makeBuilder(project, project.editSampling);
    const PoseOptimization alone = optimizer.optimize(
        buildKeyFrame(builder, project, dome), builder.pattern(), project.keyFrames[dome].pose);
    EXPECT_EQ(alone.pose, results[dome]->pose);
    // Cancelled before the start: nothing is optimised.
    const std::atomic<bool> cancel{true};
    for (const auto& result : optimiseKeyFramePoses(project, project.editSampling, &cancel)) {
        EXPECT_FALSE(result.has_value());
    }
}

TEST(ExportFold, AnAnimationExportReportsProgressAndStopsWhenCancelled) {
    const Project& project = example();
    ExportOptions options;
    options.sampling = project.editSampling;
    for (int f = 0; f < project.motion.frameCount; f += 10) {
        options.frames.push_back(f);
    }
    std::atomic<int> reports{0};
    options.progress = [&](int done, int total) {
        EXPECT_LE(done, total);
        ++reports;
    };
    const std::string text = exportFold(project, options);
    EXPECT_GE(reports.load(), 1);
    EXPECT_NE(text.find("\"file_frames\""), std::string::npos);
    const std::atomic<bool> cancel{true};
    options.cancel = &cancel;
    EXPECT_THROW(exportFold(project, options), CancelledError);
}

// The workbench edits at export fidelity (issue 23): every frame of every bundled design, as the
// workbench evaluates it (the project's editing sampling) and as the exports measure it (the
// export sampling), has the same quad flatness to 1e-4 mm, and the editing sampling's flatness
// is itself export-grade (≤ 1e-4 mm). At the old editing default of n = 41 the sphere's frames
// were 0.0008–0.0055 mm flat; new projects get the same default.
TEST(EditingFidelity, EditingAndExportSamplingsAgreeOnTheBundledDesigns) {
    EXPECT_EQ(Project{}.editSampling, editingSampling());
    EXPECT_EQ(editingSampling().creaseSamples, exportSampling().creaseSamples);
    for (const char* name : {"origami-sphere-6.rfold", "lamp-shade-5.rfold", "bowl-8.rfold"}) {
        const Project project = readProjectFile(test::examplePath(name));
        auto flatness = [&](const Sampling& sampling) {
            MotionEvaluationOptions options;
            options.sampling = sampling;
            options.measureCollisions = false;
            MotionEvaluator evaluator;
            evaluator.evaluate(project, options);
            std::vector<double> perFrame;
            for (const FrameResult& frame : evaluator.frames()) {
                perFrame.push_back(frame.evaluation.metrics.flatnessMax);
            }
            return perFrame;
        };
        const std::vector<double> editing = flatness(project.editSampling);
        const std::vector<double> exported = flatness(project.exportSampling);
        ASSERT_EQ(editing.size(), exported.size()) << name;
        double worstDifference = 0.0, worstEditing = 0.0;
        for (std::size_t f = 0; f < editing.size(); ++f) {
            worstDifference = std::max(worstDifference, std::abs(editing[f] - exported[f]));
            worstEditing = std::max(worstEditing, editing[f]);
        }
        EXPECT_LE(worstDifference, 1e-4) << name;
        EXPECT_LE(worstEditing, 1e-4) << name;
    }
}

}  // namespace
}  // namespace rotafold
