#include "rotafold/fold_format.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "fold_json.h"
#include "rotafold/crease_pattern.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/project_file.h"

namespace rotafold {

using namespace fold_json;

namespace {

// Assignments and fold angles [deg] with consistent signs: valley +, mountain −.
void writeEdges(const SheetMesh& mesh, const CreaseAssignment& signs, json& object) {
    json assignment = json::array(), foldAngle = json::array(), kinds = json::array();
    for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
        const EdgeKind kind = mesh.edgeKinds[e];
        kinds.push_back(edgeKindName(kind));
        if (kind == EdgeKind::PaperEdge || kind == EdgeKind::Ruling) {
            assignment.push_back(kind == EdgeKind::PaperEdge ? "B" : "F");
            foldAngle.push_back(0.0);
            continue;
        }
        const double degrees = assignedFoldAngle(kind, mesh.edgeFoldAngles[e], signs) * kDegrees;
        // FOLD: a fold angle's sign matches its assignment; a crease flat in this frame is "F".
        assignment.push_back(degrees > 0.0 ? "V" : (degrees < 0.0 ? "M" : "F"));
        foldAngle.push_back(degrees);
    }
    object["edges_assignment"] = std::move(assignment);
    object["edges_foldAngle"] = std::move(foldAngle);
    object["rotafold:edges_kind"] = std::move(kinds);
}

}  // namespace

std::string exportFold(const Project& project, const ExportOptions& options) {
    if (options.mesh == MeshLayout::Sheet) {
        return exportFoldSheet(project, options);
    }
    const std::vector<ExportedFrame> exported = collectExportFrames(project, options);
    const SegmentBuilder builder = makeBuilder(project, options.sampling);
    const CreasePattern& pattern = builder.pattern();
    const CreaseAssignment signs = creaseAssignment(project, builder);

    std::vector<SheetMesh> meshes;
    for (const ExportedFrame& frame : exported) {
        meshes.push_back(sheetMesh(frame.shape, pattern, frame.pose));
    }
    // The crease pattern is meshed as the last exported frame (the folded target).
    const SheetMesh& top = meshes.back();
    json root;
    writeFileHeader(options.creator, project.title, exported.size(), json::array({"2D"}), root);
    root["vertices_coords"] = coordinates2d(top.flat);
    root["faces_vertices"] = top.faces;
    root["edges_vertices"] = top.edges;
    writeEdges(top, signs, root);
    root["rotafold:vertices_segment"] = top.vertexSegment;
    root["rotafold:faces_segment"] = top.faceSegment;
    root["rotafold:segments"] = project.pattern.segmentCount;
    root["rotafold:sampling"] = samplingJson(options.sampling);
    // The source project itself: what importFold gives back.
    root["rotafold:project"] = json::parse(serializeProject(project));

    json frames = json::array();
    for (std::size_t f = 0; f < meshes.size(); ++f) {
        const SheetMesh& mesh = meshes[f];
        const ExportedFrame& key = exported[f];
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
            frame["rotafold:faces_segment"] = mesh.faceSegment;
        }
        writeEdges(mesh, signs, frame);
        writeFrameMetadata(project, key, frame);
        frames.push_back(std::move(frame));
    }
    root["file_frames"] = frames;
    // Compact: a pretty-printed file puts every coordinate on a line of its own.
    return root.dump() + "\n";
}

// === The FOLD rules ==========================================================================

namespace {

using Json = nlohmann::json;

const std::set<std::string> kStandardKeys = {
    "file_spec",         "file_creator",      "file_author",     "file_title",
    "file_description",  "file_classes",      "file_frames",     "frame_author",
    "frame_title",       "frame_description", "frame_classes",   "frame_attributes",
    "frame_unit",        "frame_parent",      "frame_inherit",   "vertices_coords",
    "vertices_vertices", "vertices_edges",    "vertices_faces",  "edges_vertices",
    "edges_faces",       "edges_assignment",  "edges_foldAngle", "edges_length",
    "faces_vertices",    "faces_edges",       "faces_faces",     "faceOrders",
    "edgeOrders"};
const std::set<std::string> kFileClasses = {"singleModel", "multiModel", "animation", "diagrams"};
const std::set<std::string> kFrameClasses = {"creasePattern", "foldedForm", "graph", "linkage"};
const std::set<std::string> kFrameAttributes = {"2D",
                                                "3D",
                                                "abstract",
                                                "manifold",
                                                "nonManifold",
                                                "orientable",
                                                "nonOrientable",
                                                "selfTouching",
                                                "nonSelfTouching",
                                                "selfIntersecting",
                                                "nonSelfIntersecting",
                                                "cuts",
                                                "noCuts",
                                                "joins",
                                                "noJoins",
                                                "convexFaces",
                                                "nonconvexFaces"};
const std::set<std::string> kUnits = {"unit", "in", "pt", "m", "cm", "mm", "um", "nm"};
const std::set<std::string> kAssignments = {"B", "M", "V", "F", "U", "C", "J"};

struct Checker {
    int limit = 20;
    std::vector<std::string> found;

