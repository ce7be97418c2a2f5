// Pose optimisation and the two gap definitions (MATH.md §5.2–§5.7, §7 tests 12, 13, 15).
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <random>

#include "core/test_support.h"
#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/gap.h"
#include "rotafold/motion.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

using test::kDeg;

// The default time limit (2 s) suits interactive use; the tests assert the optimum itself, which
// must not depend on how fast the machine (or a sanitizer build) is.
PoseOptimizerOptions unhurried() {
    PoseOptimizerOptions options;
    options.maxSeconds = 120.0;
    return options;
}

// A shape that has nothing but its two boundary creases (all the gap metric reads): B− along x at
// height `lift`, B+ along the 60° direction in the plane z = 0, both of length 200 mm.
SegmentShape twoBoundaries(double lift, int points) {
    SegmentShape shape;
    shape.vertices3d.push_back(Eigen::Vector3d::Zero());
    const Eigen::Vector3d plus(std::cos(std::numbers::pi / 3), std::sin(std::numbers::pi / 3), 0);
    for (int k = 0; k < points; ++k) {
        const double u = 200.0 * k / (points - 1);
        shape.leftBoundary.arcLength.push_back(u);
        shape.leftBoundary.points.push_back(u * plus);
        shape.rightBoundary.arcLength.push_back(u);
        shape.rightBoundary.points.push_back(Eigen::Vector3d(u, 0.0, lift));
    }
    return shape;
}

TEST(GapDefinitions, KnownOffsetBetweenHandBuiltSegments) {
    // Rz(60°) carries B− onto B+ lifted by 2.5 mm: every sample is 2.5 mm away in both metrics.
    const SegmentShape shape = twoBoundaries(2.5, 7);
    for (const GapDefinition definition :
         {GapDefinition::PointToPolyline, GapDefinition::Material}) {
        const GapMetrics gap = measureGap(shape, SegmentPose{}, 6, 100, definition);
        EXPECT_NEAR(gap.mean, 2.5, 1e-12);
        EXPECT_NEAR(gap.max, 2.5, 1e-12);
        EXPECT_NEAR(gap.rms, 2.5, 1e-12);
    }
    // Slide B− along itself by 3 mm: the paper's metric sees the lift only (except at the far end,
    // where the polyline stops), the material one the full sqrt(2.5² + 3²).
    SegmentShape slid = shape;
    for (Eigen::Vector3d& p : slid.rightBoundary.points) {
        p.x() += 3.0;
    }
    const GapMetrics paper = measureGap(slid, SegmentPose{}, 6, 100);
    const GapMetrics material = measureGap(slid, SegmentPose{}, 6, 100, GapDefinition::Material);
    EXPECT_NEAR(paper.distance[50], 2.5, 1e-12);
    EXPECT_NEAR(paper.distance[0], std::hypot(2.5, 3.0), 1e-12);  // the apex sample
    for (const double d : material.distance) {
        EXPECT_NEAR(d, std::hypot(2.5, 3.0), 1e-12);
    }
}

TEST(GapDefinitions, MaterialIsNeverBelowThePaperMetric) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    for (const char* key : {"dome", "closed"}) {
        const SegmentShape shape = builder.build(test::referenceFold(key));
        const SegmentPose pose = test::referencePose(key, 81);
        const GapMetrics paper = measureGap(shape, pose, 6, 100);
        const GapMetrics material = measureGap(shape, pose, 6, 100, GapDefinition::Material);
        for (std::size_t k = 0; k < paper.distance.size(); ++k) {
            EXPECT_GE(material.distance[k], paper.distance[k] - 1e-12) << key << " sample " << k;
        }
        EXPECT_GT(material.mean, paper.mean) << key;
    }
}

