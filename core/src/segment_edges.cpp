#include "rotafold/segment_edges.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "rotafold/boundary_fold.h"

namespace rotafold {

std::vector<SegmentEdge> segmentEdges(const SegmentShape& shape, const CreasePattern& pattern,
                                      const SegmentPose& pose) {
    std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> faceOfEdge;  // face, forward
    for (std::size_t f = 0; f < shape.faces.size(); ++f) {
        const auto v = shape.vertices(shape.faces[f]);
        for (std::size_t j = 0; j < v.size(); ++j) {
            const int a = v[j], b = v[(j + 1) % v.size()];
            faceOfEdge[{std::min(a, b), std::max(a, b)}].emplace_back(static_cast<int>(f), a < b);
        }
    }
    const int n = shape.creaseSampleCount;
    const BoundaryFoldAngles boundaryFold(shape, pose, pattern.segmentCount());
    std::vector<SegmentEdge> edges;
    edges.reserve(faceOfEdge.size());
    for (const auto& [key, faces] : faceOfEdge) {
        SegmentEdge edge;
        const bool forward = faces.front().second;
        edge.a = forward ? key.first : key.second;
        edge.b = forward ? key.second : key.first;
        if (faces.size() == 1) {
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
        } else if (key.first < n && key.second == key.first + 1) {
            edge.kind = EdgeKind::CentralCrease;
            // The face that runs a→b is on the left of the edge (MATH.md §1.6 sign).
            const Face* leftFace = nullptr;
            const Face* rightFace = nullptr;
            for (const auto& [f, isForward] : faces) {
                (isForward == forward ? leftFace : rightFace) = &shape.faces[f];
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