    bool full() const { return static_cast<int>(found.size()) >= limit; }
    void report(const std::string& path, const std::string& message) {
        if (!full()) {
            found.push_back(path + ": " + message);
        }
    }

    void checkStrings(const Json& object, const std::string& key,
                      const std::set<std::string>& allowed, const std::string& path) {
        if (!object.contains(key)) {
            return;
        }
        const Json& value = object[key];
        if (!value.is_array()) {
            report(path + "/" + key, "must be an array of strings");
            return;
        }
        for (std::size_t k = 0; k < value.size(); ++k) {
            if (!value[k].is_string() || !allowed.count(value[k].get<std::string>())) {
                report(path + "/" + key + "/" + std::to_string(k),
                       "is not one of FOLD's values for " + key);
            }
        }
    }

    // Keys: standard, or namespaced custom data; file_ keys only at the top level.
    void checkKeys(const Json& frame, const std::string& path, bool topLevel) {
        for (const auto& [key, value] : frame.items()) {
            if (key.find(':') != std::string::npos) {
                if (key.front() == ':' || key.back() == ':') {
                    report(path + "/" + key, "a custom key needs a namespace and a name (ns:key)");
                }
                continue;
            }
            if (!kStandardKeys.count(key)) {
                report(path + "/" + key,
                       "is not a FOLD 1.2 key (custom data must be namespaced, e.g. 'app:" + key +
                           "')");
            } else if (!topLevel && key.rfind("file_", 0) == 0) {
                report(path + "/" + key, "file_ keys belong at the top level, not in a frame");
            }
        }
        checkStrings(frame, "frame_classes", kFrameClasses, path);
        checkStrings(frame, "frame_attributes", kFrameAttributes, path);
        if (frame.contains("frame_unit") &&
            (!frame["frame_unit"].is_string() ||
             !kUnits.count(frame["frame_unit"].get<std::string>()))) {
            report(path + "/frame_unit",
                   "is not one of FOLD's units (unit, in, pt, m, cm, mm, um, nm)");
        }
    }

