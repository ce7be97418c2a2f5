#include "rotafold/ui/parameter_graphs.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/pchip.h"
#include "scene_flush_deferral.h"

namespace rotafold::ui {

namespace {
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kHitRadius = 10.0;  // [px]
// Segments of a drawn profile: ~5 px each across a chart of ~300 px, where a PCHIP through a few
// control values bends away from its chord by less than a pixel. QtCharts strokes and fills
// every curve anew when it changes (a crease drag changes all six: the arc length is their x);
// 120 segments cost ~0.7 ms more per drag event and looked the same.
constexpr int kCurveSamples = 60;
}  // namespace

ParameterGraphs::ParameterGraphs(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("ParameterGraphs");
    m_charts[0] = makeChart(Profile::FoldAngle, tr("ρ [°]"));
    m_charts[1] = makeChart(Profile::Torsion, tr("τ [1/mm]"));
    m_xAxis = new QComboBox;
    m_xAxis->setObjectName("GraphXAxis");
    m_xAxis->addItems({tr("Arc length s [mm]"), tr("Control point")});
    connect(m_xAxis, &QComboBox::currentIndexChanged, this, &ParameterGraphs::refresh);

    auto* axisRow = new QHBoxLayout;
    auto* caption =
        new QLabel(tr("Solid: this frame (dots: control points) · dashed: previous "
                      "key frame · dotted: next key frame"));
    caption->setWordWrap(true);
    axisRow->addWidget(caption, 1);
    axisRow->addWidget(new QLabel(tr("x:")));
    axisRow->addWidget(m_xAxis);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_charts[0].view, 1);
    layout->addWidget(m_charts[1].view, 1);
    layout->addLayout(axisRow);

    for (auto signal : {&model::Document::currentFrameChanged, &model::Document::keyFrameChanged,
                        &model::Document::keyFrameAdded, &model::Document::keyFrameRemoved}) {
        connect(m_document, signal, this, &ParameterGraphs::refreshIfShownChanged);
    }
    connect(m_document, &model::Document::currentFrameEvaluated, this,
            &ParameterGraphs::refreshIfShownChanged);
    for (auto signal : {&model::Document::projectReplaced, &model::Document::patternChanged,
                        &model::Document::motionSettingsChanged}) {
        connect(m_document, signal, this, &ParameterGraphs::refresh);
    }
    if (m_document->keyFrameCount() > 0) {
        refresh();
    }
}

ParameterGraphs::Chart ParameterGraphs::makeChart(Profile profile, const QString& title) {
    Chart c;
    c.profile = profile;
    c.chart = new QChart;
    // The unit sits on the y axis: a chart title would take a third of a short chart's height.
    c.chart->setBackgroundRoundness(0);
    c.chart->layout()->setContentsMargins(0, 0, 0, 0);
    c.chart->legend()->hide();  // the pane's caption explains the curves
    c.chart->setMargins(QMargins(2, 2, 2, 2));
    c.previous = new QLineSeries;
    c.previous->setName(tr("previous key"));
    c.next = new QLineSeries;
    c.next->setName(tr("next key"));
    c.curve = new QLineSeries;
    c.curve->setName(tr("this frame"));
    c.points = new QScatterSeries;
    c.points->setName(tr("control points"));
    c.points->setMarkerSize(10.0);
    const QColor main = profile == Profile::FoldAngle ? QColor(40, 90, 200) : QColor(190, 90, 20);
    QPen curvePen(main, 2.2);
    c.curve->setPen(curvePen);
    c.points->setColor(main);
    c.points->setBorderColor(QColor(20, 20, 20));
    for (QLineSeries* faint : {c.previous, c.next}) {
        QPen pen(QColor(150, 150, 150), 1.2, faint == c.previous ? Qt::DashLine : Qt::DotLine);
        faint->setPen(pen);
    }
    for (QAbstractSeries* series :
         std::initializer_list<QAbstractSeries*>{c.previous, c.next, c.curve, c.points}) {
        c.chart->addSeries(series);
    }
    c.x = new QValueAxis;
    c.y = new QValueAxis;
    c.y->setLabelFormat(profile == Profile::FoldAngle ? "%.0f" : "%.4f");
    c.y->setTitleText(title);
    QFont titleFont = c.y->titleFont();
    titleFont.setPointSizeF(titleFont.pointSizeF() * 0.85);
    titleFont.setBold(false);
    c.y->setTitleFont(titleFont);
    c.y->setTickCount(4);
    c.x->setTruncateLabels(false);
    c.y->setTruncateLabels(false);
    c.x->setLabelFormat("%.0f");
    c.chart->addAxis(c.x, Qt::AlignBottom);
    c.chart->addAxis(c.y, Qt::AlignLeft);
    for (QAbstractSeries* series : c.chart->series()) {
        series->attachAxis(c.x);
        series->attachAxis(c.y);
    }
    c.view = new QChartView(c.chart);
    c.view->setObjectName(profile == Profile::FoldAngle ? "FoldAngleChart" : "TorsionChart");
    c.view->setRenderHint(QPainter::Antialiasing);
    deferSceneFlushes(c.view);
    c.view->setMinimumHeight(100);
    c.view->viewport()->installEventFilter(this);
    c.view->viewport()->setMouseTracking(true);
    c.view->setToolTip(
        tr("Drag a control point up or down to edit it (at an interpolated frame "
           "the frame becomes a key frame)"));
    return c;
}

