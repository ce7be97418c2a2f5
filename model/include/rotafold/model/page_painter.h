#pragma once
// The core's vector pages (vector_page.h: the printed crease pattern, the metrics chart) painted
// with QPainter: as a PDF through QPdfWriter (one page each, at their size in mm) and as PNG
// images. QtGui only; needs a QGuiApplication (fonts), which the CLI creates on the offscreen
// platform when there is no display.

#include <QImage>
#include <QString>
#include <filesystem>
#include <vector>

#include "rotafold/crease_pattern_print.h"
#include "rotafold/export_job.h"
#include "rotafold/vector_page.h"

class QPainter;

namespace rotafold::model {

// Paints the page with the painter's coordinates in millimetres (origin top-left, y down).
void paintVectorPage(QPainter& painter, const rotafold::VectorPage& page);

// PDF bytes: each page at its own size (points = mm × 72 / 25.4), vector paths and text.
// Throws rotafold::InvalidInputError for no pages.
QByteArray vectorPagesToPdf(const std::vector<rotafold::VectorPage>& pages, const QString& title,
                            const QString& creator);

// The page as an image of `dotsPerMm` (e.g. 96 dpi ≈ 3.78 /mm); transparent pages stay so.
QImage renderVectorPage(const rotafold::VectorPage& page, double dotsPerMm);

// Both written atomically (atomic_file.h); throw rotafold::Error when the file cannot be written.
void writeVectorPagesPdf(const std::filesystem::path& path,
                         const std::vector<rotafold::VectorPage>& pages, const QString& title,
                         const QString& creator);
void writeVectorPagePng(const std::filesystem::path& path, const rotafold::VectorPage& page,
                        double dotsPerMm);

// The writers an export job needs for PDF and PNG pages (export_job.h): the two above.
rotafold::PageWriters pageWriters();

}  // namespace rotafold::model
