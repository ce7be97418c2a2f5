#pragma once
// Frenet–Serret integration on SE(3) with the 4th-order Magnus scheme of math.md §3.2.
// The frame F = [T N B] stays orthonormal to round-off, and constant curvature and torsion
// (a helix) are integrated exactly whatever the step.

#include <Eigen/Core>

namespace rotafold {

// A point on the crease with its signed Frenet frame (columns T, N, B).
struct FrenetFrame {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

// Closed-form exponential of the twist (w, v): rotation R and translation p (math.md §3.2).
void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation);

// Gauss–Legendre nodes of a Magnus-4 step, as fractions of the step (math.md §3.2).
inline constexpr double kMagnusNode1 = 0.5 - 1.7320508075688772 / 6.0;
inline constexpr double kMagnusNode2 = 0.5 + 1.7320508075688772 / 6.0;

// One Magnus-4 step of length h from the signed curvature and torsion at its two Gauss nodes;
// the Darboux vector in body coordinates is (tau, 0, kappa).
inline void magnus4Step(FrenetFrame& state, double h, double kappa1, double tau1, double kappa2,
                        double tau2) {
    constexpr double kSqrt3 = 1.7320508075688772;
    const Eigen::Vector3d omega1(tau1, 0.0, kappa1);
    const Eigen::Vector3d omega2(tau2, 0.0, kappa2);
    const double commutatorWeight = kSqrt3 / 12.0 * h * h;
    // ω1 × ω2 and (ω1 − ω2) × e1 written out: Eigen's cross() needs the Geometry module.
    const Eigen::Vector3d omegaCross(omega1.y() * omega2.z() - omega1.z() * omega2.y(),
                                     omega1.z() * omega2.x() - omega1.x() * omega2.z(),
                                     omega1.x() * omega2.y() - omega1.y() * omega2.x());
    const Eigen::Vector3d difference = omega1 - omega2;
    const Eigen::Vector3d w = 0.5 * h * (omega1 + omega2) + commutatorWeight * omegaCross;
    const Eigen::Vector3d v(h, commutatorWeight * difference.z(),
                            -commutatorWeight * difference.y());
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    expSe3(w, v, rotation, translation);
    state.position += state.frame * translation;
    state.frame = state.frame * rotation;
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
