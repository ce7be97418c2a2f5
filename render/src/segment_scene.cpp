#include "rotafold/render/segment_scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkCullerCollection.h>
#include <vtkDoubleArray.h>
#include <vtkLightKit.h>
#include <vtkLookupTable.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLVertexBufferObject.h>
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
#include <vtkViewport.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "rotafold/segment_edges.h"

namespace rotafold::render {

namespace {

// A gap legend for one range. VTK's scalar bar lays itself out again (FreeType measuring every
// label, ~0.9 ms) whenever its lookup table's modification time is newer than its layout, and
// that time moves at every render (the bar's own rendering touches it). The layout depends on
// the viewport's size, the bar's own settings and text properties, and the table's range, which
// is this legend's for good (SegmentScene keeps one legend per recent range).
class GapLegendActor : public vtkScalarBarActor {
public:
    static GapLegendActor* New();
    vtkTypeMacro(GapLegendActor, vtkScalarBarActor)

protected:
    int RebuildLayoutIfNeeded(vtkViewport* viewport) override {
        const int* size = viewport->GetSize();
        const vtkMTimeType built = BuildTime.GetMTime();
        const bool stale = built == 0 || size[0] != m_laidOutSize[0] ||
                           size[1] != m_laidOutSize[1] || GetMTime() > built || !LookupTable ||
                           !TitleTextProperty || TitleTextProperty->GetMTime() > built ||
                           !LabelTextProperty || LabelTextProperty->GetMTime() > built ||
                           !AnnotationTextProperty || AnnotationTextProperty->GetMTime() > built;
        if (!stale) {
            return 1;
        }
        m_laidOutSize[0] = size[0];
        m_laidOutSize[1] = size[1];
        // VTK's own checks first (they warn of a missing table or text property).
        if (vtkScalarBarActor::RebuildLayoutIfNeeded(viewport) == 0) {
            return 0;
        }
        if (BuildTime.GetMTime() <= built) {
            RebuildLayout(viewport);
        }
        return 1;
    }

private:
    int m_laidOutSize[2] = {0, 0};
};
vtkStandardNewMacro(GapLegendActor)

}  // namespace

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

// A line set with one RGB colour per line, as plain arrays until it is drawn.
struct LineSet {
    std::vector<double> points;  // x, y, z of both ends of each line
    std::vector<unsigned char> colours;
    void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Colour& colour) {
        points.insert(points.end(), {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()});
        colours.insert(colours.end(), colour.begin(), colour.end());
    }
    bool empty() const { return colours.empty(); }
    bool operator==(const LineSet&) const = default;
};

// A polydata mapper that uploads the points as they are. VTK's default (AUTO_SHIFT_SCALE) first
// computes the range of every point array it uploads, to shift and scale coordinates far from
// the origin for float precision; that range is a threaded loop whose set-up reads
// /sys/devices/system/cpu/online (Debian's build), a tenth of the 3D view's render in a crease
// drag at n = 161. A segment lies within a metre of the origin, in mm: floats hold it to 1e-5 mm.
vtkSmartPointer<vtkPolyDataMapper> newMapper() {
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    if (auto* openGL = vtkOpenGLPolyDataMapper::SafeDownCast(mapper)) {
        openGL->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
    }
    return mapper;
}

// Points of a polydata from x, y, z triples, stored as `type`: the paper as double, the lines
// as float (what vtkPoints holds by default, and what the lines were always drawn from).
vtkSmartPointer<vtkPoints> pointsOf(const std::vector<double>& xyz, int type) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataType(type);
    const auto count = static_cast<vtkIdType>(xyz.size() / 3);
    points->SetNumberOfPoints(count);
    for (vtkIdType k = 0; k < count; ++k) {
        points->SetPoint(k, &xyz[static_cast<std::size_t>(3 * k)]);
    }
    return points;
}

