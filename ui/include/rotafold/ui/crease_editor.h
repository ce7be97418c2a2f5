#pragma once
// The crease editor: the flat segment (or the whole sheet) with its central crease, boundary
// creases, the current frame's rulings and the crease's curvature control points. Dragging a
// control point across the crease changes its 2D curvature; N and k2D have their own controls.
// In the rulings mode (shape by rulings, MATH.md §1.9) the handles are the rulings at the ruling
// control points on both sides of the crease: dragging one turns that ruling about its crease
// point and the key frame's fold follows.

#include <Eigen/Core>
#include <QTransform>
#include <QWidget>
#include <optional>

#include "rotafold/model/document.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class WrappedText;

class CreaseCanvas : public QWidget {
    Q_OBJECT

public:
    explicit CreaseCanvas(model::Document* document, QWidget* parent = nullptr);
    QSize sizeHint() const override { return {360, 360}; }
    void setWholeSheet(bool whole);
    bool wholeSheet() const { return m_wholeSheet; }
    // Widget position of curvature control point `point` (for tests and hit testing).
    QPointF controlPointPosition(int point) const;
    int controlPointCount() const;

    // The rulings mode: ruling handles instead of the crease's control points.
    void setRulingsMode(bool rulings);
    bool rulingsMode() const { return m_rulingsMode; }
    // The current frame's rulings at its ruling control points (its design's count for a key
    // frame designed by its rulings, otherwise the project's).
    RulingParameters shownRulings() const;
    int rulingHandleCount() const;
    // Repaints when what the canvas shows of the current frame changed: an edit of the pose (a
    // drag in the 3D view) changes nothing here.
    void updateIfShownChanged();

    // Widget position of a ruling handle: on the ruling, a fixed distance from its crease point
    // (on the ruling at `angle` when given: where the handle of that angle would be).
    QPointF rulingHandlePosition(const RulingHandle& handle,
                                 std::optional<double> angle = std::nullopt) const;
    // The ruling angle β of `handle` that points at widget position `at` (clamped to 2° … 178°).
    double rulingAngleTowards(const RulingHandle& handle, QPointF at) const;

signals:
    void statusMessage(const QString& message);

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

private:
    // Flat position and left normal of the crease at arc length s.
    void creaseAt(double s, Eigen::Vector2d& point, Eigen::Vector2d& normal) const;
    double controlPointArcLength(int point) const;
    void fitView();

    void paintRulingHandles(QPainter& painter) const;
    void pressRulingHandle(QPointF at);
    void dragRulingHandle(QPointF at);
    std::optional<RulingHandle> rulingHandleAt(QPointF at) const;

    model::Document* m_document;
    bool m_wholeSheet = false;
    bool m_rulingsMode = false;
    QTransform m_toWidget;  // flat pattern [mm] → widget; frozen while dragging
    int m_hover = -1;
    std::optional<RulingHandle> m_hoverHandle;
    std::optional<RulingHandle> m_dragHandle;  // the ruling being turned
    int m_dragKey = -1;                        // its key frame, once the drag has moved
    struct Drag {
        int point = -1;
        double startCurvature = 0.0;
        Eigen::Vector2d startPoint, normal;
        double scale = 0.0;  // curvature change per mm of normal displacement [1/mm²]
    } m_drag;
    std::optional<model::Document::Gesture> m_gesture;  // while a control point is dragged
    // What the last repaint for a frame change showed: the frame, its fold and flat-limit
    // direction and its key frame's ruling design.
    struct Shown {
        int frame = -1;
        FoldParameters fold;
        std::optional<FoldParameters> flatLimitDirection;
        std::optional<RulingParameters> rulings;
        bool operator==(const Shown&) const = default;
    };
    std::optional<Shown> m_shown;
};

class CreaseEditor : public QWidget {
    Q_OBJECT

public:
    explicit CreaseEditor(model::Document* document, QWidget* parent = nullptr);
    CreaseCanvas* canvas() const { return m_canvas; }
    QSpinBox* segmentCount() const { return m_segments; }
    QDoubleSpinBox* boundaryCurvature() const { return m_boundaryCurvature; }
    // "Shape by": fold & torsion (0) or rulings (1).
    QComboBox* shapeMode() const { return m_shapeMode; }

private:
    void refresh();

    model::Document* m_document;
    CreaseCanvas* m_canvas;
    QSpinBox* m_segments;
    QDoubleSpinBox* m_boundaryCurvature;
    QCheckBox* m_wholeSheet;
    QComboBox* m_shapeMode;
    WrappedText* m_status;
};

}  // namespace rotafold::ui
