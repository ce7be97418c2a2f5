#include "rotafold/vector_page.h"

#include <iomanip>
#include <sstream>

namespace rotafold {

namespace {

std::string escapeXml(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') {
                    out += c;
                }
        }
    }
    return out;
}

std::string colourHex(const std::array<unsigned char, 3>& rgb) {
    std::ostringstream out;
    out << '#' << std::hex << std::setfill('0');
    for (unsigned char c : rgb) {
        out << std::setw(2) << static_cast<int>(c);
    }
    return out.str();
}

void writePath(std::ostringstream& out, const PagePath& path) {
    out << "<path class=\"" << path.role << "\" stroke=\"" << colourHex(path.stroke.rgb)
        << "\" stroke-width=\"" << path.stroke.widthMm << '"';
    if (!path.stroke.dashMm.empty()) {
        out << " stroke-dasharray=\"";
        for (std::size_t k = 0; k < path.stroke.dashMm.size(); ++k) {
            out << (k ? "," : "") << path.stroke.dashMm[k];
        }
        out << '"';
    }
    out << " d=\"";
    for (std::size_t k = 0; k < path.points.size(); ++k) {
        out << (k ? " L" : "M") << path.points[k].x() << ' ' << path.points[k].y();
    }
    out << (path.closed ? " Z" : "") << "\"/>\n";
}

}  // namespace

std::string vectorPageToSvg(const VectorPage& page, const std::string& title) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(4);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << page.widthMm
        << "mm\" height=\"" << page.heightMm << "mm\" viewBox=\"0 0 " << page.widthMm << ' '
        << page.heightMm << "\">\n";
    out << "<title>" << escapeXml(title) << "</title>\n";
    if (page.background) {
        out << "<rect width=\"100%\" height=\"100%\" fill=\"" << colourHex(*page.background)
            << "\"/>\n";
    }
    const Eigen::AlignedBox2d& area = page.drawingArea;
    out << "<defs><clipPath id=\"drawing-area\"><rect x=\"" << area.min().x() << "\" y=\""
        << area.min().y() << "\" width=\"" << area.sizes().x() << "\" height=\"" << area.sizes().y()
        << "\"/></clipPath></defs>\n";
    out << "<g id=\"sheet\" clip-path=\"url(#drawing-area)\" fill=\"none\" "
           "stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
    for (const PagePath& path : page.sheet) {
        writePath(out, path);
    }
    out << "</g>\n<g id=\"furniture\" fill=\"none\">\n";
    for (const PagePath& path : page.furniture) {
        writePath(out, path);
    }
    out << "</g>\n<g id=\"caption\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" "
           "fill=\"#000000\">\n";
    for (const PageText& text : page.texts) {
        out << "<text x=\"" << text.position.x() << "\" y=\"" << text.position.y()
            << "\" font-size=\"" << text.sizeMm << '"';
        if (text.anchor != TextAnchor::Start) {
            out << " text-anchor=\"" << (text.anchor == TextAnchor::Middle ? "middle" : "end")
                << '"';
        }
        if (text.rgb != Rgb{0, 0, 0}) {
            out << " fill=\"" << colourHex(text.rgb) << '"';
        }
        if (text.vertical) {
            out << " transform=\"rotate(-90 " << text.position.x() << ' ' << text.position.y()
                << ")\"";
        }
        out << '>' << escapeXml(text.text) << "</text>\n";
    }
    out << "</g>\n</svg>\n";
    return out.str();
}

}  // namespace rotafold
