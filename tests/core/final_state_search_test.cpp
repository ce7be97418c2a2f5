// A final state without blind spots (issue 37): the seam fit of straight boundary creases, the
// pose's screw guess there, and the global search for a closed state within a band of folds
// (final_state_search.h) on a five-segment design whose boundary creases stay straight.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/test_support.h"
#include "rotafold/collision.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/final_state_search.h"
#include "rotafold/gap.h"
#include "rotafold/metrics.h"
#include "rotafold/motion_generator.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project.h"

namespace rotafold {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Largest distance of a polyline's points from its chord.
double deviationFromChord(const std::vector<Eigen::Vector3d>& points) {
    const Eigen::Vector3d chord = (points.back() - points.front()).normalized();
    double deviation = 0.0;
    for (const Eigen::Vector3d& p : points) {
        deviation = std::max(deviation, (p - points.front()).cross(chord).norm());
    }
    return deviation;
}

// Five segments, straight boundary creases (k2D = 0) and an arc rim, one circular crease of
// curvature `kappa` ending on the rim's middle; the naive final key asks `asked` degrees.
Project straightBoundaryDesign(double kappa, double asked) {
    CreasePatternSpec spec;
    spec.segmentCount = 5;
    spec.boundaryLength = 200.0;
    spec.boundaryCurvature = 0.0;
    spec.rim = RimShape::Arc;
    spec.creaseCurvature = {kappa};
    spec.creaseStartAngle = creaseStartAngleToRimMiddle(spec);
    Project project;
    project.title = "Five segments with straight boundary creases";
    project.pattern = spec;
    project.motion.frameCount = 120;
    KeyFrame final;
    final.name = "final";
    final.frame = 119;
    final.fold.foldAngle.assign(5, asked * kDeg);
    final.fold.torsion.assign(5, 0.0);
    project.keyFrames = {flatKeyFrame(5), final};
    project.validate();
    return project;
}

// Samples of a segment AB and of its image under a turn by `turn` about the axis through
// `centre` along `axis`; the right crease is the source, the left the image (B− → B+).
void turnedSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& axis,
                   const Eigen::Vector3d& centre, double turn, Eigen::Matrix3Xd& left,
                   Eigen::Matrix3Xd& right) {
    const Eigen::AngleAxisd rotation(turn, axis.normalized());
    right.resize(3, 50);
    left.resize(3, 50);
    for (int k = 0; k < 50; ++k) {
        const Eigen::Vector3d p = a + (b - a) * (k / 49.0);
        right.col(k) = p;
        left.col(k) = rotation * (p - centre) + centre;
    }
}

// Straight creases fit each other under every turn about their line; Kabsch picks one of those at
// random. The fit reported is the one nearest a closed seam: a pure turn by 2π/N where one exists.
TEST(SeamFit, StraightCreasesMeetByTheClosingTurnWhereOneExists) {
    const struct {
        Eigen::Vector3d a, b, axis, centre;
        double turn;
    } cases[] = {
        {{10, 0, 0}, {200, 30, 5}, {0, 0, 1}, {0, 0, 0}, 72.0 * kDeg},
        {{5, 2, -1}, {150, -40, 60}, {0.2, 0.3, 1}, {3, -4, 2}, 72.0 * kDeg},
        {{0, 50, 0}, {20, 190, -30}, {1, -0.5, 0.4}, {-20, 10, 5}, 72.0 * kDeg},
    };
    for (const auto& c : cases) {
        Eigen::Matrix3Xd left, right;
        turnedSegment(c.a, c.b, c.axis, c.centre, c.turn, left, right);
        const SeamFit fit = fitSeam(left, right, 72.0 * kDeg);
        EXPECT_LT(fit.rms, 1e-9);
        EXPECT_NEAR(fit.turn, c.turn, 1e-6);
        EXPECT_LT(fit.shift, 1e-6);
        EXPECT_LT(fit.closure, 1e-6);
        // The motion reported carries B− onto B+.
        const Eigen::Matrix3Xd moved = (fit.rotation * right).colwise() + fit.translation;
        EXPECT_LT((moved - left).cwiseAbs().maxCoeff(), 1e-6);
    }
    // Creases related by a turn of 40°: no turn by 72° closes them, and the fit says so.
    Eigen::Matrix3Xd left, right;
    turnedSegment({10, 0, 0}, {200, 30, 5}, {0, 0, 1}, {0, 0, 0}, 40.0 * kDeg, left, right);
    const SeamFit open = fitSeam(left, right, 72.0 * kDeg);
    EXPECT_LT(open.rms, 1e-9);
    EXPECT_GT(open.closure, 0.5);
}