void fillLines(const LineSet& set, vtkPolyData* data) {
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    const auto count = static_cast<vtkIdType>(set.colours.size() / 3);
    colours->SetNumberOfTuples(count);
    for (vtkIdType k = 0; k < count; ++k) {
        const vtkIdType ids[2] = {2 * k, 2 * k + 1};
        lines->InsertNextCell(2, ids);
        colours->SetTypedTuple(k, &set.colours[static_cast<std::size_t>(3 * k)]);
    }
    data->SetPoints(pointsOf(set.points, VTK_FLOAT));
    data->SetLines(lines);
    data->GetCellData()->SetScalars(colours);
}

vtkSmartPointer<vtkProperty> lineProperty(double width) {
    auto property = vtkSmartPointer<vtkProperty>::New();
    property->SetLineWidth(static_cast<float>(width));
    property->LightingOff();
    return property;
}

// Makes `actor` one copy of a shared geometry, placed by its user matrix. The copies of a
// geometry share its mapper, so VTK uploads it to OpenGL once for all N (not N times); they
// share their property too, because a mapper rebuilds its buffers whenever the property of the
// actor it draws is another one (vtkOpenGLPolyDataMapper's rebuild check).
void placeCopy(vtkActor* actor, vtkMapper* mapper, vtkProperty* property,
               const Eigen::Isometry3d& transform) {
    actor->SetMapper(mapper);
    actor->SetProperty(property);
    actor->SetBackfaceProperty(nullptr);
    vtkNew<vtkMatrix4x4> matrix;
    for (int row = 0; row < 4; ++row) {
        for (int column = 0; column < 4; ++column) {
            matrix->SetElement(row, column, transform.matrix()(row, column));
        }
    }
    actor->SetUserMatrix(matrix);
    actor->VisibilityOn();
}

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

namespace {

// What one layer of the scene drew last, with its mapper: a show() that draws the same again (a
// pose drag moves the copies, not the segment's paper, rulings or outline) keeps the mapper, and
// with it the geometry VTK has uploaded to OpenGL, instead of building it anew. The layers'
// properties are kept too, for VTK rebuilds a mapper's buffers when the property of the actor
// it draws changes its modification time (vtkOpenGLPolyDataMapper's rebuild state).
template <typename Content>
struct Layer {
    Content content;
    vtkSmartPointer<vtkPolyData> data;
    vtkSmartPointer<vtkPolyDataMapper> mapper;
    // The layer's mapper drawing `next`: its data are filled again (by `fill`) only when they
    // change. The mapper and its polydata stay the same objects, so the actors keep theirs (a
    // mapper an actor lets go of makes VTK look for reference loops: its garbage collector).
    template <typename Fill>
    vtkPolyDataMapper* update(Content&& next, Fill fill) {
        if (!mapper) {
            data = vtkSmartPointer<vtkPolyData>::New();
            mapper = newMapper();
            mapper->SetInputData(data);
        } else if (next == content) {
            return mapper;
        }
        content = std::move(next);
        fill(content, data.Get());
        return mapper;
    }
};

// A surface: the vertices (x, y, z triples) and triangles (vertex triples) of a polydata.
struct Surface {
    std::vector<double> points;
    std::vector<vtkIdType> triangles;
    bool operator==(const Surface&) const = default;
};

// The gap along the boundary creases: polylines through points with a gap value at each.
struct GapLines {
    std::vector<double> points;
    std::vector<double> values;
    std::vector<vtkIdType> lines;  // vertex pairs
    bool operator==(const GapLines&) const = default;
};

void fillSurface(const Surface& surface, vtkPolyData* data) {
    vtkNew<vtkCellArray> cells;
    for (std::size_t t = 0; t + 2 < surface.triangles.size(); t += 3) {
        cells->InsertNextCell(3, &surface.triangles[t]);
    }
    data->SetPoints(pointsOf(surface.points, VTK_DOUBLE));
    data->SetPolys(cells);
}

}  // namespace

