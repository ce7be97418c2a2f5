#include "rotafold/ui/crease_editor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <set>

#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/segment_edges.h"
#include "rotafold/ui/viewport_3d.h"
#include "wrapped_text.h"

namespace rotafold::ui {

namespace {
constexpr double kHitRadius = 9.0;  // [px]
// How far from its crease point a ruling's handle sits [px]: far enough to turn it precisely.
constexpr double kRulingHandleDistance = 38.0;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

QPointF toQt(const Eigen::Vector2d& p) {
    return {p.x(), p.y()};
}

QColor foldColour(double foldAngle) {
    if (foldAngle > 1e-6) {
        return Viewport3D::valleyColour();
    }
    return foldAngle < -1e-6 ? Viewport3D::mountainColour() : QColor(90, 90, 90);
}

// Lines gathered by pen (cosmetic: widths in pixels, whatever the zoom) and drawn with one
// drawLines() per pen. Lines of different pens overlap in the order of their pens' first
// lines, which differs from drawing each line in turn only where lines of two pens cross.
class LinesByPen {
public:
    void add(const QColor& colour, double width, const QPointF& a, const QPointF& b) {
        for (Batch& batch : m_batches) {
            if (batch.colour == colour && batch.width == width) {
                batch.lines.append(QLineF(a, b));
                return;
            }
        }
        m_batches.push_back({colour, width, {QLineF(a, b)}});
    }
    void draw(QPainter& painter) {
        for (const Batch& batch : m_batches) {
            QPen pen(batch.colour, batch.width);
            pen.setCosmetic(true);
            painter.setPen(pen);
            painter.drawLines(batch.lines);
        }
        m_batches.clear();
    }

private:
    struct Batch {
        QColor colour;
        double width;
        QList<QLineF> lines;
    };
    std::vector<Batch> m_batches;
};
}  // namespace

CreaseCanvas::CreaseCanvas(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("CreaseCanvas");
    setMouseTracking(true);
    setMinimumSize(160, 160);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    setToolTip(tr("Drag a control point across the crease to change its curvature"));
}

void CreaseCanvas::setWholeSheet(bool whole) {
    m_wholeSheet = whole;
    fitView();
    update();
}

int CreaseCanvas::controlPointCount() const {
    return m_document->keyFrameCount() > 0
               ? static_cast<int>(m_document->project().pattern.creaseCurvature.size())
               : 0;
}

double CreaseCanvas::controlPointArcLength(int point) const {
    const double length = m_document->editBuilder().pattern().creaseLength();
    const int count = controlPointCount();
    // One control value is a constant curvature: its handle sits in the middle of the crease.
    return count <= 1 ? 0.5 * length : length * point / (count - 1);
}

void CreaseCanvas::creaseAt(double s, Eigen::Vector2d& point, Eigen::Vector2d& normal) const {
    const SegmentShape& shape = m_document->shownFrameResult().evaluation.shape;
    const int n = shape.creaseSampleCount;
    const auto& arc = shape.arcLength;
    const int i = std::clamp(
        static_cast<int>(std::upper_bound(arc.begin(), arc.begin() + n, s) - arc.begin()) - 1, 0,
        n - 2);
    const double t = std::clamp((s - arc[i]) / (arc[i + 1] - arc[i]), 0.0, 1.0);
    point = (1.0 - t) * shape.vertices2d[i] + t * shape.vertices2d[i + 1];
    const Eigen::Vector2d tangent = (shape.vertices2d[i + 1] - shape.vertices2d[i]).normalized();
    normal = Eigen::Vector2d(-tangent.y(), tangent.x());
}

void CreaseCanvas::updateIfShownChanged() {
    if (m_document->keyFrameCount() == 0) {
        update();
        return;
    }
    // During a drag: when the worker has the latest edit's frame (currentFrameEvaluated).
    const FrameResult* ready = m_document->currentFrameResultIfReady();
    if (!ready) {
        return;
    }
    const FrameState& state = ready->state;
    Shown shown{m_document->currentFrame(), state.fold, state.flatLimitDirection, std::nullopt};
    if (state.keyIndex >= 0) {
        shown.rulings = m_document->project().keyFrames[state.keyIndex].rulings;
    }
    if (m_shown && *m_shown == shown) {
        return;
    }
    m_shown = std::move(shown);
    update();
}

QPointF CreaseCanvas::controlPointPosition(int point) const {
    Eigen::Vector2d p, normal;
    creaseAt(controlPointArcLength(point), p, normal);
    return m_toWidget.map(toQt(p));
}

void CreaseCanvas::fitView() {
    if (m_document->keyFrameCount() == 0 || m_drag.point >= 0) {
        return;
    }
    const CreasePattern& pattern = m_document->editBuilder().pattern();
    double left = 1e300, right = -1e300, bottom = 1e300, top = -1e300;
    const int copies = m_wholeSheet ? pattern.segmentCount() : 1;
    for (int k = 0; k < copies; ++k) {
        QTransform rotation;
        rotation.rotateRadians(k * pattern.segmentAngle());
        for (const Eigen::Vector2d& p : pattern.loop().points) {
            const QPointF q = rotation.map(toQt(p));
            left = std::min(left, q.x());
            right = std::max(right, q.x());
            bottom = std::min(bottom, q.y());
            top = std::max(top, q.y());
        }
    }
    const QRectF box(QPointF(left, bottom), QPointF(right, top));
    const double margin = 16.0;
    const double scale = std::min((width() - 2 * margin) / std::max(box.width(), 1e-9),
                                  (height() - 2 * margin) / std::max(box.height(), 1e-9));
    // y up, as on paper seen from the front.
    m_toWidget = QTransform();
    m_toWidget.translate(width() / 2.0, height() / 2.0);
    m_toWidget.scale(scale, -scale);
    m_toWidget.translate(-box.center().x(), -box.center().y());
}

void CreaseCanvas::resizeEvent(QResizeEvent*) {
    fitView();
}

void CreaseCanvas::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(rect(), QColor(250, 250, 247));
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    if (m_toWidget.isIdentity()) {
        fitView();
    }
    const CreasePattern& pattern = m_document->editBuilder().pattern();
    // The last completed evaluation (during a drag the latest edit's may still be on the worker).
    const FrameResult& result = m_document->shownFrameResult();
    const SegmentShape& shape = result.evaluation.shape;
    const int n = shape.creaseSampleCount;
    std::set<std::pair<Side, int>> crossing;
    for (const RulingCrossing& c : result.evaluation.metrics.crossings) {
        crossing.insert({c.side, c.first});
        if (!c.withCrease) {
            crossing.insert({c.side, c.second});
        }
    }
    const std::vector<SegmentEdge> edges = segmentEdges(shape, pattern, result.pose);
    const int copies = m_wholeSheet ? pattern.segmentCount() : 1;
    LinesByPen lines;
    for (int k = 0; k < copies; ++k) {
        QTransform transform;
        transform.rotateRadians(k * pattern.segmentAngle());
        transform *= m_toWidget;
        painter.setTransform(transform);
        const bool main = k == 0;
        // Paper.
        QPainterPath outline;
        outline.moveTo(toQt(pattern.loop().points.front()));
        for (const Eigen::Vector2d& p : pattern.loop().points) {
            outline.lineTo(toQt(p));
        }
        outline.closeSubpath();
        painter.setPen(Qt::NoPen);
        painter.setBrush(main ? Viewport3D::highlightPaperColour().lighter(112)
                              : Viewport3D::frontPaperColour().lighter(118));
        painter.drawPath(outline);
        // Rulings of the current frame (the same on every segment), then the creases with their
        // fold colours and the paper edge dark: the lines of one pen in one call, in the order
        // they are drawn in (a wide pen's line is stroked as a path: one path per pen, not one
        // per line of the ~3n).
        for (Side side : {Side::Left, Side::Right}) {
            for (int i = 0; i < n; ++i) {
                const Ruling& ruling = shape.rulings(side)[i];
                if (ruling.length <= 0.0) {
                    continue;
                }
                const bool bad = crossing.count({side, i}) > 0;
                lines.add(bad ? Viewport3D::crossingColour() : QColor(150, 150, 150),
                          bad ? 1.6 : 0.7, toQt(shape.vertices2d[i]),
                          toQt(shape.vertices2d[ruling.endVertex]));
            }
        }
        lines.draw(painter);
        for (const SegmentEdge& edge : edges) {
            if (edge.kind == EdgeKind::Ruling) {
                continue;
            }
            lines.add(
                edge.kind == EdgeKind::PaperEdge ? QColor(40, 40, 40) : foldColour(edge.foldAngle),
                edge.kind == EdgeKind::PaperEdge ? 1.0 : 2.2, toQt(shape.vertices2d[edge.a]),
                toQt(shape.vertices2d[edge.b]));
        }
        lines.draw(painter);
    }
    // Control points (on segment 0), in widget coordinates.
    painter.resetTransform();
    if (m_rulingsMode) {
        paintRulingHandles(painter);
        return;
    }
    for (int j = 0; j < controlPointCount(); ++j) {
        const QPointF p = controlPointPosition(j);
        const bool active = j == m_hover || j == m_drag.point;
        painter.setPen(QPen(QColor(20, 20, 20), 1.2));
        painter.setBrush(active ? palette().color(QPalette::Highlight) : QColor(255, 255, 255));
        const double r = active ? 6.0 : 4.5;
        painter.drawEllipse(p, r, r);
    }
}

