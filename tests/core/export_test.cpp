// Exports read back: FOLD by our importer and by the spec's rules, meshes by their own layouts,
// the printed crease pattern's geometry and pages, CSV tables, and golden files of a tiny case
// (tests/data/export/; ROTAFOLD_UPDATE_GOLDEN=1 rewrites them after an intended change).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/test_support.h"
#include "rotafold/crease_pattern_print.h"
#include "rotafold/data_export.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/fold_format.h"
#include "rotafold/mesh_export.h"
#include "rotafold/metrics_chart_page.h"
#include "rotafold/project_file.h"
#include "rotafold/sheet_mesh.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const Project& tinyProject() {
    static const Project project = readProjectFile(test::dataPath("export/tiny-sphere.rfold"));
    return project;
}

// The pieces layout (each segment's own mesh per frame): what these tests were written for; the
// sheet layout has its own tests below and in sheet_mesh_test.cpp.
ExportOptions allFrames(const Project& project) {
    ExportOptions options;
    options.mesh = MeshLayout::Pieces;
    options.sampling = project.exportSampling;
    for (int f = 0; f < project.motion.frameCount; ++f) {
        options.frames.push_back(f);
    }
    return options;
}

ExportOptions keyFrames(const Project& project) {
    ExportOptions options;
    options.mesh = MeshLayout::Pieces;
    options.sampling = project.exportSampling;
    for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
        options.keyFrames.push_back(k);
    }
    return options;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

// Text equal up to numbers, which may differ by 1e-7 (absolute or relative): the last digits of
// a printed double depend on the libm.
void expectTextMatches(const std::string& actual, const std::string& expected,
                       const std::string& name) {
    static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    auto split = [](const std::string& text, std::vector<std::string>& words,
                    std::vector<double>& values) {
        std::string rest;
        auto begin = std::sregex_iterator(text.begin(), text.end(), number);
        std::size_t last = 0;
        for (auto it = begin; it != std::sregex_iterator(); ++it) {
            rest += text.substr(last, it->position() - last) + "#";
            values.push_back(std::stod(it->str()));
            last = it->position() + it->length();
        }
        rest += text.substr(last);
        words.push_back(rest);
    };
    std::vector<std::string> actualWords, expectedWords;
    std::vector<double> actualValues, expectedValues;
    split(actual, actualWords, actualValues);
    split(expected, expectedWords, expectedValues);
    ASSERT_EQ(actualWords, expectedWords) << name << ": the text around the numbers differs";
    ASSERT_EQ(actualValues.size(), expectedValues.size()) << name;
    for (std::size_t k = 0; k < actualValues.size(); ++k) {
        const double a = actualValues[k], e = expectedValues[k];
        ASSERT_LE(std::abs(a - e), 1e-7 * std::max(1.0, std::abs(e)))
            << name << ": number " << k << " is " << a << ", expected " << e;
    }
}

void expectGolden(const std::string& name, const std::string& actual) {
    const fs::path path = test::dataPath("export/golden/" + name);
    if (std::getenv("ROTAFOLD_UPDATE_GOLDEN")) {
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << actual;
        GTEST_SKIP() << "rewrote " << path;
    }
    ASSERT_TRUE(fs::exists(path)) << path << " is missing (ROTAFOLD_UPDATE_GOLDEN=1 writes it)";
    expectTextMatches(actual, readFile(path), name);
}

// === FOLD ====================================================================================

TEST(FoldExport, AnimationFollowsTheSpecAndImportsAsItsProject) {
    const Project& project = tinyProject();
    const std::string text = exportFold(project, allFrames(project));
    const std::vector<std::string> violations = foldSpecViolations(text);
    EXPECT_TRUE(violations.empty()) << violations.front();
    const Json fold = Json::parse(text);
    EXPECT_EQ(fold["file_spec"], 1.2);
    EXPECT_EQ(fold["file_classes"], Json::array({"animation"}));
    EXPECT_EQ(fold["frame_unit"], "mm");
    ASSERT_EQ(fold["file_frames"].size(), 5u);
    for (const Json& frame : fold["file_frames"]) {
        EXPECT_EQ(frame["frame_inherit"], true);
        EXPECT_EQ(frame["frame_parent"], 0);
        EXPECT_TRUE(frame.contains("rotafold:time"));
        EXPECT_TRUE(frame.contains("rotafold:pose"));
        EXPECT_TRUE(frame.contains("rotafold:torsion_per_mm"));
    }
    // Every custom key is namespaced.
    for (const auto& [key, value] : fold.items()) {
        const bool standard = key.rfind("file_", 0) == 0 || key.rfind("frame_", 0) == 0 ||
                              key.rfind("vertices_", 0) == 0 || key.rfind("edges_", 0) == 0 ||
                              key.rfind("faces_", 0) == 0;
        EXPECT_TRUE(standard || key.rfind("rotafold:", 0) == 0) << key;
    }
    EXPECT_EQ(importFold(text), project);
}

