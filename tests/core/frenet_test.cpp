// math.md §7 test 2: the SE(3) exponential and the Magnus-4 integrator.
#include <gtest/gtest.h>

#include "rotafold/frenet.h"

namespace rotafold {
namespace {

auto helix = [](double, double& kappa, double& tau) {
    kappa = 0.01;
    tau = 0.005;
};

TEST(Frenet, HelixEndPointMatchesReference) {
    const FrenetFrame end = integrateFrenet(FrenetFrame{}, 0.0, 300.0, 1000, helix);
    EXPECT_NEAR(end.position.x(), 44.90826372365908, 1e-9);
    EXPECT_NEAR(end.position.y(), 158.20037960398093, 1e-9);
    EXPECT_NEAR(end.position.z(), 127.54586813817046, 1e-9);
    EXPECT_NEAR(end.frame(0, 0), -0.5820037960398095, 1e-11);
    EXPECT_NEAR(end.frame(1, 0), -0.18864670345426116, 1e-11);
    EXPECT_NEAR(end.frame(2, 0), 0.7910018980199047, 1e-11);
}

TEST(Frenet, OneStepEqualsThousandStepsForConstantCurvature) {
    const FrenetFrame one = integrateFrenet(FrenetFrame{}, 0.0, 300.0, 1, helix);
    const FrenetFrame many = integrateFrenet(FrenetFrame{}, 0.0, 300.0, 1000, helix);
    EXPECT_LT((one.position - many.position).norm(), 1e-10);
}

TEST(Frenet, FrameStaysOrthonormal) {
    const FrenetFrame end = integrateFrenet(FrenetFrame{}, 0.0, 10000.0, 5000,
                                            [](double s, double& kappa, double& tau) {
                                                kappa = 0.01 + 0.005 * std::sin(0.01 * s);
                                                tau = 0.005 * std::cos(0.02 * s);
                                            });
    const Eigen::Matrix3d defect = end.frame.transpose() * end.frame - Eigen::Matrix3d::Identity();
    EXPECT_LT(defect.cwiseAbs().maxCoeff(), 1e-11);
}

TEST(Frenet, ExponentialOfSmallTwistUsesSeries) {
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    expSe3(Eigen::Vector3d(1e-6, -2e-6, 3e-6), Eigen::Vector3d(1.0, 0.0, 0.0), rotation,
           translation);
    EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(translation.x(), 1.0, 1e-11);
}

}  // namespace
}  // namespace rotafold