void CreaseCanvas::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || m_document->keyFrameCount() == 0) {
        return;
    }
    if (m_rulingsMode) {
        pressRulingHandle(event->position());
        return;
    }
    int nearest = -1;
    double best = kHitRadius;
    for (int j = 0; j < controlPointCount(); ++j) {
        const double distance = QLineF(controlPointPosition(j), event->position()).length();
        if (distance <= best) {
            best = distance;
            nearest = j;
        }
    }
    if (nearest < 0) {
        return;
    }
    // A curvature change Δκ in the PCHIP hat around point j moves the point along the crease's
    // normal by about Δκ h²/6 (h the control spacing; L²/8 for a constant curvature at the
    // middle): the inverse makes the point follow the mouse to first order.
    const double length = m_document->editBuilder().pattern().creaseLength();
    const int count = controlPointCount();
    const double spacing = count > 1 ? length / (count - 1) : length;
    m_drag.point = nearest;
    m_drag.startCurvature = m_document->project().pattern.creaseCurvature[nearest];
    m_drag.scale = count > 1 ? 6.0 / (spacing * spacing) : 8.0 / (length * length);
    Eigen::Vector2d point;
    creaseAt(controlPointArcLength(nearest), point, m_drag.normal);
    const QPointF mouse = m_toWidget.inverted().map(event->position());
    m_drag.startPoint = Eigen::Vector2d(mouse.x(), mouse.y());
    m_gesture.emplace(*m_document);
    update();
}

