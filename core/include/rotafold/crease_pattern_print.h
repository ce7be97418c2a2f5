#pragma once
// The crease pattern printed at true scale, for folding real paper and for cutters and plotters:
// the flat sheet's creases as mountain/valley lines, the paper outline, optional rulings, a scale
// bar and a caption, laid out on pages of the user's size (tiled across several when the sheet
// is larger than one). The pages are composed here once, as plain paths and texts in
// millimetres (vector_page.h), written as SVG by the core and as PDF by the model layer's
// QPdfWriter (page_painter.h), so that both show the same thing.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "rotafold/export_frames.h"
#include "rotafold/project.h"
#include "rotafold/vector_page.h"

namespace rotafold {

// === The flat sheet ==========================================================================

enum class PrintLineKind { Mountain, Valley, PaperEdge, Ruling };

struct PrintLine {
    PrintLineKind kind = PrintLineKind::PaperEdge;
    std::vector<Eigen::Vector2d> points;  // [mm], y up, the sheet's centre (apex) at the origin
    bool closed = false;
};

struct CreasePatternDrawing {
    std::string title;
    std::vector<PrintLine> lines;
    Eigen::AlignedBox2d bounds;  // [mm]
    int creaseCount = 0;         // central + boundary creases (2N)
};

// The whole sheet: N central creases and N boundary creases (each once), mountain or valley by
// the motion's assignment (creaseAssignment), the paper outline as one closed line, and, when
// asked, the rulings of `frame` (they change from frame to frame). Curves are sampled finer
// than the mesh (≥ 256 pieces). Throws like makeBuilder.
CreasePatternDrawing creasePatternDrawing(const Project& project, const ExportedFrame& frame,
                                          const Sampling& sampling, bool withRulings);

// === Pages ===================================================================================

struct PageSetup {
    double widthMm = 210.0;  // A4 portrait by default
    double heightMm = 297.0;
    double marginMm = 10.0;
    // Each tile repeats this much of its neighbours' drawing, so that pages can be trimmed and
    // taped edge to edge (0: no overlap).
    double overlapMm = 10.0;
    // One page exactly as large as the drawing plus margins (plotters, cutters, a single SVG).
    bool fitToDrawing = false;

    // Throws InvalidInputError when the printable area is too small or a value is not finite.
    void validate() const;
};

// Named page sizes ("A4", "A3", "A5", "Letter", "Legal", "Tabloid"; any case), portrait; or
// "WxH" in millimetres ("300x400"). Throws InvalidInputError listing the names.
PageSetup pageSetupFromName(const std::string& name);

enum class MountainValleyStyle {
    Colour,  // mountain red, valley blue, solid
    Dashes,  // black: valley dashed, mountain dash-dot-dot (the diagram convention)
};

struct PrintStyle {
    MountainValleyStyle mountainValley = MountainValleyStyle::Colour;
    double creaseWidthMm = 0.35;
    bool scaleBar = true;
};

// The pages, row by row from the top left, the sheet at 1:1. Throws InvalidInputError for a bad
// page setup.
std::vector<VectorPage> composePrintPages(const CreasePatternDrawing& drawing,
                                          const PageSetup& setup, const PrintStyle& style);

}  // namespace rotafold
