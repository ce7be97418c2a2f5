#pragma once
// One parameter graph, painted directly: a few polylines, control-point marks and two value
// axes. QtCharts did the same through a graphics scene that relaid out and restroked every
// item on each change (~1 ms per chart and drag event at n = 161); this widget recomputes its
// axis layout only when a range or the size changes and otherwise just paints.

#include <QList>
#include <QPointF>
#include <QRectF>
#include <QStaticText>
#include <QWidget>
#include <array>
#include <vector>

namespace rotafold::ui {

// Round tick values for [lo, hi]: multiples of a step of 1, 2 or 5 × 10^k (at least
// `minimumStep`), at most `maximumTicks` of them inside the range (at least one step when the
// range is empty). `decimals` is what a label needs to show the step.
struct AxisTicks {
    std::vector<double> values;
    int decimals = 0;
};
AxisTicks roundTicks(double lo, double hi, int maximumTicks, double minimumStep = 0.0);

class ProfilePlot : public QWidget {
public:
    enum class Curve { Previous, Next, Current };
    static constexpr int kCurveCount = 3;

    ProfilePlot(const QString& yTitle, const QColor& colour, QWidget* parent = nullptr);

    // Each setter repaints only when what it sets differs from what is shown.
    void setCurve(Curve curve, const QList<QPointF>& points);
    void setControlPoints(const QList<QPointF>& points);
    void setXRange(double lo, double hi, double minimumStep);
    // The y axis between two of its ticks with `intervals` equal steps between them.
    void setYRange(double bottom, double top, int intervals);

    const QList<QPointF>& curve(Curve curve) const { return m_curves[static_cast<int>(curve)]; }
    const QList<QPointF>& controlPoints() const { return m_controlPoints; }
    // Widget position of a value (x, y) and back, through the current axes.
    QPointF toWidget(const QPointF& value) const;
    QPointF toValue(const QPointF& position) const;

    QSize sizeHint() const override { return {360, 150}; }
    QSize minimumSizeHint() const override { return {160, 100}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void changeEvent(QEvent* event) override;

private:
    struct Label {
        QPointF at;  // top left
        QStaticText text;
    };
    // The plot area and the axes' labels for the current ranges, size and font.
    void layOut() const;
    void invalidateLayout();

    QString m_yTitle;
    QColor m_colour;
    std::array<QList<QPointF>, kCurveCount> m_curves;
    QList<QPointF> m_controlPoints;
    double m_xLo = 0.0, m_xHi = 1.0, m_xMinimumStep = 0.0;
    double m_yBottom = 0.0, m_yTop = 1.0;
    int m_yIntervals = 1;

    mutable bool m_laidOut = false;
    mutable QRectF m_area;  // the plot area in widget coordinates
    mutable std::vector<double> m_xTicks, m_yTicks;
    mutable std::vector<Label> m_labels;
    mutable QFont m_titleFont;  // the axis title's: a little smaller than the labels'
    mutable QStaticText m_title;
    mutable QPointF m_titleAt;  // the rotated title's top left, in rotated coordinates
};

}  // namespace rotafold::ui