void CreaseCanvas::mouseMoveEvent(QMouseEvent* event) {
    if (m_rulingsMode) {
        if (m_dragHandle) {
            dragRulingHandle(event->position());
            return;
        }
        const std::optional<RulingHandle> hover = rulingHandleAt(event->position());
        if (hover != m_hoverHandle) {
            m_hoverHandle = hover;
            if (hover) {
                const RulingParameters rulings = shownRulings();
                const auto& angles =
                    hover->side == Side::Left ? rulings.leftAngle : rulings.rightAngle;
                emit statusMessage(tr("%1: %2° from the crease tangent — drag to turn it")
                                       .arg(QString::fromStdString(describeHandle(*hover)))
                                       .arg(angles[hover->index] / kDegree, 0, 'f', 2));
            }
            update();
        }
        return;
    }
    if (m_drag.point < 0) {
        int hover = -1;
        for (int j = 0; j < controlPointCount(); ++j) {
            if (QLineF(controlPointPosition(j), event->position()).length() <= kHitRadius) {
                hover = j;
            }
        }
        if (hover != m_hover) {
            m_hover = hover;
            if (hover >= 0) {
                emit statusMessage(
                    tr("Crease control point %1: κ2D = %2 /mm — drag across the crease to bend it")
                        .arg(hover + 1)
                        .arg(m_document->project().pattern.creaseCurvature[hover], 0, 'g', 4));
            }
            update();
        }
        return;
    }
    const QPointF mouse = m_toWidget.inverted().map(event->position());
    const double offset =
        (Eigen::Vector2d(mouse.x(), mouse.y()) - m_drag.startPoint).dot(m_drag.normal);
    const double curvature = m_drag.startCurvature + m_drag.scale * offset;
    try {
        m_document->setCreaseCurvature(m_drag.point, curvature);
        emit statusMessage(tr("Crease control point %1: κ2D = %2 /mm")
                               .arg(m_drag.point + 1)
                               .arg(curvature, 0, 'g', 4));
    } catch (const Error& error) {
        // The pattern refuses this curvature (the crease would leave the paper): keep the last
        // valid one and say why.
        emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
    }
}

