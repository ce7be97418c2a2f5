#pragma once
// Small plane-geometry helpers the core's sources share (internal to the core).

#include <Eigen/Core>
#include <algorithm>

namespace rotafold {

// Distance from p to the segment a–b (the projection clamped to the segment; a point segment's
// distance to a).
inline double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = b - a;
    const double lengthSquared = e.squaredNorm();
    const double t =
        lengthSquared > 0.0 ? std::clamp((p - a).dot(e) / lengthSquared, 0.0, 1.0) : 0.0;
    return (a + t * e - p).norm();
}

}  // namespace rotafold