    // The rules within one frame, inheritance applied.
    void checkFrame(const Json& frame, const std::string& path) {
        // Equal lengths of the arrays with one prefix (custom ones too: "ns:vertices_x").
        for (const char* prefix : {"vertices_", "edges_", "faces_"}) {
            std::string first;
            std::size_t length = 0;
            for (const auto& [key, value] : frame.items()) {
                const std::size_t colon = key.find(':');
                const std::string field = colon == std::string::npos ? key : key.substr(colon + 1);
                if (field.rfind(prefix, 0) != 0) {
                    continue;
                }
                if (!value.is_array()) {
                    report(path + "/" + key, "must be an array");
                    continue;
                }
                if (first.empty()) {
                    first = key;
                    length = value.size();
                } else if (value.size() != length) {
                    report(path + "/" + key, "has " + std::to_string(value.size()) +
                                                 " entries but " + first + " has " +
                                                 std::to_string(length));
                }
            }
        }
        std::size_t vertexCount = 0;
        bool haveVertices = false;
        if (frame.contains("vertices_coords") && frame["vertices_coords"].is_array()) {
            const Json& coords = frame["vertices_coords"];
            vertexCount = coords.size();
            haveVertices = true;
            std::size_t dimension = 0;
            for (std::size_t v = 0; v < coords.size() && !full(); ++v) {
                const Json& p = coords[v];
                const std::string at = path + "/vertices_coords/" + std::to_string(v);
                if (!p.is_array() || p.size() < 2 || p.size() > 3) {
                    report(at, "must be 2 or 3 numbers");
                    continue;
                }
                for (const Json& x : p) {
                    if (!x.is_number() || !std::isfinite(x.get<double>())) {
                        report(at, "must hold finite numbers");
                        break;
                    }
                }
                if (dimension == 0) {
                    dimension = p.size();
                } else if (p.size() != dimension) {
                    report(at, "has " + std::to_string(p.size()) +
                                   " coordinates, the first vertex " + std::to_string(dimension));
                }
            }
            if (frame.contains("frame_attributes") && frame["frame_attributes"].is_array()) {
                for (const Json& a : frame["frame_attributes"]) {
                    if ((a == "2D" && dimension == 3) || (a == "3D" && dimension == 2)) {
                        report(path + "/frame_attributes",
                               "says " + a.get<std::string>() + " but the vertices have " +
                                   std::to_string(dimension) + " coordinates");
                    }
                }
            }
        }
        auto index = [&](const Json& value, const std::string& at) {
            if (!value.is_number_integer() || value.get<long long>() < 0 ||
                (haveVertices && value.get<long long>() >= static_cast<long long>(vertexCount))) {
                report(at, "is not a vertex index (0 to " + std::to_string(vertexCount) +
                               " exclusive)");
                return false;
            }
            return true;
        };
        if (frame.contains("edges_vertices") && frame["edges_vertices"].is_array()) {
            std::set<std::pair<long long, long long>> seen;
            const Json& edges = frame["edges_vertices"];
            for (std::size_t e = 0; e < edges.size() && !full(); ++e) {
                const std::string at = path + "/edges_vertices/" + std::to_string(e);
                const Json& edge = edges[e];
                if (!edge.is_array() || edge.size() != 2) {
                    report(at, "must be two vertex indices");
                    continue;
                }
                if (!index(edge[0], at + "/0") || !index(edge[1], at + "/1")) {
                    continue;
                }
                const long long a = edge[0], b = edge[1];
                if (a == b) {
                    report(at, "joins a vertex to itself");
                } else if (!seen.insert({std::min(a, b), std::max(a, b)}).second) {
                    report(at, "repeats the edge " + std::to_string(a) + "–" + std::to_string(b));
                }
            }
        }
        if (frame.contains("faces_vertices") && frame["faces_vertices"].is_array()) {
            const Json& faces = frame["faces_vertices"];
            for (std::size_t f = 0; f < faces.size() && !full(); ++f) {
                const std::string at = path + "/faces_vertices/" + std::to_string(f);
                if (!faces[f].is_array() || faces[f].size() < 3) {
                    report(at, "must list 3 or more vertices");
                    continue;
                }
                for (std::size_t k = 0; k < faces[f].size(); ++k) {
                    index(faces[f][k], at + "/" + std::to_string(k));
                }
            }
        }
        const bool haveAssignment =
            frame.contains("edges_assignment") && frame["edges_assignment"].is_array();
        if (haveAssignment) {
            const Json& assignment = frame["edges_assignment"];
            for (std::size_t e = 0; e < assignment.size() && !full(); ++e) {
                if (!assignment[e].is_string() ||
                    !kAssignments.count(assignment[e].get<std::string>())) {
                    report(path + "/edges_assignment/" + std::to_string(e),
                           "is not B, M, V, F, U, C or J");
                }
            }
        }
        if (frame.contains("edges_foldAngle") && frame["edges_foldAngle"].is_array()) {
            const Json& angles = frame["edges_foldAngle"];
            for (std::size_t e = 0; e < angles.size() && !full(); ++e) {
                const std::string at = path + "/edges_foldAngle/" + std::to_string(e);
                if (angles[e].is_null()) {
                    continue;  // unknown
                }
                if (!angles[e].is_number() || !std::isfinite(angles[e].get<double>()) ||
                    std::abs(angles[e].get<double>()) > 180.0) {
                    report(at, "must be a number of degrees from -180 to 180");
                    continue;
                }
                if (!haveAssignment || e >= frame["edges_assignment"].size() ||
                    !frame["edges_assignment"][e].is_string()) {
                    continue;
                }
                const std::string a = frame["edges_assignment"][e];
                const double angle = angles[e];
                if ((a == "V" && angle < 0.0) || (a == "M" && angle > 0.0) ||
                    ((a == "F" || a == "B" || a == "C" || a == "J") && angle != 0.0)) {
                    report(at, "the fold angle " + std::to_string(angle) +
                                   " disagrees with the assignment " + a +
                                   " (valley positive, mountain negative, flat 0)");
                }
            }
        }
    }
};

// A frame with its ancestors' keys filled in (FOLD's frame_inherit), file_ keys left out.
Json resolvedFrame(const Json& root, std::size_t index, Checker& checker) {
    const Json& frames = root["file_frames"];
    Json merged = frames[index];
    std::set<std::size_t> visited{index + 1};  // 0 is the top level, k + 1 is file_frames[k]
    Json current = frames[index];
    while (current.value("frame_inherit", false)) {
        const std::string at = "/file_frames/" + std::to_string(index) + "/frame_parent";
        const Json parentId = current.value("frame_parent", Json(0));
        if (!parentId.is_number_integer() || parentId.get<long long>() < 0 ||
            parentId.get<long long>() > static_cast<long long>(frames.size())) {
            checker.report(at, "is not the index of a frame (0 is the top level)");
            break;
        }
        const auto parent = parentId.get<std::size_t>();
        if (!visited.insert(parent).second) {
            checker.report(at, "makes frames inherit from each other in a cycle");
            break;
        }
        const Json& parentFrame = parent == 0 ? root : frames[parent - 1];
        for (const auto& [key, value] : parentFrame.items()) {
            if (key.rfind("file_", 0) != 0 && !merged.contains(key)) {
                merged[key] = value;
            }
        }
        if (parent == 0) {
            break;
        }
        current = parentFrame;
    }
    return merged;
}

std::vector<std::string> checkFold(const Json& root, int limit) {
    Checker checker;
    checker.limit = limit;
    if (!root.is_object()) {
        checker.report("", "a FOLD file is a JSON object");
        return checker.found;
    }
    if (root.contains("file_spec") && !root["file_spec"].is_number()) {
        checker.report("/file_spec", "must be a number (1.2)");
    }
    for (const char* key : {"file_creator", "file_author", "file_title", "file_description"}) {
        if (root.contains(key) && !root[key].is_string()) {
            checker.report(std::string("/") + key, "must be a string");
        }
    }
    checker.checkStrings(root, "file_classes", kFileClasses, "");
    checker.checkKeys(root, "", true);
    checker.checkFrame(root, "");
    if (root.contains("file_frames")) {
        const Json& frames = root["file_frames"];
        if (!frames.is_array()) {
            checker.report("/file_frames", "must be an array of frames");
            return checker.found;
        }
        for (std::size_t f = 0; f < frames.size() && !checker.full(); ++f) {
            const std::string path = "/file_frames/" + std::to_string(f);
            if (!frames[f].is_object()) {
                checker.report(path, "a frame is a JSON object");
                continue;
            }
            checker.checkKeys(frames[f], path, false);
            if (frames[f].contains("frame_inherit") && !frames[f]["frame_inherit"].is_boolean()) {
                checker.report(path + "/frame_inherit", "must be true or false");
                continue;
            }
            checker.checkFrame(resolvedFrame(root, f, checker), path);
        }
    }
    return checker.found;
}

Json parseJson(std::string_view text, const std::string& sourceName) {
    if (text.size() > kMaxFoldFileBytes) {
        throw FileFormatError(sourceName, "",
                              "the file is larger than " + std::to_string(kMaxFoldFileBytes >> 20) +
                                  " MiB; it is not a FOLD file Rotafold wrote");
    }
    try {
        return Json::parse(text.begin(), text.end());
    } catch (const Json::parse_error& error) {
        throw FileFormatError(
            sourceName, "",
            std::string("not valid JSON (") + error.what() + "); a FOLD file is JSON text");
    } catch (const Json::exception& error) {
        // e.g. out_of_range 406: a number too large for a double ("1e999"); found by fuzzing.
        throw FileFormatError(sourceName, "",
                              std::string("not a usable JSON file (") + error.what() + ")");
    }
}

// Vertex v of the file's crease pattern where `source` (what the project gives) puts it, to
// 1e-6 mm (the file holds coordinates to 1e-15 relative).
void requireVertexAt(const Json& coords, std::size_t v, const Eigen::Vector2d& expected,
                     const char* source, const std::string& sourceName) {
    const Json& p = coords[v];
    if (!p.is_array() || p.size() != 2) {
        throw FileFormatError(sourceName, "/vertices_coords/" + std::to_string(v),
                              "the crease pattern's vertices are 2D");
    }
    const Eigen::Vector2d inFile(p[0].get<double>(), p[1].get<double>());
    const double distance = (inFile - expected).norm();
    if (!(distance <= 1e-6)) {
        std::ostringstream message;
        message << "vertex " << v << " of the crease pattern is " << distance << " mm from where "
                << source
                << " puts it: the file was changed after Rotafold wrote it, so it cannot be "
                   "imported as that project";
        throw FileFormatError(sourceName, "/vertices_coords/" + std::to_string(v), message.str());
    }
}

// A sheet-layout file's crease pattern must be the sheet mesh that its project and its recorded
// resolution and refinement give (to 1e-6 mm): triangulated again and compared vertex by vertex.
void checkSheetPattern(const Json& root, const Project& project, const Sampling& sampling,
                       const std::string& sourceName) {
    const std::string field = "/rotafold:sheet_mesh";
    const Json mesh = root.value("rotafold:sheet_mesh", Json());
    const auto number = [&](const Json& object, const char* key) {
        if (!object.is_object() || !object.contains(key) || !object[key].is_number()) {
            throw FileFormatError(sourceName, field + "/" + key,
                                  "the sheet mesh needs its resolution and refinement as numbers");
        }
        return object[key].get<double>();
    };
    SheetMeshOptions options;
    options.edgeLength = number(mesh, "edge_length_mm");
    options.creaseEdgeLength = number(mesh, "crease_edge_length_mm");
    options.isometryTolerance = number(mesh, "isometry_tolerance_mm");
    const double refinement = number(mesh, "max_refinement");
    if (!(refinement >= 0.0 && refinement <= 6.0) || refinement != std::floor(refinement)) {
        throw FileFormatError(sourceName, field + "/max_refinement",
                              "must be a whole number 0 … 6");
    }
    options.maxRefinement = static_cast<int>(refinement);
    const Json sizingJson = mesh.value("sizing", Json());
    SheetSizing sizing;
    sizing.cell = number(sizingJson, "cell_mm");
    const double columns = number(sizingJson, "columns"), rows = number(sizingJson, "rows");
    const Json origin = sizingJson.value("origin_mm", Json());
    const Json levels = sizingJson.value("levels", Json());
    if (!origin.is_array() || origin.size() != 2 || !origin[0].is_number() ||
        !origin[1].is_number() || !levels.is_array() || !(columns >= 0.0 && rows >= 0.0) ||
        columns * rows > 4e6 || static_cast<double>(levels.size()) != columns * rows) {
        throw FileFormatError(sourceName, field + "/sizing",
                              "needs origin_mm [x, y], columns, rows and columns × rows levels");
    }
    sizing.origin = {origin[0].get<double>(), origin[1].get<double>()};
    sizing.columns = static_cast<int>(columns);
    sizing.rows = static_cast<int>(rows);
    for (const Json& level : levels) {
        if (!level.is_number_integer() || level.get<int>() < 0 ||
            level.get<int>() > options.maxRefinement) {
            throw FileFormatError(sourceName, field + "/sizing/levels",
                                  "every level is a whole number 0 … max_refinement");
        }
        sizing.levels.push_back(level.get<int>());
    }
    SheetTriangulation sheet;
    try {
        sheet = triangulateSheet(makeBuilder(project, sampling), options, &sizing);
    } catch (const Error& error) {
        throw FileFormatError(sourceName, field, error.what());
    }
    const Json& coords = root.value("vertices_coords", Json::array());
    if (coords.size() != sheet.flat.size()) {
        throw FileFormatError(sourceName, "/vertices_coords",
                              "the crease pattern has " + std::to_string(coords.size()) +
                                  " vertices where the project's sheet mesh has " +
                                  std::to_string(sheet.flat.size()) +
                                  ": the file was changed after Rotafold wrote it");
    }
    for (std::size_t v = 0; v < coords.size(); ++v) {
        requireVertexAt(coords, v, sheet.flat[v], "the project's sheet mesh", sourceName);
    }
}

std::string fieldOf(const std::string& violation) {
    return violation.substr(0, violation.find(": "));
}

}  // namespace

