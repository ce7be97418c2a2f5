#pragma once
// Frenet–Serret integration on SE(3) with the 4th-order Magnus scheme of MATH.md §3.2.
// The frame F = [T N B] stays orthonormal to round-off, and constant curvature and torsion
// (a helix) are integrated exactly whatever the step.

#include <Eigen/Core>
#include <cmath>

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
// The scalars of exp_se3 at θ² = |w|²: a = sin θ/θ, b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³.
inline void se3Coefficients(double theta2, double& a, double& b, double& c) {
    if (theta2 < 0.05 * 0.05) {
        // Taylor series to θ⁶: near 0 the closed forms lose digits to cancellation, and for the
        // small steps of the crease integration this avoids sqrt, sin and cos. The first omitted
        // term is below 1.3e-16 relative at θ = 0.05.
        const double theta4 = theta2 * theta2;
        const double theta6 = theta4 * theta2;
        // Products with the reciprocal factorials: a division each was most of this branch.
        a = 1.0 - theta2 * (1.0 / 6.0) + theta4 * (1.0 / 120.0) - theta6 * (1.0 / 5040.0);
        b = 0.5 - theta2 * (1.0 / 24.0) + theta4 * (1.0 / 720.0) - theta6 * (1.0 / 40320.0);
        c = 1.0 / 6.0 - theta2 * (1.0 / 120.0) + theta4 * (1.0 / 5040.0) -
            theta6 * (1.0 / 362880.0);
        return;
    }
    const double theta = std::sqrt(theta2);
    const double sinTheta = std::sin(theta);
    a = sinTheta / theta;
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - sinTheta) / (theta2 * theta);
}

// R = I + a[w]× + b[w]×² with [w]×² = w wᵀ − θ² I, written out (expSe3 and magnus4Step).
inline void se3Rotation(double x, double y, double z, double a, double b, double theta2,
                        Eigen::Matrix3d& r) {
    const double bx = b * x, by = b * y, bz = b * z;
    const double diagonal = 1.0 - b * theta2;
    r(0, 0) = diagonal + bx * x;
    r(0, 1) = bx * y - a * z;
    r(0, 2) = bx * z + a * y;
    r(1, 0) = by * x + a * z;
    r(1, 1) = diagonal + by * y;
    r(1, 2) = by * z - a * x;
    r(2, 0) = bz * x - a * y;
    r(2, 1) = bz * y + a * x;
    r(2, 2) = diagonal + bz * z;
}
}  // namespace detail

// Gauss–Legendre nodes of a Magnus-4 step, as fractions of the step (MATH.md §3.2).
inline constexpr double kMagnusNode1 = 0.5 - 1.7320508075688772 / 6.0;
inline constexpr double kMagnusNode2 = 0.5 + 1.7320508075688772 / 6.0;

// One Magnus-4 step of length h from the signed curvature and torsion at its two Gauss nodes;
// the Darboux vector in body coordinates is (tau, 0, kappa).
//
// Written out in scalars: the crease integration takes a step per crease sample and this is its
// sequential part. With Eigen's 3-vectors and 3×3 products (not inlined at -O2) a step was a
// thousand instructions and 40 % of a rebuild; the zeros of ω = (τ, 0, κ) and v = (h, ·, 0) also
// drop a third of the arithmetic. The values are those of expSe3() and the Eigen form.
inline void magnus4Step(FrenetFrame& state, double h, double kappa1, double tau1, double kappa2,
                        double tau2) {
    constexpr double kSqrt3 = 1.7320508075688772;
    const double commutatorWeight = kSqrt3 / 12.0 * h * h;
    // Ω = h/2 (ω1 + ω2) + √3/12 h² [ω1, ω2] with ω1 × ω2 = (0, κ1τ2 − τ1κ2, 0), and the
    // translation part h e1 + √3/12 h² (ω1 − ω2) × e1 = (h, √3/12 h² (κ1 − κ2), 0).
    const double x = 0.5 * h * (tau1 + tau2);
    const double y = commutatorWeight * (kappa1 * tau2 - tau1 * kappa2);
    const double z = 0.5 * h * (kappa1 + kappa2);
    const double vx = h;
    const double vy = commutatorWeight * (kappa1 - kappa2);
    const double theta2 = x * x + y * y + z * z;
    double a = 0.0, b = 0.0, c = 0.0;
    detail::se3Coefficients(theta2, a, b, c);
    // R as in expSe3(); p = v + b (w × v) + c (w × (w × v)) with the zeros of v dropped.
    Eigen::Matrix3d r;
    detail::se3Rotation(x, y, z, a, b, theta2, r);
    const double wDotV = x * vx + y * vy;
    const double p0 = vx + b * (-z * vy) + c * (wDotV * x - theta2 * vx);
    const double p1 = vy + b * (z * vx) + c * (wDotV * y - theta2 * vy);
    const double p2 = b * (x * vy - y * vx) + c * (wDotV * z);
    // X += F p, F ← F R (row by row: each row of F is used only for its own row of the result).
    Eigen::Matrix3d& f = state.frame;
    for (int row = 0; row < 3; ++row) {
        const double f0 = f(row, 0), f1 = f(row, 1), f2 = f(row, 2);
        state.position[row] += f0 * p0 + f1 * p1 + f2 * p2;
        f(row, 0) = f0 * r(0, 0) + f1 * r(1, 0) + f2 * r(2, 0);
        f(row, 1) = f0 * r(0, 1) + f1 * r(1, 1) + f2 * r(2, 1);
        f(row, 2) = f0 * r(0, 2) + f1 * r(1, 2) + f2 * r(2, 2);
    }
}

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