void CreaseCanvas::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && m_dragHandle) {
        m_gesture.reset();
        m_dragHandle.reset();
        m_dragKey = -1;
        update();
        return;
    }
    if (event->button() == Qt::LeftButton && m_drag.point >= 0) {
        m_gesture.reset();
        m_drag.point = -1;
        fitView();
        update();
    }
}

void CreaseCanvas::setRulingsMode(bool rulings) {
    if (m_rulingsMode == rulings) {
        return;
    }
    m_rulingsMode = rulings;
    m_hover = -1;
    m_hoverHandle.reset();
    setToolTip(rulings ? tr("Drag a ruling's handle to turn it about its crease point")
                       : tr("Drag a control point across the crease to change its curvature"));
    update();
}

RulingParameters CreaseCanvas::shownRulings() const {
    return m_document->currentRulings();
}

int CreaseCanvas::rulingHandleCount() const {
    return m_document->keyFrameCount() > 0 ? static_cast<int>(shownRulings().leftAngle.size()) : 0;
}

QPointF CreaseCanvas::rulingHandlePosition(const RulingHandle& handle,
                                           std::optional<double> angle) const {
    const RulingParameters rulings = shownRulings();
    const int count = static_cast<int>(rulings.leftAngle.size());
    const double s = rulingControlArcLength(handle.index, count,
                                            m_document->editBuilder().pattern().creaseLength());
    Eigen::Vector2d point, normal;
    creaseAt(s, point, normal);
    const Eigen::Vector2d tangent(normal.y(), -normal.x());
    const double beta =
        angle ? *angle
              : (handle.side == Side::Left ? rulings.leftAngle : rulings.rightAngle)[handle.index];
    const double side = handle.side == Side::Left ? 1.0 : -1.0;
    const Eigen::Vector2d direction = std::cos(beta) * tangent + side * std::sin(beta) * normal;
    const QPointF from = m_toWidget.map(toQt(point));
    const QPointF towards = m_toWidget.map(toQt(point + direction)) - from;
    const double length = std::hypot(towards.x(), towards.y());
    return from + towards * (kRulingHandleDistance / std::max(length, 1e-12));
}

double CreaseCanvas::rulingAngleTowards(const RulingHandle& handle, QPointF at) const {
    const int count = static_cast<int>(shownRulings().leftAngle.size());
    const double s = rulingControlArcLength(handle.index, count,
                                            m_document->editBuilder().pattern().creaseLength());
    Eigen::Vector2d point, normal;
    creaseAt(s, point, normal);
    const Eigen::Vector2d tangent(normal.y(), -normal.x());
    const QPointF flat = m_toWidget.inverted().map(at);
    const Eigen::Vector2d v = Eigen::Vector2d(flat.x(), flat.y()) - point;
    const double side = handle.side == Side::Left ? 1.0 : -1.0;
    // Measured from +t towards the ruling's side; the other side clamps to the nearest limit.
    const double beta = std::atan2(side * v.dot(normal), v.dot(tangent));
    const double low = kMinRulingAngleDegrees * kDegree,
                 high = (180.0 - kMinRulingAngleDegrees) * kDegree;
    if (beta < 0.0) {
        return beta > -0.5 * 3.14159265358979323846 ? low : high;
    }
    return std::clamp(beta, low, high);
}