TEST(FoldExport, KeyFramesOfTheExampleFollowTheSpecAndImport) {
    const Project example = readProjectFile(test::handMadeSpherePath());
    ExportOptions options = keyFrames(example);
    options.sampling = test::samplingWith(41);
    const std::string text = exportFold(example, options);
    const std::vector<std::string> violations = foldSpecViolations(text);
    EXPECT_TRUE(violations.empty()) << violations.front();
    EXPECT_EQ(importFold(text), example);
}

// The assignments as the motion folds them, in both layouts: the sphere's central creases are
// valleys and its boundary creases mountains, each with a fold angle of its sign (FOLD, and
// rabbit-ear's validator, want the signs to match), "F" in a frame where the crease is flat.
TEST(FoldExport, AssignmentsAndFoldAnglesAgreeWithTheCreaseKinds) {
    const Project& project = tinyProject();
    for (const MeshLayout layout : {MeshLayout::Pieces, MeshLayout::Sheet}) {
        SCOPED_TRACE(meshLayoutName(layout));
        ExportOptions options = allFrames(project);
        options.mesh = layout;
        const Json fold = Json::parse(exportFold(project, options));
        std::map<std::string, std::set<std::string>> assignments;
        for (std::size_t f = 0; f <= fold["file_frames"].size(); ++f) {
            const Json& frame = f == 0 ? fold : fold["file_frames"][f - 1];
            if (!frame.contains("edges_foldAngle")) {
                continue;  // the sheet's crease pattern: assignments only
            }
            const Json& kinds = frame.contains("rotafold:edges_kind") ? frame["rotafold:edges_kind"]
                                                                      : fold["rotafold:edges_kind"];
            const Json& assignment = frame.contains("edges_assignment") ? frame["edges_assignment"]
                                                                        : fold["edges_assignment"];
            const Json& angle = frame["edges_foldAngle"];
            ASSERT_EQ(kinds.size(), assignment.size());
            ASSERT_EQ(kinds.size(), angle.size());
            for (std::size_t e = 0; e < kinds.size(); ++e) {
                const std::string a = assignment[e];
                assignments[kinds[e]].insert(a);
                const double degrees = angle[e];
                if (a == "V") {
                    EXPECT_GT(degrees, 0.0);
                } else if (a == "M") {
                    EXPECT_LT(degrees, 0.0);
                } else {
                    EXPECT_EQ(degrees, 0.0);
                }
            }
        }
        EXPECT_EQ(assignments["central"], (std::set<std::string>{"F", "V"}));
        EXPECT_EQ(assignments["boundary"], (std::set<std::string>{"F", "M"}));
        EXPECT_EQ(assignments["edge"], std::set<std::string>{"B"});
        if (layout == MeshLayout::Pieces) {
            EXPECT_EQ(assignments["ruling"], std::set<std::string>{"F"});
        } else {
            EXPECT_EQ(assignments["join"], std::set<std::string>{"J"});
            EXPECT_EQ(fold["edges_assignment"].size(), fold["edges_vertices"].size());
        }
    }
}