// The evaluator's Jacobian against central differences of the distances at `pose`. With
// `skipKinks`, samples whose nearest polyline segment switches within ±h are left out.
void expectJacobianMatchesDifferences(GapEvaluator& evaluator, const ReducedPose& pose,
                                      double tolerance, bool skipKinks) {
    GapEvaluator::Jacobian jacobian;
    evaluator.evaluate(pose, &jacobian);
    const std::vector<double> base = evaluator.distances();
    const double h = 1e-6;
    for (int p = 0; p < 4; ++p) {
        ReducedPose up = pose, down = pose;
        double* upValue[] = {&up.a, &up.b, &up.tx, &up.ty};
        double* downValue[] = {&down.a, &down.b, &down.tx, &down.ty};
        *upValue[p] += h;
        *downValue[p] -= h;
        evaluator.evaluate(up, nullptr);
        const std::vector<double> plus = evaluator.distances();
        evaluator.evaluate(down, nullptr);
        const std::vector<double> minus = evaluator.distances();
        for (int k = 0; k < evaluator.sampleCount(); ++k) {
            if (skipKinks && std::abs(plus[k] + minus[k] - 2 * base[k]) > 1e-6) {
                continue;
            }
            EXPECT_NEAR(jacobian(k, p), (plus[k] - minus[k]) / (2 * h), tolerance)
                << "parameter " << p << " sample " << k;
        }
    }
}

TEST(GapEvaluator, AcceleratedSearchEqualsBruteForceAndJacobianEqualsDifferences) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 161);
    const SegmentShape shape = builder.build(test::referenceFold("dome"));
    GapEvaluator evaluator;
    evaluator.reset(shape, 6, 100);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> angle(-0.6, 0.6), shift(-20.0, 20.0);
    for (int trial = 0; trial < 20; ++trial) {
        const ReducedPose pose{angle(random), angle(random), shift(random), shift(random)};
        evaluator.evaluate(pose, nullptr);
        const SegmentPose world = poseFromReduced(pose);
        const Eigen::Isometry3d neighbour = segmentCopyTransform(world, 1, 6);
        std::vector<Eigen::Vector3d> target;
        for (const Eigen::Vector3d& p : shape.rightBoundary.points) {
            target.push_back(neighbour * p);
        }
        for (int k = 0; k < evaluator.sampleCount(); ++k) {
            const double brute =
                pointToPolylineDistance(world.apply(evaluator.leftSamples()[k]), target);
            ASSERT_NEAR(evaluator.distances()[k], brute, 1e-12) << "trial " << trial;
        }
        expectJacobianMatchesDifferences(evaluator, pose, 1e-5, true);
    }
}

TEST(GapEvaluator, MaterialJacobianEqualsDifferences) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const SegmentShape shape = builder.build(test::referenceFold("closed"));
    GapEvaluator evaluator;
    evaluator.reset(shape, 6, 50, GapDefinition::Material);
    expectJacobianMatchesDifferences(evaluator, ReducedPose{0.3, -0.4, 5.0, -7.0}, 1e-6, false);
}

