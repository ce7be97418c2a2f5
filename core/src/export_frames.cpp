#include "rotafold/export_frames.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rotafold/boundary_fold.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/motion.h"

namespace rotafold {

namespace {
double signOf(double x, double fallback) {
    return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : fallback);
}
}  // namespace

std::vector<ExportedFrame> collectExportFrames(const Project& project,
                                               const ExportOptions& options) {
    project.validate();
    if (options.keyFrames.empty() && options.frames.empty()) {
        throw InvalidInputError("nothing to export: no frame selected");
    }
    std::vector<ExportedFrame> exported;
    if (!options.frames.empty()) {
        for (int f : options.frames) {
            if (f < 0 || f >= project.motion.frameCount) {
                throw InvalidInputError("frame " + std::to_string(f) +
                                        " is not in the motion (frames 0 to " +
                                        std::to_string(project.motion.frameCount - 1) + ")");
            }
        }
        MotionEvaluationOptions evaluation;
        evaluation.sampling = options.sampling;
        evaluation.measureCollisions = false;
        evaluation.onlyFrames = options.frames;
        MotionEvaluator evaluator;
        if (evaluator.evaluate(project, evaluation, options.cancel, options.progress).cancelled) {
            throw CancelledError();
        }
        for (int f : options.frames) {
            const FrameResult& result = evaluator.frames()[f];
            const int key = result.state.keyIndex;
            exported.push_back(
                {key >= 0 ? project.keyFrames[key].name : "frame " + std::to_string(f), key, f,
                 result.state.fold, result.pose, result.evaluation.shape});
        }
        return exported;
    }
    const SegmentBuilder builder = makeBuilder(project, options.sampling);
    for (int index : options.keyFrames) {
        if (index < 0 || index >= static_cast<int>(project.keyFrames.size())) {
            throw InvalidInputError("key frame " + std::to_string(index) +
                                    " does not exist (the project has " +
                                    std::to_string(project.keyFrames.size()) + ")");
        }
        if (options.cancel && options.cancel->load()) {
            throw CancelledError();
        }
        const KeyFrame& key = project.keyFrames[index];
        exported.push_back({key.name, index, key.frame, key.fold, key.pose,
                            buildKeyFrame(builder, project, index)});
        if (options.progress) {
            options.progress(static_cast<int>(exported.size()),
                             static_cast<int>(options.keyFrames.size()));
        }
    }
    return exported;
}

const char* meshLayoutName(MeshLayout layout) {
    return layout == MeshLayout::Sheet ? "sheet" : "pieces";
}

MeshLayout meshLayoutFromName(const std::string& name) {
    if (name == "sheet") {
        return MeshLayout::Sheet;
    }
    if (name == "pieces") {
        return MeshLayout::Pieces;
    }
    throw InvalidInputError("unknown mesh layout '" + name + "' (use sheet or pieces)");
}

SheetExport sheetExport(const SegmentBuilder& builder, const std::vector<ExportedFrame>& frames,
                        const SheetMeshOptions& options, SheetReport* report,
                        const std::atomic<bool>* cancel) {
    std::vector<const SegmentShape*> shapes;
    for (const ExportedFrame& frame : frames) {
        shapes.push_back(&frame.shape);
    }
    SheetExport result{sheetMeshForFrames(builder, options, shapes, cancel), {}};
    for (const ExportedFrame& frame : frames) {
        if (cancel && cancel->load()) {
            throw CancelledError();
        }
        result.placements.push_back(placeSheet(result.sheet, frame.shape, frame.pose));
    }
    if (report) {
        report->vertices = result.sheet.vertexCount();
        report->triangles = static_cast<int>(result.sheet.triangles.size());
        // Away from the seam the pose moves the sheet rigidly: the refinement's own measure of
        // these frames is their isometry error.
        report->isometryError = result.sheet.refinedIsometryError;
        report->seamError = 0.0;
        for (const SheetPlacement& placement : result.placements) {
            report->seamError = std::max(report->seamError, placement.seamError);
        }
    }
    return result;
}

namespace {
Eigen::Vector3d triangleNormal(const std::vector<Eigen::Vector3d>& points,
                               const Eigen::Vector3i& t) {
    const Eigen::Vector3d cross = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    const double norm = cross.norm();
    return norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::UnitZ();
}
}  // namespace

SheetMesh sheetMeshOf(const SheetTriangulation& sheet, const SheetPlacement& placement) {
    SheetMesh mesh;
    mesh.segmentCount = sheet.segmentCount;
    mesh.verticesPerSegment = 0;
    mesh.flat = sheet.flat;
    mesh.folded = placement.vertices;
    mesh.vertexSegment = sheet.vertexSegment;
    mesh.edges = sheet.edges;
    mesh.edgeKinds = sheet.edgeKinds;
    mesh.edgeFoldAngles = placement.edgeFoldAngles;
    for (std::size_t t = 0; t < sheet.triangles.size(); ++t) {
        const Eigen::Vector3i& tri = sheet.triangles[t];
        mesh.faces.push_back({tri[0], tri[1], tri[2]});
        mesh.faceSegment.push_back(sheet.triangleSegment[t]);
        mesh.faceNormals.push_back(triangleNormal(placement.vertices, tri));
        mesh.triangles.push_back(tri);
        mesh.triangleFace.push_back(static_cast<int>(t));
    }
    return mesh;
}

