#include "rotafold/gap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotafold/error.h"

namespace rotafold {

double pointToPolylineDistance(const Eigen::Vector3d& p,
                               const std::vector<Eigen::Vector3d>& points) {
    ROTAFOLD_ASSERT(!points.empty(), "distance to an empty polyline");
    double best = (p - points.front()).squaredNorm();
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const Eigen::Vector3d& a = points[k];
        const Eigen::Vector3d e = points[k + 1] - a;
        const double lengthSquared = e.squaredNorm();
        const double t =
            lengthSquared > 0.0 ? std::clamp((p - a).dot(e) / lengthSquared, 0.0, 1.0) : 0.0;
        best = std::min(best, (a + t * e - p).squaredNorm());
    }
    return std::sqrt(best);
}

GapMetrics measureGap(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                      int samples) {
    ROTAFOLD_ASSERT(samples >= 2, "the gap needs at least two samples");
    ROTAFOLD_ASSERT(!shape.leftBoundary.points.empty() && !shape.rightBoundary.points.empty(),
                    "a boundary crease of the segment is empty");
    // B− of the neighbouring segment: Rz(2π/N)·P(B−).
    const Eigen::Isometry3d neighbour = segmentCopyTransform(pose, 1, segmentCount);
    std::vector<Eigen::Vector3d> target;
    target.reserve(shape.rightBoundary.points.size());
    for (const Eigen::Vector3d& p : shape.rightBoundary.points) {
        target.push_back(neighbour * p);
    }
    GapMetrics gap;
    gap.arcLength.resize(samples);
    gap.distance.resize(samples);
    const double length = shape.leftBoundary.arcLength.back();
    double sum = 0.0, sumSquares = 0.0;
    for (int k = 0; k < samples; ++k) {
        const double u = length * k / (samples - 1);
        const double d = pointToPolylineDistance(pose.apply(shape.leftBoundary.pointAt(u)), target);
        gap.arcLength[k] = u;
        gap.distance[k] = d;
        sum += d;
        sumSquares += d * d;
        gap.max = std::max(gap.max, d);
    }
    gap.mean = sum / samples;
    gap.rms = std::sqrt(sumSquares / samples);
    return gap;
}

}  // namespace rotafold