// Each rule of the checker catches the file that breaks it.
TEST(FoldSpecViolations, CatchEachBrokenRule) {
    const Project& project = tinyProject();
    const Json good = Json::parse(exportFold(project, keyFrames(project)));
    ASSERT_TRUE(foldSpecViolations(good.dump()).empty());
    struct Case {
        const char* what;
        std::function<void(Json&)> breakIt;
        const char* expected;  // part of the first violation
    };
    const std::vector<Case> cases = {
        {"array lengths", [](Json& f) { f["edges_foldAngle"].erase(0); }, "/edges_foldAngle"},
        {"custom lengths", [](Json& f) { f["rotafold:vertices_segment"].push_back(0); },
         "rotafold:vertices_segment"},
        {"index range", [](Json& f) { f["edges_vertices"][3][1] = 1000000; },
         "/edges_vertices/3/1"},
        {"self loop", [](Json& f) { f["edges_vertices"][2][1] = f["edges_vertices"][2][0]; },
         "/edges_vertices/2"},
        {"duplicate edge",
         [](Json& f) {
             f["edges_vertices"][5] =
                 Json::array({f["edges_vertices"][4][1], f["edges_vertices"][4][0]});
         },
         "repeats"},
        {"assignment value", [](Json& f) { f["edges_assignment"][0] = "X"; },
         "/edges_assignment/0"},
        {"sign agreement",
         [](Json& f) {
             for (std::size_t e = 0; e < f["edges_assignment"].size(); ++e) {
                 if (f["edges_assignment"][e] == "M") {
                     f["edges_foldAngle"][e] = 30.0;
                     return;
                 }
             }
         },
         "disagrees"},
        {"flat edge angle",
         [](Json& f) {
             for (std::size_t e = 0; e < f["edges_assignment"].size(); ++e) {
                 if (f["edges_assignment"][e] == "F") {
                     f["edges_foldAngle"][e] = 1.0;
                     return;
                 }
             }
         },
         "disagrees"},
        {"angle range", [](Json& f) { f["edges_foldAngle"][0] = 200.0; }, "-180 to 180"},
        {"face size",
         [](Json& f) {
             f["faces_vertices"][0] = Json::array({0, 1});
         },
         "/faces_vertices/0"},
        {"non-finite",
         [](Json& f) {
             f["vertices_coords"][0] = Json::array({0.0, "x"});
         },
         "/vertices_coords/0"},
        {"dimensions",
         [](Json& f) {
             f["vertices_coords"][1] = Json::array({0.0, 0.0, 0.0});
         },
         "/vertices_coords/1"},
        {"unit", [](Json& f) { f["frame_unit"] = "furlong"; }, "/frame_unit"},
        {"file class", [](Json& f) { f["file_classes"] = Json::array({"movie"}); },
         "/file_classes/0"},
        {"unnamespaced key", [](Json& f) { f["torsion"] = 1; }, "/torsion"},
        {"parent range", [](Json& f) { f["file_frames"][0]["frame_parent"] = 99; }, "frame_parent"},
        {"parent cycle",
         [](Json& f) {
             f["file_frames"][0]["frame_parent"] = 2;
             f["file_frames"][1]["frame_parent"] = 1;
         },
         "cycle"},
        {"inherited lengths", [](Json& f) { f["file_frames"][1]["vertices_coords"].erase(0); },
         "/file_frames/1"},
        {"frame 3D attribute",
         [](Json& f) { f["file_frames"][0]["frame_attributes"] = Json::array({"2D"}); },
         "/file_frames/0/frame_attributes"},
        {"file key in a frame", [](Json& f) { f["file_frames"][0]["file_title"] = "x"; },
         "/file_frames/0/file_title"},
    };
    for (const Case& c : cases) {
        Json broken = good;
        c.breakIt(broken);
        const std::vector<std::string> violations = foldSpecViolations(broken.dump());
        ASSERT_FALSE(violations.empty()) << c.what;
        EXPECT_NE(violations.front().find(c.expected), std::string::npos)
            << c.what << ": " << violations.front();
    }
    EXPECT_FALSE(foldSpecViolations("{\"file_spec\": ").empty());
    EXPECT_FALSE(foldSpecViolations("[1, 2]").empty());
}