// Curved creases determine their fit: the screw reported is Kabsch's own.
TEST(SeamFit, CurvedCreasesKeepKabschsScrew) {
    const SegmentShape shape =
        test::builderFor(test::creaseA(), 81).build(test::referenceFold("closed"));
    Eigen::Matrix3Xd left(3, 100), right(3, 100);
    const double length = shape.leftBoundary.arcLength.back();
    for (int k = 0; k < 100; ++k) {
        left.col(k) = shape.leftBoundary.pointAt(length * k / 99.0);
        right.col(k) = shape.rightBoundary.pointAt(length * k / 99.0);
    }
    const Eigen::Matrix4d kabsch = Eigen::umeyama(right, left, false);
    const Eigen::AngleAxisd screw(Eigen::Matrix3d(kabsch.topLeftCorner<3, 3>()));
    const SeamFit fit = fitSeam(shape, 100, std::numbers::pi / 3.0);
    EXPECT_NEAR(fit.turn, screw.angle(), 1e-9);
    EXPECT_NEAR(fit.shift, std::abs(screw.axis().dot(kabsch.topRightCorner<3, 1>())), 1e-9);
    EXPECT_LE(fit.closure,
              fit.rms + fit.shift +
                  kSeamTurnWeight * std::pow((fit.turn - std::numbers::pi / 3.0) / kDeg, 2) +
                  1e-12);
}

// The flat sheet's straight creases: the screw guess is the flat pose (the axis through the apex).
TEST(SeamFit, TheFlatSheetsScrewGuessIsTheFlatPose) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    const SegmentShape flat = builder.build(FoldParameters{});
    GapEvaluator evaluator;
    evaluator.reset(flat, 6, 100);
    const std::optional<SegmentPose> guess = screwAxisGuess(evaluator, 20 * kDeg);
    ASSERT_TRUE(guess.has_value());
    EXPECT_LT(evaluator.evaluate(*guess), 1e-6);
}

class StraightBoundaryDesign : public ::testing::Test {
protected:
    // κ = 0.003 /mm, asked 135°: Generate Motion of before issue 37 moved its fold to 108°.
    const Project design = straightBoundaryDesign(0.003, 135.0);
    const SegmentBuilder search = makeBuilder(design, searchSampling(design.editSampling));
    const SegmentBuilder verification = makeBuilder(design, design.exportSampling);
    ShapeOptimizerOptions shape = [&] {
        ShapeOptimizerOptions options;
        options.collisions.contactTolerance = design.motion.paperThickness;
        return options;
    }();
    ClosedStateSearchOptions band = [] {
        ClosedStateSearchOptions options;
        options.lowestMeanFold = 132.0 * kDeg;
        options.highestMeanFold = 138.0 * kDeg;
        options.preferredMeanFold = 135.0 * kDeg;
        options.threads = 2;
        return options;
    }();
};

