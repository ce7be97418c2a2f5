#include "rotafold/ui/viewport_3d.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLightKit.h>
#include <vtkLine.h>
#include <vtkLookupTable.h>
#include <vtkMapper.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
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
    std::vector<vtkSmartPointer<vtkActor>> collisionActors;  // per segment, may be empty
    vtkNew<vtkScalarBarActor> gapLegend;
    vtkNew<vtkLookupTable> gapTable;
    double gapMaximum = 0.0;
    bool painting = false;
    Eigen::AlignedBox3d sceneBounds;  // empty: frame the actors
    // What was shown last: the pose drag starts from it, tests read the copies' vertices.
    SegmentPose shownPose;
    std::vector<vtkSmartPointer<vtkPoints>> shownPoints;  // per copy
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
        dragStartPose = shownPose;
        Eigen::Vector3d right, up, towards;
        cameraAxes(right, up, towards, dragMillimetresPerPixel);
        // Of the segment's in-plane axes, the one nearest the screen's vertical turns with a
        // horizontal drag, the other with a vertical drag; signs make the paper follow the mouse.
        const Eigen::Matrix3d axes = shownPose.rotation.toRotationMatrix();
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

    void clear() {
        for (auto& actor : paperActors) {
            if (actor) {
                renderer->RemoveActor(actor);
            }
        }
        for (auto& actor : lineActors) {
            renderer->RemoveActor(actor);
        }
        for (auto& actor : collisionActors) {
            if (actor) {
                renderer->RemoveActor(actor);
            }
        }
        renderer->RemoveViewProp(gapLegend);
        paperActors.clear();
        lineActors.clear();
        collisionActors.clear();
        gapMaximum = 0.0;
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

    // Gap legend: green (closed) through yellow to red (the frame's largest gap).
    d->gapTable->SetNumberOfTableValues(64);
    for (int k = 0; k < 64; ++k) {
        const QColor c = gapColour(k / 63.0);
        d->gapTable->SetTableValue(k, c.redF(), c.greenF(), c.blueF(), 1.0);
    }
    d->gapLegend->SetLookupTable(d->gapTable);
    d->gapLegend->SetTitle("gap [mm]");
    d->gapLegend->SetNumberOfLabels(5);
    d->gapLegend->SetLabelFormat("%.3g");
    d->gapLegend->SetPosition(0.88, 0.08);
    d->gapLegend->SetWidth(0.1);
    d->gapLegend->SetHeight(0.45);
    d->gapLegend->UnconstrainedFontSizeOn();
    d->gapLegend->GetTitleTextProperty()->SetFontSize(14);
    d->gapLegend->GetLabelTextProperty()->SetFontSize(12);
    for (vtkTextProperty* text :
         {d->gapLegend->GetTitleTextProperty(), d->gapLegend->GetLabelTextProperty()}) {
        text->SetColor(0.95, 0.95, 0.95);
        text->ShadowOff();
        text->ItalicOff();
    }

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
QColor Viewport3D::highlightPaperColour() {
    return {250, 204, 138};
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
QColor Viewport3D::crossingColour() {
    return {255, 140, 0};
}
QColor Viewport3D::collisionColour() {
    return {220, 0, 200};
}
QColor Viewport3D::gapColour(double fraction) {
    const double f = std::clamp(fraction, 0.0, 1.0);
    // Green → yellow over the first half, yellow → red over the second.
    const double red = f < 0.5 ? 2.0 * f : 1.0;
    const double green = f < 0.5 ? 0.8 + 0.2 * 2.0 * f : 2.0 * (1.0 - f);
    return QColor::fromRgbF(static_cast<float>(red), static_cast<float>(green), 0.1f);
}

double Viewport3D::gapLegendMaximum() const {
    return d->gapMaximum;
}

namespace {
// The legend's upper end: the largest gap rounded up to 1, 2 or 5 times a power of ten.
double niceCeiling(double value) {
    if (!(value > 0.0)) {
        return 0.0;
    }
    const double power = std::pow(10.0, std::floor(std::log10(value)));
    for (const double step : {1.0, 2.0, 5.0, 10.0}) {
        if (value <= step * power * (1.0 + 1e-12)) {
            return step * power;
        }
    }
    return 10.0 * power;
}

// The gap at flat arc length u, linear between the samples.
double gapAt(const FrameDiagnostics& diagnostics, double u) {
    const auto& us = diagnostics.gapArcLength;
    const auto& gaps = diagnostics.gapDistance;
    if (us.empty()) {
        return 0.0;
    }
    if (u <= us.front()) {
        return gaps.front();
    }
    if (u >= us.back()) {
        return gaps.back();
    }
    const auto k =
        static_cast<std::size_t>(std::upper_bound(us.begin(), us.end(), u) - us.begin()) - 1;
    const double t = (u - us[k]) / (us[k + 1] - us[k]);
    return (1.0 - t) * gaps[k] + t * gaps[k + 1];
}
}  // namespace

void Viewport3D::showSegments(const CreasePattern& pattern, const SegmentShape& shape,
                              const SegmentPose& pose, const FrameDiagnostics& diagnostics,
                              const DisplayOptions& display) {
    const int segmentCount = pattern.segmentCount();
    const int highlighted = std::clamp(display.highlighted, 0, segmentCount - 1);
    d->clear();
    d->shownPose = pose;
    d->shownPoints.clear();
    d->picker->InitializePickList();
    const Triangulation triangles = triangulate(shape);
    const std::set<int> colliding(diagnostics.collidingFaces.begin(),
                                  diagnostics.collidingFaces.end());
    // Rulings in a crossing, per side (a ruling that hits the crease is one of them too).
    std::set<std::pair<Side, int>> crossingRulings;
    for (const RulingCrossing& c : diagnostics.crossings) {
        crossingRulings.insert({c.side, c.first});
        if (!c.withCrease) {
            crossingRulings.insert({c.side, c.second});
        }
    }
    // A closed frame (the flat sheet) has nothing to show: its creases keep their fold colours.
    constexpr double kClosedGap = 1e-6;  // [mm]
    const bool gapColours = diagnostics.showGap && diagnostics.gapDistance.size() >= 2 &&
                            diagnostics.gapDistance.size() == diagnostics.gapArcLength.size() &&
                            *std::max_element(diagnostics.gapDistance.begin(),
                                              diagnostics.gapDistance.end()) > kClosedGap;
    if (gapColours) {
        const double largest =
            *std::max_element(diagnostics.gapDistance.begin(), diagnostics.gapDistance.end());
        d->gapMaximum = niceCeiling(largest);
        d->gapTable->SetTableRange(0.0, d->gapMaximum);
        d->gapTable->Build();
    }
    // B+ of each copy, coloured by the gap at each of its vertices.
    vtkNew<vtkPoints> gapPoints;
    vtkNew<vtkCellArray> gapLines;
    vtkNew<vtkDoubleArray> gapValues;
    LineSet creases, rulings, outline, warnings;
    const int n = shape.creaseSampleCount;
    // Creases and paper edge with their fold angles, computed once for all copies. Each
    // boundary crease is drawn as B+ of one segment (it is B− of the next).
    std::vector<SegmentEdge> lines;
    for (const SegmentEdge& edge : segmentEdges(shape, pattern, pose)) {
        const bool leftBoundary =
            edge.kind == EdgeKind::BoundaryCrease && edge.outlinePart == LoopLabel::LeftBoundary;
        if (edge.kind == EdgeKind::CentralCrease || edge.kind == EdgeKind::PaperEdge ||
            (leftBoundary && !gapColours)) {
            lines.push_back(edge);
        }
    }
    using Others = DisplayOptions::OtherSegments;
    for (int k = 0; k < segmentCount; ++k) {
        const Eigen::Isometry3d transform = segmentCopyTransform(pose, k, segmentCount);
        vtkNew<vtkPoints> points;
        points->SetDataType(VTK_DOUBLE);
        for (const Eigen::Vector3d& v : shape.vertices3d) {
            addPoint(points, transform * v);
        }
        d->shownPoints.emplace_back(points.GetPointer());
        const bool plain = k != highlighted;
        if (plain && display.others == Others::Hidden) {
            d->paperActors.push_back(nullptr);
            d->collisionActors.push_back(nullptr);
            continue;
        }
        vtkNew<vtkCellArray> cells, collidingCells;
        for (std::size_t t = 0; t < triangles.triangles.size(); ++t) {
            const Eigen::Vector3i& tri = triangles.triangles[t];
            const vtkIdType ids[3] = {tri[0], tri[1], tri[2]};
            (colliding.count(triangles.faceOfTriangle[t]) ? collidingCells : cells)
                ->InsertNextCell(3, ids);
        }
        vtkNew<vtkPolyData> paper;
        paper->SetPoints(points);
        paper->SetPolys(cells);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(paper);
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        // The highlighted segment is a shade warmer, so that its rulings read as its own.
        setColour(actor->GetProperty(), plain ? frontPaperColour() : highlightPaperColour());
        if (plain && display.others == Others::Wireframe) {
            actor->GetProperty()->SetRepresentationToWireframe();
            actor->GetProperty()->LightingOff();
        }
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
        vtkSmartPointer<vtkActor> collisionActor;
        if (collidingCells->GetNumberOfCells() > 0) {
            vtkNew<vtkPolyData> faces;
            faces->SetPoints(points);
            faces->SetPolys(collidingCells);
            vtkNew<vtkPolyDataMapper> facesMapper;
            facesMapper->SetInputData(faces);
            collisionActor = vtkSmartPointer<vtkActor>::New();
            collisionActor->SetMapper(facesMapper);
            setColour(collisionActor->GetProperty(), collisionColour());
            collisionActor->GetProperty()->SetAmbient(0.4);
            collisionActor->GetProperty()->SetDiffuse(0.6);
            d->renderer->AddActor(collisionActor);
            d->picker->AddPickList(collisionActor);
        }
        d->collisionActors.push_back(collisionActor);

        // Both sides of each boundary crease carry its gap: B+ of this copy and B− of the next
        // are the same crease of the sheet, and where they part one may hide under the paper.
        for (const BoundaryCrease* boundary : {&shape.leftBoundary, &shape.rightBoundary}) {
            if (!gapColours) {
                break;
            }
            vtkIdType previous = -1;
            for (std::size_t v = 0; v < boundary->points.size(); ++v) {
                const vtkIdType id =
                    gapPoints->InsertNextPoint((transform * boundary->points[v]).eval().data());
                gapValues->InsertNextValue(gapAt(diagnostics, boundary->arcLength[v]));
                if (previous >= 0) {
                    const vtkIdType ids[2] = {previous, id};
                    gapLines->InsertNextCell(2, ids);
                }
                previous = id;
            }
        }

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
        // The highlighted segment's rulings; crossing rulings on every copy, as a warning.
        for (Side side : {Side::Left, Side::Right}) {
            for (int i = 0; i < n; ++i) {
                const Ruling& ruling = shape.rulings(side)[i];
                const bool crossing = crossingRulings.count({side, i}) > 0;
                if (ruling.length > 0.0 && (!plain || display.rulingsOnAll || crossing)) {
                    (crossing ? warnings : rulings)
                        .add(transform * shape.vertices3d[i],
                             transform * shape.vertices3d[ruling.endVertex],
                             crossing ? crossingColour() : QColor(70, 70, 70));
                }
            }
        }
    }
    for (auto actor :
         {creases.actor(3.0), rulings.actor(1.0), outline.actor(1.5), warnings.actor(2.5)}) {
        d->renderer->AddActor(actor);
        d->lineActors.push_back(actor);
    }
    if (gapColours) {
        vtkNew<vtkPolyData> gapData;
        gapData->SetPoints(gapPoints);
        gapData->SetLines(gapLines);
        gapData->GetPointData()->SetScalars(gapValues);
        vtkNew<vtkPolyDataMapper> gapMapper;
        gapMapper->SetInputData(gapData);
        gapMapper->SetLookupTable(d->gapTable);
        gapMapper->UseLookupTableScalarRangeOn();
        gapMapper->SetScalarModeToUsePointData();
        auto gapActor = vtkSmartPointer<vtkActor>::New();
        gapActor->SetMapper(gapMapper);
        gapActor->GetProperty()->SetLineWidth(5.0f);
        gapActor->GetProperty()->LightingOff();
        d->renderer->AddActor(gapActor);
        d->lineActors.push_back(gapActor);
        d->renderer->AddViewProp(d->gapLegend);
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
        if ((d->paperActors[k] && d->paperActors[k] == actor) ||
            (d->collisionActors[k] && d->collisionActors[k] == actor)) {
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

void Viewport3D::setPoseDragMode(bool enabled) {
    d->poseMode = enabled;
    setCursor(enabled ? Qt::SizeAllCursor : Qt::ArrowCursor);
}

bool Viewport3D::poseDragMode() const {
    return d->poseMode;
}

Eigen::Vector3d Viewport3D::shownVertex(int copy, int vertex) const {
    if (copy < 0 || copy >= static_cast<int>(d->shownPoints.size()) || vertex < 0 ||
        vertex >= d->shownPoints[copy]->GetNumberOfPoints()) {
        return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    Eigen::Vector3d p;
    d->shownPoints[copy]->GetPoint(vertex, p.data());
    return p;
}

int Viewport3D::shownCopyCount() const {
    return static_cast<int>(d->shownPoints.size());
}

void Viewport3D::mousePressEvent(QMouseEvent* event) {
    const bool poseButton = event->button() == Qt::LeftButton || event->button() == Qt::RightButton;
    if (d->drag == Impl::Drag::None && poseButton && !d->shownPoints.empty() &&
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