struct SegmentScene::Impl {
    vtkRenderer* renderer = nullptr;
    Layer<Surface> plainPaperLayer, highlightedPaperLayer, collisionLayer;
    Layer<LineSet> creaseLayer, rulingLayer, outlineLayer, warningLayer;
    Layer<GapLines> gapLayer;
    vtkSmartPointer<vtkProperty> plainPaper, highlightedPaper, backPaper, collisionPaper;
    vtkSmartPointer<vtkProperty> creaseLines, rulingLines, outlineLines, warningLines, gapLines;
    vtkNew<vtkLightKit> lights;  // key, fill and back lights: paper reads well from any side
    vtkNew<vtkCellPicker> picker;
    // The actors in the renderer, reused by every show() instead of being removed and made
    // again (a few dozen per frame); those beyond `actorsInUse` are hidden.
    std::vector<vtkSmartPointer<vtkActor>> actors;
    std::size_t actorsInUse = 0;
    std::vector<vtkActor*> paperActors;      // one per segment, may be null
    std::vector<vtkActor*> collisionActors;  // per segment, may be null

    vtkActor* nextActor() {
        if (actorsInUse == actors.size()) {
            actors.push_back(vtkSmartPointer<vtkActor>::New());
            renderer->AddActor(actors.back());
        }
        return actors[actorsInUse++];
    }
    // The legends of the last few ranges, the latest first: a drag that goes back and forth
    // across a step of the range switches between two laid-out legends.
    std::vector<std::pair<double, vtkSmartPointer<GapLegendActor>>> gapLegends;
    GapLegendActor* shownLegend = nullptr;
    vtkNew<vtkLookupTable> gapTable;
    double gapMaximum = 0.0;
    double gapTableMaximum = -1.0;  // the range gapTable was last built for
    GapLegendActor* legendFor(double maximum);
    SegmentPose shownPose;
    std::vector<Eigen::Vector3d> shownVertices;     // the segment's, in its own frame
    std::vector<Eigen::Isometry3d> copyTransforms;  // where each copy is shown
    Eigen::AlignedBox3d shownBounds;                // of every copy's vertices
};

GapLegendActor* SegmentScene::Impl::legendFor(double maximum) {
    for (std::size_t k = 0; k < gapLegends.size(); ++k) {
        if (gapLegends[k].first == maximum) {
            const auto at = gapLegends.begin() + static_cast<std::ptrdiff_t>(k);
            std::rotate(gapLegends.begin(), at, at + 1);
            return gapLegends.front().second;
        }
    }
    constexpr std::size_t kKept = 4;
    if (gapLegends.size() == kKept) {
        if (shownLegend == gapLegends.back().second) {
            renderer->RemoveViewProp(shownLegend);
            shownLegend = nullptr;
        }
        gapLegends.pop_back();
    }
    vtkNew<vtkLookupTable> table;
    table->DeepCopy(gapTable);
    table->SetTableRange(0.0, maximum);
    auto legend = vtkSmartPointer<GapLegendActor>::New();
    legend->SetLookupTable(table);
    legend->SetTitle("gap [mm]");
    legend->SetNumberOfLabels(5);
    legend->SetLabelFormat("%.3g");
    legend->SetPosition(0.88, 0.08);
    legend->SetWidth(0.1);
    legend->SetHeight(0.45);
    legend->UnconstrainedFontSizeOn();
    legend->GetTitleTextProperty()->SetFontSize(14);
    legend->GetLabelTextProperty()->SetFontSize(12);
    for (vtkTextProperty* text : {legend->GetTitleTextProperty(), legend->GetLabelTextProperty()}) {
        text->SetColor(0.95, 0.95, 0.95);
        text->ShadowOff();
        text->ItalicOff();
    }
    gapLegends.insert(gapLegends.begin(), {maximum, legend});
    return legend;
}