// The nearest-segment certificates: one evaluator followed along a walk of poses (small steps
// like the optimiser's last iterations, larger ones, and jumps) against a fresh evaluator for
// each pose, which searches every sample. A certificate may only skip work: distances and
// Jacobian equal to the bit, and most samples of the small steps certified.
TEST(GapEvaluator, CertifiedNearestSegmentsEqualTheSearchToTheBit) {
    for (const char* key : {"dome", "closed"}) {
        const SegmentBuilder builder = test::builderFor(test::creaseA(), 161);
        const SegmentShape shape = builder.build(test::referenceFold(key));
        GapEvaluator followed;
        followed.reset(shape, 6, 100);
        std::mt19937 random(11);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        ReducedPose pose{0.1, -0.05, 2.0, -1.0};
        long certifiedInSmallSteps = 0, samplesInSmallSteps = 0;
        for (int step = 0; step < 300; ++step) {
            // Angle and shift scales: micro-steps, LM-sized steps, and every 25th a jump.
            const double scale = step % 25 == 24 ? 0.3 : (step % 3 == 0 ? 1e-2 : 1e-5);
            pose.a += scale * unit(random);
            pose.b += scale * unit(random);
            pose.tx += 20.0 * scale * unit(random);
            pose.ty += 20.0 * scale * unit(random);
            const GapEvaluator::SearchCounts before = followed.searchCounts();
            GapEvaluator::Jacobian followedJacobian, searchedJacobian;
            const double followedMean = followed.evaluate(pose, &followedJacobian);
            GapEvaluator searched;
            searched.reset(shape, 6, 100);
            const double searchedMean = searched.evaluate(pose, &searchedJacobian);
            ASSERT_EQ(searched.searchCounts().certified, 0);
            ASSERT_EQ(followedMean, searchedMean) << key << " step " << step;
            for (int k = 0; k < followed.sampleCount(); ++k) {
                ASSERT_EQ(followed.distances()[k], searched.distances()[k])
                    << key << " step " << step << " sample " << k;
                for (int p = 0; p < 4; ++p) {
                    ASSERT_EQ(followedJacobian(k, p), searchedJacobian(k, p))
                        << key << " step " << step << " sample " << k << " parameter " << p;
                }
            }
            if (scale == 1e-5) {
                certifiedInSmallSteps += followed.searchCounts().certified - before.certified;
                samplesInSmallSteps += followed.sampleCount();
            }
        }
        EXPECT_GT(certifiedInSmallSteps, samplesInSmallSteps * 9 / 10) << key;
        EXPECT_GT(followed.searchCounts().searched, 0) << key;
    }
}
struct OptimumCase {
    const char* key;
    double mean, meanTolerance, max, maxTolerance;
};

class ReferenceOptimum : public ::testing::TestWithParam<OptimumCase> {};

// MATH.md §7 test 12: the optimised gaps of the reference states at n = 81, K = 100, reached from
// the identity and the screw-axis guess alone (no hint of the answer).
TEST_P(ReferenceOptimum, FoundFromScratch) {
    const OptimumCase& c = GetParam();
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const SegmentShape shape = builder.build(test::referenceFold(c.key));
    PoseOptimizer optimizer(unhurried());
    const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
    EXPECT_NEAR(result.gapAfter, c.mean, c.meanTolerance) << toString(result.stopReason);
    EXPECT_NEAR(result.maxGapAfter, c.max, c.maxTolerance);
    EXPECT_LT(result.gapAfter, result.gapBefore);
    // The gauge of §5.3 is applied: the apex at z = 0, and the same pose as the prototype's.
    EXPECT_NEAR(result.pose.apply(shape.vertices3d[0]).z(), 0.0, 1e-9);
    const SegmentPose reference = test::referencePose(c.key, 81);
    EXPECT_LT(result.pose.rotation.angularDistance(reference.rotation), 1e-3) << c.key;
    EXPECT_LT((result.pose.translation - reference.translation).norm(), 0.05) << c.key;
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceOptimum,
                         ::testing::Values(OptimumCase{"closed", 0.0377, 0.0005, 0.1735, 0.002},
                                           OptimumCase{"dome", 0.4378, 0.002, 1.666, 0.01}),
                         [](const auto& paramInfo) { return std::string(paramInfo.param.key); });

