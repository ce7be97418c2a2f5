// math.md §7 test 14: every frame of the linear flat → dome → closed motion has valid rulings;
// per-parameter PCHIP in time makes the first frames cross (§6.3).
#include <gtest/gtest.h>

#include "core/test_support.h"
#include "rotafold/metrics.h"
#include "rotafold/pchip.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

const Project& example() {
    static const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    return project;
}

// One control value of the key frames as a function of time.
std::vector<double> series(std::vector<double> FoldParameters::*field, std::size_t j) {
    std::vector<double> values;
    for (const KeyFrame& key : example().keyFrames) {
        values.push_back((key.fold.*field)[j]);
    }
    return values;
}

FoldParameters linearAt(double t) {
    const auto& keys = example().keyFrames;
    std::size_t k = 0;
    while (k + 2 < keys.size() && t > keys[k + 1].time) {
        ++k;
    }
    const double u = (t - keys[k].time) / (keys[k + 1].time - keys[k].time);
    FoldParameters fold = keys[k].fold;
    for (std::size_t j = 0; j < fold.foldAngle.size(); ++j) {
        fold.foldAngle[j] = (1 - u) * keys[k].fold.foldAngle[j] + u * keys[k + 1].fold.foldAngle[j];
        fold.torsion[j] = (1 - u) * keys[k].fold.torsion[j] + u * keys[k + 1].fold.torsion[j];
    }
    return fold;
}

TEST(KeyFrameValidity, LinearMotionHasNoCrossingRulings) {
    const SegmentBuilder builder = test::builderFor(example().pattern, 81);
    for (int frame = 0; frame <= 20; ++frame) {
        const double t = frame / 20.0;
        BuildOptions options;
        if (frame == 0) {
            options.flatLimitDirection = example().keyFrames[1].fold;  // linear path tangent
        }
        const SegmentMetrics metrics = measureSegment(builder.build(linearAt(t), options));
        EXPECT_EQ(metrics.rulingCrossingCount(), 0) << "t = " << t;
        EXPECT_TRUE(metrics.valid()) << "t = " << t;
    }
}

TEST(KeyFrameValidity, PchipInTimeMakesTheFirstFramesInvalid) {
    // Keys at t = 0, 0.5, 1: PCHIP over [0, 1] with evenly spaced control values.
    const std::size_t controls = example().keyFrames[0].fold.foldAngle.size();
    std::vector<Pchip> rho, tau;
    for (std::size_t j = 0; j < controls; ++j) {
        rho.emplace_back(series(&FoldParameters::foldAngle, j), 1.0);
        tau.emplace_back(series(&FoldParameters::torsion, j), 1.0);
    }
    const SegmentBuilder builder = test::builderFor(example().pattern, 81);
    for (double t : {0.0, 0.05, 0.10}) {
        FoldParameters fold, direction;
        fold.foldAngle.clear();
        fold.torsion.clear();
        direction = fold;
        for (std::size_t j = 0; j < controls; ++j) {
            fold.foldAngle.push_back(rho[j].value(t));
            fold.torsion.push_back(tau[j].value(t));
            // The time derivative at the flat key; only its direction matters, so scale it down.
            direction.foldAngle.push_back(0.01 * rho[j].derivative(0.0));
            direction.torsion.push_back(0.01 * tau[j].derivative(0.0));
        }
        BuildOptions options;
        options.flatLimitDirection = direction;
        const SegmentMetrics metrics = measureSegment(builder.build(fold, options));
        EXPECT_FALSE(metrics.valid()) << "t = " << t;
        EXPECT_GT(metrics.rulingCrossingCount(), 0) << "t = " << t;
    }
}

}  // namespace
}  // namespace rotafold
