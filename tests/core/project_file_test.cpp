// Project file v3 (and the v1 and v2 migrations): exact round trips, atomic writes, and a clear
// error for every bad file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/project_file.h"
#include "rotafold/ruling_design.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

fs::path scratchDirectory() {
    const fs::path dir =
        fs::temp_directory_path() / ("rotafold-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

const std::string kReferenceV1 = "reference/reference-motion-v1.rfold";

TEST(ProjectFile, ExampleIsAMotionFromFlatToClosed) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    EXPECT_EQ(project.motion.frameCount, 120);
    EXPECT_EQ(project.motion.interpolation, Interpolation::Linear);
    EXPECT_TRUE(project.motion.optimisePoseEveryFrame);
    ASSERT_GE(project.keyFrames.size(), 3u);
    EXPECT_EQ(project.keyFrames.front().name, "flat");
    EXPECT_EQ(project.keyFrames.front().frame, 0);
    EXPECT_EQ(project.keyFrames.back().name, "closed");
    EXPECT_EQ(project.keyFrames.back().frame, 119);
    EXPECT_EQ(project.pattern.segmentCount, 6);
    EXPECT_EQ(project.exportSampling.creaseSamples, 161);
}

TEST(ProjectFile, VersionOneIsMigrated) {
    // The reference project of MATH.md §5.7 in format version 1: key frames at times 0, 0.5, 1.
    const Project project = readProjectFile(test::dataPath(kReferenceV1));
    EXPECT_EQ(project.motion.frameCount, 41);  // the prototype's frame count
    ASSERT_EQ(project.keyFrames.size(), 3u);
    EXPECT_EQ(project.keyFrames[1].name, "dome");
    EXPECT_EQ(project.keyFrames[1].frame, 20);
    EXPECT_EQ(project.keyFrames[2].frame, 40);
    EXPECT_EQ(project.motion.interpolation, Interpolation::Linear);
    // Saved again it is the current version and reads back identical.
    const std::string text = serializeProject(project);
    EXPECT_NE(text.find("\"version\": " + std::to_string(kProjectFormatVersion)),
              std::string::npos);
    EXPECT_EQ(parseProject(text), project);

    // Times that do not land on 41 frames pick a finer motion; constants spread over profiles.
    auto json = test::readJson(kReferenceV1);
    json["key_frames"][1]["time"] = 0.3125;
    json["key_frames"][1]["torsion_per_mm"] = {0.0035};
    const Project finer = parseProject(json.dump());
    EXPECT_EQ(finer.motion.frameCount, 81);
    EXPECT_EQ(finer.keyFrames[1].frame, 25);
    EXPECT_EQ(finer.keyFrames[1].fold.torsion, std::vector<double>(5, 0.0035));
}

TEST(ProjectFile, ReferenceKeysReproduceTheReferenceGapsAndDevelopability) {
    const Project project = readProjectFile(test::dataPath(kReferenceV1));
    const SegmentBuilder builder = makeBuilder(project, project.exportSampling);
    const FrameEvaluation dome = evaluateKeyFrame(builder, project, 1);
    const FrameEvaluation closed = evaluateKeyFrame(builder, project, 2);
    EXPECT_NEAR(dome.gap.mean, 0.4378, 0.0005);
    EXPECT_NEAR(closed.gap.mean, 0.0377, 0.0002);
    for (int k = 0; k < 3; ++k) {
        const FrameEvaluation e = evaluateKeyFrame(builder, project, k);
        EXPECT_LE(e.metrics.flatnessMax, 1e-4) << k;
        EXPECT_LE(e.metrics.angleSumErrorMax, 1e-4) << k;
        EXPECT_LE(e.metrics.isometryMax, 1e-4) << k;
        EXPECT_TRUE(e.metrics.valid()) << k;
        EXPECT_EQ(e.metrics.rulingCrossingCount(), 0) << k;
    }
}

TEST(ProjectFile, RoundTripIsExact) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const std::string text = serializeProject(project);
    const Project again = parseProject(text);
    EXPECT_EQ(again, project);
    EXPECT_EQ(serializeProject(again), text);

    // Awkward doubles survive too.
    Project odd = project;
    odd.title = "ünïcödé \"quoted\"\n";
    odd.keyFrames[1].fold.torsion = {1e-300, -0.1 + 0.2, 3.0000000000000004e-3, 0.0, -1e-3};
    odd.keyFrames[1].pose.translation = {1.0 / 3.0, -2.0 / 7.0, 0.0};
    odd.pattern.rim = RimShape::Arc;
    odd.motion.interpolation = Interpolation::MonotoneCubic;
    odd.motion.optimisePoseEveryFrame = false;
    odd.motion.paperThickness = 0.3;
    EXPECT_EQ(parseProject(serializeProject(odd)), odd);
}