// The bundled example's key frames, starting from its stored pose perturbed by up to 10° and
// 10 mm, with only the perturbed pose to start from.
TEST(PoseOptimizer, ReturnsToTheReferenceGapsFromPerturbedPoses) {
    const Project project = readProjectFile(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const SegmentBuilder builder = makeBuilder(project, project.exportSampling);
    PoseOptimizerOptions options = unhurried();
    options.tryAllStarts = false;
    PoseOptimizer optimizer(options);
    std::mt19937 random(2026);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    struct Expected {
        const char* name;
        double mean, tolerance;
    };
    for (const Expected& expected :
         {Expected{"closed", 0.0377, 0.0005}, Expected{"dome", 0.4378, 0.002}}) {
        int index = 0;
        while (project.keyFrames[index].name != expected.name) {
            ++index;
        }
        const SegmentShape shape = buildKeyFrame(builder, project, index);
        const SegmentPose reference = project.keyFrames[index].pose;
        for (int trial = 0; trial < 8; ++trial) {
            const Eigen::Vector3d axis =
                Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
            const double angle = 10.0 * kDeg * std::abs(unit(random));
            const Eigen::Vector3d offset =
                10.0 * std::abs(unit(random)) *
                Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
            SegmentPose start = reference;
            start.rotation = Eigen::AngleAxisd(angle, axis) * reference.rotation;
            start.translation += offset;
            const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), start);
            EXPECT_NEAR(result.gapAfter, expected.mean, expected.tolerance)
                << expected.name << " trial " << trial << ": " << angle / kDeg << "°, "
                << offset.norm() << " mm, " << toString(result.stopReason);
            EXPECT_LE(result.gapAfter, result.gapBefore);
        }
    }
}

// MATH.md §7 test 15: the sheet centre held on the symmetry axis.
TEST(PoseOptimizer, ApexOnAxisReferenceGaps) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    PoseOptimizerOptions options = unhurried();
    options.constraint = PoseConstraint::ApexOnAxis;
    PoseOptimizer optimizer(options);
    for (const auto& [key, mean, tolerance] :
         {std::tuple{"dome", 0.777, 0.005}, std::tuple{"closed", 0.0783, 0.001}}) {
        const SegmentShape shape = builder.build(test::referenceFold(key));
        const PoseOptimization result =
            optimizer.optimize(shape, builder.pattern(), test::referencePose(key, 81));
        EXPECT_NEAR(result.gapAfter, mean, tolerance) << key;
        EXPECT_LT(result.apexAxisDistance, 1e-9) << key;
    }
    // Free, the apex is off the axis by 2.19 mm (dome) and 0.17 mm (closed) (§5.7).
    PoseOptimizer free(unhurried());
    for (const auto& [key, distance] : {std::pair{"dome", 2.19}, std::pair{"closed", 0.17}}) {
        const SegmentShape shape = builder.build(test::referenceFold(key));
        const PoseOptimization result =
            free.optimize(shape, builder.pattern(), test::referencePose(key, 81));
        EXPECT_NEAR(result.apexAxisDistance, distance, 0.01) << key;
    }
}

// MATH.md §5.5 on the verification segments of §4.2 (n = 81): optimised mean gaps 4.70 (A),
// 4.46 (B), 4.07 mm (C), max 18.3–18.9 mm, 25–27 mm at the identity; C's optimum has the apex
// 18.7 mm off the axis, and 6.45 mm with the axis forced through the apex.
TEST(PoseOptimizer, VerificationSegments) {
    struct Case {
        const char* name;
        CreasePatternSpec spec;
        FoldParameters fold;
        double mean;
    };
    const Case cases[] = {{"A", test::creaseA(), test::constantFold(90, 0.0), 4.70},
                          {"B", test::creaseB(), test::constantFold(90, 0.0), 4.46},
                          {"C", test::creaseB(), test::foldC(), 4.07}};
    PoseOptimizer optimizer(unhurried());
    for (const Case& c : cases) {
        const SegmentBuilder builder = test::builderFor(c.spec, 81);
        const SegmentShape shape = builder.build(c.fold);
        const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
        // "25–27 mm" in the notes, to two digits: B's is 24.72.
        EXPECT_GT(result.gapBefore, 24.5) << c.name;
        EXPECT_LT(result.gapBefore, 27.5) << c.name;
        EXPECT_NEAR(result.gapAfter, c.mean, 0.01) << c.name;
        EXPECT_GT(result.maxGapAfter, 18.2) << c.name;
        EXPECT_LT(result.maxGapAfter, 19.0) << c.name;
        if (std::string(c.name) == "C") {
            EXPECT_NEAR(result.apexAxisDistance, 18.7, 0.1);
            PoseOptimizerOptions options = unhurried();
            options.constraint = PoseConstraint::ApexOnAxis;
            PoseOptimizer held(options);
            EXPECT_NEAR(held.optimize(shape, builder.pattern(), result.pose).gapAfter, 6.45, 0.01);
        }
    }
}

