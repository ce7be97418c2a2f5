// Project file v1: exact round trips, atomic writes, and a clear error for every bad file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

fs::path scratchDirectory() {
    const fs::path dir =
        fs::temp_directory_path() / ("rotafold-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

TEST(ProjectFile, ExampleHasTheReferenceKeyFrames) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    ASSERT_EQ(project.keyFrames.size(), 3u);
    EXPECT_EQ(project.keyFrames[0].name, "flat");
    EXPECT_EQ(project.keyFrames[1].name, "dome");
    EXPECT_EQ(project.keyFrames[2].name, "closed");
    EXPECT_EQ(project.pattern.segmentCount, 6);
    EXPECT_EQ(project.exportSampling.creaseSamples, 161);
}

TEST(ProjectFile, ExampleReproducesTheReferenceGapsAndDevelopability) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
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
    odd.keyFrames[1].fold.torsion = {1e-300, -0.1 + 0.2, 3.0000000000000004e-3};
    odd.keyFrames[1].pose.translation = {1.0 / 3.0, -2.0 / 7.0, 0.0};
    odd.pattern.rim = RimShape::Arc;
    EXPECT_EQ(parseProject(serializeProject(odd)), odd);
}

TEST(ProjectFile, BundledExampleIsWrittenByteForByte) {
    // The example is a golden file: saving it again reproduces it exactly.
    const std::string path = test::examplePath("origami-sphere-6.rfold");
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(serializeProject(readProjectFile(path)), bytes);
    // Format and version come first, for people and tools that peek at the file.
    EXPECT_EQ(bytes.rfind("{\n  \"format\": \"rotafold-project\",\n  \"version\": 1,", 0), 0u);
}

TEST(ProjectFile, WriteIsAtomicAndReadable) {
    const fs::path path = scratchDirectory() / "round-trip.rfold";
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    writeProjectFile(path, project);
    EXPECT_EQ(readProjectFile(path), project);
    EXPECT_FALSE(fs::exists(path.string() + ".rotafold-tmp"));
    // Writing into a folder that does not exist fails and leaves nothing behind.
    EXPECT_THROW(writeProjectFile(scratchDirectory() / "missing" / "x.rfold", project), Error);
}

TEST(ProjectFile, OlderVersionFieldsAreOptional) {
    // Sampling may be omitted: the defaults apply.
    std::string text =
        serializeProject(readProjectFile(test::examplePath("origami-sphere-6.rfold")));
    auto json = nlohmann::json::parse(text);
    json.erase("sampling");
    json.erase("title");
    const Project project = parseProject(json.dump());
    EXPECT_EQ(project.editSampling, Sampling{});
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
