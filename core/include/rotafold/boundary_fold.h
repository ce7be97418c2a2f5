#pragma once
// Fold angle across a boundary crease between segment 0 and its neighbour (math.md §5.4's ρ_b).

#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

// Signed dihedral across B+ of segment 0 at flat arc length u, between its own face and the
// face of segment 1 on the other side (which meets it along that segment's B−); the same sign
// convention as the central crease (ρ > 0 valley from the front). 0 where no face is found.
double boundaryFoldAngle(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                         double u);

}  // namespace rotafold
