#pragma once
// The 3D view: VTK rendering inside a Qt6 QOpenGLWidget through vtkGenericOpenGLRenderWindow
// (docs/dev/ARCHITECTURE.md, "The VTK bridge"). No VTK type appears in this header.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QColor>
#include <QOpenGLWidget>
#include <memory>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/metrics.h"
#include "rotafold/render/segment_scene.h"
#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold::ui {

// Sets the default OpenGL surface format VTK's OpenGL2 backend needs (3.2 core, double
// buffered, RGBA8, depth 24, no multisampling). Call before the QApplication is created.
void setDefaultSurfaceFormat();

using FrameDiagnostics = render::FrameDiagnostics;
using DisplayOptions = render::DisplayOptions;

class Viewport3D : public QOpenGLWidget {
    Q_OBJECT

public:
    explicit Viewport3D(QWidget* parent = nullptr);
    ~Viewport3D() override;

    static QColor frontPaperColour();
    static QColor highlightPaperColour();
    static QColor backPaperColour();
    static QColor mountainColour();
    static QColor valleyColour();
    static QColor crossingColour();   // rulings that cross inside the paper
    static QColor collisionColour();  // faces that pass through another face
    // The gap legend's colour at `fraction` ∈ [0, 1] of its range (green → yellow → red).
    static QColor gapColour(double fraction);

    // Shows the N posed copies of a segment.
    void showSegments(const CreasePattern& pattern, const SegmentShape& shape,
                      const SegmentPose& pose, const FrameDiagnostics& diagnostics = {},
                      const DisplayOptions& display = {});
    // World position of mesh vertex `vertex` of copy `copy` as last shown (for tests), or NaN.
    Eigen::Vector3d shownVertex(int copy, int vertex) const;
    int shownCopyCount() const;

    // Pose dragging: with the mode on (or Ctrl held), the left button rotates the segment about
    // its own in-plane axes through the apex (Shift: about its normal), the right button moves
    // it in the view plane (Shift: along the symmetry axis). The camera keeps the middle button
    // and the wheel. The view only reports the new pose; the owner pushes it as an edit.
    void setPoseDragMode(bool enabled);
    bool poseDragMode() const;
    // The upper end of the gap legend after the last showSegments() [mm]; 0 without a legend.
    double gapLegendMaximum() const;
    // The GUI thread's processor time spent drawing the view so far [ns]: VTK and the OpenGL
    // driver (with Mesa's software rasteriser, its share on this thread). The benchmarks tell
    // the GUI thread's own work from the drawing by it.
    double renderThreadNanoseconds() const;
    // How often the view was drawn so far (the benchmarks check that every event's frame was).
    int renderCount() const;
    // The region the camera frames: the whole motion, so that switching frames keeps the view.
    // Without it the camera frames the segments shown.
    void setSceneBounds(const Eigen::AlignedBox3d& bounds);
    // Fits the camera to the scene, looking from the default direction.
    void resetCamera();
    void setViewDirection(const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up);
    // The camera as it is now (the animation export renders from it), and setting it back.
    render::CameraView cameraView() const;
    void setCameraView(const render::CameraView& view);

    // The segment under a widget position, or -1 (a ray cast: no rendering needed).
    int pickSegment(const QPoint& position) const;
    // Where a world point appears in widget coordinates.
    QPointF projectToWidget(const Eigen::Vector3d& world) const;

signals:
    void poseDragStarted();
    // The pose the drag has reached, from the pose shown when it started (no drift).
    void poseDragged(const rotafold::SegmentPose& pose);
    void poseDragFinished();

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
