#include "rotafold/ui/viewport_3d.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

namespace rotafold::ui {

struct Viewport3D::Impl {
    Viewport3D* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    // What is shown: the pose drag starts from its pose, tests read the copies' vertices.
    std::unique_ptr<render::SegmentScene> scene;
    bool painting = false;
    double renderNanoseconds = 0.0;   // renderThreadNanoseconds()
    int renderCount = 0;              // renderCount()
    Eigen::AlignedBox3d sceneBounds;  // empty: frame the actors
    bool poseMode = false;
    enum class Drag { None, Rotate, Spin, Translate, Lift } drag = Drag::None;
    QPointF dragStart;
    SegmentPose dragStartPose;
    Eigen::Vector3d dragAxisHorizontal, dragAxisVertical;  // world axes the drag rotates about
    double dragMillimetresPerPixel = 0.1;

    // The camera's right and up directions in world coordinates.
    void cameraAxes(Eigen::Vector3d& right, Eigen::Vector3d& up, Eigen::Vector3d& towardsViewer,
                    double& millimetresPerPixel) const {
        vtkCamera* camera = renderer->GetActiveCamera();
        double position[3], focal[3], viewUp[3];
        camera->GetPosition(position);
        camera->GetFocalPoint(focal);
        camera->GetViewUp(viewUp);
        towardsViewer = (Eigen::Vector3d(position) - Eigen::Vector3d(focal)).normalized();
        up = Eigen::Vector3d(viewUp);
        up = (up - up.dot(towardsViewer) * towardsViewer).normalized();
        right = up.cross(towardsViewer).normalized();
        const double distance = (Eigen::Vector3d(position) - Eigen::Vector3d(focal)).norm();
        const double height = std::max(1, widget->height());
        millimetresPerPixel =
            camera->GetParallelProjection()
                ? 2.0 * camera->GetParallelScale() / height
                : 2.0 * distance * std::tan(camera->GetViewAngle() * std::numbers::pi / 360.0) /
                      height;
    }

    void startPoseDrag(const QMouseEvent* event) {
        const bool shift = event->modifiers() & Qt::ShiftModifier;
        drag = event->button() == Qt::LeftButton ? (shift ? Drag::Spin : Drag::Rotate)
                                                 : (shift ? Drag::Lift : Drag::Translate);
        dragStart = event->position();
        dragStartPose = scene->shownPose();
        Eigen::Vector3d right, up, towards;
        cameraAxes(right, up, towards, dragMillimetresPerPixel);
        // Of the segment's in-plane axes, the one nearest the screen's vertical turns with a
        // horizontal drag, the other with a vertical drag; signs make the paper follow the mouse.
        const Eigen::Matrix3d axes = dragStartPose.rotation.toRotationMatrix();
        const Eigen::Vector3d ex = axes.col(0), ey = axes.col(1);
        const bool xVertical = std::abs(ex.dot(up)) >= std::abs(ey.dot(up));
        const Eigen::Vector3d vertical = xVertical ? ex : ey, horizontal = xVertical ? ey : ex;
        dragAxisHorizontal = vertical.dot(up) >= 0.0 ? vertical : -vertical;
        dragAxisVertical = horizontal.dot(right) >= 0.0 ? horizontal : -horizontal;
    }

    SegmentPose dragPose(const QPointF& position) const {
        constexpr double kRadiansPerPixel = 0.5 * std::numbers::pi / 180.0;
        const double dx = position.x() - dragStart.x(), dy = position.y() - dragStart.y();
        SegmentPose pose = dragStartPose;
        // Rotations about the apex (mesh vertex 0, the segment origin): it stays where it is.
        Eigen::Quaterniond turn = Eigen::Quaterniond::Identity();
        switch (drag) {
            case Drag::Rotate:
                turn = Eigen::AngleAxisd(kRadiansPerPixel * dy, dragAxisVertical) *
                       Eigen::AngleAxisd(kRadiansPerPixel * dx, dragAxisHorizontal);
                break;
            case Drag::Spin:
                turn = Eigen::AngleAxisd(kRadiansPerPixel * dx,
                                         dragStartPose.rotation * Eigen::Vector3d::UnitZ());
                break;
            case Drag::Translate: {
                Eigen::Vector3d right, up, towards;
                double unused = 0.0;
                cameraAxes(right, up, towards, unused);
                pose.translation += dragMillimetresPerPixel * (dx * right - dy * up);
                break;
            }
            case Drag::Lift:
                pose.translation.z() -= dragMillimetresPerPixel * dy;
                break;
            case Drag::None:
                break;
        }
        pose.rotation = (turn * dragStartPose.rotation).normalized();
        return pose;
    }
    QMetaObject::Connection contextCleanup;