QChartView* ParameterGraphs::chartView(Profile profile) const {
    return m_charts[profile == Profile::FoldAngle ? 0 : 1].view;
}

int ParameterGraphs::controlPointCount(Profile profile) const {
    return static_cast<int>(m_charts[profile == Profile::FoldAngle ? 0 : 1].points->count());
}

QPointF ParameterGraphs::controlPointPosition(Profile profile, int point) const {
    const Chart& c = m_charts[profile == Profile::FoldAngle ? 0 : 1];
    const QPointF scene = c.chart->mapToPosition(c.points->at(point), c.points);
    return c.view->mapFromScene(scene);
}

std::vector<double> ParameterGraphs::displayValues(Profile profile,
                                                   const FoldParameters& fold) const {
    std::vector<double> values = profile == Profile::FoldAngle ? fold.foldAngle : fold.torsion;
    if (profile == Profile::FoldAngle) {
        for (double& v : values) {
            v *= kDegreesPerRadian;
        }
    }
    return values;
}

double ParameterGraphs::controlX(int point, int count) const {
    if (m_xAxis->currentIndex() == 1) {
        return point + 1;
    }
    const double length = m_document->editBuilder().pattern().creaseLength();
    return count <= 1 ? 0.5 * length : length * point / (count - 1);
}

void ParameterGraphs::refresh() {
    for (Chart& c : m_charts) {
        c.shown.reset();
    }
    refreshIfShownChanged();
}

void ParameterGraphs::refreshIfShownChanged() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    // What fill() draws: the frame's fold and those of the key frames around it, each chart its
    // own profile of them (a fold-angle drag leaves the torsion chart as it is).
    // During a drag: when the worker has the latest edit's frame (currentFrameEvaluated).
    const FrameResult* ready = m_document->currentFrameResultIfReady();
    if (!ready) {
        return;
    }
    const FrameState& state = ready->state;
    const Project& project = m_document->project();
    std::vector<const FoldParameters*> folds{&state.fold};
    const int keys = static_cast<int>(project.keyFrames.size());
    for (const int key :
         {state.previousKey, state.nextKey, state.keyIndex - 1, state.keyIndex + 1}) {
        folds.push_back(key >= 0 && key < keys ? &project.keyFrames[key].fold : nullptr);
    }
    for (Chart& c : m_charts) {
        Chart::Shown shown{m_document->currentFrame(), {}};
        for (const FoldParameters* fold : folds) {
            shown.values.push_back(fold ? displayValues(c.profile, *fold) : std::vector<double>{});
        }
        if (c.shown && *c.shown == shown) {
            continue;
        }
        c.shown = std::move(shown);
        fill(c);
    }
}

