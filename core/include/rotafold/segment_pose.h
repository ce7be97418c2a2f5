#pragma once
// The rigid pose of segment 0 and its N−1 rotated clones (MATH.md §5.1, §5.3, §6.2).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rotafold/crease_pattern.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

// x ↦ R x + t for segment 0, from segment-local (flat pattern) coordinates to world.
struct SegmentPose {
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();

    Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return rotation * x + translation; }
    bool operator==(const SegmentPose& other) const {
        return rotation.coeffs() == other.rotation.coeffs() && translation == other.translation;
    }
};

// The 4 pose degrees of freedom that matter under the symmetry: R = Rz(ψ)·Rx(a)·Ry(b),
// t = Rz(ψ)(tx, ty, 0) + (0, 0, tz); ψ and tz are the gauge (§5.3).
struct ReducedPose {
    double a = 0.0, b = 0.0;    // [rad]
    double tx = 0.0, ty = 0.0;  // [mm]
};

Eigen::Matrix3d rotationAboutZ(double angle);

// The tilt A = Rx(a)·Ry(b) of a reduced pose and its partial derivatives ∂A/∂a, ∂A/∂b (for the
// pose optimiser's exact Jacobian).
struct Tilt {
    Eigen::Matrix3d rotation, byA, byB;
};
Tilt tiltOf(double a, double b);
SegmentPose poseFromReduced(const ReducedPose& reduced, double psi = 0.0, double tz = 0.0);
// The inverse map of §5.3; ψ and tz are returned through the optional pointers.
ReducedPose reducedFromPose(const SegmentPose& pose, double* psi = nullptr, double* tz = nullptr);

// Fixes the gauge (§5.3): ψ makes the posed mesh's area centroid have the polar angle of the flat
// pattern's area centroid, tz puts the apex at z = 0. The identity in the flat state.
SegmentPose fixGauge(const SegmentPose& pose, const SegmentShape& shape,
                     const CreasePattern& pattern);

// World transform of segment copy k: Rz(2πk/N)·P.
Eigen::Isometry3d segmentCopyTransform(const SegmentPose& pose, int copy, int segmentCount);

// Shortest-path unit-quaternion slerp, constant-speed down to sin θ = 1e-6 (§6.2).
Eigen::Quaterniond slerpShortest(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to,
                                 double u);

}  // namespace rotafold
