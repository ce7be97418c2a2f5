#include "profile_plot.h"

#include <QEvent>
#include <QFontMetricsF>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace rotafold::ui {

namespace {
constexpr double kTickLength = 4.0;  // [px]
constexpr double kGap = 3.0;         // between a label and what it labels [px]
constexpr double kMarkRadius = 5.0;  // a control point's mark [px]
// The x labels' least distance apart, in widths of the widest label.
constexpr double kLabelSpacing = 1.8;

// Decimals that show a step of 1, 2 or 5 × 10^k exactly.
int decimalsFor(double step) {
    return std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
}

QString tickText(double value, int decimals) {
    return QString::number(value + 0.0, 'f', decimals);  // + 0.0: no "-0"
}
}  // namespace

AxisTicks roundTicks(double lo, double hi, int maximumTicks, double minimumStep) {
    AxisTicks ticks;
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
        return ticks;
    }
    const double span = hi > lo ? hi - lo : std::max({minimumStep, std::abs(lo), 1.0});
    const double rough = span / std::max(1, maximumTicks - 1);
    const double power = std::pow(10.0, std::floor(std::log10(rough)));
    double step = 10.0 * power;
    for (const double multiple : {1.0, 2.0, 5.0}) {
        if (multiple * power >= rough * (1.0 - 1e-12)) {
            step = multiple * power;
            break;
        }
    }
    step = std::max(step, minimumStep);
    const double first = std::ceil(lo / step - 1e-9);
    for (int k = 0;; ++k) {
        const double value = (first + k) * step;
        if (value > hi + 1e-9 * step || k > maximumTicks) {
            break;
        }
        ticks.values.push_back(std::abs(value) < 1e-9 * step ? 0.0 : value);
    }
    ticks.decimals = decimalsFor(step);
    return ticks;
}

ProfilePlot::ProfilePlot(const QString& yTitle, const QColor& colour, QWidget* parent)
    : QWidget(parent), m_yTitle(yTitle), m_colour(colour) {
    // Everything is painted, opaque: Qt need not paint the pane's background below it first.
    setAttribute(Qt::WA_OpaquePaintEvent);
    setMinimumHeight(100);
}

void ProfilePlot::setCurve(Curve curve, const QList<QPointF>& points) {
    QList<QPointF>& shown = m_curves[static_cast<int>(curve)];
    if (shown != points) {
        shown = points;
        update();
    }
}

void ProfilePlot::setControlPoints(const QList<QPointF>& points) {
    if (m_controlPoints != points) {
        m_controlPoints = points;
        update();
    }
}

void ProfilePlot::setXRange(double lo, double hi, double minimumStep) {
    if (lo != m_xLo || hi != m_xHi || minimumStep != m_xMinimumStep) {
        m_xLo = lo;
        m_xHi = hi;
        m_xMinimumStep = minimumStep;
        invalidateLayout();
    }
}

void ProfilePlot::setYRange(double bottom, double top, int intervals) {
    if (bottom != m_yBottom || top != m_yTop || intervals != m_yIntervals) {
        m_yBottom = bottom;
        m_yTop = top;
        m_yIntervals = std::max(1, intervals);
        invalidateLayout();
    }
}

void ProfilePlot::invalidateLayout() {
    m_laidOut = false;
    update();
}

void ProfilePlot::resizeEvent(QResizeEvent* event) {
    m_laidOut = false;
    QWidget::resizeEvent(event);
}

void ProfilePlot::changeEvent(QEvent* event) {
    if (event->type() == QEvent::FontChange || event->type() == QEvent::StyleChange) {
        invalidateLayout();
    }
    QWidget::changeEvent(event);
}

QPointF ProfilePlot::toWidget(const QPointF& value) const {
    layOut();
    const double xSpan = m_xHi > m_xLo ? m_xHi - m_xLo : 1.0;
    const double ySpan = m_yTop > m_yBottom ? m_yTop - m_yBottom : 1.0;
    return {m_area.left() + (value.x() - m_xLo) / xSpan * m_area.width(),
            m_area.bottom() - (value.y() - m_yBottom) / ySpan * m_area.height()};
}

QPointF ProfilePlot::toValue(const QPointF& position) const {
    layOut();
    const double width = std::max(m_area.width(), 1.0);
    const double height = std::max(m_area.height(), 1.0);
    return {m_xLo + (position.x() - m_area.left()) / width * (m_xHi - m_xLo),
            m_yBottom + (m_area.bottom() - position.y()) / height * (m_yTop - m_yBottom)};
}