std::optional<RulingHandle> CreaseCanvas::rulingHandleAt(QPointF at) const {
    std::optional<RulingHandle> nearest;
    double best = kHitRadius;
    const int count = rulingHandleCount();
    for (Side side : {Side::Left, Side::Right}) {
        for (int i = 0; i < count; ++i) {
            const double distance = QLineF(rulingHandlePosition({i, side}), at).length();
            if (distance <= best) {
                best = distance;
                nearest = RulingHandle{i, side};
            }
        }
    }
    return nearest;
}

void CreaseCanvas::paintRulingHandles(QPainter& painter) const {
    const RulingParameters rulings = shownRulings();
    const int count = static_cast<int>(rulings.leftAngle.size());
    const double length = m_document->editBuilder().pattern().creaseLength();
    const int key = m_document->currentKeyFrame();
    const std::optional<RulingParameters>& design =
        key >= 0 ? m_document->project().keyFrames[key].rulings : std::nullopt;
    for (Side side : {Side::Left, Side::Right}) {
        const QColor colour = side == Side::Left ? QColor(30, 110, 200) : QColor(200, 110, 30);
        for (int i = 0; i < count; ++i) {
            const RulingHandle handle{i, side};
            Eigen::Vector2d point, normal;
            creaseAt(rulingControlArcLength(i, count, length), point, normal);
            const QPointF from = m_toWidget.map(toQt(point));
            const QPointF at = rulingHandlePosition(handle);
            // The design's angle where the fold cannot meet it: a dashed line to aim at.
            if (design) {
                const double wanted =
                    (side == Side::Left ? design->leftAngle : design->rightAngle)[i];
                const double shown =
                    (side == Side::Left ? rulings.leftAngle : rulings.rightAngle)[i];
                if (std::abs(wanted - shown) > 0.05 * kDegree) {
                    painter.setPen(QPen(colour, 1.0, Qt::DashLine));
                    painter.drawLine(from, rulingHandlePosition(handle, wanted));
                }
            }
            const bool active = m_hoverHandle == handle || m_dragHandle == handle;
            painter.setPen(QPen(colour, active ? 2.4 : 1.6));
            painter.drawLine(from, at);
            painter.setBrush(active ? palette().color(QPalette::Highlight) : QColor(255, 255, 255));
            painter.setPen(QPen(colour.darker(140), 1.2));
            const double r = active ? 5.5 : 4.0;
            painter.drawRect(QRectF(at.x() - r, at.y() - r, 2 * r, 2 * r));
        }
    }
}

void CreaseCanvas::pressRulingHandle(QPointF at) {
    const std::optional<RulingHandle> handle = rulingHandleAt(at);
    if (!handle) {
        return;
    }
    m_dragHandle = handle;
    m_dragKey = -1;
    m_gesture.emplace(*m_document);
    update();
}

void CreaseCanvas::dragRulingHandle(QPointF at) {
    try {
        // The first move makes an interpolated frame a key frame (in the gesture's undo step).
        if (m_dragKey < 0) {
            m_dragKey = m_document->editableKeyFrame();
        }
        const double beta = rulingAngleTowards(*m_dragHandle, at);
        const RulingFit fit = m_document->setRuling(m_dragKey, *m_dragHandle, beta);
        emit statusMessage(tr("%1: %2°; the other rulings moved by up to %3°")
                               .arg(QString::fromStdString(describeHandle(*m_dragHandle)))
                               .arg(beta / kDegree, 0, 'f', 2)
                               .arg(fit.worstDeviation / kDegree, 0, 'f', 2));
    } catch (const Error& error) {
        // Refused (the rulings would fold the paper through itself, cross, or cannot be met):
        // the last valid state stays, and the status says why.
        emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
    }
    update();
}

