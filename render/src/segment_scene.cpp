#include "rotafold/render/segment_scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkDoubleArray.h>
#include <vtkLightKit.h>
#include <vtkLookupTable.h>
#include <vtkMapper.h>
#include <vtkNew.h>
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

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "rotafold/segment_edges.h"

namespace rotafold::render {

namespace palette {
Colour frontPaper() {
    return {242, 226, 186};
}
Colour highlightPaper() {
    return {250, 204, 138};
}
Colour backPaper() {
    return {112, 160, 214};
}
Colour mountain() {
    return {200, 30, 30};
}
Colour valley() {
    return {20, 60, 200};
}
Colour crossing() {
    return {255, 140, 0};
}
Colour collision() {
    return {220, 0, 200};
}
Colour gap(double fraction) {
    const double f = std::clamp(fraction, 0.0, 1.0);
    // Green → yellow over the first half, yellow → red over the second.
    const double red = f < 0.5 ? 2.0 * f : 1.0;
    const double green = f < 0.5 ? 0.8 + 0.2 * 2.0 * f : 2.0 * (1.0 - f);
    auto byte = [](double v) { return static_cast<unsigned char>(std::lround(255.0 * v)); };
    return {byte(red), byte(green), byte(0.1)};
}
}  // namespace palette

namespace {

void setColour(vtkProperty* property, const Colour& colour) {
    property->SetColor(colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
}

// Valley blue, mountain red, unfolded grey.
Colour creaseColour(double foldAngle) {
    constexpr double kUnfolded = 1e-6;  // [rad]
    if (foldAngle > kUnfolded) {
        return palette::valley();
    }
    return foldAngle < -kUnfolded ? palette::mountain() : Colour{60, 60, 60};
}

// A line-set polydata with one RGB colour per line.
struct LineSet {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colours;
    LineSet() { colours->SetNumberOfComponents(3); }
    void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Colour& colour) {
        const vtkIdType ids[2] = {points->InsertNextPoint(a.data()),
                                  points->InsertNextPoint(b.data())};
        lines->InsertNextCell(2, ids);
        colours->InsertNextTypedTuple(colour.data());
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

struct SegmentScene::Impl {
    vtkRenderer* renderer = nullptr;
    vtkNew<vtkLightKit> lights;  // key, fill and back lights: paper reads well from any side
    vtkNew<vtkCellPicker> picker;
    std::vector<vtkSmartPointer<vtkActor>> paperActors;  // one per segment, may be null
    std::vector<vtkSmartPointer<vtkActor>> lineActors;
    std::vector<vtkSmartPointer<vtkActor>> collisionActors;  // per segment, may be null
    vtkNew<vtkScalarBarActor> gapLegend;
    vtkNew<vtkLookupTable> gapTable;
    double gapMaximum = 0.0;
    SegmentPose shownPose;
    std::vector<vtkSmartPointer<vtkPoints>> shownPoints;  // per copy
};

SegmentScene::SegmentScene(vtkRenderer* renderer) : d(std::make_unique<Impl>()) {
    d->renderer = renderer;
    renderer->GradientBackgroundOn();
    renderer->SetBackground(0.20, 0.22, 0.26);
    renderer->SetBackground2(0.42, 0.45, 0.50);
    renderer->TwoSidedLightingOn();
    d->lights->AddLightsToRenderer(renderer);

    // Gap legend: green (closed) through yellow to red (the frame's largest gap).
    d->gapTable->SetNumberOfTableValues(64);
    for (int k = 0; k < 64; ++k) {
        const Colour c = palette::gap(k / 63.0);
        d->gapTable->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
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

SegmentScene::~SegmentScene() {
    clear();
}

void SegmentScene::clear() {
    for (auto* list : {&d->paperActors, &d->lineActors, &d->collisionActors}) {
        for (auto& actor : *list) {
            if (actor) {
                d->renderer->RemoveActor(actor);
            }
        }
        list->clear();
    }
    d->renderer->RemoveViewProp(d->gapLegend);
    d->gapMaximum = 0.0;
}

double SegmentScene::gapLegendMaximum() const {
    return d->gapMaximum;
}

const SegmentPose& SegmentScene::shownPose() const {
    return d->shownPose;
}

Eigen::Vector3d SegmentScene::shownVertex(int copy, int vertex) const {
    if (copy < 0 || copy >= static_cast<int>(d->shownPoints.size()) || vertex < 0 ||
        vertex >= d->shownPoints[copy]->GetNumberOfPoints()) {
        return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    Eigen::Vector3d p;
    d->shownPoints[copy]->GetPoint(vertex, p.data());
    return p;
}

int SegmentScene::shownCopyCount() const {
    return static_cast<int>(d->shownPoints.size());
}

int SegmentScene::pickSegment(double x, double y) const {
    if (!d->picker->Pick(x, y, 0.0, d->renderer)) {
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

void SegmentScene::show(const CreasePattern& pattern, const SegmentShape& shape,
                        const SegmentPose& pose, const FrameDiagnostics& diagnostics,
                        const DisplayOptions& display) {
    const int segmentCount = pattern.segmentCount();
    const int highlighted = std::clamp(display.highlighted, 0, segmentCount - 1);
    clear();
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
            points->InsertNextPoint((transform * v).eval().data());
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
        setColour(actor->GetProperty(), plain ? palette::frontPaper() : palette::highlightPaper());
        if (plain && display.others == Others::Wireframe) {
            actor->GetProperty()->SetRepresentationToWireframe();
            actor->GetProperty()->LightingOff();
        }
        actor->GetProperty()->SetAmbient(0.25);
        actor->GetProperty()->SetDiffuse(0.75);
        vtkNew<vtkProperty> back;
        setColour(back, palette::backPaper());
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
            setColour(collisionActor->GetProperty(), palette::collision());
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
                outline.add(a, b, Colour{40, 40, 40});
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
                             crossing ? palette::crossing() : Colour{70, 70, 70});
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
}

void frameCamera(vtkRenderer* renderer, const Eigen::AlignedBox3d& bounds,
                 const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up) {
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->SetFocalPoint(0.0, 0.0, 0.0);
    camera->SetPosition(towardsViewer.x(), towardsViewer.y(), towardsViewer.z());
    camera->SetViewUp(up.x(), up.y(), up.z());
    if (bounds.isEmpty()) {
        renderer->ResetCamera();
    } else {
        const Eigen::Vector3d& lo = bounds.min();
        const Eigen::Vector3d& hi = bounds.max();
        renderer->ResetCamera(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
        // ResetCamera fits the bounding sphere of the box; the model itself is smaller.
        camera->Zoom(1.4);
    }
    renderer->ResetCameraClippingRange();
}

CameraView cameraView(vtkRenderer* renderer) {
    vtkCamera* camera = renderer->GetActiveCamera();
    CameraView view;
    camera->GetPosition(view.position.data());
    camera->GetFocalPoint(view.focalPoint.data());
    camera->GetViewUp(view.viewUp.data());
    view.viewAngleDegrees = camera->GetViewAngle();
    view.parallel = camera->GetParallelProjection() != 0;
    view.parallelScale = camera->GetParallelScale();
    return view;
}

void setCameraView(vtkRenderer* renderer, const CameraView& view) {
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->SetPosition(view.position.data());
    camera->SetFocalPoint(view.focalPoint.data());
    camera->SetViewUp(view.viewUp.data());
    camera->SetViewAngle(view.viewAngleDegrees);
    camera->SetParallelProjection(view.parallel ? 1 : 0);
    camera->SetParallelScale(view.parallelScale);
    renderer->ResetCameraClippingRange();
}

}  // namespace rotafold::render
