#include "rotafold/ui/parameter_graphs.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "profile_plot.h"
#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/pchip.h"

namespace rotafold::ui {

namespace {
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kHitRadius = 10.0;  // [px]
// Segments of a drawn profile: ~5 px each across a plot of ~300 px, where a PCHIP through a few
// control values bends away from its chord by less than a pixel (a crease drag changes all six
// curves: the arc length is their x).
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
    layout->addWidget(m_charts[0].plot, 1);
    layout->addWidget(m_charts[1].plot, 1);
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
    // The unit sits on the y axis: a title above would take a third of a short plot's height.
    const QColor main = profile == Profile::FoldAngle ? QColor(40, 90, 200) : QColor(190, 90, 20);
    c.plot = new ProfilePlot(title, main);
    c.plot->setObjectName(profile == Profile::FoldAngle ? "FoldAngleChart" : "TorsionChart");
    c.plot->installEventFilter(this);
    c.plot->setMouseTracking(true);
    c.plot->setToolTip(
        tr("Drag a control point up or down to edit it (at an interpolated frame "
           "the frame becomes a key frame)"));
    return c;
}

QWidget* ParameterGraphs::plot(Profile profile) const {
    return m_charts[profile == Profile::FoldAngle ? 0 : 1].plot;
}

int ParameterGraphs::controlPointCount(Profile profile) const {
    return static_cast<int>(
        m_charts[profile == Profile::FoldAngle ? 0 : 1].plot->controlPoints().size());
}

QPointF ParameterGraphs::controlPointPosition(Profile profile, int point) const {
    const ProfilePlot* plot = m_charts[profile == Profile::FoldAngle ? 0 : 1].plot;
    return plot->toWidget(plot->controlPoints().at(point));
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

// The y axis for values in [lo, hi]: at least `minimumSpan` wide, with a small margin, rounded
// out to 2 to 4 steps of 1, 2 or 5 × 10^k (the tightest such range), so that the ticks fall on
// round numbers and the axis holds still while a drag moves the values inside it (a new range
// lays out the plot's labels again).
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
    using Curve = ProfilePlot::Curve;
    auto curve = [&](const FoldParameters* fold, Curve which) {
        QList<QPointF> line;
        const std::vector<double> values =
            fold ? displayValues(c.profile, *fold) : std::vector<double>{};
        const int count = static_cast<int>(values.size());
        if (count == 1) {
            line = {QPointF(controlX(0, 2), values[0]), QPointF(controlX(1, 2), values[0])};
        } else if (count > 1) {
            // The profile as the geometry uses it: PCHIP between the control values (§1.2).
            const Pchip pchip(values, 1.0);
            for (int k = 0; k <= kCurveSamples; ++k) {
                const double u = static_cast<double>(k) / kCurveSamples;
                const double x =
                    controlX(0, count) + u * (controlX(count - 1, count) - controlX(0, count));
                line.append(QPointF(x, pchip.value(u)));
            }
        }
        c.plot->setCurve(which, line);
        if (which == Curve::Current) {
            QList<QPointF> marks;
            for (int j = 0; j < count; ++j) {
                marks.append(QPointF(controlX(j, count), values[j]));
            }
            c.plot->setControlPoints(marks);
        }
    };
    curve(&state.fold, Curve::Current);
    const int keys = static_cast<int>(project.keyFrames.size());
    auto keyFold = [&](int key) {
        return key >= 0 && key < keys ? &project.keyFrames[key].fold : nullptr;
    };
    if (state.previousKey >= 0 && state.previousKey != state.nextKey) {
        curve(keyFold(state.previousKey), Curve::Previous);
        curve(keyFold(state.nextKey), Curve::Next);
    } else {
        // At a key frame the faint curves are its neighbours.
        const int key = state.keyIndex;
        curve(key > 0 ? keyFold(key - 1) : nullptr, Curve::Previous);
        curve(key >= 0 ? keyFold(key + 1) : nullptr, Curve::Next);
    }
    const int count = std::max(static_cast<int>(c.plot->controlPoints().size()), 2);
    // The control-point axis ticks whole points only.
    c.plot->setXRange(controlX(0, count), controlX(count - 1, count),
                      m_xAxis->currentIndex() == 1 ? 1.0 : 0.0);
    if (m_drag.point >= 0) {
        return;  // the y axis holds still under a dragged point
    }
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (const Curve which : {Curve::Current, Curve::Previous, Curve::Next}) {
        for (const QPointF& p : c.plot->curve(which)) {
            lo = first ? p.y() : std::min(lo, p.y());
            hi = first ? p.y() : std::max(hi, p.y());
            first = false;
        }
    }
    const double minimumSpan = c.profile == Profile::FoldAngle ? 10.0 : 0.002;
    const AxisRange range = niceAxisRange(lo, hi, minimumSpan);
    c.plot->setYRange(range.bottom, range.top, range.intervals);
}

bool ParameterGraphs::eventFilter(QObject* watched, QEvent* event) {
    int index = -1;
    for (int k = 0; k < 2; ++k) {
        if (watched == m_charts[k].plot) {
            index = k;
        }
    }
    if (index < 0 || m_document->keyFrameCount() == 0) {
        return QWidget::eventFilter(watched, event);
    }
    Chart& c = m_charts[index];
    auto* mouse = dynamic_cast<QMouseEvent*>(event);
    auto pointAt = [&](const QPointF& position) {
        int nearest = -1;
        double best = kHitRadius;
        for (int j = 0; j < controlPointCount(c.profile); ++j) {
            const double d = QLineF(controlPointPosition(c.profile, j), position).length();
            if (d <= best) {
                best = d;
                nearest = j;
            }
        }
        return nearest;
    };
    if (event->type() == QEvent::MouseMove && m_drag.point < 0) {
        // Over a mark the cursor says it moves up and down.
        if (pointAt(mouse->position()) >= 0) {
            c.plot->setCursor(Qt::SizeVerCursor);
        } else {
            c.plot->unsetCursor();
        }
        return false;
    }
    if (event->type() == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) {
        const int nearest = pointAt(mouse->position());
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
        const double value = c.plot->toValue(mouse->position()).y();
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
