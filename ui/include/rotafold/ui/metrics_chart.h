#pragma once
// The metrics chart (QtCharts): the mean gap of every frame (the paper's Fig. 8) and the
// developability error (largest quad flatness), the current frame and the key frames marked.
// Clicking the chart jumps to that frame. A high-sampling evaluation adds its gap curve; the
// material gap (the same point of paper seen from both segments) can be shown beside the gap.

#include <QWidget>
#include <vector>

class QChart;
class QCheckBox;
class QChartView;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
class QLogValueAxis;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class MetricsChart : public QWidget {
    Q_OBJECT

public:
    explicit MetricsChart(model::Document* document, QWidget* parent = nullptr);

    QChartView* chartView() const { return m_view; }
    // The frame under a position of chartView()->viewport().
    int frameAt(const QPointF& position) const;
    QPointF framePosition(int frame) const;
    // The mean gap per frame of an evaluation at another sampling (empty clears it).
    void setHighSamplingGaps(const std::vector<double>& gaps, int creaseSamples);
    // A reference curve of the mean gap per frame, e.g. before Generate Motion… (empty clears
    // it). It stays through edits, until the project is replaced or another one is set.
    void setComparisonGaps(const std::vector<double>& gaps, const QString& name);
    int comparisonFrameCount() const;
    int plottedFrameCount() const;
    // The material gap's curve, beside the paper's gap (remembered between sessions).
    void setMaterialGapShown(bool shown);
    bool materialGapShown() const;
    // Its points: one per frame when shown and evaluated, none otherwise.
    int materialGapFrameCount() const;

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void refresh();
    void markCurrentFrame();

    model::Document* m_document;
    QChart* m_chart;
    QChartView* m_view;
    QLineSeries* m_gap;
    QLineSeries* m_materialGap;
    QCheckBox* m_showMaterialGap;
    QLineSeries* m_flatness;
    QLineSeries* m_highSampling;
    QLineSeries* m_comparison;
    QScatterSeries* m_keys;
    QLineSeries* m_current;
    QValueAxis* m_frames;
    QValueAxis* m_gapAxis;
    QValueAxis* m_flatnessAxis;
};

}  // namespace rotafold::ui
