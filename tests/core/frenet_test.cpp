// MATH.md §7 test 2: the SE(3) exponential and the Magnus-4 integrator.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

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

// The written-out step against its definition (MATH.md §3.2): Ω from the Gauss-node Darboux
// vectors and the commutator, then X += F p, F ← F R with the general expSe3(). Short and long
// steps, so both the Taylor and the closed-form branch are compared.
TEST(Frenet, MagnusStepMatchesTheExponentialOfItsTwist) {
    constexpr double kSqrt3 = 1.7320508075688772;
    FrenetFrame state;
    state.position << 3.0, -1.0, 2.0;
    state.frame = integrateFrenet(FrenetFrame{}, 0.0, 40.0, 7, helix).frame;  // not the identity
    for (double h : {0.05, 0.7, 12.0, 90.0}) {
        const double kappa1 = 0.031, tau1 = -0.012, kappa2 = -0.004, tau2 = 0.027;
        const Eigen::Vector3d omega1(tau1, 0.0, kappa1), omega2(tau2, 0.0, kappa2);
        const double weight = kSqrt3 / 12.0 * h * h;
        const Eigen::Vector3d cross(omega1.y() * omega2.z() - omega1.z() * omega2.y(),
                                    omega1.z() * omega2.x() - omega1.x() * omega2.z(),
                                    omega1.x() * omega2.y() - omega1.y() * omega2.x());
        const Eigen::Vector3d w = 0.5 * h * (omega1 + omega2) + weight * cross;
        const Eigen::Vector3d v(h, weight * (kappa1 - kappa2), 0.0);
        Eigen::Matrix3d rotation;
        Eigen::Vector3d translation;
        expSe3(w, v, rotation, translation);
        const Eigen::Vector3d expectedPosition = state.position + state.frame * translation;
        const Eigen::Matrix3d expectedFrame = state.frame * rotation;

        FrenetFrame stepped = state;
        magnus4Step(stepped, h, kappa1, tau1, kappa2, tau2);
        EXPECT_LT((stepped.position - expectedPosition).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + h))
            << "h = " << h;
        EXPECT_LT((stepped.frame - expectedFrame).cwiseAbs().maxCoeff(), 1e-15) << "h = " << h;
    }
}

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// The vectorised increments (two steps per operation, the segment rebuild's) against the scalar
// step, bit for bit: results must not depend on how they were computed. Steps short enough for
// the Taylor branch, pairs mixing it with the closed form (the whole pair falls back), and an odd
// count (the last step alone).
TEST(Frenet, VectorisedIncrementsAndTheirApplicationAreTheScalarStepsBitForBit) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> curvature(-0.08, 0.08), shortStep(0.01, 0.6);
    for (std::size_t steps : {1u, 2u, 7u, 64u, 641u}) {
        std::vector<double> stepLength(steps), kappa(2 * steps), tau(2 * steps);
        for (std::size_t k = 0; k < steps; ++k) {
            // Every fifth step long: θ² beyond the Taylor series' limit.
            stepLength[k] = k % 5 == 3 ? 9.0 : shortStep(random);
            for (std::size_t node : {2 * k, 2 * k + 1}) {
                kappa[node] = curvature(random);
                tau[node] = curvature(random);
            }
        }
        std::vector<MagnusIncrementPair> pairs((steps + 1) / 2);
        magnus4Increments(stepLength.data(), kappa.data(), tau.data(), steps, pairs.data());
        FrenetFrame scalar;
        scalar.position << 3.0, -1.0, 2.0;
        scalar.frame = integrateFrenet(FrenetFrame{}, 0.0, 40.0, 7, helix).frame;
        FrenetFrame start = scalar;
        std::vector<Eigen::Matrix3d> frames(steps);
        std::vector<Eigen::Vector3d> positions(steps);
        applyMagnusIncrements(start, pairs.data(), static_cast<int>(steps), 1, frames.data(),
                              positions.data());
        for (std::size_t k = 0; k < steps; ++k) {
            MagnusIncrement expected;
            magnus4Increment(stepLength[k], kappa[2 * k], tau[2 * k], kappa[2 * k + 1],
                             tau[2 * k + 1], expected);
            for (int e = 0; e < 9; ++e) {
                ASSERT_TRUE(sameBits(pairs[k / 2].rotation[e][k % 2], expected.rotation[e]))
                    << "step " << k << " of " << steps << ", R element " << e;
            }
            for (int e = 0; e < 3; ++e) {
                ASSERT_TRUE(sameBits(pairs[k / 2].translation[e][k % 2], expected.translation[e]))
                    << "step " << k << " of " << steps << ", p element " << e;
            }
            magnus4Step(scalar, stepLength[k], kappa[2 * k], tau[2 * k], kappa[2 * k + 1],
                        tau[2 * k + 1]);
            for (int e = 0; e < 9; ++e) {
                ASSERT_TRUE(sameBits(frames[k].data()[e], scalar.frame.data()[e]))
                    << "step " << k << ", frame element " << e;
            }
            for (int e = 0; e < 3; ++e) {
                ASSERT_TRUE(sameBits(positions[k][e], scalar.position[e]))
                    << "step " << k << ", position element " << e;
            }
        }
        EXPECT_EQ(start.frame, scalar.frame);
        EXPECT_EQ(start.position, scalar.position);
    }
}

// Groups of sub-steps store the state after each group only.
TEST(Frenet, AppliedIncrementsStoreTheStateAfterEachGroup) {
    const std::size_t groups = 5, perGroup = 3, steps = groups * perGroup;
    std::vector<double> stepLength(steps, 0.4), kappa(2 * steps), tau(2 * steps);
    for (std::size_t node = 0; node < 2 * steps; ++node) {
        kappa[node] = 0.02 + 0.001 * static_cast<double>(node);
        tau[node] = -0.01 + 0.0005 * static_cast<double>(node);
    }
    std::vector<MagnusIncrementPair> pairs((steps + 1) / 2);
    magnus4Increments(stepLength.data(), kappa.data(), tau.data(), steps, pairs.data());
    FrenetFrame grouped, stepped;
    std::vector<Eigen::Matrix3d> frames(groups);
    std::vector<Eigen::Vector3d> positions(groups);
    applyMagnusIncrements(grouped, pairs.data(), static_cast<int>(groups),
                          static_cast<int>(perGroup), frames.data(), positions.data());
    for (std::size_t k = 0; k < steps; ++k) {
        magnus4Step(stepped, stepLength[k], kappa[2 * k], tau[2 * k], kappa[2 * k + 1],
                    tau[2 * k + 1]);
        if ((k + 1) % perGroup == 0) {
            EXPECT_EQ(frames[k / perGroup], stepped.frame) << "group " << k / perGroup;
            EXPECT_EQ(positions[k / perGroup], stepped.position) << "group " << k / perGroup;
        }
    }
    EXPECT_EQ(grouped.frame, stepped.frame);
}

}  // namespace
}  // namespace rotafold