std::vector<std::string> foldSpecViolations(std::string_view text, int limit) {
    Json root;
    try {
        root = Json::parse(text.begin(), text.end());
    } catch (const Json::parse_error& error) {
        return {std::string(": not valid JSON (") + error.what() + ")"};
    } catch (const Json::exception& error) {  // a number too large for a double
        return {std::string(": not a usable JSON file (") + error.what() + ")"};
    }
    return checkFold(root, limit);
}

Project importFold(std::string_view text, const std::string& sourceName) {
    const Json root = parseJson(text, sourceName);
    const std::vector<std::string> violations = checkFold(root, 1);
    if (!violations.empty()) {
        throw FileFormatError(sourceName, fieldOf(violations.front()),
                              "does not follow the FOLD 1.2 rules: " + violations.front());
    }
    if (!root.contains("rotafold:project") || !root["rotafold:project"].is_object()) {
        throw FileFormatError(sourceName, "/rotafold:project",
                              "this FOLD file was not written by Rotafold (it has no "
                              "rotafold:project); Rotafold imports only the FOLD files it "
                              "exports — open the .rfold project instead");
    }
    const Project project =
        parseProject(root["rotafold:project"].dump(), sourceName + " (rotafold:project)");

    // The crease pattern in the file must be the one the project describes: the crease samples
    // of every segment where the pattern puts them.
    const Json sampling = root.value("rotafold:sampling", Json::object());
    const Json samples = sampling.value("crease_samples", Json());
    const Json substeps = sampling.value("integrator_substeps", Json());
    const Json curveSegments = sampling.value("curve_segments", Json());
    if (!samples.is_number_integer() || !substeps.is_number_integer() ||
        !curveSegments.is_number_integer()) {
        throw FileFormatError(sourceName, "/rotafold:sampling",
                              "needs crease_samples, integrator_substeps and curve_segments as "
                              "whole numbers (the sampling the crease pattern was exported at)");
    }
    Sampling exported = project.exportSampling;
    exported.creaseSamples = samples.get<int>();
    exported.integratorSubsteps = substeps.get<int>();
    exported.curveSegments = curveSegments.get<int>();
    try {
        exported.validate();
    } catch (const InvalidInputError& error) {
        throw FileFormatError(sourceName, "/rotafold:sampling", error.what());
    }
    if (root.contains("rotafold:mesh") && root["rotafold:mesh"] == "sheet") {
        checkSheetPattern(root, project, exported, sourceName);
        return project;
    }
    const CreasePattern pattern(project.pattern, exported.curveSegments);
    const FlatCrease crease =
        sampleFlatCrease(pattern, exported.creaseSamples, integrationSubsteps(exported));
    const Json& coords = root.value("vertices_coords", Json::array());
    const int segments = pattern.segmentCount();
    if (coords.empty() || coords.size() % static_cast<std::size_t>(segments) != 0) {
        throw FileFormatError(sourceName, "/vertices_coords",
                              "the crease pattern has " + std::to_string(coords.size()) +
                                  " vertices, which is not a multiple of the project's " +
                                  std::to_string(segments) + " segments");
    }
    const std::size_t perSegment = coords.size() / static_cast<std::size_t>(segments);
    if (perSegment < crease.position.size() || coords.front().size() != 2) {
        throw FileFormatError(sourceName, "/vertices_coords",
                              "is not the flat (2D) crease pattern of the project it carries");
    }
    for (int k = 0; k < segments; ++k) {
        const Eigen::Matrix2d spin =
            Eigen::Rotation2Dd(pattern.segmentAngle() * k).toRotationMatrix();
        for (std::size_t i = 0; i < crease.position.size(); ++i) {
            requireVertexAt(coords, k * perSegment + i, spin * crease.position[i],
                            "the project's crease", sourceName);
        }
    }
    return project;
}

Project readFoldFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw FileFormatError(path.string(), "", "cannot open the file for reading");
    }
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (!error && size > kMaxFoldFileBytes) {
        throw FileFormatError(
            path.string(), "",
            "the file is larger than " + std::to_string(kMaxFoldFileBytes >> 20) + " MiB");
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return importFold(buffer.str(), path.string());
}

}  // namespace rotafold