// κ = 0.002 /mm with torsion 0.01 /mm: every ruling ends on the rim, so each boundary crease stays
// a straight line in one flat face. Any turn about that line fits one crease onto the other, and
// Kabsch's answer is arbitrary (here 162°, 60°, 158° and 45° at the four folds); the seam fit
// finds the turn by 72° without shift that closes the seam, and the pose optimiser the pose that
// closes it (at 120° from the screw-axis start, which straight creases had none of before).
TEST(StraightBoundaryCreases, TheSeamFitFindsTheTurnThatClosesThem) {
    const Project design = straightBoundaryDesign(0.002, 120.0);
    const SegmentBuilder builder = makeBuilder(design, design.exportSampling);
    for (double degrees : {60.0, 80.0, 100.0, 120.0}) {
        const SegmentShape built = builder.build(test::constantFold(degrees, 0.01));
        EXPECT_LT(deviationFromChord(built.leftBoundary.points), 1e-9 * 200.0) << degrees;
        EXPECT_LT(deviationFromChord(built.rightBoundary.points), 1e-9 * 200.0) << degrees;
        const SeamFit fit = fitSeam(built, 100, 72.0 * kDeg);
        EXPECT_LT(fit.rms, 1e-9) << degrees;
        EXPECT_NEAR(fit.turn, 72.0 * kDeg, 1e-4) << degrees;
        EXPECT_LT(fit.shift, 1e-6) << degrees;
        EXPECT_LT(fit.closure, 1e-5) << degrees;
        PoseOptimizer poses;
        const PoseOptimization posed = poses.optimize(built, builder.pattern(), SegmentPose{});
        EXPECT_LT(posed.gapAfter, 1e-6) << degrees << "°: " << toString(posed.start);
        EXPECT_LT(posed.maxGapAfter, 1e-5) << degrees;
    }
}

// Generate Motion on the straight-boundary design asked 120°: every frame within the defaults,
// the fold where the designer asked it.
TEST(StraightBoundaryCreases, GenerateMotionFoldsTheDesign) {
    const Project design = straightBoundaryDesign(0.002, 120.0);
    MotionGenerationOptions options;
    options.threads = 2;
    const MotionGeneration generated = generateMotion(design, options);
    EXPECT_EQ(generated.stop, MotionGenerationStop::WithinTolerance) << generated.summary();
    EXPECT_FALSE(generated.finalFoldMoved);
    const std::vector<double>& rho = generated.project.keyFrames.back().fold.foldAngle;
    double mean = 0.0;
    for (double value : rho) {
        mean += value / static_cast<double>(rho.size());
    }
    EXPECT_NEAR(mean, 120.0 * kDeg, 3.0 * kDeg + 1e-9);
}

// Asked 135°, the design closes within 3° of it (the closed state: a graded fold with torsion
// near its bound); its boundary creases meet by 72° there.
TEST_F(StraightBoundaryDesign, ClosesWithinTheBandAroundTheAskedFold) {
    const ClosedStateSearch found = searchClosedState(search, &verification, shape, band);
    const ClosedStateCandidate& best = found.best;
    ASSERT_TRUE(best.closes) << best.gap << " / " << best.maxGap << " at " << best.meanFold / kDeg;
    EXPECT_GE(best.meanFold, band.lowestMeanFold - 1e-9);
    EXPECT_LE(best.meanFold, band.highestMeanFold + 1e-9);
    EXPECT_LE(best.gap, 0.25);
    EXPECT_LE(best.maxGap, 1.0);
    EXPECT_EQ(best.collisionDepth, 0.0);
    EXPECT_GE(best.focalMargin, shape.focalMargin);
    // What the search reports is what an evaluation of its own measures.
    const SegmentShape built = verification.build(best.fold);
    EXPECT_TRUE(measureRulings(built).valid());
    const GapMetrics gap = measureGap(built, best.pose, 5, design.exportSampling.gapSamples);
    EXPECT_NEAR(gap.mean, best.gap, 1e-9);
    EXPECT_NEAR(gap.max, best.maxGap, 1e-9);
    EXPECT_TRUE(findCollisions(built, best.pose, 5, shape.collisions).collisions.empty());
    // Its boundary creases meet by 2π/5 without a shift.
    const SeamFit seam = fitSeam(built, 100, 72.0 * kDeg);
    EXPECT_NEAR(seam.turn, 72.0 * kDeg, 1.0 * kDeg);
    EXPECT_LT(seam.shift, 0.25);
}

