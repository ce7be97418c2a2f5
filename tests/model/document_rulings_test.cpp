// The document's rulings mode (issue 21): a ruling turned is one undo step that undo takes back
// exactly; fold and crease edits keep a design's form; the ruling control points setting.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QTemporaryDir>
#include <numbers>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/project_file.h"

namespace rotafold::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

QCoreApplication& application() {
    static int argc = 1;
    static char name[] = "rotafold_model_rulings_tests";
    static char* argv[] = {name, nullptr};
    static QCoreApplication app(argc, argv);
    return app;
}

class DocumentRulings : public ::testing::Test {
protected:
    void SetUp() override {
        application();
        ASSERT_TRUE(m_scratch.isValid());
        document.setRecoveryDirectory(m_scratch.filePath("recovery"));
        document.setBackgroundEvaluation(false);
        document.open(QString::fromStdString(test::examplePath("origami-sphere-6.rfold")));
        closed = document.keyFrameCount() - 1;
    }
    std::string text() const { return serializeProject(document.project()); }
    QString scratch(const QString& name) const { return m_scratch.filePath(name); }

    Document document;
    int closed = 0;

private:
    QTemporaryDir m_scratch;
};

TEST_F(DocumentRulings, TurningARulingIsOneUndoStepThatUndoTakesBack) {
    const std::string before = text();
    const RulingParameters shown = document.keyFrameRulings(closed);
    ASSERT_EQ(shown.leftAngle.size(), 9u);  // the default 2M − 1
    {
        // A drag: many moves, one gesture.
        const Document::Gesture gesture(document);
        for (double delta : {1.0, 2.0, 3.0, 4.0}) {
            document.setRuling(closed, {4, Side::Left}, shown.leftAngle[4] + delta * kDeg);
        }
    }
    EXPECT_EQ(document.undoStack()->count(), 1);
    const KeyFrame& key = document.project().keyFrames[closed];
    ASSERT_TRUE(key.rulings);
    // The design is what the frame shows: the dragged ruling where it was turned.
    EXPECT_NEAR(key.rulings->leftAngle[4], shown.leftAngle[4] + 4.0 * kDeg, 0.01 * kDeg);
    EXPECT_EQ(*key.rulings, document.keyFrameRulings(closed));
    const RulingParameters now = document.keyFrameRulings(closed);
    EXPECT_NEAR(now.leftAngle[4], shown.leftAngle[4] + 4.0 * kDeg, 0.01 * kDeg);
    EXPECT_NE(key.fold,
              readProjectFile(test::examplePath("origami-sphere-6.rfold")).keyFrames[closed].fold);
    const QString path = scratch("dragged.rfold");
    document.saveAs(path);
    EXPECT_EQ(readProjectFile(path.toStdString()), document.project()) << "reads back exactly";
    document.undoStack()->undo();
    EXPECT_EQ(text(), before);
    document.undoStack()->redo();
    EXPECT_NEAR(document.keyFrameRulings(closed).leftAngle[4], shown.leftAngle[4] + 4.0 * kDeg,
                0.01 * kDeg);
}

TEST_F(DocumentRulings, ADragOnAnInterpolatedFrameMakesItAKeyFrameInTheSameStep) {
    document.setCurrentFrame(60);
    ASSERT_LT(document.currentKeyFrame(), 0);
    const std::string before = text();
    {
        const Document::Gesture gesture(document);
        const int key = document.editableKeyFrame();
        const RulingParameters shown = document.keyFrameRulings(key);
        document.setRuling(key, {2, Side::Right}, shown.rightAngle[2] - 2.0 * kDeg);
    }
    EXPECT_GE(document.currentKeyFrame(), 0);
    EXPECT_TRUE(document.project().keyFrames[document.currentKeyFrame()].rulings);
    EXPECT_EQ(document.undoStack()->count(), 1);
    document.undoStack()->undo();
    EXPECT_EQ(text(), before);
}

TEST_F(DocumentRulings, RefusedRulingsChangeNothingAndSayWhy) {
    const std::string before = text();
    try {
        document.setRuling(closed, {0, Side::Left}, 1.0 * kDeg);
        FAIL();
    } catch (const InvalidInputError& error) {
        EXPECT_NE(std::string(error.what()).find("left ruling 1"), std::string::npos);
    }
    // Rulings that cross inside the paper: a strong twist at one handle only.
    bool refused = false;
    try {
        document.setRuling(closed, {5, Side::Left}, 170.0 * kDeg);
    } catch (const GeometryError& error) {
        refused = true;
        EXPECT_TRUE(std::string(error.what()).find("cross") != std::string::npos ||
                    std::string(error.what()).find("cannot turn") != std::string::npos ||
                    std::string(error.what()).find("180°") != std::string::npos)
            << error.what();
    }
    EXPECT_TRUE(refused);
    EXPECT_EQ(text(), before);
    EXPECT_EQ(document.undoStack()->count(), 0);
}

TEST_F(DocumentRulings, FoldAndCreaseEditsKeepTheDesignsForm) {
    RulingParameters design = document.keyFrameRulings(closed);
    design.leftAngle[3] += 1.5 * kDeg;
    document.setKeyFrameRulings(closed, design);
    ASSERT_TRUE(document.project().keyFrames[closed].rulings);

    // A fold edit: the design follows the fold, the form stays.
    const double rho = document.project().keyFrames[closed].fold.foldAngle[2];
    document.setFoldAngle(closed, 2, rho + 1.0 * kDeg);
    const KeyFrame& edited = document.project().keyFrames[closed];
    ASSERT_TRUE(edited.rulings);
    const RulingParameters shown = document.keyFrameRulings(closed);
    for (std::size_t i = 0; i < shown.leftAngle.size(); ++i) {
        EXPECT_NEAR(edited.rulings->leftAngle[i], shown.leftAngle[i], 1e-12);
    }

    // A crease edit: the rulings stay on the paper and the fold follows; saved and read back,
    // the project is the same (the stored fold agrees with the rulings).
    const RulingParameters kept = *edited.rulings;
    const double k = document.project().pattern.creaseCurvature[0];
    document.setCreaseCurvature(0, k * 1.02);
    EXPECT_EQ(*document.project().keyFrames[closed].rulings, kept);
    const QString path = scratch("kept.rfold");
    document.saveAs(path);
    EXPECT_EQ(readProjectFile(path.toStdString()), document.project());
    document.undoStack()->undo();  // the crease edit and the refit: one step
    EXPECT_DOUBLE_EQ(document.project().pattern.creaseCurvature[0], k);

    // Back to the fold form.
    document.clearKeyFrameRulings(closed);
    EXPECT_FALSE(document.project().keyFrames[closed].rulings);
}

TEST_F(DocumentRulings, TheRulingControlPointsResampleTheDesigns) {
    document.setKeyFrameRulings(closed, document.keyFrameRulings(closed));
    document.setRulingControlPoints(5);
    EXPECT_EQ(document.project().rulingControlCount(), 5);
    EXPECT_EQ(document.project().keyFrames[closed].rulings->leftAngle.size(), 5u);
    EXPECT_EQ(document.keyFrameRulings(closed).leftAngle.size(), 5u);
    document.undoStack()->undo();
    EXPECT_EQ(document.project().keyFrames[closed].rulings->leftAngle.size(), 9u);
    EXPECT_THROW(document.setRulingControlPoints(500), InvalidInputError);
}

}  // namespace
}  // namespace rotafold::model
