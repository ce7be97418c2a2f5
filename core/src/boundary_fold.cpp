#include "rotafold/boundary_fold.h"

#include <algorithm>
#include <cmath>

namespace rotafold {

BoundaryFoldAngles::BoundaryFoldAngles(const SegmentShape& shape, const SegmentPose& pose,
                                       int segmentCount)
    : m_shape(shape),
      m_self(segmentCopyTransform(pose, 0, segmentCount)),
      m_neighbour(segmentCopyTransform(pose, 1, segmentCount)) {
    for (const Face& face : shape.faces) {
        const auto v = shape.vertices(face);
        for (std::size_t j = 0; j < v.size(); ++j) {
            const int a = v[j], b = v[(j + 1) % v.size()];
            m_faceOfEdge.emplace(std::pair{std::min(a, b), std::max(a, b)}, &face);
        }
    }
}

const Face* BoundaryFoldAngles::faceAlong(const BoundaryCrease& crease, double u, int& from,
                                          int& to) const {
    if (crease.vertices.size() < 2) {
        return nullptr;
    }
    const auto it = std::upper_bound(crease.arcLength.begin(), crease.arcLength.end(), u);
    const auto k =
        std::clamp<std::ptrdiff_t>(it - crease.arcLength.begin() - 1, 0,
                                   static_cast<std::ptrdiff_t>(crease.vertices.size()) - 2);
    from = crease.vertices[k];
    to = crease.vertices[k + 1];
    const auto face = m_faceOfEdge.find({std::min(from, to), std::max(from, to)});
    return face == m_faceOfEdge.end() ? nullptr : face->second;
}

double BoundaryFoldAngles::at(double u) const {
    int ownFrom = 0, ownTo = 0, otherFrom = 0, otherTo = 0;
    const Face* own = faceAlong(m_shape.leftBoundary, u, ownFrom, ownTo);
    const Face* other = faceAlong(m_shape.rightBoundary, u, otherFrom, otherTo);
    if (!own || !other) {
        return 0.0;
    }
    // Going outwards along B+, segment 1 lies on the left and segment 0 on the right.
    const Eigen::Vector3d nRight = m_self.linear() * faceNormal(m_shape, *own);
    const Eigen::Vector3d nLeft = m_neighbour.linear() * faceNormal(m_shape, *other);
    Eigen::Vector3d edge =
        m_self.linear() * (m_shape.vertices3d[ownTo] - m_shape.vertices3d[ownFrom]);
    edge += m_neighbour.linear() * (m_shape.vertices3d[otherTo] - m_shape.vertices3d[otherFrom]);
    edge.normalize();
    return std::atan2(nRight.cross(nLeft).dot(edge), nLeft.dot(nRight));
}

double boundaryFoldAngle(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                         double u) {
    return BoundaryFoldAngles(shape, pose, segmentCount).at(u);
}

}  // namespace rotafold