    void makeCurrent(vtkObject*, unsigned long, void*) {
        if (QOpenGLContext::currentContext() != widget->context()) {
            widget->makeCurrent();
        }
    }
    void isCurrent(vtkObject*, unsigned long, void* callData) {
        // Without an answer here Render() and hardware picking silently do nothing.
        *static_cast<bool*>(callData) = QOpenGLContext::currentContext() == widget->context();
    }
    void frameDone(vtkObject*, unsigned long, void*) {
        if (!painting) {
            widget->update();  // a render requested elsewhere must reach the screen
        }
    }
    void renderRequested(vtkObject*, unsigned long, void*) { widget->update(); }

    // A Qt mouse button as VTK's press/release event.
    void forwardButton(QMouseEvent* event, bool press) {
        eventPosition(event->position(), event->modifiers());
        unsigned long id = 0;
        switch (event->button()) {
            case Qt::LeftButton:
                id = press ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent;
                break;
            case Qt::MiddleButton:
                id = press ? vtkCommand::MiddleButtonPressEvent
                           : vtkCommand::MiddleButtonReleaseEvent;
                break;
            case Qt::RightButton:
                id =
                    press ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent;
                break;
            default:
                return;
        }
        interactor->InvokeEvent(id);
    }

    void eventPosition(const QPointF& position, Qt::KeyboardModifiers modifiers) {
        const double ratio = widget->devicePixelRatioF();
        interactor->SetEventInformationFlipY(
            static_cast<int>(position.x() * ratio), static_cast<int>(position.y() * ratio),
            (modifiers & Qt::ControlModifier) ? 1 : 0, (modifiers & Qt::ShiftModifier) ? 1 : 0);
        interactor->SetAltKey((modifiers & Qt::AltModifier) ? 1 : 0);
    }
};

void setDefaultSurfaceFormat() {
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setSamples(0);
    QSurfaceFormat::setDefaultFormat(format);
}

Viewport3D::Viewport3D(QWidget* parent) : QOpenGLWidget(parent), d(std::make_unique<Impl>()) {
    d->widget = this;
    setFocusPolicy(Qt::StrongFocus);
    setUpdateBehavior(QOpenGLWidget::NoPartialUpdate);
    setMouseTracking(true);
    setMinimumSize(320, 240);

    d->renderWindow->SetReadyForRendering(false);
    d->renderWindow->SetFrameBlitModeToNoBlit();
    d->renderWindow->AddRenderer(d->renderer);
    d->renderWindow->AddObserver(vtkCommand::WindowMakeCurrentEvent, d.get(), &Impl::makeCurrent);
    d->renderWindow->AddObserver(vtkCommand::WindowIsCurrentEvent, d.get(), &Impl::isCurrent);
    d->renderWindow->AddObserver(vtkCommand::WindowFrameEvent, d.get(), &Impl::frameDone);

    d->scene = std::make_unique<render::SegmentScene>(d->renderer);

    d->interactor->SetRenderWindow(d->renderWindow);
    d->interactor->SetInteractorStyle(d->style);
    d->interactor->EnableRenderOff();
    d->interactor->AddObserver(vtkCommand::RenderEvent, d.get(), &Impl::renderRequested);
    d->interactor->Initialize();
}

Viewport3D::~Viewport3D() {
    // The context outlives this destructor body; its cleanup must not reach the freed state.
    QObject::disconnect(d->contextCleanup);
    makeCurrent();
    d->scene.reset();
    d->renderWindow->Finalize();
    doneCurrent();
}

namespace {
QColor toQColor(const render::Colour& colour) {
    return {colour[0], colour[1], colour[2]};
}
}  // namespace

QColor Viewport3D::frontPaperColour() {
    return toQColor(render::palette::frontPaper());
}
QColor Viewport3D::highlightPaperColour() {
    return toQColor(render::palette::highlightPaper());
}
QColor Viewport3D::backPaperColour() {
    return toQColor(render::palette::backPaper());
}
QColor Viewport3D::mountainColour() {
    return toQColor(render::palette::mountain());
}
QColor Viewport3D::valleyColour() {
    return toQColor(render::palette::valley());
}
QColor Viewport3D::crossingColour() {
    return toQColor(render::palette::crossing());
}
QColor Viewport3D::collisionColour() {
    return toQColor(render::palette::collision());
}
QColor Viewport3D::gapColour(double fraction) {
    return toQColor(render::palette::gap(fraction));
}

double Viewport3D::gapLegendMaximum() const {
    return d->scene->gapLegendMaximum();
}

void Viewport3D::showSegments(const CreasePattern& pattern, const SegmentShape& shape,
                              const SegmentPose& pose, const FrameDiagnostics& diagnostics,
                              const DisplayOptions& display) {
    d->scene->show(pattern, shape, pose, diagnostics, display);
    update();
}

void Viewport3D::setSceneBounds(const Eigen::AlignedBox3d& bounds) {
    d->sceneBounds = bounds;
}

void Viewport3D::resetCamera() {
    setViewDirection(Eigen::Vector3d(0.55, -0.75, 0.45).normalized(), Eigen::Vector3d::UnitZ());
}

void Viewport3D::setViewDirection(const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up) {
    render::frameCamera(d->renderer, d->sceneBounds, towardsViewer, up);
    update();
}

render::CameraView Viewport3D::cameraView() const {
    return render::cameraView(d->renderer);
}

void Viewport3D::setCameraView(const render::CameraView& view) {
    render::setCameraView(d->renderer, view);
    update();
}

int Viewport3D::pickSegment(const QPoint& position) const {
    const double ratio = devicePixelRatioF();
    const int height = static_cast<int>(this->height() * ratio);
    return d->scene->pickSegment(position.x() * ratio, height - 1 - position.y() * ratio);
}

QPointF Viewport3D::projectToWidget(const Eigen::Vector3d& world) const {
    d->renderer->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
    d->renderer->WorldToDisplay();
    double display[3];
    d->renderer->GetDisplayPoint(display);
    const double ratio = devicePixelRatioF();
    const double height = this->height() * ratio;
    return {display[0] / ratio, (height - 1 - display[1]) / ratio};
}

void Viewport3D::initializeGL() {
    d->renderWindow->SetOwnContext(false);
    d->renderWindow->OpenGLInitContext();
    // Floating a dock destroys and recreates the context: release VTK's resources with it.
    QObject::disconnect(d->contextCleanup);
    d->contextCleanup = connect(
        context(), &QOpenGLContext::aboutToBeDestroyed, this,
        [this] {
            makeCurrent();
            d->renderWindow->Finalize();
            d->renderWindow->SetReadyForRendering(false);
        },
        Qt::DirectConnection);
}

void Viewport3D::resizeGL(int width, int height) {
    const double ratio = devicePixelRatioF();
    const int w = static_cast<int>(width * ratio), h = static_cast<int>(height * ratio);
    d->renderWindow->SetSize(w, h);
    d->interactor->UpdateSize(w, h);
    d->renderer->ResetCameraClippingRange();
}

namespace {
double threadCpuNanoseconds() {
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) * 1e9 + static_cast<double>(now.tv_nsec);
}
}  // namespace