TEST(FoldImport, RefusesFilesItCannotTakeForItsProject) {
    const Project& project = tinyProject();
    const Json good = Json::parse(exportFold(project, keyFrames(project)));
    auto message = [](const std::string& text) {
        try {
            importFold(text, "test.fold");
        } catch (const FileFormatError& error) {
            return std::string(error.what());
        }
        return std::string("imported");
    };
    // Moved by 0.01 mm in another tool.
    Json moved = good;
    moved["vertices_coords"][3][0] = moved["vertices_coords"][3][0].get<double>() + 0.01;
    EXPECT_NE(message(moved.dump()).find("changed after Rotafold wrote it"), std::string::npos);
    // A number beyond a double (found by fuzzing: it escaped as a JSON library exception).
    EXPECT_NE(
        message(R"({"file_spec": 1.2, "vertices_coords": [[1e999, 0]]})").find("number overflow"),
        std::string::npos);
    EXPECT_NE(foldSpecViolations(R"({"x": -1e400})").front().find("number overflow"),
              std::string::npos);
    // Another program's FOLD.
    Json foreign = good;
    foreign.erase("rotafold:project");
    EXPECT_NE(message(foreign.dump()).find("not written by Rotafold"), std::string::npos);
    // A project that is not valid inside.
    Json badProject = good;
    badProject["rotafold:project"]["pattern"]["segments"] = 2;
    EXPECT_NE(message(badProject.dump()).find("segments"), std::string::npos);
    Json badSampling = good;
    badSampling["rotafold:sampling"]["crease_samples"] = -3;
    EXPECT_NE(message(badSampling.dump()).find("rotafold:sampling"), std::string::npos);
    // Broken by the rules, not JSON, truncated, binary.
    Json unspec = good;
    unspec["edges_assignment"][0] = "Q";
    EXPECT_NE(message(unspec.dump()).find("FOLD 1.2 rules"), std::string::npos);
    const std::string text = good.dump();
    EXPECT_NE(message(text.substr(0, text.size() / 2)).find("not valid JSON"), std::string::npos);
    EXPECT_NE(message(std::string("\x89PNG\r\n\x1a\n\0\0", 10)).find("not valid JSON"),
              std::string::npos);
    EXPECT_NE(message("{}").find("not written by Rotafold"), std::string::npos);
}

TEST(FoldImport, ReadsAFileFromDisk) {
    const Project& project = tinyProject();
    const fs::path path =
        fs::temp_directory_path() / ("rotafold-import-" + std::to_string(::getpid()) + ".fold");
    writeTextFileAtomically(path, exportFold(project, allFrames(project)));
    EXPECT_EQ(readFoldFile(path), project);
    fs::remove(path);
    EXPECT_THROW(readFoldFile(path), FileFormatError);
}

// === Meshes ==================================================================================

struct Model {
    SheetMesh mesh;
    Eigen::AlignedBox3d bounds;
};

Model tinyClosedModel() {
    const Project& project = tinyProject();
    ExportOptions options = keyFrames(project);
    options.keyFrames = {2};
    const ExportedFrame frame = collectExportFrames(project, options).front();
    Model model{
        sheetMesh(frame.shape, CreasePattern(project.pattern, options.sampling.curveSegments),
                  frame.pose),
        {}};
    for (const Eigen::Vector3d& p : model.mesh.folded) {
        model.bounds.extend(p);
    }
    return model;
}

TEST(MeshExport, ObjHasEveryVertexTextureCoordinateNormalFaceAndGroup) {
    const Model model = tinyClosedModel();
    const std::string obj = writeMesh(model.mesh, MeshFormat::Obj, {});
    std::istringstream in(obj);
    std::string line;
    std::size_t v = 0, vt = 0, vn = 0, f = 0;
    std::set<std::string> groups;
    Eigen::AlignedBox3d box;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string tag;
        words >> tag;
        if (tag == "v") {
            Eigen::Vector3d p;
            words >> p.x() >> p.y() >> p.z();
            box.extend(p);
            ++v;
        } else if (tag == "vt") {
            double s = -1, t = -1;
            words >> s >> t;
            EXPECT_GE(s, 0.0);
            EXPECT_LE(s, 1.0 + 1e-12);
            EXPECT_GE(t, 0.0);
            EXPECT_LE(t, 1.0 + 1e-12);
            ++vt;
        } else if (tag == "vn") {
            Eigen::Vector3d n;
            words >> n.x() >> n.y() >> n.z();
            EXPECT_NEAR(n.norm(), 1.0, 1e-8);
            ++vn;
        } else if (tag == "f") {
            std::string corner;
            while (words >> corner) {
                const int index = std::stoi(corner.substr(0, corner.find('/')));
                EXPECT_GE(index, 1);
                EXPECT_LE(index, static_cast<int>(model.mesh.folded.size()));
            }
            ++f;
        } else if (tag == "g") {
            std::string name;
            words >> name;
            groups.insert(name);
        }
    }
    EXPECT_EQ(v, model.mesh.folded.size());
    EXPECT_EQ(vt, model.mesh.folded.size());
    EXPECT_EQ(vn, model.mesh.faces.size());
    EXPECT_EQ(f, model.mesh.faces.size());
    EXPECT_EQ(groups.size(), 6u);
    EXPECT_LT((box.min() - model.bounds.min()).norm(), 1e-6);
    EXPECT_LT((box.max() - model.bounds.max()).norm(), 1e-6);
}