namespace {

// QtCharts redraws (and relays out its chart) for every replace(), equal points or not: in a
// drag the faint neighbouring curves and most marks stay as they are.
void replaceIfChanged(QXYSeries* series, const QList<QPointF>& points) {
    if (series->points() != points) {
        series->replace(points);
    }
}

// The y axis for values in [lo, hi]: at least `minimumSpan` wide, with a small margin, rounded
// out to 2 to 4 steps of 1, 2 or 5 × 10^k (the tightest such range), so that the ticks fall on
// round numbers and the axis holds still while a drag moves the values inside it (a new range
// relays out every curve of the chart and its labels).
struct AxisRange {
    double bottom = 0.0, top = 1.0;
    int intervals = 1;
};
AxisRange niceAxisRange(double lo, double hi, double minimumSpan) {
    if (hi - lo < minimumSpan) {
        const double middle = 0.5 * (lo + hi);
        lo = middle - 0.5 * minimumSpan;
        hi = middle + 0.5 * minimumSpan;
    }
    const double margin = 0.05 * (hi - lo);
    lo -= margin;
    hi += margin;
    AxisRange best{lo, hi, 0};
    for (int intervals = 2; intervals <= 4; ++intervals) {
        const double rough = (hi - lo) / intervals;
        const double power = std::pow(10.0, std::floor(std::log10(rough)));
        for (const double multiple : {1.0, 2.0, 5.0, 10.0, 20.0}) {
            const double step = multiple * power;
            const double bottom = std::floor(lo / step) * step;
            const double top = bottom + intervals * step;
            if (step >= rough * (1.0 - 1e-12) && top >= hi) {
                if (best.intervals == 0 || top - bottom < (best.top - best.bottom) * (1.0 - 1e-9)) {
                    best = {bottom, top, intervals};
                }
                break;
            }
        }
    }
    if (best.intervals == 0) {  // not reached for finite values
        best.intervals = 3;
    }
    return best;
}

}  // namespace

void ParameterGraphs::fill(Chart& c) {
    const FrameResult& result = m_document->currentFrameResult();
    const FrameState& state = result.state;
    const Project& project = m_document->project();
    auto curve = [&](const FoldParameters& fold, QLineSeries* series, QScatterSeries* points) {
        const std::vector<double> values = displayValues(c.profile, fold);
        const int count = static_cast<int>(values.size());
        QList<QPointF> line;
        if (count == 1) {
            line = {QPointF(controlX(0, 2), values[0]), QPointF(controlX(1, 2), values[0])};
        } else {
            // The profile as the geometry uses it: PCHIP between the control values (§1.2).
            const Pchip pchip(values, 1.0);
            for (int k = 0; k <= kCurveSamples; ++k) {
                const double u = static_cast<double>(k) / kCurveSamples;
                const double x =
                    controlX(0, count) + u * (controlX(count - 1, count) - controlX(0, count));
                line.append(QPointF(x, pchip.value(u)));
            }
        }
        replaceIfChanged(series, line);
        if (points) {
            QList<QPointF> marks;
            for (int j = 0; j < count; ++j) {
                marks.append(QPointF(controlX(j, count), values[j]));
            }
            replaceIfChanged(points, marks);
        }
    };
    curve(state.fold, c.curve, c.points);
    const bool bracketed = state.previousKey >= 0 && state.previousKey != state.nextKey;
    if (bracketed) {
        curve(project.keyFrames[state.previousKey].fold, c.previous, nullptr);
        curve(project.keyFrames[state.nextKey].fold, c.next, nullptr);
    } else {
        // At a key frame the faint curves are its neighbours.
        const int key = state.keyIndex;
        if (key > 0) {
            curve(project.keyFrames[key - 1].fold, c.previous, nullptr);
        } else {
            replaceIfChanged(c.previous, {});
        }
        if (key >= 0 && key + 1 < static_cast<int>(project.keyFrames.size())) {
            curve(project.keyFrames[key + 1].fold, c.next, nullptr);
        } else {
            replaceIfChanged(c.next, {});
        }
    }
    const QString name = state.keyIndex >= 0
                             ? tr("key frame %1").arg(project.keyFrames[state.keyIndex].frame)
                             : tr("frame %1 (interpolated)").arg(m_document->currentFrame());
    if (c.curve->name() != name) {
        c.curve->setName(name);
    }
    if (m_drag.point >= 0) {
        return;  // the axes hold still under a dragged point
    }
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (QLineSeries* series : {c.curve, c.previous, c.next}) {
        for (const QPointF& p : series->points()) {
            lo = first ? p.y() : std::min(lo, p.y());
            hi = first ? p.y() : std::max(hi, p.y());
            first = false;
        }
    }
    const double minimumSpan = c.profile == Profile::FoldAngle ? 10.0 : 0.002;
    const AxisRange range = niceAxisRange(lo, hi, minimumSpan);
    if (c.y->tickCount() != range.intervals + 1) {
        c.y->setTickCount(range.intervals + 1);
    }
    c.y->setRange(range.bottom, range.top);  // QtCharts does nothing when the range is the same
    const int count = static_cast<int>(c.points->count());
    c.x->setRange(controlX(0, std::max(count, 2)),
                  controlX(std::max(count, 2) - 1, std::max(count, 2)));
}