// A key frame designed by its rulings keeps that form through a save and reads back exactly;
// its fold is derived from the rulings on load (MATH.md §1.9).
TEST(ProjectFile, AKeyFrameDesignedByRulingsReadsBackExactly) {
    Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const CreasePattern pattern(project.pattern);
    KeyFrame& key = project.keyFrames[1];
    RulingParameters design = rulingsOfFold(pattern, key.fold, project.rulingControlCount());
    design.leftAngle[4] += 2.0 * test::kDeg;  // a design no fold meets exactly
    key.fold = fitFoldToRulings(pattern, design, key.fold).fold;
    key.rulings = design;
    project.rulingControlPoints = 9;
    const std::string text = serializeProject(project);
    EXPECT_NE(text.find("\"rulings\""), std::string::npos);
    EXPECT_NE(text.find("\"ruling_control_points\": 9"), std::string::npos);
    EXPECT_EQ(parseProject(text), project);

    // Rulings edited by hand: the stored fold no longer agrees, the fold is derived again.
    auto json = nlohmann::json::parse(text);
    json["key_frames"][1]["rulings"]["left_rad"][4] = design.leftAngle[4] - 3.0 * test::kDeg;
    const Project edited = parseProject(json.dump());
    RulingParameters editedDesign = design;
    editedDesign.leftAngle[4] -= 3.0 * test::kDeg;
    EXPECT_EQ(edited.keyFrames[1].rulings, editedDesign);
    const RulingFit expected = fitFoldToRulings(pattern, editedDesign, key.fold);
    for (std::size_t j = 0; j < key.fold.foldAngle.size(); ++j) {
        EXPECT_NEAR(edited.keyFrames[1].fold.foldAngle[j], expected.fold.foldAngle[j], 1e-9);
    }
    EXPECT_GT(std::abs(edited.keyFrames[1].fold.foldAngle[4] - key.fold.foldAngle[4]), 1e-4);

    // A version-2 file has no rulings: every key frame is in the fold form.
    const Project old = readProjectFile(test::handMadeSpherePath());
    for (const KeyFrame& k : old.keyFrames) {
        EXPECT_FALSE(k.rulings);
    }
}

TEST(ProjectFile, BadRulingsAreRefusedNamingTheField) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    auto json = nlohmann::json::parse(serializeProject(project));
    auto expectError = [&](const nlohmann::json& rulings, const std::string& field,
                           const std::string& words) {
        auto bad = json;
        bad["key_frames"][1]["rulings"] = rulings;
        try {
            parseProject(bad.dump(), "bad.rfold");
            FAIL() << "accepted " << rulings.dump();
        } catch (const FileFormatError& error) {
            EXPECT_EQ(error.field(), field) << error.what();
            EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
        }
    };
    const nlohmann::json left = {1.2, 1.3, 1.4}, right = {1.6, 1.7, 1.8};
    expectError({{"right_rad", right}, {"fold_angle_at_start_rad", 2.0}},
                "/key_frames/1/rulings/left_rad", "missing");
    expectError({{"left_rad", left}, {"right_rad", {1.6}}, {"fold_angle_at_start_rad", 2.0}},
                "/key_frames/1/rulings", "as many left as right");
    expectError(
        {{"left_rad", {1.2, 0.01, 1.4}}, {"right_rad", right}, {"fold_angle_at_start_rad", 2.0}},
        "/key_frames/1/rulings", "left ruling 2");
    expectError({{"left_rad", left}, {"right_rad", right}, {"fold_angle_at_start_rad", 0.0}},
                "/key_frames/1/rulings", "flat");
    expectError({{"left_rad", {0.35, 0.35, 0.35}},
                 {"right_rad", {2.8, 2.8, 2.8}},
                 {"fold_angle_at_start_rad", 3.0}},
                "/key_frames/1/rulings", "180°");
    json["ruling_control_points"] = 0;
    try {
        parseProject(json.dump());
        FAIL();
    } catch (const FileFormatError& error) {
        EXPECT_EQ(error.field(), "/ruling_control_points");
    }
}

TEST(ProjectFile, BundledExampleIsWrittenByteForByte) {
    // The example is a golden file: saving it again reproduces it exactly.
    const std::string path = test::examplePath("origami-sphere-6.rfold");
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(serializeProject(readProjectFile(path)), bytes);
    // Format and version come first, for people and tools that peek at the file.
    EXPECT_EQ(bytes.rfind("{\n  \"format\": \"rotafold-project\",\n  \"version\": 3,", 0), 0u);
}