// MATH.md §5.6: gap versus torsion, crease A, n = 81, optimised pose (mean / max).
TEST(PoseOptimizer, GapVersusTorsionTable) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    PoseOptimizer optimizer(unhurried());
    struct Row {
        double rho, tau, mean, max;
    };
    for (const Row& row :
         {Row{60, 1e-3, 1.035, 5.76}, Row{60, 2e-3, 0.265, 1.70}, Row{60, 3e-3, 0.089, 0.61},
          Row{90, 2e-3, 1.310, 5.29}, Row{90, 3e-3, 0.575, 2.16}, Row{90, 4e-3, 0.328, 1.28},
          Row{90, 5e-3, 0.170, 0.71}, Row{100, 5e-3, 0.345, 1.37}}) {
        const SegmentShape shape = builder.build(test::constantFold(row.rho, row.tau));
        const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
        EXPECT_NEAR(result.gapAfter, row.mean, 0.002) << row.rho << "° " << row.tau;
        EXPECT_NEAR(result.maxGapAfter, row.max, 0.015) << row.rho << "° " << row.tau;
    }
}

TEST(PoseOptimizer, FlatStateIsAlreadyClosed) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    const SegmentShape flat = builder.build(FoldParameters{});
    PoseOptimizer optimizer(unhurried());
    const PoseOptimization result = optimizer.optimize(flat, builder.pattern(), SegmentPose{});
    EXPECT_EQ(result.stopReason, PoseStopReason::AlreadyClosed);
    EXPECT_LT(result.gapAfter, 1e-9);
    EXPECT_LT((result.pose.rotation.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
    // (Its straight boundary creases' screw guess: SeamFit.TheFlatSheetsScrewGuessIsTheFlatPose.)
}

// §5.5: for constant fold the Kabsch angle is ≈ 180° − ρ; at ρ = 30° (150°) it is a wrong branch
// and must be gated out, at ρ = 120° (60° = 2π/6) it is used.
TEST(PoseOptimizer, ScrewAxisGuessIsGated) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    GapEvaluator evaluator;
    evaluator.reset(builder.build(test::constantFold(30, 0.0)), 6, 100);
    EXPECT_FALSE(screwAxisGuess(evaluator, 20 * kDeg).has_value());
    EXPECT_TRUE(screwAxisGuess(evaluator, 180 * kDeg).has_value());
    const SegmentShape shape = builder.build(test::constantFold(120, 0.0));
    evaluator.reset(shape, 6, 100);
    const auto guess = screwAxisGuess(evaluator, 20 * kDeg);
    ASSERT_TRUE(guess.has_value());
    // It is a good start: the closed branch's gap (1.175 mm after optimisation) is near.
    EXPECT_LT(evaluator.evaluate(*guess), 5.0);
}

// §5.5's constant-fold family: the branch follows from the starts tried; trying all of them finds
// the table's optima (crease A, τ = 0, n = 41).
TEST(PoseOptimizer, ConstantFoldFamilyBothBranches) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    PoseOptimizer optimizer(unhurried());
    for (const auto& [rho, mean] :
         {std::pair{60.0, 3.058}, std::pair{90.0, 4.699}, std::pair{100.0, 5.364},
          std::pair{110.0, 1.298}, std::pair{120.0, 1.175}, std::pair{130.0, 1.905}}) {
        const SegmentShape shape = builder.build(test::constantFold(rho, 0.0));
        const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
        EXPECT_NEAR(result.gapAfter, mean, 0.01) << "rho = " << rho;
    }
}

