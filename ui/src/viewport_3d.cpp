#include "rotafold/ui/viewport_3d.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLightKit.h>
#include <vtkLine.h>
#include <vtkMapper.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <cmath>
#include <vector>

#include "rotafold/segment_edges.h"

namespace rotafold::ui {

namespace {

void setColour(vtkProperty* property, const QColor& colour) {
    property->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

void addPoint(vtkPoints* points, const Eigen::Vector3d& p) {
    points->InsertNextPoint(p.data());
}

// A line-set polydata with one RGB colour per line.
struct LineSet {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colours;
    LineSet() { colours->SetNumberOfComponents(3); }
    void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const QColor& colour) {
        const vtkIdType ids[2] = {points->InsertNextPoint(a.data()),
                                  points->InsertNextPoint(b.data())};
        lines->InsertNextCell(2, ids);
        const unsigned char rgb[3] = {static_cast<unsigned char>(colour.red()),
                                      static_cast<unsigned char>(colour.green()),
                                      static_cast<unsigned char>(colour.blue())};
        colours->InsertNextTypedTuple(rgb);
    }
    vtkSmartPointer<vtkActor> actor(double width) {
        vtkNew<vtkPolyData> data;
        data->SetPoints(points);
        data->SetLines(lines);
        data->GetCellData()->SetScalars(colours);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(data);
        auto result = vtkSmartPointer<vtkActor>::New();
        result->SetMapper(mapper);
        result->GetProperty()->SetLineWidth(static_cast<float>(width));
        result->GetProperty()->LightingOff();
        return result;
    }
};

}  // namespace

struct Viewport3D::Impl {
    Viewport3D* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    vtkNew<vtkCellPicker> picker;
    vtkNew<vtkLightKit> lights;  // key, fill and back lights: paper reads well from any side
    std::vector<vtkSmartPointer<vtkActor>> paperActors;  // one per segment
    std::vector<vtkSmartPointer<vtkActor>> lineActors;
    bool painting = false;
    Eigen::AlignedBox3d sceneBounds;  // empty: frame the actors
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

    void clear() {
        for (auto& actor : paperActors) {
            renderer->RemoveActor(actor);
        }
        for (auto& actor : lineActors) {
            renderer->RemoveActor(actor);
        }
        paperActors.clear();
        lineActors.clear();
    }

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

    d->renderer->GradientBackgroundOn();
    d->renderer->SetBackground(0.20, 0.22, 0.26);
    d->renderer->SetBackground2(0.42, 0.45, 0.50);
    d->renderer->TwoSidedLightingOn();
    d->lights->AddLightsToRenderer(d->renderer);

    d->interactor->SetRenderWindow(d->renderWindow);
    d->interactor->SetInteractorStyle(d->style);
    d->interactor->EnableRenderOff();
    d->interactor->AddObserver(vtkCommand::RenderEvent, d.get(), &Impl::renderRequested);
    d->interactor->Initialize();

