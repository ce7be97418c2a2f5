// rotafold-cli in-process: output, JSON, FOLD and OBJ exports read back, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "cli/cli_run.h"
#include "core/test_support.h"
#include "gui_spec.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

Result run(std::vector<std::string> arguments) {
    return test::runCli(arguments);
}

const std::string kExample = test::handMadeSpherePath();

fs::path scratch(const std::string& name) {
    return test::cliScratch(name);
}

nlohmann::json readJsonFile(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

TEST(Cli, InfoDescribesTheProject) {
    const Result r = run({"info", kExample});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("N = 6"), std::string::npos);
    EXPECT_NE(r.out.find("Key frames   8"), std::string::npos);
    EXPECT_NE(r.out.find("Motion       120 frames, linear"), std::string::npos);
    EXPECT_NE(r.out.find("closed"), std::string::npos);
    EXPECT_NE(r.out.find("174.7405992"), std::string::npos);
}

// Issue 19: the flagship example is a generated, checked motion. At its export sampling and its
// paper thickness (0.1 mm) no frame collides or has crossing rulings, and every frame is within
// the generator's default gap tolerances; its key frames are named by what they do.
TEST(Cli, TheBundledSphereFoldsWithoutCollisionsOrCrossingsInAnyFrame) {
    const std::string flagship = test::examplePath("origami-sphere-6.rfold");
    const Result r = run({"evaluate", flagship, "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto all = nlohmann::json::parse(r.out);
    ASSERT_EQ(all.size(), 120u);
    for (const auto& frame : all) {
        EXPECT_EQ(frame["crease_samples"], 161);
        EXPECT_EQ(frame["collisions"]["model_pairs"], 0) << frame["frame"];
        EXPECT_EQ(frame["ruling_crossings"], 0) << frame["frame"];
        EXPECT_TRUE(frame["valid"].get<bool>()) << frame["frame"];
        EXPECT_LE(frame["gap_mean_mm"].get<double>(), 0.25) << frame["frame"];
        EXPECT_LE(frame["gap_max_mm"].get<double>(), 1.0) << frame["frame"];
    }
    const Project project = readProjectFile(flagship);
    EXPECT_LE(project.keyFrames.size(), 8u);
    for (const KeyFrame& key : project.keyFrames) {
        EXPECT_FALSE(key.name.empty() || key.name.rfind("frame ", 0) == 0) << key.name;
    }
    // The table says which contact it judged at.
    EXPECT_NE(run({"evaluate", flagship, "--frame", "closed"}).out.find("contact below 0.1 mm"),
              std::string::npos);
}

TEST(Cli, EvaluateCoversEveryFrameOfTheMotion) {
    const Result r = run({"evaluate", kExample, "--json", "--samples", "41"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto all = nlohmann::json::parse(r.out);
    ASSERT_EQ(all.size(), 120u);
    for (std::size_t f = 0; f < all.size(); ++f) {
        EXPECT_EQ(all[f]["frame"], f);
        EXPECT_LE(all[f]["gap_mean_mm"].get<double>(), 0.5);
        EXPECT_EQ(all[f]["pose"], all[f]["key_frame"].is_null() ? "optimised" : "key frame");
    }
    // --frames all is the default (compared at a coarse sampling: the whole motion twice).
    const std::vector<std::string> coarse{"--json", "--samples", "21", "--gap-samples", "20"};
    std::vector<std::string> byDefault{"evaluate", kExample};
    byDefault.insert(byDefault.end(), coarse.begin(), coarse.end());
    std::vector<std::string> explicitAll = byDefault;
    explicitAll.insert(explicitAll.end(), {"--frames", "all"});
    EXPECT_EQ(run(explicitAll).out, run(byDefault).out);
    EXPECT_EQ(run({"evaluate", kExample, "--frames", "some"}).code, 2);
    EXPECT_EQ(run({"evaluate", kExample, "--frame", "3", "--frames", "all"}).code, 2);
    EXPECT_EQ(run({"evaluate", kExample, "--frame", "120"}).code, 1);
}

TEST(Cli, EvaluateKeyFramesOnly) {
    const Result r = run({"evaluate", kExample, "--json", "--frames", "keys"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto all = nlohmann::json::parse(r.out);
    ASSERT_EQ(all.size(), 8u);
    // The reference key frames: flat, dome and closed.
    const nlohmann::json frames = {all[0], all[1], all[7]};
    for (const auto& frame : frames) {
        for (const char* key : {"flatness_mm", "angle_sum_deg", "isometry_mm", "ruling_crossings",
                                "gap_mean_mm", "gap_max_mm"}) {
            EXPECT_TRUE(frame.contains(key)) << key;
        }
        EXPECT_LE(frame["flatness_mm"].get<double>(), 1e-4);
        EXPECT_EQ(frame["ruling_crossings"].get<int>(), 0);
    }
    EXPECT_NEAR(frames[1]["gap_mean_mm"].get<double>(), 0.438, 0.0005);
    EXPECT_NEAR(frames[2]["gap_mean_mm"].get<double>(), 0.0377, 0.0002);
    EXPECT_NEAR(frames[1]["gap_max_mm"].get<double>(), 1.666, 0.01);
}

TEST(Cli, EvaluateOneFrameByNameOrIndex) {
    const Result byName = run({"evaluate", kExample, "--frame", "dome", "--json"});
    const Result byIndex = run({"evaluate", kExample, "--frame", "60", "--json"});
    ASSERT_EQ(byName.code, 0);
    EXPECT_EQ(byName.out, byIndex.out);
    EXPECT_EQ(nlohmann::json::parse(byName.out).size(), 1u);
    const Result text = run({"evaluate", kExample, "--samples", "81", "--frames", "keys"});
    EXPECT_EQ(text.code, 0);
    EXPECT_NE(text.out.find("n = 81"), std::string::npos);
}

// The FOLD spec's structural rules, checked on one frame's arrays.
void checkFoldArrays(const nlohmann::json& frame, std::size_t vertexCount, int dimensions) {
    const auto& coords = frame["vertices_coords"];
    ASSERT_EQ(coords.size(), vertexCount);
    for (const auto& c : coords) {
        ASSERT_EQ(c.size(), static_cast<std::size_t>(dimensions));
    }
    const auto& edges = frame["edges_vertices"];
    const auto& assignment = frame["edges_assignment"];
    // The sheet's crease pattern gives assignments only (every crease is at 0° there).
    const nlohmann::json angle = frame.contains("edges_foldAngle")
                                     ? frame["edges_foldAngle"]
                                     : nlohmann::json(std::vector<double>(edges.size(), 0.0));
    ASSERT_EQ(edges.size(), assignment.size());
    ASSERT_EQ(edges.size(), angle.size());
    std::set<std::pair<int, int>> seen;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const int a = edges[e][0], b = edges[e][1];
        ASSERT_GE(a, 0);
        ASSERT_LT(static_cast<std::size_t>(b), vertexCount);
        ASSERT_NE(a, b);
        EXPECT_TRUE(seen.insert({std::min(a, b), std::max(a, b)}).second) << "duplicate edge";
        const std::string kind = assignment[e];
        const double fold = angle[e];
        EXPECT_GE(fold, -180.0);
        EXPECT_LE(fold, 180.0);
        if (kind == "M") {
            EXPECT_LE(fold, 0.0);
        } else if (kind == "V") {
            EXPECT_GE(fold, 0.0);
        } else {
            EXPECT_TRUE(kind == "B" || kind == "F" || kind == "J") << kind;
            EXPECT_EQ(fold, 0.0);
        }
    }
    for (const auto& face : frame["faces_vertices"]) {
        ASSERT_GE(face.size(), 3u);
        for (const auto& v : face) {
            ASSERT_LT(v.get<std::size_t>(), vertexCount);
        }
    }
}

TEST(Cli, ExportFoldFollowsTheSpec) {
    for (const std::string layout : {"sheet", "pieces"}) {
        SCOPED_TRACE(layout);
        const fs::path out = scratch("sphere-" + layout + ".fold");
        const Result r =
            run({"export", kExample, "--format", "fold", "--mesh", layout, "-o", out.string()});
        ASSERT_EQ(r.code, 0) << r.err;
        // The sheet says how large it is and how well it holds the frames.
        EXPECT_EQ(r.out.find("one sheet:") != std::string::npos, layout == "sheet") << r.out;
        const auto fold = readJsonFile(out);
        EXPECT_EQ(fold["file_spec"].get<double>(), 1.2);
        EXPECT_EQ(fold["frame_unit"], "mm");
        EXPECT_NE(fold["file_creator"].get<std::string>().find("Rotafold"), std::string::npos);
        const std::size_t vertices = fold["vertices_coords"].size();
        checkFoldArrays(fold, vertices, 2);
        // Faces are counter-clockwise on the flat pattern.
        for (const auto& face : fold["faces_vertices"]) {
            double area = 0.0;
            for (std::size_t k = 0; k < face.size(); ++k) {
                const auto& p = fold["vertices_coords"][face[k].get<int>()];
                const auto& q = fold["vertices_coords"][face[(k + 1) % face.size()].get<int>()];
                area += p[0].get<double>() * q[1].get<double>() -
                        q[0].get<double>() * p[1].get<double>();
            }
            EXPECT_GT(area, 0.0);
        }
        // Every kind of edge is there: creases both ways, the paper edge, rulings (pieces) or the
        // triangulation's joins (one sheet).
        std::set<std::string> kinds(fold["edges_assignment"].begin(),
                                    fold["edges_assignment"].end());
        EXPECT_EQ(kinds, (std::set<std::string>{"B", layout == "sheet" ? "J" : "F", "M", "V"}));
        const auto& frames = fold["file_frames"];
        ASSERT_EQ(frames.size(), 8u);
        for (const auto& frame : frames) {
            EXPECT_TRUE(frame["frame_inherit"].get<bool>());
            EXPECT_EQ(frame["frame_classes"], nlohmann::json::array({"foldedForm"}));
            nlohmann::json merged = fold;
            merged.erase("file_frames");
            for (const auto& [key, value] : frame.items()) {
                merged[key] = value;
            }
            checkFoldArrays(merged, merged["vertices_coords"].size(), 3);
            // Custom data stays under the namespace.
            for (const auto& [key, value] : frame.items()) {
                EXPECT_TRUE(key.rfind("frame_", 0) == 0 || key.rfind("vertices_", 0) == 0 ||
                            key.rfind("edges_", 0) == 0 || key.rfind("faces_", 0) == 0 ||
                            key.rfind("rotafold:", 0) == 0)
                    << key;
            }
        }
        // The closed frame shares the crease pattern's vertices; so does every frame of the sheet.
        EXPECT_EQ(frames[7]["vertices_coords"].size(), vertices);
        EXPECT_EQ(frames[7].count("faces_vertices"), 0u);
        if (layout == "sheet") {
            for (const auto& frame : frames) {
                EXPECT_EQ(frame["vertices_coords"].size(), vertices);
                EXPECT_EQ(frame.count("faces_vertices") + frame.count("edges_vertices"), 0u);
            }
        }
    }
}

TEST(Cli, ExportFoldAllFramesIsAnAnimation) {
    const fs::path out = scratch("motion.fold");
    // A coarse sheet (its layout is tested elsewhere): the test is about the frames.
    const Result r =
        run({"export", kExample, "--format", "fold", "--all-frames", "--samples", "21",
             "--edge-length", "20", "--isometry-tolerance", "0.5", "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto fold = readJsonFile(out);
    EXPECT_EQ(fold["file_classes"], nlohmann::json::array({"animation"}));
    const auto& frames = fold["file_frames"];
    ASSERT_EQ(frames.size(), 120u);
    for (std::size_t f = 0; f < frames.size(); ++f) {
        EXPECT_EQ(frames[f]["rotafold:frame"], f);
        EXPECT_EQ(frames[f]["frame_classes"], nlohmann::json::array({"foldedForm"}));
    }
    EXPECT_EQ(frames[60]["frame_title"], "dome");
    EXPECT_EQ(frames[61]["frame_title"], "frame 61");
    EXPECT_EQ(frames[61].count("rotafold:key_frame_index"), 0u);
    // The FOLD file opens as the project it came from; changing it needs a project file.
    const Result info = run({"info", out.string()});
    ASSERT_EQ(info.code, 0) << info.err;
    EXPECT_NE(info.out.find("Key frames   8"), std::string::npos);
    EXPECT_EQ(run({"add-keyframe", out.string(), "--frame", "30"}).code, 2);
    // One interpolated frame alone.
    const fs::path one = scratch("frame-30.fold");
    ASSERT_EQ(
        run({"export", kExample, "--format", "fold", "--frame", "30", "-o", one.string()}).code, 0);
    EXPECT_EQ(readJsonFile(one)["file_frames"].size(), 1u);
    // Meshes of several frames are a numbered series.
    const fs::path series = scratch("series.ply");
    ASSERT_EQ(
        run({"export", kExample, "--frames", "keys", "--samples", "9", "-o", series.string()}).code,
        0);
    for (const char* name : {"series-0000.ply", "series-0060.ply", "series-0119.ply"}) {
        EXPECT_TRUE(fs::exists(series.parent_path() / name)) << name;
    }
}

TEST(Cli, AddKeyframeTurnsAnInterpolatedFrameIntoAKeyFrame) {
    const fs::path copy = scratch("add-key.rfold");
    fs::copy_file(kExample, copy, fs::copy_options::overwrite_existing);
    const Result r = run({"add-keyframe", copy.string(), "--frame", "90"});
    ASSERT_EQ(r.code, 0) << r.err;
    const Project project = readProjectFile(copy);
    ASSERT_EQ(project.keyFrames.size(), 9u);
    const int index = project.keyFrameAt(90);
    ASSERT_GE(index, 0);
    EXPECT_EQ(project.keyFrames[index].name, "frame 90");
    // The new key frame shows what the interpolated frame showed (same shape, same pose).
    const auto before = nlohmann::json::parse(
        run({"evaluate", kExample, "--frame", "90", "--json", "--samples", "41"}).out);
    const auto after = nlohmann::json::parse(
        run({"evaluate", copy.string(), "--frame", "90", "--json", "--samples", "41"}).out);
    EXPECT_EQ(after[0]["pose"], "key frame");
    EXPECT_NEAR(after[0]["gap_mean_mm"].get<double>(), before[0]["gap_mean_mm"].get<double>(),
                1e-6);
    EXPECT_EQ(run({"add-keyframe", copy.string(), "--frame", "90"}).code, 1);  // a key now
    EXPECT_EQ(run({"add-keyframe", copy.string()}).code, 2);
}

TEST(Cli, ExportObjWritesOneFilePerKeyFrame) {
    const fs::path out = scratch("sphere.obj");
    const Result r = run({"export", kExample, "--format", "obj", "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* name : {"sphere-0000.obj", "sphere-0060.obj", "sphere-0119.obj"}) {
        std::ifstream in(out.parent_path() / name);
        ASSERT_TRUE(in) << name;
        int vertices = 0, normals = 0, faces = 0, groups = 0;
        std::string line;
        while (std::getline(in, line)) {
            vertices += line.rfind("v ", 0) == 0;
            normals += line.rfind("vn ", 0) == 0;
            faces += line.rfind("f ", 0) == 0;
            groups += line.rfind("g ", 0) == 0;
        }
        EXPECT_EQ(groups, 6);
        EXPECT_GT(vertices, 6 * 161);
        EXPECT_EQ(normals, faces);
    }
    const fs::path single = scratch("closed-only.obj");
    EXPECT_EQ(
        run({"export", kExample, "--format", "obj", "--frame", "closed", "-o", single.string()})
            .code,
        0);
    EXPECT_TRUE(fs::exists(single));
}

TEST(Cli, EvaluateDetailListsGapSamplesAndCollisions) {
    const Result r =
        run({"evaluate", kExample, "--json", "--detail", "--samples", "41", "--frames", "keys"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto keys = nlohmann::json::parse(r.out);
    for (const auto& frame : keys) {
        EXPECT_EQ(frame["gap_per_sample"].size(), 100u);
    }
    const nlohmann::json frames = {keys[0], keys[1], keys[7]};  // flat, dome, closed
    for (const auto& frame : frames) {
        const auto& samples = frame["gap_per_sample"];
        ASSERT_EQ(samples.size(), 100u);
        double sum = 0.0;
        for (const auto& s : samples) {
            sum += s["gap_mm"].get<double>();
            EXPECT_GE(s["material_gap_mm"].get<double>(), s["gap_mm"].get<double>() - 1e-12);
        }
        EXPECT_NEAR(sum / 100.0, frame["gap_mean_mm"].get<double>(), 1e-12);
        const auto& collisions = frame["collisions"];
        EXPECT_EQ(collisions["pairs"].empty(), collisions["model_pairs"].get<int>() == 0);
    }
    // The closed fan's neighbouring fins pass through each other (see the core tests).
    EXPECT_EQ(frames[0]["collisions"]["model_pairs"], 0);
    EXPECT_EQ(frames[1]["collisions"]["model_pairs"], 0);
    EXPECT_GT(frames[2]["collisions"]["model_pairs"].get<int>(), 0);
    const Result text = run({"evaluate", kExample, "--frame", "dome", "--detail"});
    EXPECT_NE(text.out.find("gap per sample"), std::string::npos);
    // Penetrations below a paper thickness of 0.5 mm count as touching.
    const auto thick = nlohmann::json::parse(
        run({"evaluate", kExample, "--frame", "closed", "--json", "--contact-tolerance", "0.5"})
            .out);
    EXPECT_EQ(thick[0]["collisions"]["model_pairs"], 0);
    EXPECT_EQ(run({"evaluate", kExample, "--contact-tolerance", "-1"}).code, 2);
    // The gap's sample count is a setting; the mean depends on it slightly (MATH.md §5.2).
    const auto coarse = nlohmann::json::parse(
        run({"evaluate", kExample, "--frame", "dome", "--json", "--detail", "--gap-samples", "25"})
            .out);
    EXPECT_EQ(coarse[0]["gap_per_sample"].size(), 25u);
    EXPECT_GT(coarse[0]["gap_mean_mm"].get<double>(), frames[1]["gap_mean_mm"].get<double>());
    EXPECT_EQ(run({"evaluate", kExample, "--gap-samples", "1"}).code, 1);
}

TEST(Cli, OptimizePoseRestoresAPerturbedProject) {
    // Spoil the dome's pose (a 6° turn and 5 mm shift), then let optimize-pose repair it.
    Project project = readProjectFile(kExample);
    KeyFrame& dome = project.keyFrames[1];
    ASSERT_EQ(dome.name, "dome");
    dome.pose.rotation =
        Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 0).normalized()) * dome.pose.rotation;
    dome.pose.translation += Eigen::Vector3d(3, -4, 0);
    const fs::path spoiled = scratch("spoiled.rfold");
    writeProjectFile(spoiled, project);
    const fs::path repaired = scratch("repaired.rfold");
    const Result r =
        run({"optimize-pose", spoiled.string(), "--frame", "dome", "-o", repaired.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote"), std::string::npos);
    // The input is untouched; the output has the reference gap again.
    EXPECT_EQ(readProjectFile(spoiled).keyFrames[1].pose, dome.pose);
    const auto frames = nlohmann::json::parse(
        run({"evaluate", repaired.string(), "--frame", "dome", "--json"}).out);
    EXPECT_NEAR(frames[0]["gap_mean_mm"].get<double>(), 0.4378, 0.002);
    // Without -o the file itself is updated; the apex can be held on the axis.
    ASSERT_EQ(run({"optimize-pose", spoiled.string(), "--apex-on-axis", "--frame", "60"}).code, 0);
    const auto held =
        nlohmann::json::parse(run({"evaluate", spoiled.string(), "--frame", "60", "--json"}).out);
    EXPECT_NEAR(held[0]["gap_mean_mm"].get<double>(), 0.777, 0.005);
    // Optimised for the material gap, that gap is smaller than at the paper metric's optimum.
    const double materialAtPaperOptimum = frames[0]["material_gap_mean_mm"].get<double>();
    const fs::path material = scratch("material.rfold");
    ASSERT_EQ(run({"optimize-pose", repaired.string(), "--material-gap", "--frame", "dome", "-o",
                   material.string()})
                  .code,
              0);
    const auto materialFrames =
        nlohmann::json::parse(run({"evaluate", material.string(), "--frame", "60", "--json"}).out);
    EXPECT_LT(materialFrames[0]["material_gap_mean_mm"].get<double>(),
              materialAtPaperOptimum - 0.01);
}

// The option table drives the parser, --help and the manual page: each option of the table is
// in all three, and an option is accepted exactly by the commands the table gives it.
std::string exampleValue(const app::OptionSpec& option) {
    switch (option.kind) {
        case app::ValueKind::Flag:
            return "";
        case app::ValueKind::Length:
            return "1.5";
        case app::ValueKind::PositiveInt:
            return "3";
        case app::ValueKind::Choice:
            return std::string(option.argument.substr(0, option.argument.find('|')));
        case app::ValueKind::Text:
            return "x";
    }
    return "";
}

TEST(CliOptions, EveryParsedOptionIsInTheHelpAndTheManualPage) {
    const Result help = run({"--help"});
    ASSERT_EQ(help.code, 0);
    EXPECT_EQ(help.out, cli::usageText());
    const std::string page = app::manualPage(cli::program(), "9.9", "2026-01-01");
    // roff writes an option's leading dashes as minus signs.
    auto roffName = [](std::string_view name) {
        std::string escaped;
        for (; name.starts_with('-'); name.remove_prefix(1)) {
            escaped += "\\-";
        }
        return escaped + std::string(name);
    };
    for (const app::OptionSpec& option : cli::program().options) {
        const std::string label = (option.alias.empty() ? "" : std::string(option.alias) + ", ") +
                                  std::string(option.name);
        EXPECT_NE(help.out.find("\n  " + label), std::string::npos)
            << option.name << " is parsed but not in --help";
        EXPECT_NE(page.find("\\fB" + roffName(option.name) + "\\fR"), std::string::npos)
            << option.name << " is parsed but not in rotafold-cli(1)";
    }
    for (const app::CommandSpec& command : cli::program().commands) {
        const std::string arguments(command.arguments);
        EXPECT_NE(help.out.find("\n  " + std::string(command.name) + " " + arguments),
                  std::string::npos)
            << command.name;
        EXPECT_NE(page.find("\\fB" + roffName(command.name) + "\\fR " + arguments),
                  std::string::npos)
            << command.name;
    }
    // It had drifted before the table: parsed, but missing from the hand-written help.
    EXPECT_NE(help.out.find("--all-frames"), std::string::npos);
    const std::string guiPage = app::manualPage(app::guiProgram(), "9.9", "2026-01-01");
    for (const app::OptionSpec& option : app::guiProgram().options) {
        EXPECT_NE(guiPage.find("\\fB" + roffName(option.name) + "\\fR"), std::string::npos)
            << option.name << " is not in rotafold(1)";
    }
}

TEST(CliOptions, EachOptionAppliesExactlyToTheCommandsOfTheTable) {
    const app::ProgramSpec& program = cli::program();
    for (const app::OptionSpec& option : program.options) {
        if (option.name == "--help" || option.name == "--version") {
            continue;  // answered before any parsing
        }
        for (std::size_t c = 0; c < program.commands.size(); ++c) {
            std::vector<std::string> arguments{std::string(program.commands[c].name), "f.rfold",
                                               std::string(option.name)};
            if (option.kind != app::ValueKind::Flag) {
                arguments.push_back(exampleValue(option));
            }
            const bool applies = option.commands & app::commandBit(static_cast<int>(c));
            if (applies) {
                EXPECT_NO_THROW(cli::Arguments::parse(arguments))
                    << option.name << " with " << program.commands[c].name;
                const cli::Arguments parsed = cli::Arguments::parse(arguments);
                EXPECT_EQ(static_cast<std::size_t>(parsed.command()), c);
                EXPECT_EQ(parsed.file(), "f.rfold");
            } else {
                try {
                    cli::Arguments::parse(arguments);
                    ADD_FAILURE() << option.name << " accepted by " << program.commands[c].name;
                } catch (const cli::UsageError& error) {
                    EXPECT_NE(std::string(error.what()).find("does not apply to"),
                              std::string::npos)
                        << error.what();
                }
            }
        }
    }
    // Values are checked when they are read, with the option named.
    try {
        cli::Arguments::parse({"evaluate", "f.rfold", "--frames", "some"});
        ADD_FAILURE();
    } catch (const cli::UsageError& error) {
        EXPECT_STREQ(error.what(), "--frames takes all or keys (got 'some')");
    }
    const Result wrongCommand = run({"optimize-motion", kExample, "--samples", "41"});
    EXPECT_EQ(wrongCommand.code, 2);
    EXPECT_NE(wrongCommand.err.find("--samples does not apply to optimize-motion"),
              std::string::npos);
}

TEST(Cli, ExitCodes) {
    EXPECT_EQ(run({}).code, 2);
    const Result help = run({"--help"});
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("--keep-final-fold"), std::string::npos);
    EXPECT_EQ(run({"frobnicate", kExample}).code, 2);
    EXPECT_EQ(run({"info"}).code, 2);
    EXPECT_EQ(run({"evaluate", kExample, "--bogus"}).code, 2);
    EXPECT_EQ(run({"evaluate", kExample, "--samples", "zero"}).code, 2);
    EXPECT_EQ(run({"export", kExample, "--format", "3ds", "-o", "x"}).code, 2);
    EXPECT_EQ(run({"export", kExample, "-o", "table.csv"}).code, 2);  // which table?
    EXPECT_EQ(run({"export", kExample, "-o", "x.svg", "--page", "B7"}).code, 1);
    EXPECT_EQ(run({"export", kExample, "-o", "x.svg", "--style", "wavy"}).code, 2);
    const Result missing = run({"info", "/nonexistent/file.rfold"});
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
    const Result bad = run({"evaluate", test::dataPath("bad/unknown-version.rfold")});
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("/version"), std::string::npos);
    const Result noFrame = run({"evaluate", kExample, "--frame", "sideways"});
    EXPECT_EQ(noFrame.code, 1);
    EXPECT_NE(noFrame.err.find("there is no frame 'sideways'"), std::string::npos);
    EXPECT_EQ(run({"evaluate", kExample, "--samples", "2"}).code, 1);
    EXPECT_EQ(run({"optimize-pose"}).code, 2);
    EXPECT_EQ(run({"optimize-pose", "/nonexistent/file.rfold"}).code, 1);
}

}  // namespace
TEST(Cli, ExportsTheCreasePatternTablesAndChart) {
    // The crease pattern: tiled SVG pages, a one-page PDF of the sheet's size.
    const fs::path svg = scratch("pattern.svg");
    Result r = run(
        {"export", kExample, "-o", svg.string(), "--page", "A4", "--rulings", "--samples", "21"});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* name : {"pattern-0001.svg", "pattern-0004.svg"}) {
        EXPECT_TRUE(fs::exists(svg.parent_path() / name)) << name;
    }
    const fs::path pdf = scratch("pattern.pdf");
    r = run({"export", kExample, "-o", pdf.string(), "--page", "fit", "--style", "dashes",
             "--samples", "21"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("1 page(s) of 366.41 x 430 mm"), std::string::npos) << r.out;
    std::ifstream in(pdf, std::ios::binary);
    std::string head(5, '\0');
    in.read(head.data(), 5);
    EXPECT_EQ(head, "%PDF-");
    // Tables and the chart cover every frame.
    const fs::path metrics = scratch("metrics.csv");
    r = run(
        {"export", kExample, "--format", "metrics-csv", "--samples", "21", "-o", metrics.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream table(metrics);
    int lines = 0;
    for (std::string line; std::getline(table, line);) {
        ++lines;
    }
    EXPECT_EQ(lines, 121);
    const fs::path chart = scratch("chart.png");
    r = run({"export", kExample, "--format", "chart-png", "--samples", "21", "--dpi", "96", "-o",
             chart.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GT(fs::file_size(chart), 1000u);
    EXPECT_EQ(
        run({"export", kExample, "--format", "chart-svg", "--frame", "3", "-o", "c.svg"}).code, 2);
}

TEST(Cli, OptimizeMotionWritesAGeneratedMotion) {
    const fs::path out = scratch("generated.rfold");
    const Result r = run({"optimize-motion", test::dataPath("export/tiny-sphere.rfold"),
                          "--evaluations", "40", "--max-key-frames", "4", "-o", out.string()});
    // 0 within tolerance, 1 when the tolerances were not reached: the motion is written anyway.
    EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
    EXPECT_NE(r.out.find("key frames"), std::string::npos) << r.out;
    const Project generated = readProjectFile(out);
    EXPECT_LE(generated.keyFrames.size(), 4u);
    EXPECT_GE(generated.keyFrames.size(), 2u);
    EXPECT_EQ(run({"optimize-motion", kExample, "--tolerance", "0", "-o", out.string()}).code, 1);
    EXPECT_EQ(run({"optimize-motion", kExample, "--tolerance", "abc"}).code, 2);
}

// repair on a design that already closes says so and writes it unchanged (the very bytes); its
// options are checked before anything is searched. (The repair of designs that cannot close is
// the acceptance tests': a minute each.)
TEST(Cli, RepairLeavesADesignThatClosesUnchangedAndRefusesBadOptions) {
    const std::string sphere = test::examplePath("origami-sphere-6.rfold");
    const fs::path out = scratch("repaired.rfold");
    fs::remove(out);
    Result r = run({"repair", sphere, "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("already closes"), std::string::npos) << r.out;
    auto bytes = [](const fs::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EXPECT_EQ(bytes(out), bytes(sphere));
    r = run({"repair", sphere, "--json", "--allow-rim", "--fold-band", "any", "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(r.out);
    EXPECT_TRUE(report.at("already_closes").get<bool>());
    EXPECT_TRUE(report.at("alternatives").empty());
    EXPECT_TRUE(report.at("design_state").at("closes").get<bool>());
    EXPECT_EQ(report.at("written").get<std::string>(), out.string());
    for (const std::vector<std::string>& bad : {std::vector<std::string>{"--fold-band", "wide"},
                                                {"--fold-band", "200"},
                                                {"--alternative", "0"},
                                                {"--fold-band", "-3"}}) {
        std::vector<std::string> arguments{"repair", sphere};
        arguments.insert(arguments.end(), bad.begin(), bad.end());
        const Result refused = run(arguments);
        EXPECT_EQ(refused.code, 2) << bad[0] << " " << bad[1] << ": " << refused.err;
        EXPECT_NE(refused.err.find(bad[0]), std::string::npos) << refused.err;
    }
    EXPECT_EQ(run({"repair", sphere, "--samples", "41"}).code, 2);  // not an option of repair
}

}  // namespace rotafold
