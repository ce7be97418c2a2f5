#include "rotafold/segment_pose.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rotafold {

Eigen::Matrix3d rotationAboutZ(double angle) {
    return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Tilt tiltOf(double a, double b) {
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    Eigen::Matrix3d rx, ry, drx, dry;
    rx << 1, 0, 0, 0, ca, -sa, 0, sa, ca;
    ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
    drx << 0, 0, 0, 0, -sa, -ca, 0, ca, -sa;
    dry << -sb, 0, cb, 0, 0, 0, -cb, 0, -sb;
    return {rx * ry, drx * ry, rx * dry};
}

SegmentPose poseFromReduced(const ReducedPose& reduced, double psi, double tz) {
    const Eigen::Matrix3d rz = rotationAboutZ(psi);
    const Eigen::Matrix3d rotation = rz * Eigen::AngleAxisd(reduced.a, Eigen::Vector3d::UnitX()) *
                                     Eigen::AngleAxisd(reduced.b, Eigen::Vector3d::UnitY());
    SegmentPose pose;
    pose.rotation = Eigen::Quaterniond(rotation).normalized();
    pose.translation =
        rz * Eigen::Vector3d(reduced.tx, reduced.ty, 0.0) + Eigen::Vector3d(0, 0, tz);
    return pose;
}

ReducedPose reducedFromPose(const SegmentPose& pose, double* psi, double* tz) {
    // u = Rᵀ e_z, a = asin(u_y), b = atan2(−u_x, u_z); ψ from R·(Rx(a)Ry(b))ᵀ   (§5.3)
    const Eigen::Matrix3d rotation = pose.rotation.toRotationMatrix();
    const Eigen::Vector3d u = rotation.transpose() * Eigen::Vector3d::UnitZ();
    ReducedPose reduced;
    reduced.a = std::asin(std::clamp(u.y(), -1.0, 1.0));
    reduced.b = std::atan2(-u.x(), u.z());
    const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(reduced.a, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(reduced.b, Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    const Eigen::Matrix3d spin = rotation * tilt.transpose();
    const double angle = std::atan2(spin(1, 0), spin(0, 0));
    const Eigen::Vector3d local = rotationAboutZ(-angle) * pose.translation;
    reduced.tx = local.x();
    reduced.ty = local.y();
    if (psi) {
        *psi = angle;
    }
    if (tz) {
        *tz = pose.translation.z();
    }
    return reduced;
}

SegmentPose fixGauge(const SegmentPose& pose, const SegmentShape& shape,
                     const CreasePattern& pattern) {
    // Area-weighted centroid of the posed mesh, faces fan-triangulated (not the vertex centroid:
    // the vertices are unevenly spread and it rotates the flat state by ~1°).
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    double area = 0.0;
    for (const Face& face : shape.faces) {
        const Eigen::Vector3d a = pose.apply(shape.vertices3d[shape.vertices(face)[0]]);
        for (std::size_t k = 1; k + 1 < shape.vertices(face).size(); ++k) {
            const Eigen::Vector3d b = pose.apply(shape.vertices3d[shape.vertices(face)[k]]);
            const Eigen::Vector3d c = pose.apply(shape.vertices3d[shape.vertices(face)[k + 1]]);
            const double triangleArea = 0.5 * (b - a).cross(c - a).norm();
            weighted += triangleArea * (a + b + c) / 3.0;
            area += triangleArea;
        }
    }
    SegmentPose fixed = pose;
    if (area > 0.0) {
        const Eigen::Vector2d flat = pattern.areaCentroid();
        const double target = std::atan2(flat.y(), flat.x());
        const double current = std::atan2(weighted.y(), weighted.x());
        const Eigen::Matrix3d spin = rotationAboutZ(target - current);
        fixed.rotation = Eigen::Quaterniond(spin * pose.rotation.toRotationMatrix()).normalized();
        fixed.translation = spin * pose.translation;
    }
    fixed.translation.z() -= fixed.apply(shape.vertices3d[0]).z();
    return fixed;
}

Eigen::Isometry3d segmentCopyTransform(const SegmentPose& pose, int copy, int segmentCount) {
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    transform.linear() = pose.rotation.toRotationMatrix();
    transform.translation() = pose.translation;
    Eigen::Isometry3d spin = Eigen::Isometry3d::Identity();
    spin.linear() = rotationAboutZ(2.0 * std::numbers::pi * copy / segmentCount);
    return spin * transform;
}

Eigen::Quaterniond slerpShortest(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to,
                                 double u) {
    Eigen::Vector4d q0 = from.coeffs(), q1 = to.coeffs();
    if (q0.dot(q1) < 0.0) {
        q1 = -q1;
    }
    // The half angle from chord lengths: accurate also for nearly equal rotations, where acos of
    // the dot product loses half the digits. MATH.md §6.2 switches to normalised lerp below
    // cos θ = 0.9995, which is not constant-speed (5e-5 relative at 0.04 rad); here lerp is
    // used only once sin θ is too small to divide by, where the two agree to O(θ²) < 1e-12.
    const double theta = 2.0 * std::atan2((q1 - q0).norm(), (q1 + q0).norm());
    Eigen::Vector4d q;
    if (std::sin(theta) < 1e-6) {
        q = ((1.0 - u) * q0 + u * q1).normalized();
    } else {
        q = (std::sin((1.0 - u) * theta) * q0 + std::sin(u * theta) * q1) / std::sin(theta);
    }
    Eigen::Quaterniond result;
    result.coeffs() = q;
    return result.normalized();
}

}  // namespace rotafold
