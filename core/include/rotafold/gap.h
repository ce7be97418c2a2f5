#pragma once
// The connectivity (gap) metric between neighbouring segments (math.md §5.2): samples on B+ of
// segment 0, distance to B− of segment 1 as a polyline.

#include <Eigen/Core>
#include <vector>

#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

struct GapMetrics {
    double mean = 0.0, max = 0.0, rms = 0.0;  // [mm]
    std::vector<double> arcLength;            // u_k of each sample [mm]
    std::vector<double> distance;             // per sample [mm]
};

// Distance from p to the polyline through `points` (projection clamped to each segment).
double pointToPolylineDistance(const Eigen::Vector3d& p,
                               const std::vector<Eigen::Vector3d>& points);

// The paper's metric, with K = `samples` points uniform in flat arc length, both ends included.
GapMetrics measureGap(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                      int samples);

}  // namespace rotafold