bool ParameterGraphs::eventFilter(QObject* watched, QEvent* event) {
    int index = -1;
    for (int k = 0; k < 2; ++k) {
        if (watched == m_charts[k].view->viewport()) {
            index = k;
        }
    }
    if (index < 0 || m_document->keyFrameCount() == 0) {
        return QWidget::eventFilter(watched, event);
    }
    Chart& c = m_charts[index];
    auto* mouse = dynamic_cast<QMouseEvent*>(event);
    if (event->type() == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) {
        int nearest = -1;
        double best = kHitRadius;
        for (int j = 0; j < c.points->count(); ++j) {
            const double d = QLineF(controlPointPosition(c.profile, j), mouse->position()).length();
            if (d <= best) {
                best = d;
                nearest = j;
            }
        }
        if (nearest < 0) {
            return false;
        }
        const int frame = m_document->currentFrame();
        if (m_document->currentKeyFrame() < 0 && m_confirm && !m_confirm(frame)) {
            return true;
        }
        const int keysBefore = m_document->keyFrameCount();
        m_gesture.emplace(*m_document);
        try {
            m_drag = {index, nearest, m_document->editableKeyFrame()};
        } catch (const Error& error) {
            m_gesture.reset();
            emit statusMessage(
                tr("Cannot edit this frame: %1").arg(QString::fromStdString(error.what())));
            return true;
        }
        if (m_document->keyFrameCount() > keysBefore) {
            emit statusMessage(tr("Frame %1 is now a key frame").arg(frame));
        }
        return true;
    }
    if (event->type() == QEvent::MouseMove && m_drag.point >= 0 && m_drag.chart == index) {
        const double value =
            c.chart->mapToValue(c.view->mapToScene(mouse->position().toPoint()), c.points).y();
        try {
            if (c.profile == Profile::FoldAngle) {
                m_document->setFoldAngle(m_drag.keyIndex, m_drag.point, value / kDegreesPerRadian);
                emit statusMessage(
                    tr("Fold angle at point %1: %2°").arg(m_drag.point + 1).arg(value, 0, 'f', 2));
            } else {
                m_document->setTorsion(m_drag.keyIndex, m_drag.point, value);
                emit statusMessage(
                    tr("Torsion at point %1: %2 /mm").arg(m_drag.point + 1).arg(value, 0, 'g', 4));
            }
        } catch (const Error& error) {
            emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
        }
        return true;
    }
    if (event->type() == QEvent::MouseButtonRelease && m_drag.point >= 0) {
        m_gesture.reset();
        m_drag = {};
        refresh();
        return true;
    }
    return QWidget::eventFilter(watched, event);
}

}  // namespace rotafold::ui
