// SegmentShape's own methods and the helpers that read a built shape (segment_shape.h).
#include "rotafold/segment_shape.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "rotafold/error.h"

namespace rotafold {

void SegmentShape::clearMesh() {
    vertices2d.clear();
    vertices3d.clear();
    vertexKinds.clear();
    vertexSigma.clear();
    faces.clear();
    faceVertexIndices.clear();
    for (BoundaryCrease* crease : {&leftBoundary, &rightBoundary}) {
        crease->arcLength.clear();
        crease->vertices.clear();
        crease->points.clear();
    }
    foldInfeasible = false;
}

void SegmentShape::clear() {
    clearMesh();
    creaseSampleCount = 0;
    for (auto* list : {&arcLength, &foldAngle, &torsion, &curvature2d, &foldAngleMidpoint}) {
        list->clear();
    }
    frames.clear();
    surfaceNormalLeft.clear();
    surfaceNormalRight.clear();
    rulingsLeft.clear();
    rulingsRight.clear();
}

int SegmentShape::tangentRulingCount() const {
    int count = 0;
    for (const auto* list : {&rulingsLeft, &rulingsRight}) {
        for (const Ruling& ruling : *list) {
            count += (ruling.tangent && ruling.length > 0.0) ? 1 : 0;
        }
    }
    return count;
}

Eigen::Vector3d BoundaryCrease::pointAt(double u) const {
    ROTAFOLD_ASSERT(!points.empty(), "empty boundary crease");
    if (points.size() == 1 || u <= arcLength.front()) {
        return points.front();
    }
    if (u >= arcLength.back()) {
        return points.back();
    }
    const auto it = std::upper_bound(arcLength.begin(), arcLength.end(), u);
    const auto k = static_cast<std::size_t>(it - arcLength.begin()) - 1;
    const double t = (u - arcLength[k]) / (arcLength[k + 1] - arcLength[k]);
    return (1.0 - t) * points[k] + t * points[k + 1];
}

Eigen::Vector3d faceNormal(const SegmentShape& shape, const Face& face) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    const auto vertices = shape.vertices(face);
    const auto count = vertices.size();
    for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Vector3d& a = shape.vertices3d[vertices[k]];
        const Eigen::Vector3d& b = shape.vertices3d[vertices[(k + 1) % count]];
        normal += a.cross(b);
    }
    const double norm = normal.norm();
    return norm > 0.0 ? Eigen::Vector3d(normal / norm) : Eigen::Vector3d::UnitZ();
}

Triangulation triangulate(const SegmentShape& shape) {
    Triangulation result;
    result.triangles.reserve(shape.faces.size() * 2);
    result.faceOfTriangle.reserve(shape.faces.size() * 2);
    for (std::size_t f = 0; f < shape.faces.size(); ++f) {
        const auto v = shape.vertices(shape.faces[f]);
        const auto face = static_cast<int>(f);
        if (v.size() == 4) {
            const double d02 = (shape.vertices3d[v[0]] - shape.vertices3d[v[2]]).squaredNorm();
            const double d13 = (shape.vertices3d[v[1]] - shape.vertices3d[v[3]]).squaredNorm();
            if (d02 <= d13) {
                result.triangles.emplace_back(v[0], v[1], v[2]);
                result.triangles.emplace_back(v[0], v[2], v[3]);
            } else {
                result.triangles.emplace_back(v[0], v[1], v[3]);
                result.triangles.emplace_back(v[1], v[2], v[3]);
            }
            result.faceOfTriangle.push_back(face);
            result.faceOfTriangle.push_back(face);
            continue;
        }
        for (std::size_t k = 1; k + 1 < v.size(); ++k) {
            result.triangles.emplace_back(v[0], v[k], v[k + 1]);
            result.faceOfTriangle.push_back(face);
        }
    }
    return result;
}

}  // namespace rotafold