// The three starts of an interpolated frame usually lead into one basin: a start that reaches
// the basin of an earlier one stops there instead of being followed and polished to the same
// optimum again. Same optimum as the given start alone, at well under the 2.8 times its
// evaluations that following every start took (the bundled motion, every interpolated frame).
TEST(PoseOptimizer, StartsSharingABasinArePolishedOnce) {
    const Project project = readProjectFile(ROTAFOLD_HANDMADE_SPHERE_FILE);
    MotionEvaluationOptions options;
    options.sampling = project.editSampling;
    options.measureCollisions = false;
    options.threads = 1;
    MotionEvaluator allStarts, givenStart;
    allStarts.evaluate(project, options);
    options.pose.tryAllStarts = false;
    givenStart.evaluate(project, options);
    long evaluationsAll = 0, evaluationsGiven = 0;
    int optimised = 0;
    for (std::size_t f = 0; f < allStarts.frames().size(); ++f) {
        const auto& all = allStarts.frames()[f].poseOptimization;
        const auto& given = givenStart.frames()[f].poseOptimization;
        ASSERT_EQ(all.has_value(), given.has_value()) << "frame " << f;
        if (!all) {
            continue;
        }
        ++optimised;
        evaluationsAll += all->evaluations;
        evaluationsGiven += given->evaluations;
        EXPECT_LE(all->gapAfter, given->gapAfter + 1e-5) << "frame " << f;
    }
    ASSERT_GT(optimised, 100);
    EXPECT_LT(evaluationsAll, 2 * evaluationsGiven)
        << evaluationsAll << " evaluations with all starts, " << evaluationsGiven << " given only";
}

TEST(PoseOptimizer, NeverWorseThanItsStartAndRepeatable) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    const SegmentShape shape = builder.build(test::referenceFold("dome"));
    PoseOptimizerOptions options;
    options.maxIterations = 1;
    options.tryAllStarts = false;
    PoseOptimizer cramped(options);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> angle(-1.0, 1.0), shift(-50.0, 50.0);
    for (int trial = 0; trial < 30; ++trial) {
        const SegmentPose start =
            poseFromReduced({angle(random), angle(random), shift(random), shift(random)});
        const PoseOptimization result = cramped.optimize(shape, builder.pattern(), start);
        EXPECT_LE(result.gapAfter, result.gapBefore + 1e-12) << "trial " << trial;
    }
    // Reusing the optimiser (its buffers) does not change the answer.
    PoseOptimizer optimizer(unhurried());
    const PoseOptimization first = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
    optimizer.optimize(builder.build(test::referenceFold("closed")), builder.pattern(),
                       SegmentPose{});
    const PoseOptimization again = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
    EXPECT_DOUBLE_EQ(first.gapAfter, again.gapAfter);
    EXPECT_EQ(first.start, again.start);
}

TEST(PoseOptimizer, StopsOnItsTimeLimit) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const SegmentShape shape = builder.build(test::referenceFold("dome"));
    PoseOptimizerOptions options;
    options.maxSeconds = 1e-6;
    PoseOptimizer optimizer(options);
    const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
    EXPECT_EQ(result.stopReason, PoseStopReason::TimeLimit);
    EXPECT_LE(result.gapAfter, result.gapBefore);
}