TEST(MeshExport, BinaryLayoutsHoldTheModel) {
    const Model model = tinyClosedModel();
    // STL: 80-byte header, count, 50 bytes per triangle.
    const std::string stl = writeMesh(model.mesh, MeshFormat::Stl, {});
    std::uint32_t count = 0;
    std::memcpy(&count, stl.data() + 80, 4);
    EXPECT_EQ(count, model.mesh.triangles.size());
    EXPECT_EQ(stl.size(), 84u + 50u * count);
    EXPECT_NE(stl.rfind("solid", 0), 0u);
    // PLY: the header's counts.
    const std::string ply = writeMesh(model.mesh, MeshFormat::Ply, {});
    EXPECT_NE(ply.find("element vertex " + std::to_string(model.mesh.folded.size()) + "\n"),
              std::string::npos);
    EXPECT_NE(ply.find("element face " + std::to_string(model.mesh.faces.size()) + "\n"),
              std::string::npos);
    // GLB: magic, version, total length.
    const std::string glb = writeMesh(model.mesh, MeshFormat::Glb, {});
    std::uint32_t header[3];
    std::memcpy(header, glb.data(), sizeof header);
    EXPECT_EQ(header[0], 0x46546C67u);
    EXPECT_EQ(header[1], 2u);
    EXPECT_EQ(header[2], glb.size());
    EXPECT_EQ(glb.size() % 4, 0u);
    // glTF: the accessors' bounds are the model's, per segment.
    const Json gltf = Json::parse(writeMesh(model.mesh, MeshFormat::Gltf, {}));
    EXPECT_EQ(gltf["asset"]["version"], "2.0");
    EXPECT_EQ(gltf["meshes"].size(), 6u);
    Eigen::AlignedBox3d box;
    for (const Json& accessor : gltf["accessors"]) {
        if (accessor.contains("min")) {
            box.extend(Eigen::Vector3d(accessor["min"][0], accessor["min"][1], accessor["min"][2]));
            box.extend(Eigen::Vector3d(accessor["max"][0], accessor["max"][1], accessor["max"][2]));
        }
    }
    EXPECT_LT((box.min() - model.bounds.min()).norm(), 1e-4);
    EXPECT_LT((box.max() - model.bounds.max()).norm(), 1e-4);
}

TEST(MeshExport, SeriesAreNumberedByFrameAndAllWritten) {
    EXPECT_EQ(seriesPaths("out/m.obj", {7}, 120), std::vector<fs::path>{"out/m.obj"});
    EXPECT_EQ(seriesPaths("out/m.obj", {0, 119}, 120),
              (std::vector<fs::path>{"out/m-0000.obj", "out/m-0119.obj"}));
    EXPECT_EQ(seriesPaths("m.ply", {3, 12345}, 100000),
              (std::vector<fs::path>{"m-00003.ply", "m-12345.ply"}));
    const Project& project = tinyProject();
    const fs::path folder =
        fs::temp_directory_path() / ("rotafold-series-" + std::to_string(::getpid()));
    fs::create_directories(folder);
    const auto paths =
        exportMeshFiles(project, allFrames(project), MeshFormat::Stl, folder / "s.stl");
    ASSERT_EQ(paths.size(), 5u);
    for (const fs::path& path : paths) {
        EXPECT_TRUE(fs::exists(path)) << path;
    }
    EXPECT_EQ(paths[4].filename(), "s-0004.stl");
    fs::remove_all(folder);
    EXPECT_THROW(meshFormatFromName("3ds"), InvalidInputError);
    EXPECT_EQ(meshFormatFromName(".GLB"), MeshFormat::Glb);
}

// The triangles of a binary STL with their corners welded where they are the same float point.
std::vector<Eigen::Vector3i> weldedStl(const std::string& bytes, std::size_t& points) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    EXPECT_EQ(bytes.size(), 84u + 50u * count);
    std::map<std::array<float, 3>, int> index;
    std::vector<Eigen::Vector3i> triangles;
    for (std::uint32_t t = 0; t < count; ++t) {
        Eigen::Vector3i triangle;
        for (int c = 0; c < 3; ++c) {
            std::array<float, 3> p{};
            std::memcpy(p.data(), bytes.data() + 84 + 50 * t + 12 + 12 * c, 12);
            triangle[c] = index.emplace(p, static_cast<int>(index.size())).first->second;
        }
        triangles.push_back(triangle);
    }
    points = index.size();
    return triangles;
}

