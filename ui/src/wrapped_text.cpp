#include "wrapped_text.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QPainter>
#include <QResizeEvent>
#include <climits>

namespace rotafold::ui {

namespace {
constexpr int kTextFlags = Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap;
}  // namespace

WrappedText::WrappedText(QWidget* parent) : QWidget(parent) {
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
    // What a selectable label offered: the numbers can be copied (right click, or Ctrl+C with
    // the focus here).
    setFocusPolicy(Qt::ClickFocus);
    setContextMenuPolicy(Qt::ActionsContextMenu);
    auto* copy = new QAction(tr("Copy"), this);
    copy->setShortcut(QKeySequence::Copy);
    copy->setShortcutContext(Qt::WidgetShortcut);
    connect(copy, &QAction::triggered, this,
            [this] { QApplication::clipboard()->setText(m_text); });
    addAction(copy);
}

void WrappedText::setText(const QString& text) {
    if (text == m_text) {
        return;
    }
    m_text = text;
    const int height = heightForWidth(width());
    if (height != m_height) {
        m_height = height;
        updateGeometry();
    }
    update();
}

int WrappedText::heightForWidth(int width) const {
    if (m_text.isEmpty()) {
        return 0;
    }
    const QRect bounds = fontMetrics().boundingRect(QRect(0, 0, std::max(width, 1), INT_MAX / 2),
                                                    kTextFlags, m_text);
    return bounds.height();
}

QSize WrappedText::sizeHint() const {
    // As wide as the longest line; the layout narrows it, and heightForWidth() wraps.
    const QRect unwrapped = fontMetrics().boundingRect(QRect(0, 0, INT_MAX / 2, INT_MAX / 2),
                                                       Qt::AlignLeft | Qt::AlignTop, m_text);
    return {unwrapped.width(), heightForWidth(unwrapped.width())};
}

QSize WrappedText::minimumSizeHint() const {
    return {fontMetrics().averageCharWidth() * 12, 0};
}

void WrappedText::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    m_height = heightForWidth(event->size().width());
}

void WrappedText::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setPen(palette().color(QPalette::WindowText));
    painter.drawText(rect(), kTextFlags, m_text);
}

StatusText::StatusText(QWidget* parent) : QWidget(parent) {
    setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
}

void StatusText::setText(const QString& text) {
    if (text != m_text) {
        m_text = text;
        update();
    }
}

QSize StatusText::sizeHint() const {
    return {fontMetrics().averageCharWidth() * 40, fontMetrics().height()};
}

QSize StatusText::minimumSizeHint() const {
    return {1, fontMetrics().height()};
}

void StatusText::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setPen(palette().color(QPalette::WindowText));
    painter.drawText(rect(), Qt::AlignLeft | Qt::AlignVCenter,
                     fontMetrics().elidedText(m_text, Qt::ElideRight, width()));
}

}  // namespace rotafold::ui
