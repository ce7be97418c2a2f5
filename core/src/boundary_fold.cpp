#include "rotafold/boundary_fold.h"

#include <algorithm>
#include <cmath>

namespace rotafold {

namespace {

// The face that has the boundary-crease edge containing flat arc length u, and that edge's ends.
const Face* faceAlong(const SegmentShape& shape, const BoundaryCrease& crease, double u, int& from,
                      int& to) {
    if (crease.vertices.size() < 2) {
        return nullptr;
    }
    const auto it = std::upper_bound(crease.arcLength.begin(), crease.arcLength.end(), u);
    const auto k =
        std::clamp<std::ptrdiff_t>(it - crease.arcLength.begin() - 1, 0,
                                   static_cast<std::ptrdiff_t>(crease.vertices.size()) - 2);
    from = crease.vertices[k];
    to = crease.vertices[k + 1];
    for (const Face& face : shape.faces) {
        const auto& v = face.vertices;
        for (std::size_t j = 0; j < v.size(); ++j) {
            const int a = v[j], b = v[(j + 1) % v.size()];
            if ((a == from && b == to) || (a == to && b == from)) {
                return &face;
            }
        }
    }
    return nullptr;
}

}  // namespace

double boundaryFoldAngle(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                         double u) {
    int ownFrom = 0, ownTo = 0, otherFrom = 0, otherTo = 0;
    const Face* own = faceAlong(shape, shape.leftBoundary, u, ownFrom, ownTo);
    const Face* other = faceAlong(shape, shape.rightBoundary, u, otherFrom, otherTo);
    if (!own || !other) {
        return 0.0;
    }
    const Eigen::Isometry3d self = segmentCopyTransform(pose, 0, segmentCount);
    const Eigen::Isometry3d neighbour = segmentCopyTransform(pose, 1, segmentCount);
    // Going outwards along B+, segment 1 lies on the left and segment 0 on the right.
    const Eigen::Vector3d nRight = self.linear() * faceNormal(shape, *own);
    const Eigen::Vector3d nLeft = neighbour.linear() * faceNormal(shape, *other);
    Eigen::Vector3d edge = self.linear() * (shape.vertices3d[ownTo] - shape.vertices3d[ownFrom]);
    edge += neighbour.linear() * (shape.vertices3d[otherTo] - shape.vertices3d[otherFrom]);
    edge.normalize();
    return std::atan2(nRight.cross(nLeft).dot(edge), nLeft.dot(nRight));
}

}  // namespace rotafold