// One sheet as meshes: an OBJ is one shell whose vertices the segments share (its only border
// the paper's edge), and the thickened STL a closed, edge-manifold solid, read back from the file.
TEST(MeshExport, TheSheetIsOneShellAndItsThickenedSolidIsClosed) {
    const Project sphere = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    ExportOptions options;
    options.sampling = test::samplingWith(81);
    options.frames = {60, 119};
    const fs::path folder =
        fs::temp_directory_path() / ("rotafold-sheet-" + std::to_string(::getpid()));
    fs::create_directories(folder);
    MeshExportSettings solid;
    solid.thickness = 0.2;
    const auto stl = exportMeshFiles(sphere, options, MeshFormat::Stl, folder / "s.stl", solid);
    ASSERT_EQ(stl.size(), 2u);
    for (const fs::path& path : stl) {
        std::size_t points = 0;
        const std::vector<Eigen::Vector3i> triangles = weldedStl(readFile(path), points);
        const MeshTopologyReport topology = meshTopology(triangles);
        EXPECT_TRUE(topology.closedManifold())
            << path << ": " << topology.boundaryEdges << " border, " << topology.nonManifoldEdges
            << " non-manifold, " << topology.misorientedEdges << " misoriented edges";
        // Euler: a closed surface of genus 0 (the sheet, a disc, thickened: a ball).
        EXPECT_EQ(static_cast<long>(points) - topology.edges + static_cast<long>(triangles.size()),
                  2);
    }
    const auto obj = exportMeshFiles(sphere, options, MeshFormat::Obj, folder / "s.obj");
    ASSERT_EQ(obj.size(), 2u);
    std::istringstream text(readFile(obj.back()));
    std::vector<Eigen::Vector3i> triangles;
    long vertices = 0;
    for (std::string line; std::getline(text, line);) {
        if (line.rfind("v ", 0) == 0) {
            ++vertices;
        } else if (line.rfind("f ", 0) == 0) {
            std::istringstream face(line.substr(2));
            Eigen::Vector3i t;
            for (int c = 0; c < 3; ++c) {
                std::string corner;
                face >> corner;
                t[c] = std::stoi(corner) - 1;
            }
            triangles.push_back(t);
        }
    }
    const MeshTopologyReport topology = meshTopology(triangles);
    EXPECT_EQ(topology.nonManifoldEdges + topology.misorientedEdges, 0);
    EXPECT_GT(topology.boundaryEdges, 0);                                           // the rim
    EXPECT_EQ(vertices - topology.edges + static_cast<long>(triangles.size()), 1);  // one disc
    fs::remove_all(folder);
}

// A cancel that comes with the last frame's progress report, when every mesh is built but none is
// written yet, writes none of them: the user asked for nothing.
TEST(MeshExport, ACancelAfterTheLastFrameWritesNoFile) {
    const Project& project = tinyProject();
    const fs::path folder =
        fs::temp_directory_path() / ("rotafold-cancelled-" + std::to_string(::getpid()));
    fs::create_directories(folder);
    std::atomic<bool> cancel{false};
    ExportOptions options = keyFrames(project);
    options.cancel = &cancel;
    int reports = 0;
    options.progress = [&](int done, int total) {
        ++reports;
        if (done == total) {
            cancel = true;
        }
    };
    EXPECT_THROW(exportMeshFiles(project, options, MeshFormat::Obj, folder / "k.obj"),
                 CancelledError);
    EXPECT_EQ(reports, static_cast<int>(project.keyFrames.size()));
    EXPECT_TRUE(fs::is_empty(folder));
    fs::remove_all(folder);
}

// === The printed crease pattern ==============================================================

double polylineLength(const std::vector<Eigen::Vector2d>& points) {
    double length = 0.0;
    for (std::size_t k = 1; k < points.size(); ++k) {
        length += (points[k] - points[k - 1]).norm();
    }
    return length;
}