SegmentScene::SegmentScene(vtkRenderer* renderer) : d(std::make_unique<Impl>()) {
    d->renderer = renderer;
    // The frustum culler asks every actor for its bounds at every render: the scene is a few
    // dozen actors, all of them in view, and Debian's VTK computes each actor's bounds with a
    // threaded loop whose set-up reads /sys/devices/system/cpu/online (a system call) every time.
    renderer->GetCullers()->RemoveAllItems();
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
    auto paperProperty = [](const Colour& colour, double ambient) {
        auto property = vtkSmartPointer<vtkProperty>::New();
        setColour(property, colour);
        property->SetAmbient(ambient);
        property->SetDiffuse(1.0 - ambient);
        return property;
    };
    // The highlighted segment is a shade warmer, so that its rulings read as its own.
    d->plainPaper = paperProperty(palette::frontPaper(), 0.25);
    d->highlightedPaper = paperProperty(palette::highlightPaper(), 0.25);
    d->backPaper = paperProperty(palette::backPaper(), 0.25);
    d->collisionPaper = paperProperty(palette::collision(), 0.4);
    d->creaseLines = lineProperty(3.0);
    d->rulingLines = lineProperty(1.0);
    d->outlineLines = lineProperty(1.5);
    d->warningLines = lineProperty(2.5);
    d->gapLines = lineProperty(5.0);
    d->picker->SetTolerance(0.0);
    d->picker->PickFromListOn();
    // Lines drawn on the paper must win the depth test against it.
    vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();
}

SegmentScene::~SegmentScene() {
    clear();
}

void SegmentScene::clear() {
    for (const auto& actor : d->actors) {
        d->renderer->RemoveActor(actor);
    }
    d->actors.clear();
    d->actorsInUse = 0;
    d->paperActors.clear();
    d->collisionActors.clear();
    removeGapLegend();
}

void SegmentScene::removeGapLegend() {
    if (d->shownLegend) {
        d->renderer->RemoveViewProp(d->shownLegend);
        d->shownLegend = nullptr;
    }
    d->gapMaximum = 0.0;
}

double SegmentScene::gapLegendMaximum() const {
    return d->gapMaximum;
}

const SegmentPose& SegmentScene::shownPose() const {
    return d->shownPose;
}

