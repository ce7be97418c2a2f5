#include "rotafold/crease_pattern_print.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "rotafold/crease_pattern.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"

namespace rotafold {

// === The flat sheet ==========================================================================

CreasePatternDrawing creasePatternDrawing(const Project& project, const ExportedFrame& frame,
                                          const Sampling& sampling, bool withRulings) {
    const SegmentBuilder builder = makeBuilder(project, sampling);
    const CreaseAssignment signs = creaseAssignment(project, builder);
    // Finer than the mesh: a printed curve must not show its polygon.
    constexpr int kMinimumPieces = 256;
    const CreasePattern pattern(project.pattern, std::max(kMinimumPieces, sampling.curveSegments));
    const FlatCrease crease = sampleFlatCrease(
        pattern, std::max(kMinimumPieces + 1, sampling.creaseSamples), sampling.integratorSubsteps);
    const BoundaryLoop& loop = pattern.loop();
    // The loop's parts as polylines: B− from the apex outwards, then the rim C− → C+.
    std::vector<Eigen::Vector2d> boundary, rim;
    const std::size_t size = loop.points.size();
    for (std::size_t k = 0; k < size; ++k) {
        const Eigen::Vector2d& a = loop.points[k];
        const Eigen::Vector2d& b = loop.points[(k + 1) % size];
        std::vector<Eigen::Vector2d>* target = nullptr;
        if (loop.edgeLabels[k] == LoopLabel::RightBoundary) {
            target = &boundary;
        } else if (loop.edgeLabels[k] == LoopLabel::Edge) {
            target = &rim;
        }
        if (target) {
            if (target->empty()) {
                target->push_back(a);
            }
            target->push_back(b);
        }
    }
    const PrintLineKind centralKind =
        signs.centralSign > 0.0 ? PrintLineKind::Valley : PrintLineKind::Mountain;
    const PrintLineKind boundaryKind =
        signs.boundarySign > 0.0 ? PrintLineKind::Valley : PrintLineKind::Mountain;

    CreasePatternDrawing drawing;
    drawing.title = project.title;
    PrintLine outline{PrintLineKind::PaperEdge, {}, true};
    std::vector<PrintLine> rulings;
    const int segments = pattern.segmentCount();
    for (int k = 0; k < segments; ++k) {
        const Eigen::Rotation2Dd spin(pattern.segmentAngle() * k);
        auto rotated = [&](const std::vector<Eigen::Vector2d>& points) {
            std::vector<Eigen::Vector2d> out;
            out.reserve(points.size());
            for (const Eigen::Vector2d& p : points) {
                out.push_back(spin * p);
            }
            return out;
        };
        drawing.lines.push_back({centralKind, rotated(crease.position), false});
        drawing.lines.push_back({boundaryKind, rotated(boundary), false});
        for (const Eigen::Vector2d& p : rotated(rim)) {
            if (outline.points.empty() || (outline.points.back() - p).norm() > 1e-9) {
                outline.points.push_back(p);
            }
        }
        if (withRulings) {
            const SegmentShape& shape = frame.shape;
            for (Side side : {Side::Left, Side::Right}) {
                for (int i = 0; i < shape.creaseSampleCount; ++i) {
                    const Ruling& ruling = shape.rulings(side)[i];
                    if (ruling.length > 0.0 && ruling.endVertex >= 0) {
                        rulings.push_back({PrintLineKind::Ruling,
                                           {spin * shape.vertices2d[i],
                                            spin * shape.vertices2d[ruling.endVertex]},
                                           false});
                    }
                }
            }
        }
    }
    drawing.creaseCount = static_cast<int>(drawing.lines.size());
    if (outline.points.size() > 1 &&
        (outline.points.front() - outline.points.back()).norm() < 1e-9) {
        outline.points.pop_back();
    }
    // Rulings under the creases, the outline on top.
    drawing.lines.insert(drawing.lines.begin(), rulings.begin(), rulings.end());
    drawing.lines.push_back(std::move(outline));
    for (const PrintLine& line : drawing.lines) {
        for (const Eigen::Vector2d& p : line.points) {
            drawing.bounds.extend(p);
        }
    }
    return drawing;
}

// === Pages ===================================================================================

void PageSetup::validate() const {
    for (double value : {widthMm, heightMm, marginMm, overlapMm}) {
        if (!std::isfinite(value) || value < 0.0) {
            throw InvalidInputError(
                "page sizes, margins and overlap must be finite and not negative");
        }
    }
    if (!fitToDrawing && (widthMm > 5000.0 || heightMm > 5000.0)) {
        throw InvalidInputError("a page of " + std::to_string(widthMm) + " × " +
                                std::to_string(heightMm) +
                                " mm is larger than 5 m: give the size in millimetres");
    }
    if (!fitToDrawing && (widthMm - 2.0 * marginMm < 40.0 || heightMm - 2.0 * marginMm < 50.0)) {
        throw InvalidInputError(
            "the margins leave less than 40 × 50 mm to print on: make them smaller or the page "
            "larger");
    }
    if (!fitToDrawing && overlapMm > 0.5 * (widthMm - 2.0 * marginMm)) {
        throw InvalidInputError("the overlap must be at most half of the printable width");
    }
}

PageSetup pageSetupFromName(const std::string& name) {
    std::string lower;
    for (char c : name) {
        lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    static const std::map<std::string, std::pair<double, double>> kSizes = {
        {"a5", {148.0, 210.0}},     {"a4", {210.0, 297.0}},    {"a3", {297.0, 420.0}},
        {"a2", {420.0, 594.0}},     {"a1", {594.0, 841.0}},    {"a0", {841.0, 1189.0}},
        {"letter", {215.9, 279.4}}, {"legal", {215.9, 355.6}}, {"tabloid", {279.4, 431.8}}};
    PageSetup setup;
    if (lower == "fit") {
        setup.fitToDrawing = true;
        return setup;
    }
    if (const auto it = kSizes.find(lower); it != kSizes.end()) {
        setup.widthMm = it->second.first;
        setup.heightMm = it->second.second;
        return setup;
    }
    const std::size_t x = lower.find('x');
    if (x != std::string::npos) {
        try {
            std::size_t usedW = 0, usedH = 0;
            const std::string w = lower.substr(0, x), h = lower.substr(x + 1);
            setup.widthMm = std::stod(w, &usedW);
            setup.heightMm = std::stod(h, &usedH);
            if (usedW == w.size() && usedH == h.size()) {
                setup.validate();
                return setup;
            }
        } catch (const std::logic_error&) {
        }
    }
    throw InvalidInputError("unknown page size '" + name +
                            "' (use A5, A4, A3, A2, A1, A0, Letter, Legal, Tabloid, fit, or "
                            "WIDTHxHEIGHT in mm such as 300x400)");
}

namespace {

constexpr double kCaptionHeight = 10.0;  // [mm] title, page label, legend and scale bar
constexpr double kTextSize = 2.8;        // [mm]
constexpr double kCharWidth = 0.56;      // of the text size: a generous estimate for sans fonts

Stroke strokeFor(PrintLineKind kind, const PrintStyle& style) {
    const bool colour = style.mountainValley == MountainValleyStyle::Colour;
    const double w = style.creaseWidthMm;
    switch (kind) {
        case PrintLineKind::Mountain:
            return colour ? Stroke{{214, 39, 40}, w, {}}
                          : Stroke{{0, 0, 0}, w, {6.0, 1.5, 0.6, 1.5, 0.6, 1.5}};
        case PrintLineKind::Valley:
            return colour ? Stroke{{31, 90, 200}, w, {}} : Stroke{{0, 0, 0}, w, {3.0, 2.0}};
        case PrintLineKind::Ruling:
            return Stroke{{150, 150, 150},
                          0.5 * w,
                          colour ? std::vector<double>{} : std::vector<double>{0.8, 1.2}};
        case PrintLineKind::PaperEdge:
            return Stroke{{0, 0, 0}, 1.2 * w, {}};
    }
    return {};
}

const char* roleOf(PrintLineKind kind) {
    switch (kind) {
        case PrintLineKind::Mountain:
            return "mountain";
        case PrintLineKind::Valley:
            return "valley";
        case PrintLineKind::Ruling:
            return "ruling";
        case PrintLineKind::PaperEdge:
            return "edge";
    }
    return "edge";
}

// Number of tiles along one direction: the first shows `content`, each next one `content − overlap`
// more.
int tileCount(double extent, double content, double overlap) {
    if (extent <= content) {
        return 1;
    }
    return 1 + static_cast<int>(std::ceil((extent - content) / (content - overlap) - 1e-9));
}

double scaleBarLength(double available) {
    for (double length : {200.0, 100.0, 50.0, 20.0, 10.0}) {
        if (length <= available) {
            return length;
        }
    }
    return 5.0;
}

}  // namespace

std::vector<VectorPage> composePrintPages(const CreasePatternDrawing& drawing,
                                          const PageSetup& setupIn, const PrintStyle& style) {
    PageSetup setup = setupIn;
    setup.validate();
    if (drawing.bounds.isEmpty()) {
        throw InvalidInputError("the crease pattern is empty: nothing to print");
    }
    const Eigen::Vector2d size = drawing.bounds.sizes();
    if (setup.fitToDrawing) {
        setup.widthMm = std::max(size.x(), 80.0) + 2.0 * setup.marginMm;
        setup.heightMm = size.y() + 2.0 * setup.marginMm + kCaptionHeight;
        setup.overlapMm = 0.0;
    }
    const double contentWidth = setup.widthMm - 2.0 * setup.marginMm;
    const double contentHeight = setup.heightMm - 2.0 * setup.marginMm - kCaptionHeight;
    const int columns = tileCount(size.x(), contentWidth, setup.overlapMm);
    const int rows = tileCount(size.y(), contentHeight, setup.overlapMm);
    const double stepX = contentWidth - setup.overlapMm, stepY = contentHeight - setup.overlapMm;
    // The tiles together cover this much; the drawing sits in its middle.
    const double coveredWidth = contentWidth + (columns - 1) * stepX;
    const double coveredHeight = contentHeight + (rows - 1) * stepY;
    const Eigen::Vector2d centre = drawing.bounds.center();
    const double left = centre.x() - 0.5 * coveredWidth, top = centre.y() + 0.5 * coveredHeight;

    std::vector<VectorPage> pages;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) {
            VectorPage page;
            page.widthMm = setup.widthMm;
            page.heightMm = setup.heightMm;
            page.row = r;
            page.column = c;
            page.rows = rows;
            page.columns = columns;
            const Eigen::Vector2d areaMin(setup.marginMm, setup.marginMm);
            page.drawingArea = Eigen::AlignedBox2d(
                areaMin, areaMin + Eigen::Vector2d(contentWidth, contentHeight));
            // Sheet [mm, y up] → page [mm, y down] for this tile.
            const double x0 = left + c * stepX, y0 = top - r * stepY;
            auto toPage = [&](const Eigen::Vector2d& p) {
                return Eigen::Vector2d(setup.marginMm + (p.x() - x0),
                                       setup.marginMm + (y0 - p.y()));
            };
            const Eigen::AlignedBox2d window(Eigen::Vector2d(x0, y0 - contentHeight),
                                             Eigen::Vector2d(x0 + contentWidth, y0));
            for (const PrintLine& line : drawing.lines) {
                Eigen::AlignedBox2d box;
                for (const Eigen::Vector2d& p : line.points) {
                    box.extend(p);
                }
                if (!box.intersects(window)) {
                    continue;  // on other pages only
                }
                PagePath path{roleOf(line.kind), strokeFor(line.kind, style), {}, line.closed};
                path.points.reserve(line.points.size());
                for (const Eigen::Vector2d& p : line.points) {
                    path.points.push_back(toPage(p));
                }
                page.sheet.push_back(std::move(path));
            }
            // Where the neighbouring pages' drawing begins: trim along these, tape edge to edge.
            const Stroke guide{{160, 160, 160}, 0.15, {1.0, 1.0}};
            const double x1 = setup.marginMm, x2 = setup.marginMm + contentWidth;
            const double y1 = setup.marginMm, y2 = setup.marginMm + contentHeight;
            if (c > 0) {
                const double x = x1 + setup.overlapMm;
                page.furniture.push_back({"guide", guide, {{x, y1}, {x, y2}}, false});
            }
            if (r > 0) {
                const double y = y1 + setup.overlapMm;
                page.furniture.push_back({"guide", guide, {{x1, y}, {x2, y}}, false});
            }
            if (columns > 1 || rows > 1) {
                // Registration: the corners of the printable area.
                page.furniture.push_back({"guide",
                                          Stroke{{160, 160, 160}, 0.15, {}},
                                          {{x1, y1}, {x2, y1}, {x2, y2}, {x1, y2}},
                                          true});
            }

            // Caption: title and legend above, page and scale bar below.
            const double upper = setup.heightMm - setup.marginMm - 5.6;
            const double lower = setup.heightMm - setup.marginMm - 1.0;
            std::ostringstream label;
            label << "1:1 — print at actual size (100 %, no scaling)";
            if (rows * columns > 1) {
                label << " · page " << r * columns + c + 1 << " of " << rows * columns << " (row "
                      << r + 1 << ", column " << c + 1 << ")";
            }
            // Legend on the right of the upper line: mountain, valley.
            double legendX = x2;
            for (PrintLineKind kind : {PrintLineKind::Valley, PrintLineKind::Mountain}) {
                const std::string name = roleOf(kind);
                page.texts.push_back({{legendX, upper}, kTextSize, name, TextAnchor::End});
                legendX -= name.size() * kCharWidth * kTextSize + 11.0;
                page.furniture.push_back({std::string("legend-") + roleOf(kind),
                                          strokeFor(kind, style),
                                          {{legendX, upper - 0.35 * kTextSize},
                                           {legendX + 9.0, upper - 0.35 * kTextSize}},
                                          false});
                legendX -= 3.0;
            }
            std::string title = drawing.title.empty() ? "Crease pattern" : drawing.title;
            const auto titleChars =
                static_cast<std::size_t>(std::max(8.0, (legendX - x1) / (kCharWidth * kTextSize)));
            if (title.size() > titleChars) {
                title = title.substr(0, titleChars - 1) + "…";
            }
            page.texts.push_back({{x1, upper}, kTextSize, title});
            page.texts.push_back({{x1, lower}, 0.8 * kTextSize, label.str()});
            if (style.scaleBar) {
                const double length = scaleBarLength(0.3 * contentWidth);
                const double end = x2, start = x2 - length;
                const Stroke bar{{0, 0, 0}, 0.3, {}};
                page.furniture.push_back({"scale-bar", bar, {{start, lower}, {end, lower}}, false});
                const double tick = length >= 50.0 ? 10.0 : (length >= 20.0 ? 5.0 : 1.0);
                for (double x = 0.0; x <= length + 1e-9; x += tick) {
                    const double h = (x == 0.0 || std::abs(x - length) < 1e-9) ? 1.6 : 0.8;
                    page.furniture.push_back(
                        {"scale-bar", bar, {{start + x, lower}, {start + x, lower - h}}, false});
                }
                std::ostringstream text;
                text << length << " mm";
                page.texts.push_back(
                    {{start - 1.5, lower}, 0.8 * kTextSize, text.str(), TextAnchor::End});
            }
            pages.push_back(std::move(page));
        }
    }
    return pages;
}

}  // namespace rotafold
