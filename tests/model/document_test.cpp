// The document model without widgets.
#include <gtest/gtest.h>

#include <QSignalSpy>

#include "rotafold/error.h"
#include "rotafold/model/document.h"

namespace rotafold::model {
namespace {

TEST(Document, OpensTheExampleOnTheFinalKeyFrame) {
    Document document;
    QSignalSpy replaced(&document, &Document::projectReplaced);
    QSignalSpy current(&document, &Document::currentKeyFrameChanged);
    document.open(ROTAFOLD_EXAMPLE_FILE);
    EXPECT_EQ(replaced.count(), 1);
    EXPECT_EQ(current.count(), 1);
    EXPECT_EQ(document.keyFrameCount(), 3);
    EXPECT_EQ(document.currentKeyFrame(), 2);
    EXPECT_EQ(document.displayName(), "origami-sphere-6.rfold");
    EXPECT_NEAR(document.currentEvaluation().gap.mean, 0.0381, 0.0005);  // n = 41
    // The evaluation the views show carries the collisions and both gap definitions.
    EXPECT_FALSE(document.currentEvaluation().collisions.empty());
    EXPECT_GE(document.currentEvaluation().materialGap.mean, document.currentEvaluation().gap.mean);
    document.setCurrentKeyFrame(1);
    EXPECT_EQ(current.count(), 2);
    EXPECT_NEAR(document.currentEvaluation().gap.mean, 0.4377, 0.001);
    EXPECT_TRUE(document.currentEvaluation().collisions.empty());
    document.setCurrentKeyFrame(7);  // out of range: ignored
    EXPECT_EQ(document.currentKeyFrame(), 1);
}

TEST(Document, ABadFileLeavesTheOpenProjectAlone) {
    Document document;
    document.open(ROTAFOLD_EXAMPLE_FILE);
    const Project before = document.project();
    QSignalSpy replaced(&document, &Document::projectReplaced);
    EXPECT_THROW(document.open(ROTAFOLD_TEST_DATA_DIR "/bad/unknown-version.rfold"),
                 FileFormatError);
    EXPECT_THROW(document.open(ROTAFOLD_TEST_DATA_DIR "/no-such-file.rfold"), FileFormatError);
    EXPECT_EQ(replaced.count(), 0);
    EXPECT_EQ(document.project(), before);
}

}  // namespace
}  // namespace rotafold::model