// Random designs, folds and start poses: the optimiser and the collision check always finish
// with finite numbers, and the optimiser never ends above its start.
TEST(PoseOptimizer, RandomDesignsFinishFiniteAndNeverWorse) {
    std::mt19937 random(42);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    PoseOptimizerOptions options;
    options.maxIterations = 60;
    PoseOptimizer optimizer(options);
    int built = 0;
    for (int trial = 0; trial < 40; ++trial) {
        CreasePatternSpec spec = test::creaseA();
        spec.segmentCount = 3 + static_cast<int>(unit(random) * 10);
        spec.creaseCurvature = {0.001 + 0.004 * unit(random), 0.001 + 0.004 * unit(random)};
        spec.creaseStartAngle = (unit(random) - 0.5) * 0.6 * std::numbers::pi / spec.segmentCount;
        FoldParameters fold;
        for (int k = 0; k < 3; ++k) {
            fold.foldAngle.push_back((20.0 + 150.0 * unit(random)) * kDeg);
            fold.torsion.push_back((unit(random) - 0.5) * 8e-3);
        }
        SegmentShape shape;
        std::unique_ptr<SegmentBuilder> builder;
        try {
            builder =
                std::make_unique<SegmentBuilder>(CreasePattern(spec, 64), test::samplingWith(21));
            shape = builder->build(fold);
        } catch (const Error&) {
            continue;  // a design the pattern refuses (the crease misses the rim) is fine
        }
        ++built;
        const SegmentPose start =
            poseFromReduced({unit(random) - 0.5, unit(random) - 0.5, 20 * (unit(random) - 0.5),
                             20 * (unit(random) - 0.5)});
        const PoseOptimization result = optimizer.optimize(shape, builder->pattern(), start);
        ASSERT_TRUE(std::isfinite(result.gapAfter)) << "trial " << trial;
        EXPECT_LE(result.gapAfter, result.gapBefore + 1e-12) << "trial " << trial;
        EXPECT_TRUE(result.pose.rotation.coeffs().allFinite());
        const CollisionReport collisions = findCollisions(shape, result.pose, spec.segmentCount);
        EXPECT_TRUE(std::isfinite(collisions.maxDepth));
    }
    EXPECT_GT(built, 20);
}

TEST(PoseOptimizer, RejectsBadOptions) {
    PoseOptimizerOptions options;
    options.gapSamples = 1;
    EXPECT_THROW(PoseOptimizer{options}, InvalidInputError);
    options = {};
    options.maxSeconds = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(PoseOptimizer{options}, InvalidInputError);
    options = {};
    options.maxIterations = 0;
    EXPECT_THROW(PoseOptimizer{options}, InvalidInputError);
}

// Degenerate inputs terminate with a finite answer or a typed error.
TEST(PoseOptimizer, DegenerateInputs) {
    PoseOptimizer optimizer(unhurried());
    // Every vertex in one point: every copy coincides.
    {
        SegmentShape point = twoBoundaries(0.0, 5);
        for (auto* boundary : {&point.leftBoundary, &point.rightBoundary}) {
            for (Eigen::Vector3d& p : boundary->points) {
                p = Eigen::Vector3d(1, 2, 3);
            }
        }
        point.vertices3d.assign(1, Eigen::Vector3d(1, 2, 3));
        const CreasePattern pattern(test::creaseA(), 32);
        const PoseOptimization result = optimizer.optimize(point, pattern, SegmentPose{});
        EXPECT_TRUE(std::isfinite(result.gapAfter));
        EXPECT_LE(result.gapAfter, result.gapBefore + 1e-12);
    }
    // N = 3 folds and optimises.
    {
        CreasePatternSpec spec = test::creaseA();
        spec.segmentCount = 3;
        const SegmentBuilder builder(CreasePattern(spec, 64), test::samplingWith(41));
        const SegmentShape shape = builder.build(test::constantFold(60, 0.0));
        const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), SegmentPose{});
        EXPECT_TRUE(std::isfinite(result.gapAfter));
        EXPECT_LT(result.gapAfter, result.gapBefore);
    }
    // A boundary crease without length is refused when the pattern is made.
    {
        CreasePatternSpec spec = test::creaseA();
        spec.boundaryLength = 0.0;
        EXPECT_THROW(CreasePattern(spec, 64), InvalidInputError);
    }
    // A shape that was never built.
    EXPECT_THROW(
        optimizer.optimize(SegmentShape{}, CreasePattern(test::creaseA(), 32), SegmentPose{}),
        InvalidInputError);
}

}  // namespace
}  // namespace rotafold
