#include "rotafold/frenet.h"

#include <cmath>

#include "simd_double2.h"

namespace rotafold {

void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation) {
    const double theta2 = w.squaredNorm();
    double a = 0.0, b = 0.0, c = 0.0;
    detail::se3Coefficients(theta2, a, b, c);
    // V v = v + b (w × v) + c (w × (w × v)) written out (Eigen's cross() needs the Geometry
    // module).
    const double x = w.x(), y = w.y(), z = w.z();
    detail::se3Rotation(x, y, z, a, b, theta2,
                        [&](int e, double value) { rotation(e / 3, e % 3) = value; });
    const Eigen::Vector3d wv(y * v.z() - z * v.y(), z * v.x() - x * v.z(), x * v.y() - y * v.x());
    const double wDotV = x * v.x() + y * v.y() + z * v.z();
    translation = v + b * wv + c * (wDotV * w - theta2 * v);
}

namespace {
// Step k's scalar increment into its lane of the pairs.
void magnus4IncrementInLane(const double* stepLength, const double* nodeKappa,
                            const double* nodeTau, std::size_t k, MagnusIncrementPair* pairs) {
    MagnusIncrement increment;
    magnus4Increment(stepLength[k], nodeKappa[2 * k], nodeTau[2 * k], nodeKappa[2 * k + 1],
                     nodeTau[2 * k + 1], increment);
    MagnusIncrementPair& pair = pairs[k / 2];
    for (int e = 0; e < 9; ++e) {
        pair.rotation[e][k % 2] = increment.rotation[e];
    }
    for (int e = 0; e < 3; ++e) {
        pair.translation[e][k % 2] = increment.translation[e];
    }
}
}  // namespace

void magnus4Increments(const double* stepLength, const double* nodeKappa, const double* nodeTau,
                       std::size_t steps, MagnusIncrementPair* pairs) {
    using simd::Double2;
    std::size_t k = 0;
    // Steps k and k + 1 in the two lanes; their nodes are 2k, 2k + 1 and 2k + 2, 2k + 3.
    for (; k + 2 <= steps; k += 2) {
        const Double2 h = simd::load2(stepLength + k);
        const Double2 kappaFirst = simd::load2(nodeKappa + 2 * k);
        const Double2 kappaSecond = simd::load2(nodeKappa + 2 * k + 2);
        const Double2 tauFirst = simd::load2(nodeTau + 2 * k);
        const Double2 tauSecond = simd::load2(nodeTau + 2 * k + 2);
        const Double2 kappa1{kappaFirst[0], kappaSecond[0]}, kappa2{kappaFirst[1], kappaSecond[1]};
        const Double2 tau1{tauFirst[0], tauSecond[0]}, tau2{tauFirst[1], tauSecond[1]};
        Double2 x, y, z, vy;
        detail::magnusTwist(h, kappa1, tau1, kappa2, tau2, x, y, z, vy);
        const Double2 theta2 = x * x + y * y + z * z;
        if (!simd::all(theta2 < detail::kSe3TaylorLimit)) {
            // A long or sharply curved step (sqrt, sin and cos): one lane at a time.
            magnus4IncrementInLane(stepLength, nodeKappa, nodeTau, k, pairs);
            magnus4IncrementInLane(stepLength, nodeKappa, nodeTau, k + 1, pairs);
            continue;
        }
        Double2 a, b, c;
        detail::se3Taylor(theta2, a, b, c);
        MagnusIncrementPair& pair = pairs[k / 2];
        detail::magnusExponential(
            x, y, z, h, vy, theta2, a, b, c,
            [&](int e, Double2 value) ROTAFOLD_ALWAYS_INLINE_LAMBDA {
                simd::store2(e < 9 ? pair.rotation[e] : pair.translation[e - 9], value);
            });
    }
    for (; k < steps; ++k) {
        magnus4IncrementInLane(stepLength, nodeKappa, nodeTau, k, pairs);
    }
}

void applyMagnusIncrements(FrenetFrame& state, const MagnusIncrementPair* pairs, int groups,
                           int stepsPerGroup, Eigen::Matrix3d* frames, Eigen::Vector3d* positions) {
    using simd::Double2;
    const Eigen::Matrix3d& f = state.frame;
    // Columns 0, 1, 2 of rows 0 and 1, and row 2; the position likewise.
    Double2 column0{f(0, 0), f(1, 0)}, column1{f(0, 1), f(1, 1)}, column2{f(0, 2), f(1, 2)};
    double f20 = f(2, 0), f21 = f(2, 1), f22 = f(2, 2);
    Double2 x01{state.position[0], state.position[1]};
    double x2 = state.position[2];
    std::size_t k = 0;
    for (int g = 0; g < groups; ++g) {
        for (int step = 0; step < stepsPerGroup; ++step, ++k) {
            const MagnusIncrementPair& pair = pairs[k / 2];
            const std::size_t lane = k % 2;
            const double r0 = pair.rotation[0][lane], r1 = pair.rotation[1][lane],
                         r2 = pair.rotation[2][lane], r3 = pair.rotation[3][lane],
                         r4 = pair.rotation[4][lane], r5 = pair.rotation[5][lane],
                         r6 = pair.rotation[6][lane], r7 = pair.rotation[7][lane],
                         r8 = pair.rotation[8][lane];
            const double p0 = pair.translation[0][lane], p1 = pair.translation[1][lane],
                         p2 = pair.translation[2][lane];
            // X += F p, F ← F R in the order of applyMagnusIncrement().
            x01 += column0 * p0 + column1 * p1 + column2 * p2;
            const Double2 next0 = column0 * r0 + column1 * r3 + column2 * r6;
            const Double2 next1 = column0 * r1 + column1 * r4 + column2 * r7;
            const Double2 next2 = column0 * r2 + column1 * r5 + column2 * r8;
            column0 = next0;
            column1 = next1;
            column2 = next2;
            x2 += f20 * p0 + f21 * p1 + f22 * p2;
            const double next20 = f20 * r0 + f21 * r3 + f22 * r6;
            const double next21 = f20 * r1 + f21 * r4 + f22 * r7;
            const double next22 = f20 * r2 + f21 * r5 + f22 * r8;
            f20 = next20;
            f21 = next21;
            f22 = next22;
        }
        Eigen::Matrix3d& frame = frames[g];
        frame(0, 0) = column0[0], frame(1, 0) = column0[1], frame(2, 0) = f20;
        frame(0, 1) = column1[0], frame(1, 1) = column1[1], frame(2, 1) = f21;
        frame(0, 2) = column2[0], frame(1, 2) = column2[1], frame(2, 2) = f22;
        positions[g] << x01[0], x01[1], x2;
    }
    if (groups > 0) {
        state.frame = frames[groups - 1];
        state.position = positions[groups - 1];
    }
}

}  // namespace rotafold