TEST(CreasePatternPrint, TheSheetAtTrueScale) {
    const Project& project = tinyProject();
    ExportOptions options = keyFrames(project);
    options.keyFrames = {2};
    const ExportedFrame frame = collectExportFrames(project, options).front();
    const CreasePatternDrawing drawing =
        creasePatternDrawing(project, frame, project.exportSampling, true);
    EXPECT_EQ(drawing.creaseCount, 12);
    int mountains = 0, valleys = 0, rulings = 0, edges = 0;
    const CreasePattern pattern(project.pattern, 256);
    for (const PrintLine& line : drawing.lines) {
        switch (line.kind) {
            case PrintLineKind::Mountain:
                ++mountains;
                // The boundary creases: straight, Lb long.
                EXPECT_NEAR(polylineLength(line.points), project.pattern.boundaryLength, 1e-6);
                break;
            case PrintLineKind::Valley:
                ++valleys;
                EXPECT_NEAR(polylineLength(line.points), pattern.creaseLength(), 0.01);
                break;
            case PrintLineKind::Ruling:
                ++rulings;
                break;
            case PrintLineKind::PaperEdge:
                ++edges;
                EXPECT_TRUE(line.closed);
                // A regular hexagon of circumradius Lb.
                EXPECT_NEAR(
                    polylineLength(line.points) + (line.points.back() - line.points.front()).norm(),
                    6.0 * project.pattern.boundaryLength, 1e-6);
                break;
        }
    }
    EXPECT_EQ(mountains, 6);
    EXPECT_EQ(valleys, 6);
    EXPECT_EQ(edges, 1);
    EXPECT_GT(rulings, 6 * 2 * (project.exportSampling.creaseSamples - 2));
    EXPECT_NEAR(drawing.bounds.sizes().y(), 2.0 * project.pattern.boundaryLength, 1e-6);
}

TEST(CreasePatternPrint, TilesCoverTheSheetWithTheirOverlap) {
    const Project& project = tinyProject();
    ExportOptions options = keyFrames(project);
    options.keyFrames = {2};
    const ExportedFrame frame = collectExportFrames(project, options).front();
    const CreasePatternDrawing drawing =
        creasePatternDrawing(project, frame, project.exportSampling, false);
    PageSetup a4;  // 190 × 267 mm printable minus the caption
    const std::vector<VectorPage> pages = composePrintPages(drawing, a4, PrintStyle{});
    // The sheet is 346 × 400 mm: 2 columns and 2 rows of A4.
    ASSERT_EQ(pages.size(), 4u);
    EXPECT_EQ(pages[3].row, 1);
    EXPECT_EQ(pages[3].column, 1);
    for (const VectorPage& page : pages) {
        EXPECT_DOUBLE_EQ(page.widthMm, 210.0);
        EXPECT_DOUBLE_EQ(page.heightMm, 297.0);
    }
    // The outline's vertices: every one is on some page, and the pages' placements agree with
    // a single translation per page (1:1, no scaling): distances between page points equal the
    // sheet's.
    const PrintLine& outline = drawing.lines.back();
    ASSERT_EQ(outline.kind, PrintLineKind::PaperEdge);
    for (const Eigen::Vector2d& corner : outline.points) {
        bool shown = false;
        for (const VectorPage& page : pages) {
            const PagePath& edge = page.sheet.back();
            ASSERT_EQ(edge.role, "edge");
            const Eigen::Vector2d offset =
                edge.points[0] - Eigen::Vector2d(outline.points[0].x(), -outline.points[0].y());
            const Eigen::Vector2d onPage = Eigen::Vector2d(corner.x(), -corner.y()) + offset;
            shown = shown || page.drawingArea.contains(onPage);
            EXPECT_NEAR(polylineLength(edge.points), polylineLength(outline.points), 1e-9);
        }
        EXPECT_TRUE(shown);
    }
    // Neighbouring tiles share 10 mm of drawing.
    const double shift = pages[1].sheet.back().points[0].x() - pages[0].sheet.back().points[0].x();
    EXPECT_NEAR(-shift, 190.0 - 10.0, 1e-9);
    // Fit: one page exactly the drawing plus margins and caption.
    PageSetup fit;
    fit.fitToDrawing = true;
    const std::vector<VectorPage> one = composePrintPages(drawing, fit, PrintStyle{});
    ASSERT_EQ(one.size(), 1u);
    EXPECT_NEAR(one[0].widthMm, drawing.bounds.sizes().x() + 20.0, 1e-9);
    // A scale bar of 50 mm or more, with its label.
    bool bar = false;
    for (const PagePath& path : one[0].furniture) {
        if (path.role == "scale-bar" && path.points.size() == 2 &&
            std::abs(path.points[0].y() - path.points[1].y()) < 1e-12) {
            EXPECT_GE(path.points[1].x() - path.points[0].x(), 50.0);
            bar = true;
        }
    }
    EXPECT_TRUE(bar);
}

