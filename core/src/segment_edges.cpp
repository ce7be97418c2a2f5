#include "rotafold/segment_edges.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "rotafold/boundary_fold.h"

namespace rotafold {

std::vector<SegmentEdge> segmentEdges(const SegmentShape& shape, const CreasePattern& pattern,
                                      const SegmentPose& pose) {
    // Every face's sides as (lower vertex, upper vertex, face, runs lower → upper), sorted by
    // vertex pair and then by face: each edge's sides side by side, the edges in the order of
    // their vertex pairs. (A map of vectors did the same with an allocation per edge, most of
    // the function's time: 0.1 ms per frame at n = 161, and the views ask at every drag event.)
    struct FaceSide {
        int lower, upper, face;
        bool forward;
    };
    std::vector<FaceSide> sides;
    for (std::size_t f = 0; f < shape.faces.size(); ++f) {
        const auto v = shape.vertices(shape.faces[f]);
        for (std::size_t j = 0; j < v.size(); ++j) {
            const int a = v[j], b = v[(j + 1) % v.size()];
            sides.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), a < b});
        }
    }
    std::sort(sides.begin(), sides.end(), [](const FaceSide& p, const FaceSide& q) {
        return std::tie(p.lower, p.upper, p.face) < std::tie(q.lower, q.upper, q.face);
    });
    const int n = shape.creaseSampleCount;
    const BoundaryFoldAngles boundaryFold(shape, pose, pattern.segmentCount());
    std::vector<SegmentEdge> edges;
    edges.reserve(sides.size() / 2 + 1);
    for (std::size_t first = 0; first < sides.size();) {
        std::size_t last = first + 1;
        while (last < sides.size() && sides[last].lower == sides[first].lower &&
               sides[last].upper == sides[first].upper) {
            ++last;
        }
        const FaceSide* faces = &sides[first];
        const std::size_t faceCount = last - first;
        first = last;
        SegmentEdge edge;
        const bool forward = faces[0].forward;
        edge.a = forward ? faces[0].lower : faces[0].upper;
        edge.b = forward ? faces[0].upper : faces[0].lower;
        if (faceCount == 1) {
            const Eigen::Vector2d middle =
                0.5 * (shape.vertices2d[edge.a] + shape.vertices2d[edge.b]);
            const LoopLabel label = pattern.nearestOutlinePart(middle);
            if (label == LoopLabel::Edge) {
                edge.kind = EdgeKind::PaperEdge;
            } else {
                edge.kind = EdgeKind::BoundaryCrease;
                edge.outlinePart = label;
                const bool left = label == LoopLabel::LeftBoundary;
                const double u = 0.5 * (pattern.boundaryArcLength(shape.vertexSigma[edge.a], left) +
                                        pattern.boundaryArcLength(shape.vertexSigma[edge.b], left));
                edge.foldAngle = boundaryFold.at(std::max(u, 0.0));
            }
        } else if (faces[0].lower < n && faces[0].upper == faces[0].lower + 1) {
            edge.kind = EdgeKind::CentralCrease;
            // The face that runs a→b is on the left of the edge (MATH.md §1.6 sign).
            const Face* leftFace = nullptr;
            const Face* rightFace = nullptr;
            for (std::size_t k = 0; k < faceCount; ++k) {
                (faces[k].forward == forward ? leftFace : rightFace) = &shape.faces[faces[k].face];
            }
            if (leftFace && rightFace) {
                const Eigen::Vector3d nL = faceNormal(shape, *leftFace);
                const Eigen::Vector3d nR = faceNormal(shape, *rightFace);
                const Eigen::Vector3d e =
                    (shape.vertices3d[edge.b] - shape.vertices3d[edge.a]).normalized();
                edge.foldAngle = std::atan2(nR.cross(nL).dot(e), nL.dot(nR));
            }
        }
        edges.push_back(edge);
    }
    return edges;
}

}  // namespace rotafold
