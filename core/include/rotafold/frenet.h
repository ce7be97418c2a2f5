#pragma once
// Frenet–Serret integration on SE(3) with the 4th-order Magnus scheme of MATH.md §3.2.
// The frame F = [T N B] stays orthonormal to round-off, and constant curvature and torsion
// (a helix) are integrated exactly whatever the step.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

#include "rotafold/always_inline.h"

namespace rotafold {

// A point on the crease with its signed Frenet frame (columns T, N, B).
struct FrenetFrame {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

// Closed-form exponential of the twist (w, v): rotation R and translation p (MATH.md §3.2).
void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation);

namespace detail {
// θ² below which exp_se3's scalars come from their Taylor series.
inline constexpr double kSe3TaylorLimit = 0.05 * 0.05;

// The scalars of exp_se3 by their Taylor series to θ⁶, for θ² < kSe3TaylorLimit: near 0 the closed
// forms lose digits to cancellation, and for the small steps of the crease integration this
// avoids sqrt, sin and cos. The first omitted term is below 1.3e-16 relative at θ = 0.05.
// `Value` is double or a vector of doubles: the same operations in every lane.
template <class Value>
ROTAFOLD_ALWAYS_INLINE void se3Taylor(Value theta2, Value& a, Value& b, Value& c) {
    const Value theta4 = theta2 * theta2;
    const Value theta6 = theta4 * theta2;
    // Products with the reciprocal factorials: a division each was most of this branch.
    a = 1.0 - theta2 * (1.0 / 6.0) + theta4 * (1.0 / 120.0) - theta6 * (1.0 / 5040.0);
    b = 0.5 - theta2 * (1.0 / 24.0) + theta4 * (1.0 / 720.0) - theta6 * (1.0 / 40320.0);
    c = 1.0 / 6.0 - theta2 * (1.0 / 120.0) + theta4 * (1.0 / 5040.0) - theta6 * (1.0 / 362880.0);
}

// The scalars of exp_se3 at θ² = |w|²: a = sin θ/θ, b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³.
inline void se3Coefficients(double theta2, double& a, double& b, double& c) {
    if (theta2 < kSe3TaylorLimit) {
        se3Taylor(theta2, a, b, c);
        return;
    }
    const double theta = std::sqrt(theta2);
    const double sinTheta = std::sin(theta);
    a = sinTheta / theta;
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - sinTheta) / (theta2 * theta);
}

// R = I + a[w]× + b[w]×² with [w]×² = w wᵀ − θ² I, written out row by row: store(e, R_e) for
// e = 0 … 8 (a vectorised caller stores each element where it belongs as soon as it is computed,
// rather than keeping nine vectors alive).
template <class Value, class Store>
ROTAFOLD_ALWAYS_INLINE void se3Rotation(Value x, Value y, Value z, Value a, Value b, Value theta2,
                                        Store&& store) {
    const Value bx = b * x, by = b * y, bz = b * z;
    const Value diagonal = 1.0 - b * theta2;
    store(0, diagonal + bx * x);
    store(1, bx * y - a * z);
    store(2, bx * z + a * y);
    store(3, by * x + a * z);
    store(4, diagonal + by * y);
    store(5, by * z - a * x);
    store(6, bz * x - a * y);
    store(7, bz * y + a * x);
    store(8, diagonal + bz * z);
}

// The twist of a Magnus-4 step of length h from the signed curvature and torsion at its two
// Gauss nodes; the Darboux vector in body coordinates is (τ, 0, κ). Ω = h/2 (ω1 + ω2) +
// √3/12 h² [ω1, ω2] with ω1 × ω2 = (0, κ1τ2 − τ1κ2, 0) is (x, y, z), and the translation part
// h e1 + √3/12 h² (ω1 − ω2) × e1 = (h, vy, 0).
template <class Value>
ROTAFOLD_ALWAYS_INLINE void magnusTwist(Value h, Value kappa1, Value tau1, Value kappa2, Value tau2,
                                        Value& x, Value& y, Value& z, Value& vy) {
    constexpr double kSqrt3 = 1.7320508075688772;
    const Value commutatorWeight = kSqrt3 / 12.0 * h * h;
    x = 0.5 * h * (tau1 + tau2);
    y = commutatorWeight * (kappa1 * tau2 - tau1 * kappa2);
    z = 0.5 * h * (kappa1 + kappa2);
    vy = commutatorWeight * (kappa1 - kappa2);
}

// exp of the twist: R as in expSe3() into store(0 … 8, ·), p = v + b (w × v) + c (w × (w × v))
// with the zeros of v = (vx, vy, 0) dropped into store(9 … 11, ·).
template <class Value, class Store>
ROTAFOLD_ALWAYS_INLINE void magnusExponential(Value x, Value y, Value z, Value vx, Value vy,
                                              Value theta2, Value a, Value b, Value c,
                                              Store&& store) {
    se3Rotation(x, y, z, a, b, theta2, store);
    const Value wDotV = x * vx + y * vy;
    store(9, vx + b * (-z * vy) + c * (wDotV * x - theta2 * vx));
    store(10, vy + b * (z * vx) + c * (wDotV * y - theta2 * vy));
    store(11, b * (x * vy - y * vx) + c * (wDotV * z));
}
}  // namespace detail

// Gauss–Legendre nodes of a Magnus-4 step, as fractions of the step (MATH.md §3.2).
inline constexpr double kMagnusNode1 = 0.5 - 1.7320508075688772 / 6.0;
inline constexpr double kMagnusNode2 = 0.5 + 1.7320508075688772 / 6.0;