TEST(CreasePatternPrint, PageSetupsAreCheckedWithUsefulMessages) {
    EXPECT_DOUBLE_EQ(pageSetupFromName("letter").widthMm, 215.9);
    EXPECT_DOUBLE_EQ(pageSetupFromName("300x400").heightMm, 400.0);
    EXPECT_TRUE(pageSetupFromName("fit").fitToDrawing);
    EXPECT_THROW(pageSetupFromName("B7"), InvalidInputError);
    EXPECT_THROW(pageSetupFromName("30x40"), InvalidInputError);
    EXPECT_THROW(pageSetupFromName("nanx400"), InvalidInputError);
    PageSetup margins;
    margins.marginMm = 100.0;
    EXPECT_THROW(margins.validate(), InvalidInputError);
    PageSetup overlap;
    overlap.overlapMm = 150.0;
    EXPECT_THROW(overlap.validate(), InvalidInputError);
}

// === Tables and the chart ====================================================================

std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    for (std::size_t k = 0; k < text.size(); ++k) {
        const char c = text[k];
        if (quoted) {
            if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
                field += '"';
                ++k;
            } else if (c == '"') {
                quoted = false;
            } else {
                field += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            row.push_back(field);
            field.clear();
        } else if (c == '\r' && k + 1 < text.size() && text[k + 1] == '\n') {
            row.push_back(field);
            rows.push_back(row);
            row.clear();
            field.clear();
            ++k;
        } else {
            field += c;
        }
    }
    return rows;
}

TEST(DataExport, TablesHoldEveryFrameAndControlPoint) {
    Project project = tinyProject();
    project.keyFrames[1].name = "dome, \"half\"";  // a comma and quotes survive
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = project.exportSampling;
    evaluator.evaluate(project, evaluation);
    const auto metrics = parseCsv(metricsCsv(project, evaluator.frames()));
    ASSERT_EQ(metrics.size(), 6u);
    for (const auto& row : metrics) {
        EXPECT_EQ(row.size(), metrics[0].size());
    }
    EXPECT_EQ(metrics[0][4], "gap_mean_mm");
    EXPECT_EQ(metrics[3][2], "dome, \"half\"");
    for (int f = 0; f < 5; ++f) {
        EXPECT_NEAR(std::stod(metrics[f + 1][4]), evaluator.frames()[f].evaluation.gap.mean, 1e-9);
    }
    const CreasePattern pattern(project.pattern, 8);
    const auto parameters =
        parseCsv(parametersCsv(project, evaluator.frames(), pattern.creaseLength()));
    ASSERT_EQ(parameters.size(), 1u + 5u * (5u + 5u));
    const auto& last = parameters.back();  // frame 4, torsion at the last control point
    EXPECT_EQ(last[0], "4");
    EXPECT_EQ(last[3], "torsion_per_mm");
    EXPECT_NEAR(std::stod(last[5]), pattern.creaseLength(), 1e-9);
    EXPECT_NEAR(std::stod(last[6]), project.keyFrames[2].fold.torsion.back(), 1e-12);
    Project other = project;
    other.motion.frameCount = 7;
    EXPECT_THROW(metricsCsv(other, evaluator.frames()), InvalidInputError);
}

// === Golden files ============================================================================

TEST(ExportGolden, TinySphere) {
    const Project& project = tinyProject();
    expectGolden("tiny-sphere.fold", exportFold(project, allFrames(project)));
    const Model model = tinyClosedModel();
    const MeshHeader header{"Rotafold", project.title, "closed", 4};
    expectGolden("tiny-sphere-closed.obj", writeMesh(model.mesh, MeshFormat::Obj, header));
    expectGolden("tiny-sphere-closed.gltf", writeMesh(model.mesh, MeshFormat::Gltf, header));
    ExportOptions options = keyFrames(project);
    options.keyFrames = {2};
    const ExportedFrame frame = collectExportFrames(project, options).front();
    PageSetup fit;
    fit.fitToDrawing = true;
    PrintStyle dashes;
    dashes.mountainValley = MountainValleyStyle::Dashes;
    const auto pages = composePrintPages(
        creasePatternDrawing(project, frame, project.exportSampling, true), fit, dashes);
    expectGolden("tiny-sphere-crease-pattern.svg", vectorPageToSvg(pages.front(), project.title));
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = project.exportSampling;
    evaluator.evaluate(project, evaluation);
    expectGolden("tiny-sphere-metrics.csv", metricsCsv(project, evaluator.frames()));
    expectGolden("tiny-sphere-metrics-chart.svg",
                 vectorPageToSvg(metricsChartPage(project, evaluator.frames()), project.title));
}

}  // namespace
}  // namespace rotafold
