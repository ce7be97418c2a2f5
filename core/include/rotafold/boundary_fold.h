#pragma once
// Fold angle across a boundary crease between segment 0 and its neighbour (MATH.md §5.4's ρ_b).

#include <map>
#include <utility>

#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

// Signed dihedral across B+ of segment 0 between its own face and the face of segment 1 on the
// other side (which meets it along that segment's B−), with the central crease's sign convention
// (ρ > 0 valley from the front). Builds its edge lookup once; queries are O(log n).
class BoundaryFoldAngles {
public:
    BoundaryFoldAngles(const SegmentShape& shape, const SegmentPose& pose, int segmentCount);
    // At flat arc length u along the boundary crease [rad]; 0 where no face is found.
    double at(double u) const;

private:
    const Face* faceAlong(const BoundaryCrease& crease, double u, int& from, int& to) const;

    const SegmentShape& m_shape;
    Eigen::Isometry3d m_self;
    Eigen::Isometry3d m_neighbour;
    std::map<std::pair<int, int>, const Face*> m_faceOfEdge;
};

// One query; for many, construct BoundaryFoldAngles once.
double boundaryFoldAngle(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                         double u);

}  // namespace rotafold