CreaseEditor::CreaseEditor(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("CreaseEditor");
    m_canvas = new CreaseCanvas(document);
    m_segments = new QSpinBox;
    m_segments->setObjectName("SegmentCount");
    m_segments->setRange(3, 64);
    m_segments->setKeyboardTracking(false);
    m_segments->setToolTip(tr("N: the number of segments around the axis"));
    m_boundaryCurvature = new QDoubleSpinBox;
    m_boundaryCurvature->setObjectName("BoundaryCurvature");
    m_boundaryCurvature->setDecimals(5);
    m_boundaryCurvature->setRange(-0.05, 0.05);
    m_boundaryCurvature->setSingleStep(0.0005);
    m_boundaryCurvature->setSuffix(tr(" /mm"));
    m_boundaryCurvature->setKeyboardTracking(false);
    m_boundaryCurvature->setToolTip(tr("k2D: the curvature of the boundary creases (0: straight)"));
    m_wholeSheet = new QCheckBox(tr("Whole sheet"));
    m_wholeSheet->setObjectName("WholeSheet");
    m_wholeSheet->setToolTip(tr("Show all N segments of the flat sheet"));
    m_shapeMode = new QComboBox;
    m_shapeMode->setObjectName("ShapeMode");
    m_shapeMode->addItems({tr("Fold angle & torsion"), tr("Rulings")});
    m_shapeMode->setToolTip(
        tr("What the handles edit: the crease's curvature (the shape by fold angle and torsion "
           "is edited in the graphs), or the rulings of the current frame on both sides of the "
           "crease (the fold follows them)"));
    // Rewritten at every mouse event of a drag: a QLabel would relayout the pane each time.
    m_status = new WrappedText;
    m_status->setObjectName("CreaseEditorStatus");

    auto* form = new QFormLayout;
    form->addRow(tr("Shape by"), m_shapeMode);
    form->addRow(tr("Segments N"), m_segments);
    form->addRow(tr("Boundary curvature k2D"), m_boundaryCurvature);
    form->addRow(m_wholeSheet);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(m_canvas, 1);
    layout->addLayout(form);
    layout->addWidget(m_status);

    auto apply = [this](auto edit) {
        try {
            edit();
            m_status->setText({});
        } catch (const Error& error) {
            m_status->setText(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
            refresh();
        }
    };
    connect(m_segments, &QSpinBox::valueChanged, this,
            [this, apply](int n) { apply([this, n] { m_document->setSegmentCount(n); }); });
    connect(m_boundaryCurvature, &QDoubleSpinBox::valueChanged, this,
            [this, apply](double k) { apply([this, k] { m_document->setBoundaryCurvature(k); }); });
    connect(m_wholeSheet, &QCheckBox::toggled, m_canvas, &CreaseCanvas::setWholeSheet);
    connect(m_shapeMode, &QComboBox::currentIndexChanged, this, [this](int mode) {
        m_canvas->setRulingsMode(mode == 1);
        m_status->setText({});
        QSettings().setValue("creaseEditor/shapeBy", mode == 1 ? "rulings" : "fold");
    });
    // The mode the user worked in last time.
    if (QSettings().value("creaseEditor/shapeBy").toString() == "rulings") {
        m_shapeMode->setCurrentIndex(1);
    }
    connect(m_canvas, &CreaseCanvas::statusMessage, m_status, &WrappedText::setText);
    for (auto signal : {&model::Document::projectReplaced, &model::Document::patternChanged}) {
        connect(m_document, signal, this, &CreaseEditor::refresh);
    }
    for (auto signal : {&model::Document::currentFrameChanged, &model::Document::keyFrameChanged,
                        &model::Document::keyFrameAdded, &model::Document::keyFrameRemoved}) {
        connect(m_document, signal, m_canvas, &CreaseCanvas::updateIfShownChanged);
    }
    connect(m_document, &model::Document::currentFrameEvaluated, m_canvas,
            &CreaseCanvas::updateIfShownChanged);
    connect(m_document, &model::Document::motionSettingsChanged, m_canvas,
            qOverload<>(&QWidget::update));
    if (m_document->keyFrameCount() > 0) {
        refresh();
    }
}

void CreaseEditor::refresh() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    const CreasePatternSpec& spec = m_document->project().pattern;
    {
        const QSignalBlocker a(m_segments), b(m_boundaryCurvature);
        m_segments->setValue(spec.segmentCount);
        m_boundaryCurvature->setValue(spec.boundaryCurvature);
    }
    m_canvas->setWholeSheet(m_canvas->wholeSheet());  // refits the view to the new pattern
}

}  // namespace rotafold::ui
