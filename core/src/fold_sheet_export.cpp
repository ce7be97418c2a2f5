// FOLD export of the sheet layout: the sheet mesh's crease pattern at the top level, every frame
// inheriting it and giving only its vertices' 3D coordinates and its creases' fold angles (and,
// where a crease is flat in the frame, the assignments with "F" for it)
// (docs/user-guide/12-file-format.md, "FOLD", "One sheet").

#include <cmath>

#include "fold_json.h"
#include "rotafold/evaluation.h"
#include "rotafold/fold_format.h"
#include "rotafold/project_file.h"

namespace rotafold {

using namespace fold_json;

namespace {

const char* vertexKindName(SheetVertexKind kind) {
    switch (kind) {
        case SheetVertexKind::Apex:
            return "apex";
        case SheetVertexKind::Seam:
            return "seam";
        case SheetVertexKind::Crease:
            return "crease";
        case SheetVertexKind::Free:
            return "free";
    }
    return "free";
}

// Rounded to a micrometre (and fold angles to a micro-degree): a folded frame's vertices are
// placed to ~1e-6 mm, and 17 significant digits would double the file.
double rounded(double value) {
    return std::round(value * 1e6) / 1e6;
}

json roundedCoordinates3d(const std::vector<Eigen::Vector3d>& points) {
    json array = json::array();
    for (const Eigen::Vector3d& p : points) {
        array.push_back({rounded(p.x()), rounded(p.y()), rounded(p.z())});
    }
    return array;
}

}  // namespace

std::string exportFoldSheet(const Project& project, const ExportOptions& options) {
    const std::vector<ExportedFrame> exported = collectExportFrames(project, options);
    const SegmentBuilder builder = makeBuilder(project, options.sampling);
    const CreaseAssignment signs = creaseAssignment(project, builder);
    const SheetExport sheetExported =
        sheetExport(builder, exported, options.sheet, options.sheetReport, options.cancel);
    const SheetTriangulation& sheet = sheetExported.sheet;

    json root;
    writeFileHeader(options.creator, project.title, exported.size(),
                    json::array({"2D", "manifold", "orientable", "joins"}), root);
    root["vertices_coords"] = coordinates2d(sheet.flat);
    json faces = json::array();
    for (const Eigen::Vector3i& t : sheet.triangles) {
        faces.push_back({t[0], t[1], t[2]});
    }
    root["faces_vertices"] = std::move(faces);
    root["edges_vertices"] = sheet.edges;
    // One assignment for the whole motion: each crease's kind decides it (creaseAssignment).
    json assignment = json::array(), kinds = json::array();
    for (const EdgeKind kind : sheet.edgeKinds) {
        kinds.push_back(edgeKindName(kind));
        if (kind == EdgeKind::PaperEdge) {
            assignment.push_back("B");
        } else if (kind == EdgeKind::Join) {
            assignment.push_back("J");
        } else {
            const double sign =
                kind == EdgeKind::CentralCrease ? signs.centralSign : signs.boundarySign;
            assignment.push_back(sign > 0.0 ? "V" : "M");
        }
    }
    // The crease pattern gives no fold angles: FOLD wants a fold angle's sign to match its
    // assignment, and every crease of the flat sheet is at 0°.
    const json topAssignment = assignment;
    root["edges_assignment"] = std::move(assignment);
    root["rotafold:edges_kind"] = std::move(kinds);
    json vertexKinds = json::array();
    for (const SheetVertexKind kind : sheet.vertexKind) {
        vertexKinds.push_back(vertexKindName(kind));
    }
    root["rotafold:vertices_kind"] = std::move(vertexKinds);
    root["rotafold:vertices_segment"] = sheet.vertexSegment;
    root["rotafold:faces_segment"] = sheet.triangleSegment;
    root["rotafold:segments"] = project.pattern.segmentCount;
    root["rotafold:sampling"] = samplingJson(options.sampling);
    root["rotafold:mesh"] = "sheet";
    root["rotafold:sheet_mesh"] =
        json{{"edge_length_mm", sheet.options.edgeLength},
             {"crease_edge_length_mm", sheet.options.creaseSpacing()},
             {"isometry_tolerance_mm", sheet.options.isometryTolerance},
             {"max_refinement", sheet.options.maxRefinement},
             {"isometry_error_mm", sheet.refinedIsometryError},
             {"sizing",
              {{"origin_mm", {sheet.sizing.origin.x(), sheet.sizing.origin.y()}},
               {"cell_mm", sheet.sizing.cell},
               {"columns", sheet.sizing.columns},
               {"rows", sheet.sizing.rows},
               {"levels", sheet.sizing.levels}}}};
    root["rotafold:project"] = json::parse(serializeProject(project));

    json frames = json::array();
    for (std::size_t f = 0; f < exported.size(); ++f) {
        const SheetPlacement& placement = sheetExported.placements[f];
        json frame;
        frame["frame_title"] = exported[f].title;
        frame["frame_inherit"] = true;
        frame["frame_parent"] = 0;
        frame["frame_classes"] = json::array({"foldedForm"});
        frame["frame_attributes"] = json::array({"3D", "manifold", "orientable", "joins"});
        frame["vertices_coords"] = roundedCoordinates3d(placement.vertices);
        json foldAngles = json::array();
        json frameAssignment = topAssignment;
        bool flatCreases = false;
        for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
            const EdgeKind kind = sheet.edgeKinds[e];
            if (kind != EdgeKind::CentralCrease && kind != EdgeKind::BoundaryCrease) {
                foldAngles.push_back(0);  // "0", not "0.0": most of the edges, every frame
                continue;
            }
            const double expected =
                kind == EdgeKind::CentralCrease ? signs.centralSign : signs.boundarySign;
            const double angle = assignedFoldAngle(kind, placement.edgeFoldAngles[e], signs);
            // Against its assignment only by round-off or a touch of the wrong way while the
            // crease is all but flat: written as flat, so the sign matches the assignment.
            const double degrees = angle * expected < 0.0 ? 0.0 : rounded(angle * kDegrees);
            if (degrees == 0.0) {
                // Flat in this frame (or bent the other way by round-off): FOLD's "F", unfolded.
                foldAngles.push_back(0);
                frameAssignment[e] = "F";
                flatCreases = true;
            } else {
                foldAngles.push_back(degrees);
            }
        }
        frame["edges_foldAngle"] = std::move(foldAngles);
        if (flatCreases) {
            frame["edges_assignment"] = std::move(frameAssignment);
        }
        frame["rotafold:seam_error_mm"] = placement.seamError;
        frame["rotafold:apex_error_mm"] = placement.apexError;
        writeFrameMetadata(project, exported[f], frame);
        frames.push_back(std::move(frame));
    }
    root["file_frames"] = std::move(frames);
    return root.dump() + "\n";
}

}  // namespace rotafold
