// The research prototype's files (issue 21): what each column means, refusals of what Rotafold
// does not import, bad bytes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/prototype_files.h"
#include "rotafold/segment_builder.h"

namespace rotafold {
namespace {

using test::kDeg;

TEST(PrototypeFiles, TheSampleCurveIsReadColumnByColumn) {
    const PrototypeCurve curve = readPrototypeCurve(test::dataPath("prototype/P1.txt"));
    EXPECT_EQ(curve.fileType, 10);
    EXPECT_EQ(curve.mode, PrototypeMode::PatternFoldTorsion);
    ASSERT_EQ(curve.alpha.size(), 7u);
    EXPECT_DOUBLE_EQ(curve.curvature3d[0], 0.031173);
    EXPECT_DOUBLE_EQ(curve.torsion[0], 0.0);
    EXPECT_DOUBLE_EQ(curve.alpha[3], 1.047198);
    EXPECT_DOUBLE_EQ(curve.curvature2d[3], 0.007831);
}

TEST(PrototypeFiles, ThePoseFileGivesTheFrameOfTheCreaseStart) {
    const PrototypePose pose = readPrototypePose(test::dataPath("prototype/P1_m2m3.txt"));
    // The file's rows are T, N, B (OpenGL column order).
    EXPECT_DOUBLE_EQ(pose.frame(0, 0), 0.724086);
    EXPECT_DOUBLE_EQ(pose.frame(2, 1), -0.913828);
    EXPECT_DOUBLE_EQ(pose.pattern(1, 0), 0.258819);  // the crease starts at +15° on its sheet
}

// The imported segment's crease starts with the prototype's 3D frame: R·Rz(θ0) = [T N B].
TEST(PrototypeFiles, TheImportedPoseCarriesTheCreaseStartOntoThePrototypes) {
    const PrototypeCurve curve = readPrototypeCurve(test::dataPath("prototype/P1.txt"));
    const PrototypePose pose = readPrototypePose(test::dataPath("prototype/P1_m2m3.txt"));
    const PrototypeImport imported = importPrototype(curve, pose, 4);
    const KeyFrame& state = imported.project.keyFrames.back();
    const Eigen::Matrix3d start =
        Eigen::AngleAxisd(imported.project.pattern.creaseStartAngle, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    const Eigen::Matrix3d carried = state.pose.rotation.toRotationMatrix() * start;
    EXPECT_LT((carried - pose.frame.topLeftCorner<3, 3>()).norm(), 1e-5);
    // Fold ρ = 2α, torsion as given; the 180° ends are moved to 178° and said so.
    EXPECT_NEAR(state.fold.foldAngle[2], 2.0 * 1.122964, 1e-12);
    EXPECT_NEAR(state.fold.foldAngle[0], 178.0 * kDeg, 1e-12);
    bool said = false;
    for (const std::string& note : imported.notes) {
        said = said || note.find("178°") != std::string::npos;
    }
    EXPECT_TRUE(said);
    // The crease has the file's 2D curvature control values and the prototype's length.
    EXPECT_EQ(imported.project.pattern.creaseCurvature, curve.curvature2d);
    EXPECT_NEAR(CreasePattern(imported.project.pattern).creaseLength(), kPrototypeCreaseLength,
                1e-3);
}

TEST(PrototypeFiles, ModeAIsConvertedThroughThePrototypesOwnRelation) {
    const PrototypeCurve curve = parsePrototypeCurve(
        "2 0 # file type, mode\n3 # plot count\n0.006 0.001 40 0\n0.005 0.001 45 0\n"
        "0.006 0.001 50 0\n",
        "kta.txt");
    EXPECT_EQ(curve.mode, PrototypeMode::CurvatureTorsionFold);
    EXPECT_NEAR(curve.alpha[1], 45.0 * kDeg, 1e-15);  // type 2: degrees
    const PrototypeImport imported = importPrototype(curve, std::nullopt, 6);
    EXPECT_NEAR(imported.project.pattern.creaseCurvature[1], 0.005 * std::cos(45.0 * kDeg), 1e-15);
    EXPECT_NEAR(imported.project.keyFrames.back().fold.foldAngle[1], 90.0 * kDeg, 1e-12);
}

void expectRefused(std::string_view text, const std::string& words) {
    try {
        parsePrototypeCurve(text, "bad.txt");
        FAIL() << "accepted: " << text;
    } catch (const FileFormatError& error) {
        EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
}

TEST(PrototypeFiles, WhatRotafoldDoesNotImportIsRefusedSayingWhich) {
    expectRefused("10 2 # file type, mode\n2\n0.01 0 0.5 0.004\n0.01 0 0.5 0.004\n", "mode 2 (C");
    expectRefused("10 3\n2\n0.01 0 0.5 0.004\n0.01 0 0.5 0.004\n", "mode 3 (R");
    expectRefused("1\n3\nx y\n0 0\n1 0\n2 0\nx y z\n0 0 0\n1 0 0\n2 0 0\n", "file type 1");
    expectRefused("10 7\n2\n0.01 0 0.5 0.004\n0.01 0 0.5 0.004\n", "mode 7");
    expectRefused("12 1\n", "file type 12");
    expectRefused("10 1\n3\n0.01 0 0.5 0.004\n0.01 0 0.5 0.004\n", "announces 3");
    expectRefused("10 1\n2\n0.01 0 0.5\n0.01 0 0.5 0.004\n", "four numbers");
    expectRefused("10 1\n2\n0.01 0 nan 0.004\n0.01 0 0.5 0.004\n", "finite");
    expectRefused("10 1\n2\n0.01 0 2.0 0.004\n0.01 0 0.5 0.004\n", "-90°");
    expectRefused("10 1\n11\n", "between 2 and 10");
    expectRefused("", "empty");
    expectRefused(std::string("10 1\n2\n0.01 0 0.5 0.004\n\x01\x02 0 0.5 0.004\n"), "not text");
}

TEST(PrototypeFiles, RulingFilesAreTwoLinesOfRadians) {
    const RulingParameters r = readPrototypeRulings(test::dataPath("prototype/rulings003.txt"));
    ASSERT_EQ(r.leftAngle.size(), 7u);
    EXPECT_DOUBLE_EQ(r.leftAngle[0], 2.79711);
    EXPECT_DOUBLE_EQ(r.rightAngle[6], 0.147554);
    EXPECT_THROW(parsePrototypeRulings("1 2 3\n", "r.txt"), FileFormatError);
    EXPECT_THROW(parsePrototypeRulings("1 2 3\n1 2\n", "r.txt"), FileFormatError);
    EXPECT_THROW(parsePrototypeRulings("1 2 3\n1 2 4\n", "r.txt"), FileFormatError);  // 4 > π
    EXPECT_THROW(parsePrototypePose("m2\n1 0 0\n0 1 0\n", "p.txt"), FileFormatError);
}

TEST(PrototypeFiles, RandomBytesNeverCrash) {
    std::mt19937 random(21);
    const std::string sample =
        "10 1 # file type, mode\n3\n0.01 0 0.5 0.004\n0.01 0 0.6 0.004\n"
        "0.01 0 0.7 0.004\nm2\n1 0 0\n0 1 0\n0 0 1\n";
    for (int trial = 0; trial < 2000; ++trial) {
        std::string text = sample;
        for (int k = 0; k < 1 + trial % 6; ++k) {
            text[random() % text.size()] = static_cast<char>(random() % 256);
        }
        for (auto parse : {+[](std::string_view t) { (void)parsePrototypeCurve(t, "f"); },
                           +[](std::string_view t) { (void)parsePrototypePose(t, "f"); },
                           +[](std::string_view t) { (void)parsePrototypeRulings(t, "f"); }}) {
            try {
                parse(text);
            } catch (const Error&) {
                // refused with a message: fine
            }
        }
    }
}

}  // namespace
}  // namespace rotafold