// The preferred fold may lie outside the band (the generator searches around the folds where
// the seam closes, far from the asked one): the search's verdict is what an evaluation of its own
// state says. Corpus d11 (asked 85°) searched at 135°–145°: before, the preference lifted the
// cost of its best past the threshold of the collision check, and a state 17 mm through its
// neighbours was reported closed.
TEST(ClosedStateSearch, ItsVerdictIsAnEvaluationsWhenThePreferredFoldIsOutsideTheBand) {
    const Project design = makeDesignCorpus({})[11].project;
    const SegmentBuilder search = makeBuilder(design, searchSampling(design.editSampling));
    const SegmentBuilder verification = makeBuilder(design, design.exportSampling);
    ShapeOptimizerOptions shape;
    shape.collisions.contactTolerance = design.motion.paperThickness;
    ClosedStateSearchOptions band;
    band.lowestMeanFold = 135.0 * kDeg;
    band.highestMeanFold = 145.0 * kDeg;
    band.preferredMeanFold = 85.0 * kDeg;
    band.threads = 2;
    const ClosedStateSearch found = searchClosedState(search, &verification, shape, band);
    const SegmentShape built = verification.build(found.best.fold);
    const SegmentMetrics rulings = measureRulings(built);
    const int segments = design.pattern.segmentCount;
    const GapMetrics gap = measureGap(built, found.best.pose, segments, 100);
    const double depth =
        findCollisions(built, found.best.pose, segments, shape.collisions).maxDepth;
    const bool closes = rulings.valid() && rulings.focal.margin >= shape.focalMargin &&
                        gap.mean <= 0.25 && gap.max <= 1.0 && depth == 0.0;
    EXPECT_EQ(found.best.closes, closes)
        << "mean " << gap.mean << ", max " << gap.max << ", " << depth << " mm deep";
    if (found.best.closes) {
        EXPECT_EQ(found.best.collisionDepth, depth);
    }
}

TEST_F(StraightBoundaryDesign, TheSearchGivesTheSameStateOnOneAndTwoThreads) {
    band.evaluationsPerRun = 300;
    band.threads = 1;
    const ClosedStateSearch one = searchClosedState(search, &verification, shape, band);
    band.threads = 2;
    const ClosedStateSearch two = searchClosedState(search, &verification, shape, band);
    EXPECT_EQ(one.best.fold, two.best.fold);
    EXPECT_EQ(one.best.pose, two.best.pose);
    EXPECT_EQ(one.best.gap, two.best.gap);
    EXPECT_EQ(one.evaluations, two.evaluations);
    // Another seed is another search.
    band.seed = 2;
    const ClosedStateSearch other = searchClosedState(search, &verification, shape, band);
    EXPECT_NE(other.best.fold, one.best.fold);
}

TEST_F(StraightBoundaryDesign, TheSearchRefusesBadOptions) {
    const std::function<void(ClosedStateSearchOptions&)> breakages[] = {
        [](ClosedStateSearchOptions& o) { o.lowestMeanFold = 140.0 * kDeg; },  // above the highest
        [](ClosedStateSearchOptions& o) { o.highestMeanFold = 181.0 * kDeg; },
        [](ClosedStateSearchOptions& o) { o.runs = 0; },
        [](ClosedStateSearchOptions& o) { o.evaluationsPerRun = 5; },
        [](ClosedStateSearchOptions& o) { o.meanGapTolerance = 0.0; },
        [](ClosedStateSearchOptions& o) { o.controlValues = 1; },
        [](ClosedStateSearchOptions& o) { o.threads = -1; },
        [](ClosedStateSearchOptions& o) { o.searchCreaseSamples = 2; },
    };
    for (const auto& breakIt : breakages) {
        ClosedStateSearchOptions bad = band;
        breakIt(bad);
        EXPECT_THROW(searchClosedState(search, &verification, shape, bad), InvalidInputError);
    }
}

}  // namespace
}  // namespace rotafold
