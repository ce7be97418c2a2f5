// rotafold-cli rulings, set-rulings and import-prototype (issue 21): the round trip of a key
// frame's rulings, the prototype's sample files, refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli.h"
#include "cli/cli_run.h"
#include "core/test_support.h"
#include "rotafold/evaluation.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

Result run(std::vector<std::string> arguments) {
    return test::runCli(arguments);
}

fs::path scratch(const std::string& name) {
    return test::cliScratch(name);
}

std::string joined(const nlohmann::json& values) {
    std::string text;
    for (const auto& v : values) {
        std::ostringstream number;
        number.precision(17);
        number << v.get<double>();
        text += (text.empty() ? "" : ",") + number.str();
    }
    return text;
}

double meshDistance(const Project& a, int keyA, const Project& b, int keyB) {
    const SegmentBuilder builderA = makeBuilder(a, a.exportSampling);
    const SegmentBuilder builderB = makeBuilder(b, b.exportSampling);
    const SegmentShape shapeA = buildKeyFrame(builderA, a, keyA);
    const SegmentShape shapeB = buildKeyFrame(builderB, b, keyB);
    EXPECT_EQ(shapeA.vertices3d.size(), shapeB.vertices3d.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < shapeA.vertices3d.size() && k < shapeB.vertices3d.size(); ++k) {
        worst = std::max(worst, (shapeA.vertices3d[k] - shapeB.vertices3d[k]).norm());
    }
    return worst;
}

// The round trip: the ruling angles a key frame shows (`rulings --json`), set again by
// `set-rulings`, give back its fold angle and torsion (1e-6 rad, 1e-8 /mm) and its mesh (1e-6
// mm); for every key frame of every bundled design, and for an interpolated frame (which becomes
// a key frame with the same shape).
TEST(CliRulings, ARulingsRoundTripReproducesTheKeyFrame) {
    int checked = 0;
    for (const char* example : {"origami-sphere-6.rfold", "lamp-shade-5.rfold", "bowl-8.rfold"}) {
        const std::string path = test::examplePath(example);
        const Project original = readProjectFile(path);
        std::vector<int> frames;
        for (const KeyFrame& key : original.keyFrames) {
            if (!key.fold.isFlat()) {
                frames.push_back(key.frame);
            }
        }
        frames.push_back(original.keyFrames.back().frame - 3);  // interpolated
        for (int frame : frames) {
            const Result shown = run({"rulings", path, "--frame", std::to_string(frame), "--json"});
            ASSERT_EQ(shown.code, 0) << shown.err;
            const auto rulings = nlohmann::json::parse(shown.out)["frames"][0];
            const fs::path out =
                scratch(std::string(example) + "-" + std::to_string(frame) + ".rfold");
            const Result set = run({"set-rulings", path, "--frame", std::to_string(frame), "--left",
                                    joined(rulings["left_rad"]), "--right",
                                    joined(rulings["right_rad"]), "-o", out.string()});
            ASSERT_EQ(set.code, 0) << example << " frame " << frame << ": " << set.err;
            const Project designed = readProjectFile(out);
            const int key = designed.keyFrameAt(frame);
            ASSERT_GE(key, 0);
            ASSERT_TRUE(designed.keyFrames[key].rulings);
            const int before = original.keyFrameAt(frame);
            // The fold the frame had: a key frame's, or the interpolated one (add-keyframe).
            Project reference = original;
            if (before < 0) {
                const fs::path added = scratch("added.rfold");
                ASSERT_EQ(run({"add-keyframe", path, "--frame", std::to_string(frame), "-o",
                               added.string()})
                              .code,
                          0);
                reference = readProjectFile(added);
            }
            const int referenceKey = reference.keyFrameAt(frame);
            const FoldParameters& a = reference.keyFrames[referenceKey].fold;
            const FoldParameters& b = designed.keyFrames[key].fold;
            for (std::size_t j = 0; j < a.foldAngle.size(); ++j) {
                EXPECT_NEAR(b.foldAngle[j], a.foldAngle[j], 1e-6) << example << " " << frame;
                EXPECT_NEAR(b.torsion[j], a.torsion[j], 1e-8) << example << " " << frame;
            }
            EXPECT_LT(meshDistance(reference, referenceKey, designed, key), 1e-6);
            ++checked;
        }
    }
    EXPECT_GE(checked, 10);
}

