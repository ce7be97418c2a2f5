#pragma once
// The parameter graphs: fold angle and torsion along the crease, one plot each —
// the current frame's curve with its control points, the neighbouring key frames' curves faint.
// Dragging a control point edits it; at an interpolated frame the frame first becomes a key
// frame (one undo step with the edit), as in the paper.

#include <QWidget>
#include <functional>
#include <optional>
#include <vector>

#include "rotafold/fold_parameters.h"
#include "rotafold/model/document.h"

class QComboBox;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class ProfilePlot;

class ParameterGraphs : public QWidget {
    Q_OBJECT

public:
    enum class Profile { FoldAngle, Torsion };

    explicit ParameterGraphs(model::Document* document, QWidget* parent = nullptr);

    // The widget that shows a profile and takes the mouse.
    QWidget* plot(Profile profile) const;
    // Widget position (in plot(profile)) of a control point's marker.
    QPointF controlPointPosition(Profile profile, int point) const;
    int controlPointCount(Profile profile) const;
    // Asked before an interpolated frame becomes a key frame; false cancels the edit. Unset:
    // the frame becomes a key frame without asking.
    void setConfirmNewKeyFrame(std::function<bool(int frame)> confirm) {
        m_confirm = std::move(confirm);
    }

signals:
    void statusMessage(const QString& message);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    struct Chart {
        Profile profile;
        // The current frame's curve (PCHIP between its control points, which are draggable at
        // a key frame) and the bracketing key frames' curves, faint.
        ProfilePlot* plot = nullptr;
        // What the last fill() drew: the frame and the profile's values of the folds drawn.
        struct Shown {
            int frame = -1;
            std::vector<std::vector<double>> values;
            bool operator==(const Shown&) const = default;
        };
        std::optional<Shown> shown;
    };
    Chart makeChart(Profile profile, const QString& title);
    void refresh();
    // refresh() when the curves would change: an edit of the pose changes none of them.
    void refreshIfShownChanged();
    void fill(Chart& chart);
    // Control values of a profile in display units (degrees, 1/mm).
    std::vector<double> displayValues(Profile profile, const FoldParameters& fold) const;
    double controlX(int point, int count) const;

    model::Document* m_document;
    Chart m_charts[2];
    QComboBox* m_xAxis;
    std::function<bool(int)> m_confirm;
    struct Drag {
        int chart = -1;
        int point = -1;
        int keyIndex = -1;
    } m_drag;
    std::optional<model::Document::Gesture> m_gesture;  // while a point is dragged
};

}  // namespace rotafold::ui