    d->picker->SetTolerance(0.0);
    d->picker->PickFromListOn();
    // Lines drawn on the paper must win the depth test against it.
    vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();
}

Viewport3D::~Viewport3D() {
    // The context outlives this destructor body; its cleanup must not reach the freed state.
    QObject::disconnect(d->contextCleanup);
    makeCurrent();
    d->clear();
    d->renderWindow->Finalize();
    doneCurrent();
}

namespace {
// Valley blue, mountain red, unfolded grey.
QColor creaseColour(double foldAngle) {
    constexpr double kUnfolded = 1e-6;  // [rad]
    if (foldAngle > kUnfolded) {
        return Viewport3D::valleyColour();
    }
    return foldAngle < -kUnfolded ? Viewport3D::mountainColour() : QColor(60, 60, 60);
}
}  // namespace

QColor Viewport3D::frontPaperColour() {
    return {242, 226, 186};
}
QColor Viewport3D::backPaperColour() {
    return {112, 160, 214};
}
QColor Viewport3D::mountainColour() {
    return {200, 30, 30};
}
QColor Viewport3D::valleyColour() {
    return {20, 60, 200};
}

void Viewport3D::showSegments(const CreasePattern& pattern, const SegmentShape& shape,
                              const SegmentPose& pose, int highlighted) {
    const int segmentCount = pattern.segmentCount();
    d->clear();
    d->picker->InitializePickList();
    const Triangulation triangles = triangulate(shape);
    LineSet creases, rulings, outline;
    const int n = shape.creaseSampleCount;
    // Creases and paper edge with their fold angles, computed once for all copies. Each
    // boundary crease is drawn as B+ of one segment (it is B− of the next).
    std::vector<SegmentEdge> lines;
    for (const SegmentEdge& edge : segmentEdges(shape, pattern, pose)) {
        const bool leftBoundary =
            edge.kind == EdgeKind::BoundaryCrease && edge.outlinePart == LoopLabel::LeftBoundary;
        if (edge.kind == EdgeKind::CentralCrease || edge.kind == EdgeKind::PaperEdge ||
            leftBoundary) {
            lines.push_back(edge);
        }
    }
    for (int k = 0; k < segmentCount; ++k) {
        const Eigen::Isometry3d transform = segmentCopyTransform(pose, k, segmentCount);
        vtkNew<vtkPoints> points;
        points->SetDataType(VTK_DOUBLE);
        for (const Eigen::Vector3d& v : shape.vertices3d) {
            addPoint(points, transform * v);
        }
        vtkNew<vtkCellArray> cells;
        for (const Eigen::Vector3i& t : triangles.triangles) {
            const vtkIdType ids[3] = {t[0], t[1], t[2]};
            cells->InsertNextCell(3, ids);
        }
        vtkNew<vtkPolyData> paper;
        paper->SetPoints(points);
        paper->SetPolys(cells);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(paper);
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        setColour(actor->GetProperty(), frontPaperColour());
        actor->GetProperty()->SetAmbient(0.25);
        actor->GetProperty()->SetDiffuse(0.75);
        vtkNew<vtkProperty> back;
        setColour(back, backPaperColour());
        back->SetAmbient(0.25);
        back->SetDiffuse(0.75);
        actor->SetBackfaceProperty(back);
        d->renderer->AddActor(actor);
        d->picker->AddPickList(actor);
        d->paperActors.push_back(actor);

        // Creases coloured mountain/valley by their fold; the paper edge thin and dark.
        for (const SegmentEdge& edge : lines) {
            const Eigen::Vector3d a = transform * shape.vertices3d[edge.a];
            const Eigen::Vector3d b = transform * shape.vertices3d[edge.b];
            if (edge.kind == EdgeKind::PaperEdge) {
                outline.add(a, b, QColor(40, 40, 40));
            } else {
                creases.add(a, b, creaseColour(edge.foldAngle));
            }
        }
        if (k == highlighted) {
            for (Side side : {Side::Left, Side::Right}) {
                for (int i = 0; i < n; ++i) {
                    const Ruling& ruling = shape.rulings(side)[i];
                    if (ruling.length > 0.0) {
                        rulings.add(transform * shape.vertices3d[i],
                                    transform * shape.vertices3d[ruling.endVertex],
                                    QColor(70, 70, 70));
                    }
                }
            }
        }
    }
    for (auto actor : {creases.actor(3.0), rulings.actor(1.0), outline.actor(1.5)}) {
        d->renderer->AddActor(actor);
        d->lineActors.push_back(actor);
    }
    update();
}

void Viewport3D::setSceneBounds(const Eigen::AlignedBox3d& bounds) {
    d->sceneBounds = bounds;
}

void Viewport3D::resetCamera() {
    setViewDirection(Eigen::Vector3d(0.55, -0.75, 0.45).normalized(), Eigen::Vector3d::UnitZ());
}

void Viewport3D::setViewDirection(const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up) {
    vtkCamera* camera = d->renderer->GetActiveCamera();
    camera->SetFocalPoint(0.0, 0.0, 0.0);
    camera->SetPosition(towardsViewer.x(), towardsViewer.y(), towardsViewer.z());
    camera->SetViewUp(up.x(), up.y(), up.z());
    if (d->sceneBounds.isEmpty()) {
        d->renderer->ResetCamera();
    } else {
        const Eigen::Vector3d& lo = d->sceneBounds.min();
        const Eigen::Vector3d& hi = d->sceneBounds.max();
        d->renderer->ResetCamera(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
        // ResetCamera fits the bounding sphere of the box; the model itself is smaller.
        camera->Zoom(1.4);
    }
    d->renderer->ResetCameraClippingRange();
    update();
}

int Viewport3D::pickSegment(const QPoint& position) const {
    const double ratio = devicePixelRatioF();
    const int height = static_cast<int>(this->height() * ratio);
    if (!d->picker->Pick(position.x() * ratio, height - 1 - position.y() * ratio, 0.0,
                         d->renderer)) {
        return -1;
    }
    vtkActor* actor = d->picker->GetActor();
    for (std::size_t k = 0; k < d->paperActors.size(); ++k) {
        if (d->paperActors[k] == actor) {
            return static_cast<int>(k);
        }
    }
    return -1;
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

void Viewport3D::paintGL() {
    vtkOpenGLState* state = d->renderWindow->GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS; VTK expects GL_LEQUAL
    d->renderWindow->SetReadyForRendering(true);
    d->painting = true;
    d->renderer->ResetCameraClippingRange();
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
}

void Viewport3D::mousePressEvent(QMouseEvent* event) {
    d->forwardButton(event, true);
}

void Viewport3D::mouseReleaseEvent(QMouseEvent* event) {
    d->forwardButton(event, false);
}

void Viewport3D::mouseMoveEvent(QMouseEvent* event) {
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
