#include "rotafold/mesh_export.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "rotafold/boundary_fold.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/motion.h"
#include "rotafold/segment_edges.h"

namespace rotafold {

namespace {

// ordered_json keeps FOLD's keys in a readable order: file_ first, then frame_, then arrays.
using json = nlohmann::ordered_json;
constexpr double kDegrees = 180.0 / std::numbers::pi;

struct FrameMesh {
    std::vector<std::vector<int>> faces;  // whole sheet, segment-major
    std::vector<std::array<int, 2>> edges;
    std::vector<EdgeKind> edgeKinds;
    std::vector<double> edgeFoldAngles;  // [rad]
    std::vector<Eigen::Vector2d> flat;
    std::vector<Eigen::Vector3d> folded;
    std::vector<int> vertexSegment;
};

FrameMesh sheetMesh(const SegmentShape& shape, const CreasePattern& pattern,
                    const SegmentPose& pose) {
    const int segments = pattern.segmentCount();
    const auto perSegment = static_cast<int>(shape.vertices2d.size());
    const std::vector<SegmentEdge> edges = segmentEdges(shape, pattern, pose);
    FrameMesh mesh;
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
        }
        for (const SegmentEdge& edge : edges) {
            mesh.edges.push_back({edge.a + offset, edge.b + offset});
            mesh.edgeKinds.push_back(edge.kind);
            mesh.edgeFoldAngles.push_back(edge.foldAngle);
        }
    }
    return mesh;
}

json coordinates2d(const std::vector<Eigen::Vector2d>& points) {
    json array = json::array();
    for (const Eigen::Vector2d& p : points) {
        array.push_back({p.x(), p.y()});
    }
    return array;
}

json coordinates3d(const std::vector<Eigen::Vector3d>& points) {
    json array = json::array();
    for (const Eigen::Vector3d& p : points) {
        array.push_back({p.x(), p.y(), p.z()});
    }
    return array;
}

// Assignments and fold angles [deg] with consistent signs: valley +, mountain −. The two signs
// give each crease kind its assignment where the angle does not decide it (flat, or wrapped
// past ±180° by a small penetration between segments).
void assignEdges(const FrameMesh& mesh, double centralSign, double boundarySign, json& assignment,
                 json& foldAngle) {
    assignment = json::array();
    foldAngle = json::array();
    for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
        const EdgeKind kind = mesh.edgeKinds[e];
        if (kind == EdgeKind::PaperEdge || kind == EdgeKind::Ruling) {
            assignment.push_back(kind == EdgeKind::PaperEdge ? "B" : "F");
            foldAngle.push_back(0.0);
            continue;
        }
        const double expected = kind == EdgeKind::CentralCrease ? centralSign : boundarySign;
        double degrees = mesh.edgeFoldAngles[e] * kDegrees;
        if (degrees * expected < 0.0 && std::abs(degrees) > 90.0) {
            degrees = 180.0 * expected;  // wrapped: the crease is folded flat (±180°)
        }
        const double sign = degrees != 0.0 ? (degrees > 0.0 ? 1.0 : -1.0) : expected;
        assignment.push_back(sign > 0.0 ? "V" : "M");
        foldAngle.push_back(degrees);
    }
}

double signOf(double x, double fallback) {
    return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : fallback);
}

}  // namespace

