// The printed crease pattern and the metrics chart read back: SVG parsed as XML (crease paths,
// true scale), PDF pages and their sizes in points, PNG sizes. Runs on Qt's offscreen platform.

#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QImage>
#include <QRegularExpression>
#include <QXmlStreamReader>
#include <cmath>

#include "core/test_support.h"
#include "rotafold/crease_pattern_print.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics_chart_page.h"
#include "rotafold/model/page_painter.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;

CreasePatternDrawing tinyDrawing(bool rulings) {
    const Project project = readProjectFile(test::dataPath("export/tiny-sphere.rfold"));
    ExportOptions options;
    options.sampling = project.exportSampling;
    options.keyFrames = {2};
    const ExportedFrame frame = collectExportFrames(project, options).front();
    return creasePatternDrawing(project, frame, project.exportSampling, rulings);
}

struct SvgSummary {
    double widthMm = 0.0, heightMm = 0.0;
    QString viewBox;
    int mountains = 0, valleys = 0, rulings = 0, edges = 0;
    std::vector<double> mountainLengths;
};

std::vector<Eigen::Vector2d> pathPoints(const QString& d) {
    std::vector<Eigen::Vector2d> points;
    const QStringList words =
        QString(d).replace('M', ' ').replace('L', ' ').replace('Z', ' ').split(' ',
                                                                               Qt::SkipEmptyParts);
    for (int k = 0; k + 1 < words.size(); k += 2) {
        points.emplace_back(words[k].toDouble(), words[k + 1].toDouble());
    }
    return points;
}

SvgSummary parseSvg(const std::string& text) {
    SvgSummary summary;
    QXmlStreamReader xml(QByteArray::fromStdString(text));
    while (!xml.atEnd()) {
        if (xml.readNext() != QXmlStreamReader::StartElement) {
            continue;
        }
        const auto attributes = xml.attributes();
        if (xml.name() == QLatin1String("svg")) {
            summary.widthMm = attributes.value("width").toString().chopped(2).toDouble();
            summary.heightMm = attributes.value("height").toString().chopped(2).toDouble();
            summary.viewBox = attributes.value("viewBox").toString();
            EXPECT_TRUE(attributes.value("width").endsWith(QLatin1String("mm")));
        } else if (xml.name() == QLatin1String("path")) {
            const QString role = attributes.value("class").toString();
            if (role == "mountain") {
                ++summary.mountains;
                const auto points = pathPoints(attributes.value("d").toString());
                double length = 0.0;
                for (std::size_t k = 1; k < points.size(); ++k) {
                    length += (points[k] - points[k - 1]).norm();
                }
                summary.mountainLengths.push_back(length);
            } else if (role == "valley") {
                ++summary.valleys;
            } else if (role == "ruling") {
                ++summary.rulings;
            } else if (role == "edge") {
                ++summary.edges;
            }
        }
    }
    EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
    return summary;
}

TEST(PageExport, SvgIsWellFormedWithEveryCreaseAtTrueScale) {
    PageSetup fit;
    fit.fitToDrawing = true;
    const auto pages = composePrintPages(tinyDrawing(true), fit, PrintStyle{});
    ASSERT_EQ(pages.size(), 1u);
    const SvgSummary svg = parseSvg(vectorPageToSvg(pages[0], "Tiny & <sphere>"));
    EXPECT_NEAR(svg.widthMm, pages[0].widthMm, 1e-3);
    EXPECT_NEAR(svg.heightMm, pages[0].heightMm, 1e-3);
    EXPECT_EQ(
        svg.viewBox,
        QString("0 0 %1 %2").arg(pages[0].widthMm, 0, 'f', 4).arg(pages[0].heightMm, 0, 'f', 4));
    // One user unit is one millimetre: the boundary creases (mountains) are 200 mm long.
    EXPECT_EQ(svg.mountains, 6);
    EXPECT_EQ(svg.valleys, 6);
    EXPECT_EQ(svg.edges, 1);
    EXPECT_GT(svg.rulings, 50);
    for (double length : svg.mountainLengths) {
        EXPECT_NEAR(length, 200.0, 1e-3);
    }
}

TEST(PageExport, PdfPagesHaveTheSheetsSizeInPoints) {
    const CreasePatternDrawing drawing = tinyDrawing(false);
    struct Case {
        PageSetup setup;
        int pages;
    };
    PageSetup a4, a3 = pageSetupFromName("A3"), fit;
    std::swap(a3.widthMm, a3.heightMm);  // landscape: the sheet's width fits, its height not
    fit.fitToDrawing = true;
    for (const Case& c : {Case{a4, 4}, Case{a3, 2}, Case{fit, 1}}) {
        const auto pages = composePrintPages(drawing, c.setup, PrintStyle{});
        ASSERT_EQ(static_cast<int>(pages.size()), c.pages);
        const QByteArray pdf = model::vectorPagesToPdf(pages, "tiny", "Rotafold test");
        ASSERT_TRUE(pdf.startsWith("%PDF-"));
        const QString text = QString::fromLatin1(pdf);
        const QRegularExpression mediaBox(R"(/MediaBox \[\s*0\s+0\s+([0-9.]+)\s+([0-9.]+)\s*\])");
        int boxes = 0;
        // Qt 6.4's QPdfWriter writes the page box in whole points (A4: 595 × 842); the drawing
        // itself is placed at 1200 dpi.
        for (auto it = mediaBox.globalMatch(text); it.hasNext();) {
            const auto match = it.next();
            EXPECT_NEAR(match.captured(1).toDouble(), pages[0].widthMm * kPointsPerMm, 0.5);
            EXPECT_NEAR(match.captured(2).toDouble(), pages[0].heightMm * kPointsPerMm, 0.5);
            ++boxes;
        }
        EXPECT_EQ(boxes, c.pages);
        EXPECT_EQ(text.count(QRegularExpression(R"(/Type\s*/Page\b(?!s))")), c.pages);
    }
    EXPECT_THROW(model::vectorPagesToPdf({}, "", ""), InvalidInputError);
}

TEST(PageExport, ChartPngHasItsSizeAndPaintsTheCurves) {
    const Project project = readProjectFile(test::dataPath("export/tiny-sphere.rfold"));
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = project.exportSampling;
    evaluator.evaluate(project, evaluation);
    const VectorPage chart = metricsChartPage(project, evaluator.frames(), 160.0, 90.0);
    const QImage image = model::renderVectorPage(chart, 150.0 / 25.4);
    EXPECT_EQ(image.width(), qRound(160.0 * 150.0 / 25.4));
    EXPECT_EQ(image.height(), qRound(90.0 * 150.0 / 25.4));
    // The mean-gap colour is on the image.
    int blue = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            blue += std::abs(c.red() - 40) < 20 && std::abs(c.green() - 90) < 20 &&
                    std::abs(c.blue() - 200) < 20;
        }
    }
    EXPECT_GT(blue, 200);
    EXPECT_THROW(metricsChartPage(project, evaluator.frames(), 10.0, 10.0), InvalidInputError);
}

}  // namespace
}  // namespace rotafold

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication application(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