Eigen::Vector3d SegmentScene::shownVertex(int copy, int vertex) const {
    if (copy < 0 || copy >= static_cast<int>(d->copyTransforms.size()) || vertex < 0 ||
        vertex >= static_cast<int>(d->shownVertices.size())) {
        return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return d->copyTransforms[copy] * d->shownVertices[vertex];
}

int SegmentScene::shownCopyCount() const {
    return static_cast<int>(d->copyTransforms.size());
}

void SegmentScene::resetClippingRange() {
    if (d->shownBounds.isEmpty()) {
        d->renderer->ResetCameraClippingRange();
        return;
    }
    const Eigen::Vector3d& lo = d->shownBounds.min();
    const Eigen::Vector3d& hi = d->shownBounds.max();
    d->renderer->ResetCameraClippingRange(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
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
    // The actors and the legend stay in the renderer (Impl::actors).
    d->actorsInUse = 0;
    d->paperActors.clear();
    d->collisionActors.clear();
    d->gapMaximum = 0.0;
    d->shownPose = pose;
    d->shownVertices = shape.vertices3d;
    d->copyTransforms.clear();
    d->shownBounds.setEmpty();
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
        if (d->gapMaximum != d->gapTableMaximum) {
            d->gapTable->SetTableRange(0.0, d->gapMaximum);
            d->gapTable->Build();
            d->gapTableMaximum = d->gapMaximum;
        }
    } else {
        removeGapLegend();
    }

    // The segment's geometry once, in its own frame; each copy places it by its matrix.
    Surface paper, collidingPaper;
    paper.points.reserve(3 * shape.vertices3d.size());
    for (const Eigen::Vector3d& v : shape.vertices3d) {
        paper.points.insert(paper.points.end(), {v.x(), v.y(), v.z()});
    }
    collidingPaper.points = paper.points;
    for (std::size_t t = 0; t < triangles.triangles.size(); ++t) {
        const Eigen::Vector3i& tri = triangles.triangles[t];
        std::vector<vtkIdType>& into =
            (colliding.count(triangles.faceOfTriangle[t]) ? collidingPaper : paper).triangles;
        into.insert(into.end(), {tri[0], tri[1], tri[2]});
    }
    using Others = DisplayOptions::OtherSegments;
    if (display.others == Others::Wireframe) {
        d->plainPaper->SetRepresentationToWireframe();  // VTK's setters leave an equal value be
        d->plainPaper->LightingOff();
    } else {
        d->plainPaper->SetRepresentationToSurface();
        d->plainPaper->LightingOn();
    }
    // The highlighted segment's mapper is its own (its property is another).
    Surface highlightedPaper = paper;
    vtkPolyDataMapper* const plainMapper = d->plainPaperLayer.update(std::move(paper), fillSurface);
    vtkPolyDataMapper* const highlightedMapper =
        d->highlightedPaperLayer.update(std::move(highlightedPaper), fillSurface);
    vtkPolyDataMapper* collisionMapper = nullptr;
    if (!collidingPaper.triangles.empty()) {
        collisionMapper = d->collisionLayer.update(std::move(collidingPaper), fillSurface);
    }

    // Creases coloured mountain/valley by their fold, the paper edge thin and dark, computed
    // once for all copies. Each boundary crease is drawn as B+ of one segment (it is B− of the
    // next); with gap colours both sides of it carry its gap instead: B+ of this copy and B− of
    // the next are the same crease of the sheet, and where they part one may hide under the
    // paper.
    LineSet creases, rulings, outline, warnings;
    for (const SegmentEdge& edge : segmentEdges(shape, pattern, pose)) {
        const bool leftBoundary =
            edge.kind == EdgeKind::BoundaryCrease && edge.outlinePart == LoopLabel::LeftBoundary;
        const Eigen::Vector3d& a = shape.vertices3d[edge.a];
        const Eigen::Vector3d& b = shape.vertices3d[edge.b];
        if (edge.kind == EdgeKind::PaperEdge) {
            outline.add(a, b, Colour{40, 40, 40});
        } else if (edge.kind == EdgeKind::CentralCrease || (leftBoundary && !gapColours)) {
            creases.add(a, b, creaseColour(edge.foldAngle));
        }
    }
    // The rulings (of the highlighted segment, or of all); crossing rulings on every copy, as a
    // warning.
    const int n = shape.creaseSampleCount;
    for (Side side : {Side::Left, Side::Right}) {
        for (int i = 0; i < n; ++i) {
            const Ruling& ruling = shape.rulings(side)[i];
            if (ruling.length > 0.0) {
                const bool crossing = crossingRulings.count({side, i}) > 0;
                (crossing ? warnings : rulings)
                    .add(shape.vertices3d[i], shape.vertices3d[ruling.endVertex],
                         crossing ? palette::crossing() : Colour{70, 70, 70});
            }
        }
    }
    struct LineLayer {
        vtkPolyDataMapper* mapper;
        vtkProperty* property;
        bool onPlainCopies = true;
    };
    std::vector<LineLayer> layers;
    for (auto [set, layer, property, onPlain] :
         {std::tuple{&creases, &d->creaseLayer, d->creaseLines.Get(), true},
          std::tuple{&rulings, &d->rulingLayer, d->rulingLines.Get(), display.rulingsOnAll},
          std::tuple{&outline, &d->outlineLayer, d->outlineLines.Get(), true},
          std::tuple{&warnings, &d->warningLayer, d->warningLines.Get(), true}}) {
        if (!set->empty()) {
            layers.push_back({layer->update(std::move(*set), fillLines), property, onPlain});
        }
    }
    if (gapColours) {
        GapLines gap;
        for (const BoundaryCrease* boundary : {&shape.leftBoundary, &shape.rightBoundary}) {
            for (std::size_t v = 0; v < boundary->points.size(); ++v) {
                const auto id = static_cast<vtkIdType>(gap.values.size());
                const Eigen::Vector3d& p = boundary->points[v];
                gap.points.insert(gap.points.end(), {p.x(), p.y(), p.z()});
                gap.values.push_back(gapAt(diagnostics, boundary->arcLength[v]));
                if (v > 0) {
                    gap.lines.insert(gap.lines.end(), {id - 1, id});
                }
            }
        }
        auto fillGap = [](const GapLines& lines, vtkPolyData* data) {
            vtkNew<vtkCellArray> cells;
            for (std::size_t k = 0; k + 1 < lines.lines.size(); k += 2) {
                cells->InsertNextCell(2, &lines.lines[k]);
            }
            vtkNew<vtkDoubleArray> values;
            values->SetNumberOfValues(static_cast<vtkIdType>(lines.values.size()));
            for (std::size_t k = 0; k < lines.values.size(); ++k) {
                values->SetValue(static_cast<vtkIdType>(k), lines.values[k]);
            }
            data->SetPoints(pointsOf(lines.points, VTK_FLOAT));
            data->SetLines(cells);
            data->GetPointData()->SetScalars(values);
        };
        vtkPolyDataMapper* const gapMapper = d->gapLayer.update(std::move(gap), fillGap);
        gapMapper->SetLookupTable(d->gapTable);  // VTK's setters leave an equal value be
        gapMapper->UseLookupTableScalarRangeOn();
        gapMapper->SetScalarModeToUsePointData();
        layers.push_back({gapMapper, d->gapLines, true});
    }

    for (int k = 0; k < segmentCount; ++k) {
        const Eigen::Isometry3d transform = segmentCopyTransform(pose, k, segmentCount);
        d->copyTransforms.push_back(transform);
        for (const Eigen::Vector3d& v : shape.vertices3d) {
            d->shownBounds.extend(transform * v);
        }
        const bool plain = k != highlighted;
        if (plain && display.others == Others::Hidden) {
            d->paperActors.push_back(nullptr);
            d->collisionActors.push_back(nullptr);
            continue;
        }
        vtkActor* paperActor = d->nextActor();
        if (plain) {
            placeCopy(paperActor, plainMapper, d->plainPaper, transform);
        } else {
            placeCopy(paperActor, highlightedMapper, d->highlightedPaper, transform);
        }
        paperActor->SetBackfaceProperty(d->backPaper);
        d->picker->AddPickList(paperActor);
        d->paperActors.push_back(paperActor);
        vtkActor* collisionActor = nullptr;
        if (collisionMapper) {
            collisionActor = d->nextActor();
            placeCopy(collisionActor, collisionMapper, d->collisionPaper, transform);
            d->picker->AddPickList(collisionActor);
        }
        d->collisionActors.push_back(collisionActor);
        for (const LineLayer& layer : layers) {
            if (!plain || layer.onPlainCopies) {
                placeCopy(d->nextActor(), layer.mapper, layer.property, transform);
            }
        }
    }
    for (std::size_t k = d->actorsInUse; k < d->actors.size(); ++k) {
        d->actors[k]->VisibilityOff();
        d->actors[k]->SetMapper(nullptr);  // the old geometry's memory goes
    }
    if (gapColours) {
        GapLegendActor* legend = d->legendFor(d->gapMaximum);
        if (legend != d->shownLegend) {
            if (d->shownLegend) {
                d->renderer->RemoveViewProp(d->shownLegend);
            }
            d->renderer->AddViewProp(legend);
            d->shownLegend = legend;
        }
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
