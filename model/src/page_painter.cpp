#include "rotafold/model/page_painter.h"

#include <QBuffer>
#include <QFont>
#include <QFontMetricsF>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>

#include "rotafold/atomic_file.h"
#include "rotafold/error.h"
#include "rotafold/mesh_export.h"

namespace rotafold::model {

namespace {

QColor toColour(const Rgb& rgb) {
    return QColor(rgb[0], rgb[1], rgb[2]);
}

void paintPath(QPainter& painter, const PagePath& path) {
    if (path.points.size() < 2) {
        return;
    }
    QPen pen(toColour(path.stroke.rgb));
    pen.setWidthF(path.stroke.widthMm);
    pen.setCapStyle(Qt::RoundCap);
    pen.setJoinStyle(Qt::RoundJoin);
    if (!path.stroke.dashMm.empty()) {
        // Qt's dash pattern is in units of the pen width.
        QList<qreal> dashes;
        for (double d : path.stroke.dashMm) {
            dashes.push_back(std::max(d, 1e-3) / std::max(path.stroke.widthMm, 1e-3));
        }
        if (dashes.size() % 2 != 0) {
            dashes += dashes;
        }
        pen.setDashPattern(dashes);
        pen.setCapStyle(Qt::FlatCap);
    }
    painter.setPen(pen);
    painter.setBrush(Qt::NoBrush);
    QPainterPath shape;
    shape.moveTo(path.points[0].x(), path.points[0].y());
    for (std::size_t k = 1; k < path.points.size(); ++k) {
        shape.lineTo(path.points[k].x(), path.points[k].y());
    }
    if (path.closed) {
        shape.closeSubpath();
    }
    painter.drawPath(shape);
}

}  // namespace

void paintVectorPage(QPainter& painter, const VectorPage& page) {
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::TextAntialiasing);
    if (page.background) {
        painter.fillRect(QRectF(0.0, 0.0, page.widthMm, page.heightMm), toColour(*page.background));
    }
    const Eigen::AlignedBox2d& area = page.drawingArea;
    painter.save();
    if (!area.isEmpty()) {
        painter.setClipRect(
            QRectF(area.min().x(), area.min().y(), area.sizes().x(), area.sizes().y()));
    }
    for (const PagePath& path : page.sheet) {
        paintPath(painter, path);
    }
    painter.restore();
    for (const PagePath& path : page.furniture) {
        paintPath(painter, path);
    }
    for (const PageText& text : page.texts) {
        // Fonts are sized in points; at 1 unit = 1 mm the painter scales them by 72/25.4 — so a
        // pixel size in (device-independent) mm units is what keeps them at text.sizeMm.
        QFont font(QStringLiteral("DejaVu Sans"));
        font.setPixelSize(100);
        const double scale = text.sizeMm / 100.0;
        painter.save();
        painter.translate(text.position.x(), text.position.y());
        if (text.vertical) {
            painter.rotate(-90.0);
        }
        painter.scale(scale, scale);
        painter.setFont(font);
        painter.setPen(toColour(text.rgb));
        const QString string = QString::fromStdString(text.text);
        const double width = QFontMetricsF(font).horizontalAdvance(string);
        const double x = text.anchor == TextAnchor::Start    ? 0.0
                         : text.anchor == TextAnchor::Middle ? -0.5 * width
                                                             : -width;
        painter.drawText(QPointF(x, 0.0), string);
        painter.restore();
    }
    painter.restore();
}

QByteArray vectorPagesToPdf(const std::vector<VectorPage>& pages, const QString& title,
                            const QString& creator) {
    if (pages.empty()) {
        throw InvalidInputError("nothing to print: no pages");
    }
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter writer(&buffer);
    writer.setTitle(title);
    writer.setCreator(creator);
    constexpr int kDotsPerInch = 1200;
    writer.setResolution(kDotsPerInch);
    auto layoutFor = [](const VectorPage& page) {
        return QPageLayout(QPageSize(QSizeF(page.widthMm, page.heightMm), QPageSize::Millimeter,
                                     QString(), QPageSize::ExactMatch),
                           QPageLayout::Portrait, QMarginsF(0, 0, 0, 0), QPageLayout::Millimeter);
    };
    writer.setPageLayout(layoutFor(pages.front()));
    QPainter painter;
    if (!painter.begin(&writer)) {
        throw Error("the PDF writer could not start");
    }
    for (std::size_t k = 0; k < pages.size(); ++k) {
        if (k > 0) {
            writer.setPageLayout(layoutFor(pages[k]));
            writer.newPage();
        }
        painter.save();
        const double dotsPerMm = kDotsPerInch / 25.4;
        painter.scale(dotsPerMm, dotsPerMm);
        paintVectorPage(painter, pages[k]);
        painter.restore();
    }
    painter.end();
    return bytes;
}

QImage renderVectorPage(const VectorPage& page, double dotsPerMm) {
    if (!(dotsPerMm > 0.0) || page.widthMm * dotsPerMm > 20000.0 ||
        page.heightMm * dotsPerMm > 20000.0) {
        throw InvalidInputError(
            "the image would be larger than 20000 pixels: lower the resolution");
    }
    QImage image(std::max(1, qRound(page.widthMm * dotsPerMm)),
                 std::max(1, qRound(page.heightMm * dotsPerMm)), QImage::Format_ARGB32);
    image.fill(Qt::transparent);
    image.setDotsPerMeterX(qRound(dotsPerMm * 1000.0));
    image.setDotsPerMeterY(qRound(dotsPerMm * 1000.0));
    QPainter painter(&image);
    painter.scale(dotsPerMm, dotsPerMm);
    paintVectorPage(painter, page);
    painter.end();
    return image;
}

void writeVectorPagesPdf(const std::filesystem::path& path, const std::vector<VectorPage>& pages,
                         const QString& title, const QString& creator) {
    const QByteArray bytes = vectorPagesToPdf(pages, title, creator);
    writeFileAtomically(path, std::string_view(bytes.constData(), bytes.size()));
}

void writeVectorPagePng(const std::filesystem::path& path, const VectorPage& page,
                        double dotsPerMm) {
    const QImage image = renderVectorPage(page, dotsPerMm);
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "PNG")) {
        throw Error("could not encode the PNG image for " + path.string());
    }
    writeFileAtomically(path, std::string_view(bytes.constData(), bytes.size()));
}

PageWriters pageWriters() {
    PageWriters writers;
    writers.pdf = [](const std::filesystem::path& path, const std::vector<VectorPage>& pages,
                     const std::string& title, const std::string& creator) {
        writeVectorPagesPdf(path, pages, QString::fromStdString(title),
                            QString::fromStdString(creator));
    };
    writers.png = [](const std::filesystem::path& path, const VectorPage& page, double dotsPerMm) {
        writeVectorPagePng(path, page, dotsPerMm);
    };
    return writers;
}

}  // namespace rotafold::model
