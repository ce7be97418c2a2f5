#include "rotafold/ui/metrics_chart.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QGraphicsLayout>
#include <QLineSeries>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QSettings>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "rotafold/model/document.h"
#include "scene_flush_deferral.h"

namespace rotafold::ui {

MetricsChart::MetricsChart(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("MetricsChart");
    m_chart = new QChart;
    m_chart->setTitle(tr("Per frame"));
    m_chart->setMargins(QMargins(2, 2, 2, 2));
    m_chart->setBackgroundRoundness(0);
    m_chart->layout()->setContentsMargins(0, 0, 0, 0);
    m_chart->legend()->setAlignment(Qt::AlignRight);
    m_gap = new QLineSeries;
    m_gap->setName(tr("mean gap [mm] (left)"));
    m_gap->setPen(QPen(QColor(40, 90, 200), 2.0));
    m_materialGap = new QLineSeries;
    m_materialGap->setName(tr("mean material gap [mm] (left)"));
    m_materialGap->setPen(QPen(QColor(30, 150, 80), 1.6, Qt::DashDotLine));
    m_highSampling = new QLineSeries;
    m_highSampling->setName(tr("mean gap, high sampling [mm]"));
    m_highSampling->setPen(QPen(QColor(20, 40, 110), 1.4, Qt::DashLine));
    m_comparison = new QLineSeries;
    m_comparison->setPen(QPen(QColor(120, 120, 120), 1.4, Qt::DotLine));
    m_comparison->setVisible(false);
    m_flatness = new QLineSeries;
    m_flatness->setName(tr("max quad flatness [mm] (right)"));
    m_flatness->setPen(QPen(QColor(200, 110, 20), 1.4));
    m_keys = new QScatterSeries;
    m_keys->setName(tr("key frames"));
    m_keys->setMarkerSize(9.0);
    m_keys->setColor(QColor(250, 250, 250));
    m_keys->setBorderColor(QColor(20, 20, 20));
    m_current = new QLineSeries;
    m_current->setName(tr("current frame"));
    m_current->setPen(QPen(QColor(220, 40, 40), 1.5));

    m_frames = new QValueAxis;
    m_frames->setTitleText(tr("frame"));
    m_frames->setLabelFormat("%d");
    m_frames->setTickType(QValueAxis::TicksDynamic);
    m_frames->setTickAnchor(0.0);
    m_frames->setTickInterval(10.0);
    m_gapAxis = new QValueAxis;
    // Units are in the legend: axis titles would be cut on a short chart.
    m_gapAxis->setLabelFormat("%.2f");
    m_flatnessAxis = new QValueAxis;
    m_flatnessAxis->setLabelFormat("%.1e");
    for (QValueAxis* axis : {m_frames, m_gapAxis, m_flatnessAxis}) {
        axis->setTruncateLabels(false);
    }
    m_chart->addAxis(m_frames, Qt::AlignBottom);
    m_chart->addAxis(m_gapAxis, Qt::AlignLeft);
    m_chart->addAxis(m_flatnessAxis, Qt::AlignRight);
    for (QAbstractSeries* s : std::initializer_list<QAbstractSeries*>{
             m_gap, m_materialGap, m_highSampling, m_comparison, m_keys, m_current}) {
        m_chart->addSeries(s);
        s->attachAxis(m_frames);
        s->attachAxis(m_gapAxis);
    }
    m_chart->addSeries(m_flatness);
    m_flatness->attachAxis(m_frames);
    m_flatness->attachAxis(m_flatnessAxis);

    m_view = new QChartView(m_chart);
    m_view->setObjectName("MetricsChartView");
    m_view->setRenderHint(QPainter::Antialiasing);
    deferSceneFlushes(m_view);
    m_view->setMinimumHeight(140);
    m_view->viewport()->installEventFilter(this);
    m_view->setToolTip(tr("Click a frame to show it"));
    m_showMaterialGap = new QCheckBox(tr("Material gap"));
    m_showMaterialGap->setObjectName("ShowMaterialGap");
    m_showMaterialGap->setToolTip(
        tr("Also plot the mean material gap: the distance between the same point of paper as "
           "each of two neighbouring segments places it. The gap (solid) is the paper's metric: "
           "the distance from a boundary crease to the nearest point of its neighbour's."));
    m_showMaterialGap->setChecked(
        QSettings().value("metricsChart/showMaterialGap", false).toBool());
    m_materialGap->setVisible(m_showMaterialGap->isChecked());
    connect(m_showMaterialGap, &QCheckBox::toggled, this, [this](bool shown) {
        QSettings().setValue("metricsChart/showMaterialGap", shown);
        m_materialGap->setVisible(shown);
        refresh();
    });
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(0);
    layout->addWidget(m_showMaterialGap, 0, Qt::AlignRight);
    layout->addWidget(m_view);

    connect(m_document, &model::Document::motionEvaluationReady, this, &MetricsChart::refresh);
    connect(m_document, &model::Document::projectReplaced, this, [this] {
        setHighSamplingGaps({}, 0);
        setComparisonGaps({}, QString());
        refresh();
    });
    connect(m_document, &model::Document::currentFrameChanged, this,
            &MetricsChart::markCurrentFrame);
    // Edits make the curves stale until the background evaluation is ready again.
    auto stale = [this] {
        // Once: a drag makes an edit at every mouse event.
        const QString title = tr("Per frame — re-evaluating…");
        if (m_chart->title() != title) {
            m_chart->setTitle(title);
        }
        if (m_highSampling->count() > 0) {
            setHighSamplingGaps({}, 0);
        }
    };
    for (auto signal : {&model::Document::keyFrameChanged, &model::Document::keyFrameAdded,
                        &model::Document::keyFrameRemoved}) {
        connect(m_document, signal, this, stale);
    }
    for (auto signal :
         {&model::Document::patternChanged, &model::Document::motionSettingsChanged}) {
        connect(m_document, signal, this, stale);
    }
    refresh();
}

int MetricsChart::plottedFrameCount() const {
    return static_cast<int>(m_gap->count());
}

void MetricsChart::setHighSamplingGaps(const std::vector<double>& gaps, int creaseSamples) {
    QList<QPointF> points;
    for (std::size_t f = 0; f < gaps.size(); ++f) {
        points.append(QPointF(static_cast<double>(f), gaps[f]));
    }
    m_highSampling->replace(points);
    m_highSampling->setName(tr("mean gap at n = %1 [mm]").arg(creaseSamples));
    m_highSampling->setVisible(!gaps.empty());
    if (!gaps.empty()) {
        const double top = *std::max_element(gaps.begin(), gaps.end());
        m_gapAxis->setMax(std::max(m_gapAxis->max(), 1.1 * top));
    }
}

void MetricsChart::setComparisonGaps(const std::vector<double>& gaps, const QString& name) {
    QList<QPointF> points;
    for (std::size_t f = 0; f < gaps.size(); ++f) {
        points.append(QPointF(static_cast<double>(f), gaps[f]));
    }
    m_comparison->replace(points);
    m_comparison->setName(name);
    m_comparison->setVisible(!gaps.empty());
    refresh();
}

void MetricsChart::setMaterialGapShown(bool shown) {
    m_showMaterialGap->setChecked(shown);
}

bool MetricsChart::materialGapShown() const {
    return m_showMaterialGap->isChecked();
}

int MetricsChart::materialGapFrameCount() const {
    return m_materialGap->isVisible() ? static_cast<int>(m_materialGap->count()) : 0;
}

int MetricsChart::comparisonFrameCount() const {
    return m_comparison->isVisible() ? static_cast<int>(m_comparison->count()) : 0;
}

void MetricsChart::refresh() {
    const auto& frames = m_document->motionFrames();
    if (m_document->keyFrameCount() == 0 || frames.empty() ||
        static_cast<int>(frames.size()) != m_document->frameCount()) {
        return;
    }
    QList<QPointF> gap, materialGap, flatness, keys;
    double gapTop = 0.0, materialTop = 0.0, flatTop = 0.0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameEvaluation& e = frames[f].evaluation;
        gap.append(QPointF(static_cast<double>(f), e.gap.mean));
        materialGap.append(QPointF(static_cast<double>(f), e.materialGap.mean));
        materialTop = std::max(materialTop, e.materialGap.mean);
        flatness.append(QPointF(static_cast<double>(f), e.metrics.flatnessMax));
        gapTop = std::max(gapTop, e.gap.mean);
        flatTop = std::max(flatTop, e.metrics.flatnessMax);
    }
    for (const KeyFrame& key : m_document->project().keyFrames) {
        keys.append(QPointF(key.frame, frames[key.frame].evaluation.gap.mean));
    }
    m_gap->replace(gap);
    m_materialGap->replace(materialGap);
    m_flatness->replace(flatness);
    m_keys->replace(keys);
    m_frames->setRange(0, std::max(1, m_document->frameCount() - 1));
    // About ten labelled ticks at round frame numbers, whatever the motion's length.
    const double step = std::max(
        1.0, std::pow(10.0, std::floor(std::log10(std::max(1, m_document->frameCount()) / 5.0))));
    m_frames->setTickInterval(m_document->frameCount() / step > 12 ? 2 * step : step);
    // The reference and material curves fit too; the title is the motion's own gap.
    double axisTop = m_materialGap->isVisible() ? std::max(gapTop, materialTop) : gapTop;
    if (m_comparison->isVisible()) {
        for (const QPointF& point : m_comparison->points()) {
            axisTop = std::max(axisTop, point.y());
        }
    }
    m_gapAxis->setRange(0.0, axisTop > 0.0 ? 1.15 * axisTop : 1.0);
    m_flatnessAxis->setRange(0.0, flatTop > 0.0 ? 1.15 * flatTop : 1e-6);
    m_chart->setTitle(m_materialGap->isVisible()
                          ? tr("Per frame — largest mean gap %1 mm, material gap %2 mm")
                                .arg(gapTop, 0, 'f', 3)
                                .arg(materialTop, 0, 'f', 3)
                          : tr("Per frame — largest mean gap %1 mm").arg(gapTop, 0, 'f', 3));
    markCurrentFrame();
}

