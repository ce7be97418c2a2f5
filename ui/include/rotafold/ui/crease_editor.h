#pragma once
// The crease editor: the flat segment (or the whole sheet) with its central crease, boundary
// creases, the current frame's rulings and the crease's curvature control points. Dragging a
// control point across the crease changes its 2D curvature; N and k2D have their own controls.

#include <Eigen/Core>
#include <QTransform>
#include <QWidget>
#include <optional>

#include "rotafold/model/document.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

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

    model::Document* m_document;
    bool m_wholeSheet = false;
    QTransform m_toWidget;  // flat pattern [mm] → widget; frozen while dragging
    int m_hover = -1;
    struct Drag {
        int point = -1;
        double startCurvature = 0.0;
        Eigen::Vector2d startPoint, normal;
        double scale = 0.0;  // curvature change per mm of normal displacement [1/mm²]
    } m_drag;
    std::optional<model::Document::Gesture> m_gesture;  // while a control point is dragged
};

class CreaseEditor : public QWidget {
    Q_OBJECT

public:
    explicit CreaseEditor(model::Document* document, QWidget* parent = nullptr);
    CreaseCanvas* canvas() const { return m_canvas; }
    QSpinBox* segmentCount() const { return m_segments; }
    QDoubleSpinBox* boundaryCurvature() const { return m_boundaryCurvature; }

private:
    void refresh();

    model::Document* m_document;
    CreaseCanvas* m_canvas;
    QSpinBox* m_segments;
    QDoubleSpinBox* m_boundaryCurvature;
    QCheckBox* m_wholeSheet;
    QLabel* m_status;
};

}  // namespace rotafold::ui
