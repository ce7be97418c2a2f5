#pragma once
// A page of plain vector graphics in millimetres (paths and texts), composed once by the core
// and written as SVG here, or painted as PDF and PNG by the model layer (page_painter.h): the
// printed crease pattern and the metrics chart.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rotafold {

using Rgb = std::array<unsigned char, 3>;

struct Stroke {
    Rgb rgb{0, 0, 0};
    double widthMm = 0.25;
    std::vector<double> dashMm;  // on, off, on, off … (empty: solid)
};

struct PagePath {
    std::string role;  // what it is, e.g. "mountain", "valley", "edge", "axis" (an SVG class)
    Stroke stroke;
    std::vector<Eigen::Vector2d> points;  // page coordinates [mm], origin top-left, y down
    bool closed = false;
};

enum class TextAnchor { Start, Middle, End };

struct PageText {
    Eigen::Vector2d position;  // on the baseline [mm]
    double sizeMm = 3.0;
    std::string text;  // UTF-8
    TextAnchor anchor = TextAnchor::Start;
    Rgb rgb{0, 0, 0};
    bool vertical = false;  // turned 90° anticlockwise about its position (a y-axis title)
};

struct VectorPage {
    double widthMm = 0.0, heightMm = 0.0;
    std::optional<Rgb> background;    // transparent when empty
    Eigen::AlignedBox2d drawingArea;  // page coordinates; `sheet` is clipped to it
    std::vector<PagePath> sheet;      // the content, clipped to drawingArea
    std::vector<PagePath> furniture;  // axes, legends, scale bar, guides: not clipped
    std::vector<PageText> texts;
    int row = 0, column = 0, rows = 1, columns = 1;  // the tile a printed page shows
};

// An SVG document of the page: width/height in mm and the viewBox in mm, so that it prints at
// true scale in any program that honours units; each path carries its role as its class.
std::string vectorPageToSvg(const VectorPage& page, const std::string& title);

}  // namespace rotafold