std::string readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t filesIn(const fs::path& folder) {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

TEST(ProjectFile, WriteIsAtomicAndReadable) {
    const fs::path folder = scratchDirectory() / "atomic";
    fs::remove_all(folder);
    fs::create_directories(folder);
    const fs::path path = folder / "round-trip.rfold";
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    writeProjectFile(path, project);
    EXPECT_EQ(readProjectFile(path), project);
    EXPECT_EQ(filesIn(folder), 1u);  // no temporary left behind
    // Writing into a folder that does not exist fails and leaves nothing behind.
    EXPECT_THROW(writeProjectFile(folder / "missing" / "x.rfold", project), Error);
}

TEST(ProjectFile, ASaveInterruptedAtAnyStepLeavesTheOldFileIntact) {
    const fs::path folder = scratchDirectory() / "interrupted";
    fs::remove_all(folder);
    fs::create_directories(folder);
    const fs::path path = folder / "project.rfold";
    const Project old = readProjectFile(test::dataPath(kReferenceV1));
    writeProjectFile(path, old);
    const std::string oldBytes = readBytes(path);
    // A project big enough to need several write chunks.
    Project changed = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    changed.title = std::string(300000, 'x');
    const std::string newBytes = serializeProject(changed);
    ASSERT_GT(newBytes.size(), 4u * 65536u);

    struct Failure {
        WriteStep step;
        int chunk;
    };
    std::vector<Failure> failures{{WriteStep::CreateTemporary, 0},
                                  {WriteStep::Sync, 0},
                                  {WriteStep::Close, 0},
                                  {WriteStep::Rename, 0}};
    for (int chunk = 0; chunk * 65536 < static_cast<int>(newBytes.size()); ++chunk) {
        failures.push_back({WriteStep::WriteChunk, chunk});
    }
    for (const Failure& failure : failures) {
        const auto fault = [&](WriteStep step, int chunk) {
            return step == failure.step && chunk == failure.chunk;
        };
        try {
            writeProjectFile(path, changed, fault);
            ADD_FAILURE() << "the failing save reported success";
        } catch (const Error& error) {
            EXPECT_NE(std::string(error.what()).find("the file on disk is unchanged"),
                      std::string::npos)
                << error.what();
        }
        EXPECT_EQ(readBytes(path), oldBytes)
            << "step " << static_cast<int>(failure.step) << " chunk " << failure.chunk;
        EXPECT_EQ(filesIn(folder), 1u) << "a temporary was left behind";
    }
    // Failing to flush the folder after the rename: the new file is in place, and it is said.
    EXPECT_THROW(
        writeProjectFile(path, changed,
                         [](WriteStep step, int) { return step == WriteStep::SyncFolder; }),
        Error);
    EXPECT_EQ(readBytes(path), newBytes);
    // And an uninterrupted save replaces it.
    writeProjectFile(path, old);
    EXPECT_EQ(readBytes(path), oldBytes);
    EXPECT_EQ(filesIn(folder), 1u);
}

TEST(ProjectFile, OlderVersionFieldsAreOptional) {
    // Sampling may be omitted: the defaults apply (editing at the export sampling).
    std::string text =
        serializeProject(readProjectFile(test::examplePath("origami-sphere-6.rfold")));
    auto json = nlohmann::json::parse(text);
    json.erase("sampling");
    json.erase("title");
    const Project project = parseProject(json.dump());
    EXPECT_EQ(project.editSampling, editingSampling());
    EXPECT_EQ(project.editSampling.creaseSamples, 161);
    EXPECT_EQ(project.exportSampling, exportSampling());
}

class BadFiles : public ::testing::TestWithParam<std::string> {};

TEST_P(BadFiles, GiveAClearError) {
    const std::string name = GetParam();
    const auto& expected = test::readJson("bad/expected-errors.json");
    ASSERT_TRUE(expected.contains(name)) << "add " << name << " to expected-errors.json";
    const std::string fragment = expected[name];
    try {
        const Project project = readProjectFile(test::dataPath("bad/" + name));
        for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
            evaluateKeyFrame(makeBuilder(project, project.exportSampling), project,
                             static_cast<int>(k));
        }
        FAIL() << name << " was accepted";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(fragment), std::string::npos)
            << name << ": message was\n  " << message << "\nexpected to contain\n  " << fragment;
    }
}

std::vector<std::string> badFileNames() {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(test::dataPath("bad"))) {
        if (entry.path().extension() == ".rfold") {
            names.push_back(entry.path().filename().string());
        }
    }
    std::sort(names.begin(), names.end());
    return names;
}

INSTANTIATE_TEST_SUITE_P(Data, BadFiles, ::testing::ValuesIn(badFileNames()),
                         [](const auto& paramInfo) {
                             std::string name =
                                 paramInfo.param.substr(0, paramInfo.param.size() - 6);
                             for (char& c : name) {
                                 c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                             }
                             return name;
                         });

TEST(ProjectFile, RandomBytesNeverCrash) {
    std::mt19937 random(12345);
    const std::string valid =
        serializeProject(readProjectFile(test::examplePath("origami-sphere-6.rfold")));
    for (int trial = 0; trial < 300; ++trial) {
        std::string text = valid;
        const int flips = 1 + static_cast<int>(random() % 8);
        for (int f = 0; f < flips; ++f) {
            text[random() % text.size()] = static_cast<char>(random() % 256);
        }
        try {
            const Project project = parseProject(text);
            project.validate();
        } catch (const Error&) {
            // expected for most mutations
        }
    }
    SUCCEED();
}

}  // namespace
}  // namespace rotafold