double Viewport3D::renderThreadNanoseconds() const {
    return d->renderNanoseconds;
}

int Viewport3D::renderCount() const {
    return d->renderCount;
}

void Viewport3D::paintGL() {
    const double started = threadCpuNanoseconds();
    vtkOpenGLState* state = d->renderWindow->GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS; VTK expects GL_LEQUAL
    d->renderWindow->SetReadyForRendering(true);
    d->painting = true;
    d->scene->resetClippingRange();
    d->renderWindow->Render();
    d->painting = false;

    // Blit VTK's display framebuffer into the widget's framebuffer (it changes: query it).
    const double ratio = devicePixelRatioF();
    const int w = static_cast<int>(width() * ratio), h = static_cast<int>(height() * ratio);
    int source[2] = {w, h};
    if (vtkOpenGLFramebufferObject* fbo = d->renderWindow->GetRenderFramebuffer()) {
        fbo->GetLastSize(source);
    }
    state->PushFramebufferBindings();
    state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    const GLenum buffer = GL_COLOR_ATTACHMENT0;
    context()->extraFunctions()->glDrawBuffers(1, &buffer);
    d->renderWindow->BlitDisplayFramebuffer(0, 0, 0, source[0], source[1], 0, 0, w, h,
                                            GL_COLOR_BUFFER_BIT, GL_LINEAR);
    // The compositor must not see VTK's alpha.
    state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    state->PopFramebufferBindings();
    d->renderWindow->SetReadyForRendering(false);
    state->Pop();
    d->renderNanoseconds += threadCpuNanoseconds() - started;
    ++d->renderCount;
}

