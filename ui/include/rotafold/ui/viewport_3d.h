#pragma once
// The 3D view: VTK rendering inside a Qt6 QOpenGLWidget through vtkGenericOpenGLRenderWindow
// (docs/dev/ARCHITECTURE.md, "The VTK bridge"). No VTK type appears in this header.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QColor>
#include <QOpenGLWidget>
#include <memory>

#include "rotafold/crease_pattern.h"
#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold::ui {

// Sets the default OpenGL surface format VTK's OpenGL2 backend needs (3.2 core, double
// buffered, RGBA8, depth 24, no multisampling). Call before the QApplication is created.
void setDefaultSurfaceFormat();

class Viewport3D : public QOpenGLWidget {
    Q_OBJECT

public:
    explicit Viewport3D(QWidget* parent = nullptr);
    ~Viewport3D() override;

    static QColor frontPaperColour();
    static QColor backPaperColour();
    static QColor mountainColour();
    static QColor valleyColour();

    // Shows the N posed copies of a segment; `highlighted` gets its rulings drawn.
    void showSegments(const CreasePattern& pattern, const SegmentShape& shape,
                      const SegmentPose& pose, int highlighted);
    // The region the camera frames: the whole motion, so that switching frames keeps the view.
    // Without it the camera frames the segments shown.
    void setSceneBounds(const Eigen::AlignedBox3d& bounds);
    // Fits the camera to the scene, looking from the default direction.
    void resetCamera();
    void setViewDirection(const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up);

    // The segment under a widget position, or -1 (a ray cast: no rendering needed).
    int pickSegment(const QPoint& position) const;
    // Where a world point appears in widget coordinates.
    QPointF projectToWidget(const Eigen::Vector3d& world) const;

protected:
    void initializeGL() override;
    void resizeGL(int width, int height) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void enterEvent(QEnterEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    struct Impl;
    std::unique_ptr<Impl> d;
};

}  // namespace rotafold::ui