// The prototype's sample ruling files on the bundled sphere's crease: developable, isometric
// frames (flatness and isometry <= 1e-4 mm at n = 161) or a refusal that says why.
TEST(CliRulings, ThePrototypesRulingFilesGiveDevelopableFramesOrARefusal) {
    const std::string sphere = test::examplePath("origami-sphere-6.rfold");
    int accepted = 0, refused = 0;
    for (int k = 0; k <= 4; ++k) {
        const std::string file = test::dataPath("prototype/rulings00" + std::to_string(k) + ".txt");
        const fs::path out = scratch("sphere-rulings" + std::to_string(k) + ".rfold");
        fs::remove(out);
        const Result r =
            run({"set-rulings", sphere, "--frame", "closed", "--from", file, "-o", out.string()});
        if (r.code != 0) {
            EXPECT_EQ(r.code, 1) << r.err;
            EXPECT_TRUE(r.err.find("ruling") != std::string::npos) << r.err;
            EXPECT_TRUE(r.err.find("cross inside the paper") != std::string::npos ||
                        r.err.find("between 2° and 178°") != std::string::npos ||
                        r.err.find("180° or more") != std::string::npos)
                << r.err;
            EXPECT_FALSE(fs::exists(out));
            ++refused;
            continue;
        }
        const Project project = readProjectFile(out);
        const int key = project.keyFrameAt(project.keyFrames.back().frame);
        const SegmentBuilder builder = makeBuilder(project, test::samplingWith(161));
        const SegmentMetrics metrics = measureSegment(buildKeyFrame(builder, project, key));
        EXPECT_TRUE(metrics.valid());
        EXPECT_LE(metrics.flatnessMax, 1e-4) << file;
        EXPECT_LE(metrics.isometryMax, 1e-4) << file;
        ++accepted;
    }
    EXPECT_EQ(accepted + refused, 5);
    EXPECT_GE(accepted, 1);
}

TEST(CliRulings, UsageErrorsNameWhatIsMissing) {
    const std::string sphere = test::examplePath("origami-sphere-6.rfold");
    Result r = run({"set-rulings", sphere, "--left", "1,2", "--right", "1,2"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--frame"), std::string::npos) << r.err;
    r = run({"set-rulings", sphere, "--frame", "closed", "--left", "90,80"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("both --left and --right"), std::string::npos) << r.err;
    r = run({"set-rulings", sphere, "--frame", "closed", "--left", "90,x", "--right", "1,2"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("comma-separated"), std::string::npos) << r.err;
    r = run({"set-rulings", sphere, "--frame", "closed", "--left", "90,80,70", "--right", "90,80",
             "--degrees"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("one per ruling control point"), std::string::npos) << r.err;
    // The flat frame has no rulings of its own.
    const fs::path out = scratch("flat.rfold");
    r = run({"set-rulings", sphere, "--frame", "flat", "--left", "90", "--right", "90", "--degrees",
             "-o", out.string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("flat"), std::string::npos) << r.err;
}

TEST(CliRulings, TheFileKeepsTheDesignAndRulingsShowsIt) {
    const std::string sphere = test::examplePath("origami-sphere-6.rfold");
    const fs::path out = scratch("designed.rfold");
    const Result set =
        run({"set-rulings", sphere, "--frame", "closed", "--left", "120,112,100,80,58,47,41,36,33",
             "--right", "117,105,89,67,54,45,40,36,33", "--degrees", "-o", out.string()});
    ASSERT_EQ(set.code, 0) << set.err;
    EXPECT_NE(set.out.find("the fold meets the rulings within"), std::string::npos);
    const Result shown = run({"rulings", out.string(), "--frame", "closed", "--json"});
    ASSERT_EQ(shown.code, 0) << shown.err;
    const auto frame = nlohmann::json::parse(shown.out)["frames"][0];
    EXPECT_TRUE(frame["designed_by_rulings"].get<bool>());
    EXPECT_NEAR(frame["design"]["left_rad"][2].get<double>(), 100.0 * test::kDeg, 1e-12);
    EXPECT_LT(frame["worst_deviation_rad"].get<double>(), 2.0 * test::kDeg);
    const Result table = run({"rulings", out.string(), "--frame", "closed"});
    EXPECT_NE(table.out.find("designed by its rulings"), std::string::npos) << table.out;
}

// The prototype's sample P1.txt with its pose file: imported as a 41-frame motion, reported.
TEST(CliImportPrototype, ThePrototypesSampleImportsAndIsReported) {
    const fs::path out = scratch("p1.rfold");
    const Result r =
        run({"import-prototype", test::dataPath("prototype/P1.txt"), "--pose",
             test::dataPath("prototype/P1_m2m3.txt"), "--segments", "4", "-o", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("mode B"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("set to 178°"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ruling crossings"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("colliding face pairs"), std::string::npos) << r.out;
    const Project project = readProjectFile(out);
    EXPECT_EQ(project.pattern.segmentCount, 4);
    EXPECT_EQ(project.motion.frameCount, 41);
    ASSERT_EQ(project.keyFrames.size(), 2u);
    EXPECT_NEAR(project.keyFrames[1].fold.foldAngle[3], 2.0 * 1.047198, 1e-12);
    EXPECT_NEAR(CreasePattern(project.pattern).creaseLength(), 195.0, 1e-3);

    const Result six = run({"import-prototype", test::dataPath("prototype/P1.txt"), "--segments",
                            "6", "-o", scratch("p1-6.rfold").string()});
    EXPECT_EQ(six.code, 1);
    EXPECT_NE(six.err.find("cannot be laid out"), std::string::npos) << six.err;
    const Result missing = run({"import-prototype", test::dataPath("prototype/P1.txt")});
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("--segments"), std::string::npos);
}

}  // namespace
}  // namespace rotafold