void Viewport3D::setPoseDragMode(bool enabled) {
    d->poseMode = enabled;
    setCursor(enabled ? Qt::SizeAllCursor : Qt::ArrowCursor);
}

bool Viewport3D::poseDragMode() const {
    return d->poseMode;
}

Eigen::Vector3d Viewport3D::shownVertex(int copy, int vertex) const {
    return d->scene->shownVertex(copy, vertex);
}

int Viewport3D::shownCopyCount() const {
    return d->scene->shownCopyCount();
}

void Viewport3D::mousePressEvent(QMouseEvent* event) {
    const bool poseButton = event->button() == Qt::LeftButton || event->button() == Qt::RightButton;
    if (d->drag == Impl::Drag::None && poseButton && d->scene->shownCopyCount() > 0 &&
        (d->poseMode || (event->modifiers() & Qt::ControlModifier))) {
        d->startPoseDrag(event);
        emit poseDragStarted();
        event->accept();
        return;
    }
    if (d->drag == Impl::Drag::None) {
        d->forwardButton(event, true);
    }
}

void Viewport3D::mouseReleaseEvent(QMouseEvent* event) {
    if (d->drag != Impl::Drag::None) {
        if (!(event->buttons() & (Qt::LeftButton | Qt::RightButton))) {
            emit poseDragged(d->dragPose(event->position()));
            d->drag = Impl::Drag::None;
            emit poseDragFinished();
        }
        event->accept();
        return;
    }
    d->forwardButton(event, false);
}

void Viewport3D::mouseMoveEvent(QMouseEvent* event) {
    if (d->drag != Impl::Drag::None) {
        if (!(event->buttons() & (Qt::LeftButton | Qt::RightButton))) {
            // The release went elsewhere (a dialog opened during the press): the drag is over.
            d->drag = Impl::Drag::None;
            emit poseDragFinished();
        } else {
            emit poseDragged(d->dragPose(event->position()));
        }
        event->accept();
        return;
    }
    d->eventPosition(event->position(), event->modifiers());
    d->interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
}

void Viewport3D::wheelEvent(QWheelEvent* event) {
    d->eventPosition(event->position(), event->modifiers());
    const int delta = event->angleDelta().y();
    if (delta > 0) {
        d->interactor->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
    } else if (delta < 0) {
        d->interactor->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
    }
    event->accept();
}

void Viewport3D::keyPressEvent(QKeyEvent* event) {
    const QString text = event->text();
    const char key = text.isEmpty() ? '\0' : text.at(0).toLatin1();
    d->interactor->SetKeyEventInformation((event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                          (event->modifiers() & Qt::ShiftModifier) ? 1 : 0, key,
                                          event->isAutoRepeat() ? 1 : 0, nullptr);
    d->interactor->InvokeEvent(vtkCommand::KeyPressEvent);
    d->interactor->InvokeEvent(vtkCommand::CharEvent);
    QOpenGLWidget::keyPressEvent(event);
}

void Viewport3D::keyReleaseEvent(QKeyEvent* event) {
    d->interactor->InvokeEvent(vtkCommand::KeyReleaseEvent);
    QOpenGLWidget::keyReleaseEvent(event);
}

void Viewport3D::enterEvent(QEnterEvent* event) {
    d->interactor->InvokeEvent(vtkCommand::EnterEvent);
    QOpenGLWidget::enterEvent(event);
}

void Viewport3D::leaveEvent(QEvent* event) {
    d->interactor->InvokeEvent(vtkCommand::LeaveEvent);
    QOpenGLWidget::leaveEvent(event);
}

}  // namespace rotafold::ui