std::string exportFold(const Project& project, const ExportOptions& options) {
    project.validate();
    if (options.keyFrames.empty() && options.frames.empty()) {
        throw InvalidInputError("nothing to export: no frame selected");
    }
    const SegmentBuilder builder = makeBuilder(project, options.sampling);
    // What each exported frame is: a key frame as stored, or a frame of the evaluated motion
    // (interpolated, its pose re-optimised when the project says so).
    struct Exported {
        std::string title;
        int keyIndex = -1;
        int frame = 0;
        FoldParameters fold;
        SegmentPose pose;
        SegmentShape shape;
    };
    std::vector<Exported> exported;
    if (!options.frames.empty()) {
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
    } else {
        for (int index : options.keyFrames) {
            const KeyFrame& key = project.keyFrames.at(index);
            exported.push_back({key.name, index, key.frame, key.fold, key.pose,
                                buildKeyFrame(builder, project, index)});
        }
    }
    const CreasePattern& pattern = builder.pattern();
    const int last = static_cast<int>(project.keyFrames.size()) - 1;

    // Mountain/valley of each crease from the motion: the central crease by the final fold, the
    // boundary creases by the first key frame where they are clearly folded but not flat-folded.
    double centralSign = 0.0;
    for (double rho : project.keyFrames[last].fold.foldAngle) {
        centralSign += rho;
    }
    centralSign = signOf(centralSign, 1.0);
    double boundarySign = 0.0;
    const double middle = 0.5 * project.pattern.boundaryLength;
    for (int k = 0; k <= last && boundarySign == 0.0; ++k) {
        const SegmentShape shape = buildKeyFrame(builder, project, k);
        const double fold =
            boundaryFoldAngle(shape, project.keyFrames[k].pose, pattern.segmentCount(), middle);
        if (std::abs(fold) * kDegrees > 1.0 && std::abs(fold) * kDegrees < 150.0) {
            boundarySign = signOf(fold, -1.0);
        }
    }
    if (boundarySign == 0.0) {
        boundarySign = -centralSign;
    }

    std::vector<FrameMesh> meshes;
    for (const Exported& frame : exported) {
        meshes.push_back(sheetMesh(frame.shape, pattern, frame.pose));
    }
    // The crease pattern is meshed as the last exported frame (the folded target).
    const FrameMesh& top = meshes.back();
    json root;
    root["file_spec"] = 1.2;
    root["file_creator"] = options.creator;
    root["file_title"] = project.title;
    root["file_classes"] = json::array({exported.size() > 1 ? "animation" : "singleModel"});
    root["frame_title"] = "crease pattern";
    root["frame_classes"] = json::array({"creasePattern"});
    root["frame_attributes"] = json::array({"2D"});
    root["frame_unit"] = "mm";
    root["vertices_coords"] = coordinates2d(top.flat);
    root["faces_vertices"] = top.faces;
    root["edges_vertices"] = top.edges;
    json assignment, foldAngle;
    assignEdges(top, centralSign, boundarySign, assignment, foldAngle);
    root["edges_assignment"] = assignment;
    root["edges_foldAngle"] = foldAngle;
    root["rotafold:vertices_segment"] = top.vertexSegment;
    root["rotafold:segments"] = project.pattern.segmentCount;

    json frames = json::array();
    for (std::size_t f = 0; f < meshes.size(); ++f) {
        const FrameMesh& mesh = meshes[f];
        const Exported& key = exported[f];
        json frame;
        frame["frame_title"] = key.title;
        frame["frame_inherit"] = true;
        frame["frame_parent"] = 0;
        frame["frame_classes"] = json::array({"foldedForm"});
        frame["frame_attributes"] = json::array({"3D"});
        frame["vertices_coords"] = coordinates3d(mesh.folded);
        if (mesh.faces != top.faces || mesh.edges != top.edges) {
            // Rulings end elsewhere in this frame, so its mesh has its own vertices and faces.
            frame["faces_vertices"] = mesh.faces;
            frame["edges_vertices"] = mesh.edges;
            frame["rotafold:vertices_flatCoords"] = coordinates2d(mesh.flat);
            frame["rotafold:vertices_segment"] = mesh.vertexSegment;
        }
        assignEdges(mesh, centralSign, boundarySign, assignment, foldAngle);
        frame["edges_assignment"] = assignment;
        frame["edges_foldAngle"] = foldAngle;
        if (key.keyIndex >= 0) {
            frame["rotafold:key_frame_index"] = key.keyIndex;
        }
        frame["rotafold:frame"] = key.frame;
        frame["rotafold:time"] = project.frameTime(key.frame);
        const Eigen::Quaterniond& q = key.pose.rotation;
        frame["rotafold:pose"] =
            json{{"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                 {"translation_mm",
                  {key.pose.translation.x(), key.pose.translation.y(), key.pose.translation.z()}}};
        frame["rotafold:fold_angle_rad"] = key.fold.foldAngle;
        frame["rotafold:torsion_per_mm"] = key.fold.torsion;
        frames.push_back(std::move(frame));
    }
    root["file_frames"] = frames;
    // Compact: a pretty-printed file puts every coordinate on a line of its own.
    return root.dump() + "\n";
}

std::string exportObj(const Project& project, int keyFrame, const Sampling& sampling) {
    project.validate();
    const SegmentBuilder builder = makeBuilder(project, sampling);
    const SegmentShape shape = buildKeyFrame(builder, project, keyFrame);
    const KeyFrame& key = project.keyFrames[keyFrame];
    const int segments = project.pattern.segmentCount;
    std::ostringstream out;
    out.precision(10);
    out << "# Rotafold OBJ export: '" << project.title << "', key frame '" << key.name
        << "', units mm\n";
    out << "# " << segments << " segments, " << shape.vertices3d.size() << " vertices and "
        << shape.faces.size() << " faces each\n";
    const auto perSegment = static_cast<int>(shape.vertices3d.size());
    for (int k = 0; k < segments; ++k) {
        const Eigen::Isometry3d transform = segmentCopyTransform(key.pose, k, segments);
        out << "g segment_" << k << "\n";
        for (const Eigen::Vector3d& v : shape.vertices3d) {
            const Eigen::Vector3d p = transform * v;
            out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
        }
        for (const Face& face : shape.faces) {
            const Eigen::Vector3d normal = transform.linear() * faceNormal(shape, face);
            out << "vn " << normal.x() << ' ' << normal.y() << ' ' << normal.z() << '\n';
        }
        for (std::size_t f = 0; f < shape.faces.size(); ++f) {
            out << 'f';
            const auto normalIndex = k * shape.faces.size() + f + 1;
            for (int v : shape.vertices(shape.faces[f])) {
                out << ' ' << (k * perSegment + v + 1) << "//" << normalIndex;
            }
            out << '\n';
        }
    }
    return out.str();
}

}  // namespace rotafold