void MetricsChart::markCurrentFrame() {
    const double x = m_document->currentFrame();
    m_current->replace(QList<QPointF>{QPointF(x, m_gapAxis->min()), QPointF(x, m_gapAxis->max())});
}

int MetricsChart::frameAt(const QPointF& position) const {
    const QPointF value = m_chart->mapToValue(m_view->mapToScene(position.toPoint()), m_gap);
    return std::clamp(static_cast<int>(std::lround(value.x())), 0,
                      std::max(0, m_document->frameCount() - 1));
}

QPointF MetricsChart::framePosition(int frame) const {
    const QPointF scene =
        m_chart->mapToPosition(QPointF(frame, 0.5 * (m_gapAxis->min() + m_gapAxis->max())), m_gap);
    return m_view->mapFromScene(scene);
}

bool MetricsChart::eventFilter(QObject* watched, QEvent* event) {
    if (watched == m_view->viewport() &&
        (event->type() == QEvent::MouseButtonPress || event->type() == QEvent::MouseMove)) {
        auto* mouse = static_cast<QMouseEvent*>(event);
        if ((mouse->buttons() & Qt::LeftButton) &&
            m_chart->plotArea().contains(m_view->mapToScene(mouse->position().toPoint()))) {
            m_document->setCurrentFrame(frameAt(mouse->position()));
            return true;
        }
    }
    return QWidget::eventFilter(watched, event);
}

}  // namespace rotafold::ui
