// The control panel's metrics text (ui/src/wrapped_text.h): it changes at every drag event, and
// only a change of its wrapped height may relayout the pane around it.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QCoreApplication>
#include <QEvent>
#include <QTest>
#include <QVBoxLayout>
#include <QWidget>

#include "wrapped_text.h"

namespace {

using rotafold::ui::WrappedText;

// Counts the layout requests a widget receives.
class LayoutRequests : public QObject {
public:
    int count = 0;
    bool eventFilter(QObject*, QEvent* event) override {
        count += event->type() == QEvent::LayoutRequest ? 1 : 0;
        return false;
    }
};

TEST(WrappedText, ANewTextOfTheSameHeightRepaintsWithoutARelayout) {
    QWidget pane;
    auto* layout = new QVBoxLayout(&pane);
    auto* text = new WrappedText;
    layout->addWidget(text);
    text->setText("Gap to the neighbour: mean 0.0012 mm\nQuad flatness ≤ 1.2e-05 mm");
    pane.resize(400, 200);
    pane.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&pane));
    QCoreApplication::processEvents();
    LayoutRequests requests;
    pane.installEventFilter(&requests);

    text->setText("Gap to the neighbour: mean 0.0013 mm\nQuad flatness ≤ 1.3e-05 mm");
    QCoreApplication::processEvents();
    EXPECT_EQ(requests.count, 0);
    EXPECT_EQ(text->text(), "Gap to the neighbour: mean 0.0013 mm\nQuad flatness ≤ 1.3e-05 mm");

    // A third line is taller: the pane makes room for it.
    const int before = text->heightForWidth(text->width());
    text->setText("Gap to the neighbour: mean 0.0013 mm\nQuad flatness ≤ 1.3e-05 mm\nValid");
    QCoreApplication::processEvents();
    EXPECT_GE(requests.count, 1);
    EXPECT_GT(text->heightForWidth(text->width()), before);
}

TEST(WrappedText, WrapsWhenNarrowAndCopiesItsText) {
    WrappedText text;
    text.setText("a long line of metrics that does not fit into a narrow pane at all");
    EXPECT_GT(text.heightForWidth(60), text.heightForWidth(2000));
    EXPECT_GT(text.heightForWidth(2000), 0);
    ASSERT_EQ(text.actions().size(), 1);
    text.actions().front()->trigger();
    EXPECT_EQ(QApplication::clipboard()->text(), text.text());
}

}  // namespace