// What a Magnus-4 step does to any state: F ← F R, X += F p. It depends on the curvature and
// torsion at the step's nodes only, not on the state, so the steps of a crease can compute theirs
// independently (magnus4Increments) and only applying them is sequential.
struct MagnusIncrement {
    double rotation[9];     // R row by row
    double translation[3];  // p
};

// The increment of a Magnus-4 step of length h from the signed curvature and torsion at its two
// Gauss nodes.
//
// Written out in scalars: with Eigen's 3-vectors and 3×3 products (not inlined at -O2) a step was
// a thousand instructions and 40 % of a rebuild; the zeros of ω = (τ, 0, κ) and v = (h, ·, 0)
// also drop a third of the arithmetic. The values are those of expSe3() and the Eigen form.
inline void magnus4Increment(double h, double kappa1, double tau1, double kappa2, double tau2,
                             MagnusIncrement& increment) {
    double x = 0.0, y = 0.0, z = 0.0, vy = 0.0;
    detail::magnusTwist(h, kappa1, tau1, kappa2, tau2, x, y, z, vy);
    const double theta2 = x * x + y * y + z * z;
    double a = 0.0, b = 0.0, c = 0.0;
    detail::se3Coefficients(theta2, a, b, c);
    detail::magnusExponential(
        x, y, z, h, vy, theta2, a, b, c, [&](int e, double value) ROTAFOLD_ALWAYS_INLINE_LAMBDA {
            (e < 9 ? increment.rotation[e] : increment.translation[e - 9]) = value;
        });
}

// X += F p, F ← F R (row by row: each row of F is used only for its own row of the result).
inline void applyMagnusIncrement(FrenetFrame& state, const MagnusIncrement& increment) {
    const double* r = increment.rotation;
    const double p0 = increment.translation[0], p1 = increment.translation[1],
                 p2 = increment.translation[2];
    Eigen::Matrix3d& f = state.frame;
    for (int row = 0; row < 3; ++row) {
        const double f0 = f(row, 0), f1 = f(row, 1), f2 = f(row, 2);
        state.position[row] += f0 * p0 + f1 * p1 + f2 * p2;
        f(row, 0) = f0 * r[0] + f1 * r[3] + f2 * r[6];
        f(row, 1) = f0 * r[1] + f1 * r[4] + f2 * r[7];
        f(row, 2) = f0 * r[2] + f1 * r[5] + f2 * r[8];
    }
}

// The increments of two consecutive steps 2b and 2b + 1, element e of step 2b + lane at [e][lane]:
// the layout in which magnus4Increments() computes them, two steps per vector operation, and
// stores them without moving lanes around.
struct MagnusIncrementPair {
    double rotation[9][2];
    double translation[3][2];
};

// applyMagnusIncrement() of `groups` × `stepsPerGroup` steps in order from `state`, storing the
// state after each group in frames[g] and positions[g] (a crease sample after its interval's
// sub-steps). This is the crease integration's sequential part: the state stays in registers,
// rows 0 and 1 of the frame in the two lanes of vectors and row 2 in scalars, each lane computing
// what applyMagnusIncrement() computes for its row, bit for bit, in two thirds of the
// multiplications.
void applyMagnusIncrements(FrenetFrame& state, const MagnusIncrementPair* pairs, int groups,
                           int stepsPerGroup, Eigen::Matrix3d* frames, Eigen::Vector3d* positions);

// One Magnus-4 step of length h from the signed curvature and torsion at its two Gauss nodes.
inline void magnus4Step(FrenetFrame& state, double h, double kappa1, double tau1, double kappa2,
                        double tau2) {
    MagnusIncrement increment;
    magnus4Increment(h, kappa1, tau1, kappa2, tau2, increment);
    applyMagnusIncrement(state, increment);
}

// The increments of `steps` consecutive steps into (steps + 1) / 2 pairs, step k of length
// stepLength[k] with its nodes' curvature and torsion at nodeKappa/nodeTau[2k] and [2k + 1]:
// magnus4Increment() of each, bit for bit, two steps per vector operation (the segment rebuild
// takes 640 steps at n = 161).
void magnus4Increments(const double* stepLength, const double* nodeKappa, const double* nodeTau,
                       std::size_t steps, MagnusIncrementPair* pairs);

// One Magnus-4 step of length h from arc length s. `curvatureTorsion(s, kappa, tau)` gives the
// signed curvature and the torsion at s.
template <class CurvatureTorsion>
void magnus4Step(FrenetFrame& state, double s, double h, CurvatureTorsion&& curvatureTorsion) {
    double kappa1 = 0.0, tau1 = 0.0, kappa2 = 0.0, tau2 = 0.0;
    curvatureTorsion(s + kMagnusNode1 * h, kappa1, tau1);
    curvatureTorsion(s + kMagnusNode2 * h, kappa2, tau2);
    magnus4Step(state, h, kappa1, tau1, kappa2, tau2);
}

// Integrates from s0 to s1 in `steps` equal Magnus-4 steps.
template <class CurvatureTorsion>
FrenetFrame integrateFrenet(FrenetFrame state, double s0, double s1, int steps,
                            CurvatureTorsion&& curvatureTorsion) {
    const double h = (s1 - s0) / steps;
    for (int k = 0; k < steps; ++k) {
        magnus4Step(state, s0 + k * h, h, curvatureTorsion);
    }
    return state;
}

}  // namespace rotafold