void ProfilePlot::layOut() const {
    if (m_laidOut) {
        return;
    }
    m_laidOut = true;  // from here on toWidget() uses the area being laid out
    m_labels.clear();
    const QFontMetricsF metrics(font());
    const double lineHeight = metrics.height();
    m_titleFont = font();
    if (m_titleFont.pointSizeF() > 0) {
        m_titleFont.setPointSizeF(m_titleFont.pointSizeF() * 0.85);
    }
    m_title = QStaticText(m_yTitle);
    m_title.prepare(QTransform(), m_titleFont);

    // The y labels at the range's equal steps.
    const double yStep = (m_yTop - m_yBottom) / m_yIntervals;
    const int yDecimals = yStep > 0 ? decimalsFor(yStep) : 0;
    m_yTicks.clear();
    std::vector<QString> yTexts;
    double yLabelWidth = 0.0;
    for (int k = 0; k <= m_yIntervals; ++k) {
        m_yTicks.push_back(k == m_yIntervals ? m_yTop : m_yBottom + k * yStep);
        yTexts.push_back(tickText(m_yTicks.back(), yDecimals));
        yLabelWidth = std::max(yLabelWidth, metrics.horizontalAdvance(yTexts.back()));
    }
    const double titleHeight = QFontMetricsF(m_titleFont).height();
    const double left = 2.0 + titleHeight + kGap + yLabelWidth + kGap + kTickLength;
    const double top = 0.5 * lineHeight + 2.0;
    const double bottom = kTickLength + kGap + lineHeight + 2.0;

    // As many x ticks as their labels leave room for: the widest label's width is that of the
    // range's ends with the step's decimals, so a first count's labels fix the second.
    const auto xLabelsFor = [&](int maximumTicks, double* widest) {
        AxisTicks ticks = roundTicks(m_xLo, m_xHi, maximumTicks, m_xMinimumStep);
        *widest = 0.0;
        for (const double value : {m_xLo, m_xHi}) {
            *widest = std::max(*widest, metrics.horizontalAdvance(tickText(value, ticks.decimals)));
        }
        return ticks;
    };
    double xLabelWidth = 0.0;
    xLabelsFor(6, &xLabelWidth);
    const double right = std::max(4.0, 0.5 * xLabelWidth + 2.0);
    m_area = QRectF(left, top, std::max(1.0, width() - left - right),
                    std::max(1.0, height() - top - bottom));
    const int fitting =
        std::clamp(static_cast<int>(m_area.width() / (kLabelSpacing * xLabelWidth)) + 1, 2, 12);
    const AxisTicks xTicks = xLabelsFor(fitting, &xLabelWidth);
    m_xTicks = xTicks.values;

    for (std::size_t k = 0; k < m_yTicks.size(); ++k) {
        const double y = toWidget({m_xLo, m_yTicks[k]}).y();
        const double width = metrics.horizontalAdvance(yTexts[k]);
        Label label{{m_area.left() - kTickLength - kGap - width, y - 0.5 * lineHeight},
                    QStaticText(yTexts[k])};
        m_labels.push_back(std::move(label));
    }
    for (const double value : m_xTicks) {
        const QString text = tickText(value, xTicks.decimals);
        const double x = toWidget({value, m_yBottom}).x();
        m_labels.push_back(
            {{x - 0.5 * metrics.horizontalAdvance(text), m_area.bottom() + kTickLength + kGap},
             QStaticText(text)});
    }
    for (Label& label : m_labels) {
        label.text.setTextFormat(Qt::PlainText);
        label.text.prepare(QTransform(), font());
    }
    // The title runs upwards along the left edge, centred on the plot area (drawn rotated by
    // −90°: x is minus the widget's y).
    m_titleAt = {-(m_area.center().y() + 0.5 * m_title.size().width()), 2.0};
}

void ProfilePlot::paintEvent(QPaintEvent*) {
    layOut();
    QPainter painter(this);
    painter.fillRect(rect(), Qt::white);

    // Grid, frame and ticks: one-pixel lines on pixel centres, not antialiased.
    auto snapped = [](double v) { return std::floor(v) + 0.5; };
    QList<QLineF> grid, ticks;
    for (const double value : m_yTicks) {
        const double y = snapped(toWidget({m_xLo, value}).y());
        grid.append(QLineF(m_area.left(), y, m_area.right(), y));
        ticks.append(QLineF(m_area.left() - kTickLength, y, m_area.left(), y));
    }
    for (const double value : m_xTicks) {
        const double x = snapped(toWidget({value, m_yBottom}).x());
        grid.append(QLineF(x, m_area.top(), x, m_area.bottom()));
        ticks.append(QLineF(x, m_area.bottom(), x, m_area.bottom() + kTickLength));
    }
    painter.setPen(QPen(QColor(225, 225, 225), 1.0));
    painter.drawLines(grid);
    painter.setPen(QPen(QColor(150, 150, 150), 1.0));
    painter.drawLines(ticks);
    painter.drawRect(QRectF(snapped(m_area.left()), snapped(m_area.top()),
                            std::floor(m_area.width()), std::floor(m_area.height())));

    painter.setPen(QColor(40, 40, 40));  // on the white plot whatever the style's palette
    for (const Label& label : m_labels) {
        painter.drawStaticText(label.at, label.text);
    }
    painter.save();
    painter.setFont(m_titleFont);
    painter.rotate(-90.0);
    painter.drawStaticText(m_titleAt, m_title);
    painter.restore();

    // The curves inside the plot area, the marks over them (a mark at the range's end whole).
    painter.setRenderHint(QPainter::Antialiasing);
    painter.save();
    painter.setClipRect(m_area.adjusted(-1.0, -1.0, 1.0, 1.0));
    // The faint curves one pixel wide: Qt's raster engine strokes such lines directly, dashes
    // and all, where a wider pen becomes a filled outline (1.2 px dashed cost ~90 µs a curve at
    // n = 161's drag, 1 px ~5 µs).
    const QPen pens[kCurveCount] = {QPen(QColor(150, 150, 150), 1.0, Qt::DashLine),
                                    QPen(QColor(150, 150, 150), 1.0, Qt::DotLine),
                                    QPen(m_colour, 2.2)};
    QList<QPointF> polyline;
    for (int c = 0; c < kCurveCount; ++c) {
        polyline.clear();
        for (const QPointF& value : m_curves[c]) {
            polyline.append(toWidget(value));
        }
        painter.setPen(pens[c]);
        painter.drawPolyline(polyline.constData(), static_cast<int>(polyline.size()));
    }
    painter.restore();
    painter.setPen(QPen(QColor(20, 20, 20), 1.0));
    painter.setBrush(m_colour);
    for (const QPointF& value : m_controlPoints) {
        painter.drawEllipse(toWidget(value), kMarkRadius, kMarkRadius);
    }
}

}  // namespace rotafold::ui
