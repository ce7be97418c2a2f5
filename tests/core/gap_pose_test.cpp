// Pose, gauge and gap metric (MATH.md §5, §6.2, §7 tests 12–13 for the stored reference poses).
#include <gtest/gtest.h>

#include <numbers>

#include "core/test_support.h"
#include "rotafold/boundary_fold.h"
#include "rotafold/error.h"
#include "rotafold/gap.h"
#include "rotafold/segment_pose.h"

namespace rotafold {
namespace {

using test::kDeg;

TEST(Gap, FlatStateHasNoGap) {
    const SegmentShape shape = test::builderFor(test::creaseA(), 81).build(FoldParameters{});
    const GapMetrics gap = measureGap(shape, SegmentPose{}, 6, 100);
    EXPECT_LT(gap.max, 1e-9);
    EXPECT_EQ(gap.distance.size(), 100u);
}

struct GapCase {
    const char* key;
    double mean, meanTolerance, max, maxTolerance;
};

class ReferenceGaps : public ::testing::TestWithParam<GapCase> {};

TEST_P(ReferenceGaps, ReproduceAtTheReferencePose) {
    const GapCase& c = GetParam();
    const auto& result = test::referenceExample()[c.key]["results"]["n81"];
    const SegmentShape shape =
        test::builderFor(test::creaseA(), 81).build(test::referenceFold(c.key));
    const GapMetrics gap = measureGap(shape, test::referencePose(c.key, 81), 6, 100);
    EXPECT_NEAR(gap.mean, c.mean, c.meanTolerance);
    EXPECT_NEAR(gap.max, c.max, c.maxTolerance);
    // And to the prototype's own digits.
    EXPECT_NEAR(gap.mean, result["gap_mean"].get<double>(), 1e-5);
    EXPECT_NEAR(gap.rms, result["gap_rms"].get<double>(), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceGaps,
                         ::testing::Values(GapCase{"closed", 0.0377, 0.0005, 0.1735, 0.002},
                                           GapCase{"dome", 0.4378, 0.002, 1.666, 0.01}),
                         [](const auto& paramInfo) { return std::string(paramInfo.param.key); });

// The seam fit (gap.h): the flat sheet's boundary creases are one turn of 2π/N apart about the
// apex's vertical; no pose of a folded state brings the material gap's RMS below the fit's; a
// state that closes has the turn of its N and no shift, one that is far from closing does not.
TEST(Gap, SeamFitIsTheSymmetryTurnWhenFlatAndBoundsEveryPose) {
    const double kSixth = 2.0 * std::numbers::pi / 6.0;
    const SegmentShape flat = test::builderFor(test::creaseA(), 81).build(FoldParameters{});
    const SeamFit flatFit = fitSeam(flat, 100, kSixth);
    EXPECT_LT(flatFit.rms, 1e-9);
    EXPECT_NEAR(flatFit.turn, 2.0 * std::numbers::pi / 6.0, 1e-9);
    EXPECT_LT(flatFit.shift, 1e-9);

    for (const char* key : {"closed", "dome"}) {
        const SegmentShape shape =
            test::builderFor(test::creaseA(), 81).build(test::referenceFold(key));
        const SeamFit fit = fitSeam(shape, 100, kSixth);
        const SegmentPose pose = test::referencePose(key, 81);
        const double materialRms = measureGap(shape, pose, 6, 100, GapDefinition::Material).rms;
        EXPECT_LE(fit.rms, materialRms + 1e-12) << key;
        // Nor does any other pose: the identity and the pose moved by a few degrees.
        SegmentPose moved = pose;
        moved.rotation = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) * pose.rotation;
        EXPECT_LE(fit.rms, measureGap(shape, moved, 6, 100, GapDefinition::Material).rms) << key;
        EXPECT_LE(fit.rms, measureGap(shape, SegmentPose{}, 6, 100, GapDefinition::Material).rms)
            << key;
    }
    // The closed state closes its seam (0.04 mm mean gap): its boundary creases meet by 60°.
    const SeamFit closed = fitSeam(
        test::builderFor(test::creaseA(), 81).build(test::referenceFold("closed")), 100, kSixth);
    EXPECT_NEAR(closed.turn * 180.0 / std::numbers::pi, 60.0, 1.0);
    EXPECT_LT(closed.shift, 0.1);
    EXPECT_THROW(fitSeam(flat, 2, kSixth), InvalidInputError);
}

TEST(Gap, InvariantUnderGaugeMotions) {
    const SegmentShape shape =
        test::builderFor(test::creaseA(), 81).build(test::referenceFold("dome"));
    const SegmentPose pose = test::referencePose("dome", 81);
    const double base = measureGap(shape, pose, 6, 100).mean;
    SegmentPose moved = pose;
    const Eigen::Matrix3d spin = rotationAboutZ(0.7);
    moved.rotation = Eigen::Quaterniond(spin * pose.rotation.toRotationMatrix());
    moved.translation = spin * pose.translation + Eigen::Vector3d(0, 0, 12.5);
    EXPECT_NEAR(measureGap(shape, moved, 6, 100).mean, base, 1e-12);
}

TEST(Pose, GaugeOfFlatIsIdentityAndReferencePosesAreGaugeFixed) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const SegmentShape flat = builder.build(FoldParameters{});
    const SegmentPose fixed = fixGauge(SegmentPose{}, flat, builder.pattern());
    EXPECT_LT((fixed.rotation.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT(fixed.translation.norm(), 1e-12);
    for (const char* key : {"dome", "closed"}) {
        const SegmentShape shape = builder.build(test::referenceFold(key));
        const SegmentPose pose = test::referencePose(key, 81);
        const SegmentPose again = fixGauge(pose, shape, builder.pattern());
        EXPECT_LT((again.rotation.toRotationMatrix() - pose.rotation.toRotationMatrix()).norm(),
                  1e-6)
            << key;
        EXPECT_LT((again.translation - pose.translation).norm(), 1e-5) << key;
    }
}

TEST(Pose, ReducedParametersRoundTrip) {
    for (const char* key : {"dome", "closed"}) {
        const auto& abtt = test::referenceExample()[key]["results"]["n81"]["pose_abtt"];
        const ReducedPose reduced = reducedFromPose(test::referencePose(key, 81));
        EXPECT_NEAR(reduced.a, abtt[0].get<double>(), 1e-9) << key;
        EXPECT_NEAR(reduced.b, abtt[1].get<double>(), 1e-9) << key;
        EXPECT_NEAR(reduced.tx, abtt[2].get<double>(), 1e-9) << key;
        EXPECT_NEAR(reduced.ty, abtt[3].get<double>(), 1e-9) << key;
        double psi = 0.0, tz = 0.0;
        const SegmentPose original = poseFromReduced({0.1, -0.2, 3.0, 4.0}, 0.5, -2.0);
        const ReducedPose back = reducedFromPose(original, &psi, &tz);
        EXPECT_NEAR(back.a, 0.1, 1e-12);
        EXPECT_NEAR(back.b, -0.2, 1e-12);
        EXPECT_NEAR(back.tx, 3.0, 1e-12);
        EXPECT_NEAR(back.ty, 4.0, 1e-12);
        EXPECT_NEAR(psi, 0.5, 1e-12);
        EXPECT_NEAR(tz, -2.0, 1e-12);
    }
}

TEST(Pose, SlerpBetweenDomeAndClosed) {
    const Eigen::Quaterniond dome = test::referencePose("dome", 161).rotation;
    const Eigen::Quaterniond closed = test::referencePose("closed", 161).rotation;
    EXPECT_LT(slerpShortest(dome, closed, 0.0).angularDistance(dome), 1e-12);
    EXPECT_LT(slerpShortest(dome, closed, 1.0).angularDistance(closed), 1e-12);
    // 109.312233° in MATH.md §7 test 13 (6 decimals); 109.31223293° from the stored poses.
    EXPECT_NEAR(dome.angularDistance(closed) / kDeg, 109.312233, 1e-6);
    const Eigen::Quaterniond half = slerpShortest(dome, closed, 0.5);
    EXPECT_NEAR(half.angularDistance(dome) / kDeg, 0.5 * dome.angularDistance(closed) / kDeg, 1e-9);
    EXPECT_NEAR(half.angularDistance(closed) / kDeg, 0.5 * dome.angularDistance(closed) / kDeg,
                1e-9);
}

}  // namespace
}  // namespace rotafold

namespace rotafold {
namespace {

class BoundaryFolds : public ::testing::TestWithParam<const char*> {};

// The fold across the boundary crease at u = 20 … 180 mm matches the prototype's ρ_b (§5.7).
TEST_P(BoundaryFolds, MatchTheReferenceStates) {
    const char* key = GetParam();
    const auto& reference = test::referenceExample()[key]["results"]["n81"]["boundary_fold_deg"];
    const SegmentShape shape =
        test::builderFor(test::creaseA(), 81).build(test::referenceFold(key));
    const SegmentPose pose = test::referencePose(key, 81);
    for (int j = 0; j < 5; ++j) {
        const double u = 20.0 + 40.0 * j;
        const double fold = boundaryFoldAngle(shape, pose, 6, u) / kDeg;
        // Near ±180° the sign is a matter of a tiny over-fold: compare on the circle. The
        // prototype agrees to 6e-4°.
        const double difference = std::remainder(fold - reference[j].get<double>(), 360.0);
        EXPECT_LT(std::abs(difference), 2e-3) << key << " u = " << u << ": " << fold;
    }
}

INSTANTIATE_TEST_SUITE_P(Reference, BoundaryFolds, ::testing::Values("dome", "closed"));

}  // namespace
}  // namespace rotafold