SheetMesh solidMeshOf(const SheetTriangulation& sheet, const SolidMesh& solid) {
    // The solid's front layer is the sheet's vertices, its back layer the same again.
    const auto count = static_cast<std::size_t>(sheet.vertexCount());
    SheetMesh mesh;
    mesh.segmentCount = sheet.segmentCount;
    mesh.verticesPerSegment = 0;
    mesh.folded = solid.vertices;
    for (std::size_t v = 0; v < solid.vertices.size(); ++v) {
        mesh.flat.push_back(sheet.flat[v % count]);
        mesh.vertexSegment.push_back(sheet.vertexSegment[v % count]);
    }
    for (std::size_t t = 0; t < solid.triangles.size(); ++t) {
        const Eigen::Vector3i& tri = solid.triangles[t];
        mesh.faces.push_back({tri[0], tri[1], tri[2]});
        mesh.faceSegment.push_back(mesh.vertexSegment[tri[0]]);
        mesh.faceNormals.push_back(triangleNormal(solid.vertices, tri));
        mesh.triangles.push_back(tri);
        mesh.triangleFace.push_back(static_cast<int>(t));
    }
    return mesh;
}

SheetMesh sheetMesh(const SegmentShape& shape, const CreasePattern& pattern,
                    const SegmentPose& pose) {
    const int segments = pattern.segmentCount();
    const auto perSegment = static_cast<int>(shape.vertices2d.size());
    const std::vector<SegmentEdge> edges = segmentEdges(shape, pattern, pose);
    const Triangulation triangulation = triangulate(shape);
    SheetMesh mesh;
    mesh.segmentCount = segments;
    mesh.verticesPerSegment = perSegment;
    for (int k = 0; k < segments; ++k) {
        const double angle = pattern.segmentAngle() * k;
        const Eigen::Matrix2d spin = Eigen::Rotation2Dd(angle).toRotationMatrix();
        const Eigen::Isometry3d transform = segmentCopyTransform(pose, k, segments);
        for (int v = 0; v < perSegment; ++v) {
            mesh.flat.push_back(spin * shape.vertices2d[v]);
            mesh.folded.push_back(transform * shape.vertices3d[v]);
            mesh.vertexSegment.push_back(k);
        }
        const int offset = k * perSegment;
        for (const Face& face : shape.faces) {
            std::vector<int> indices;
            indices.reserve(face.vertexCount);
            for (int v : shape.vertices(face)) {
                indices.push_back(v + offset);
            }
            mesh.faces.push_back(std::move(indices));
            mesh.faceSegment.push_back(k);
            mesh.faceNormals.push_back(transform.linear() * faceNormal(shape, face));
        }
        const auto faceOffset = static_cast<int>(k * shape.faces.size());
        for (std::size_t t = 0; t < triangulation.triangles.size(); ++t) {
            mesh.triangles.push_back(triangulation.triangles[t].array() + offset);
            mesh.triangleFace.push_back(triangulation.faceOfTriangle[t] + faceOffset);
        }
        for (const SegmentEdge& edge : edges) {
            mesh.edges.push_back({edge.a + offset, edge.b + offset});
            mesh.edgeKinds.push_back(edge.kind);
            mesh.edgeFoldAngles.push_back(edge.foldAngle);
        }
    }
    return mesh;
}

CreaseAssignment creaseAssignment(const Project& project, const SegmentBuilder& builder) {
    constexpr double kDegrees = 180.0 / std::numbers::pi;
    CreaseAssignment result;
    const int last = static_cast<int>(project.keyFrames.size()) - 1;
    double central = 0.0;
    for (double rho : project.keyFrames[last].fold.foldAngle) {
        central += rho;
    }
    result.centralSign = signOf(central, 1.0);
    double boundary = 0.0;
    const double middle = 0.5 * project.pattern.boundaryLength;
    for (int k = 0; k <= last && boundary == 0.0; ++k) {
        const SegmentShape shape = buildKeyFrame(builder, project, k);
        const double fold = boundaryFoldAngle(shape, project.keyFrames[k].pose,
                                              builder.pattern().segmentCount(), middle);
        if (std::abs(fold) * kDegrees > 1.0 && std::abs(fold) * kDegrees < 150.0) {
            boundary = signOf(fold, -1.0);
        }
    }
    result.boundarySign = boundary != 0.0 ? boundary : -result.centralSign;
    return result;
}

double assignedFoldAngle(EdgeKind kind, double foldAngle, const CreaseAssignment& assignment) {
    if (kind == EdgeKind::PaperEdge || kind == EdgeKind::Ruling) {
        return 0.0;
    }
    const double expected =
        kind == EdgeKind::CentralCrease ? assignment.centralSign : assignment.boundarySign;
    if (foldAngle * expected < 0.0 && std::abs(foldAngle) > 0.5 * std::numbers::pi) {
        return std::numbers::pi * expected;  // wrapped: the crease is folded flat (±180°)
    }
    return foldAngle;
}

}  // namespace rotafold
