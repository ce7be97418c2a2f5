#pragma once
// Read-only, word-wrapped text that changes often (the control panel's metrics of the current
// frame, rewritten at every mouse event of a drag) without relaying out the pane around it.
//
// A QLabel asks its layout for new geometry at every setText(), and in the control panel's
// scroll area that relayout — every wrapped label of the panel shaped again — was a tenth of the
// GUI thread's work per drag event at n = 161. This widget asks only when the wrapped text's
// height changes, and otherwise just repaints itself.

#include <QString>
#include <QWidget>

namespace rotafold::ui {

class WrappedText : public QWidget {
public:
    explicit WrappedText(QWidget* parent = nullptr);

    const QString& text() const { return m_text; }
    void setText(const QString& text);

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int width) const override;

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    QString m_text;
    int m_height = 0;  // heightForWidth(width()) of m_text
};

// One line of text that changes often (the status bar's metrics of the current frame, rewritten
// at every mouse event of a drag). A QLabel's setText() asks the layout around it for new
// geometry every time, however its size policy keeps its width out of it: the status bar's
// layout ran again, and the main window's with it (every dock laid out again). This widget is
// one line tall, as wide as the layout gives it, never asks, and only repaints; a text wider
// than it is elided (the caller puts the whole text in the tool tip).
class StatusText : public QWidget {
public:
    explicit StatusText(QWidget* parent = nullptr);

    const QString& text() const { return m_text; }
    void setText(const QString& text);

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    QString m_text;
};

}  // namespace rotafold::ui
