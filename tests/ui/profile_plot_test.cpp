// A parameter graph's plot (ui/src/profile_plot.h): its round ticks, its mapping between values
// and pixels (the drags go through it both ways), what it paints where, and that equal data
// repaints nothing.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QEvent>
#include <QImage>
#include <QTest>
#include <cmath>

#include "profile_plot.h"

namespace {

using rotafold::ui::AxisTicks;
using rotafold::ui::ProfilePlot;
using rotafold::ui::roundTicks;

// Whether `step` is 1, 2 or 5 × 10^k.
bool isRoundStep(double step) {
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    for (const double round : {1.0, 2.0, 5.0, 10.0}) {
        if (std::abs(mantissa - round) < 1e-9) {
            return true;
        }
    }
    return false;
}

TEST(ProfilePlot, TicksAreRoundMultiplesInsideTheRange) {
    struct Case {
        double lo, hi;
        int maximum;
    };
    for (const Case c :
         {Case{0.0, 175.3, 6}, Case{0.0, 175.3, 2}, Case{-0.0013, 0.0182, 5}, Case{12.5, 13.1, 4},
          Case{-90.0, 90.0, 7}, Case{1.0, 5.0, 12}, Case{0.0, 1e-6, 3}, Case{-3.7e4, 2.2e5, 6}}) {
        const AxisTicks ticks = roundTicks(c.lo, c.hi, c.maximum);
        ASSERT_GE(ticks.values.size(), 1u) << c.lo << " " << c.hi;
        EXPECT_LE(static_cast<int>(ticks.values.size()), c.maximum) << c.lo << " " << c.hi;
        const double step = ticks.values.size() > 1 ? ticks.values[1] - ticks.values[0] : 0.0;
        for (std::size_t k = 0; k < ticks.values.size(); ++k) {
            const double value = ticks.values[k];
            EXPECT_GE(value, c.lo - 1e-9 * std::abs(c.hi - c.lo));
            EXPECT_LE(value, c.hi + 1e-9 * std::abs(c.hi - c.lo));
            EXPECT_FALSE(std::signbit(value) && value == 0.0) << "no −0";
            if (k > 0) {
                EXPECT_NEAR(value - ticks.values[k - 1], step, 1e-9 * step);
            }
        }
        if (step > 0.0) {
            EXPECT_TRUE(isRoundStep(step)) << step;
            // A multiple of the step, shown exactly with the labels' decimals.
            EXPECT_NEAR(ticks.values[0] / step, std::round(ticks.values[0] / step), 1e-6);
            EXPECT_NEAR(step * std::pow(10.0, ticks.decimals),
                        std::round(step * std::pow(10.0, ticks.decimals)), 1e-6)
                << step << " needs more than " << ticks.decimals << " decimals";
            // Not sparser than needed: the step is the smallest round one that keeps to the
            // maximum, less than 2.5 times the even split's (1 → 2 → 5 → 10).
            EXPECT_GE(static_cast<int>(ticks.values.size()),
                      static_cast<int>(std::floor((c.maximum - 1) / 2.5)))
                << c.lo << " " << c.hi;
        }
    }
    // The control-point axis: whole points only, however wide the plot.
    const AxisTicks points = roundTicks(1.0, 5.0, 12, 1.0);
    EXPECT_EQ(points.values, (std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0}));
    EXPECT_EQ(points.decimals, 0);
    EXPECT_EQ(roundTicks(0.0, 175.0, 5).values, (std::vector<double>{0.0, 50.0, 100.0, 150.0}));
    EXPECT_EQ(roundTicks(-0.0013, 0.0182, 5).decimals, 3);
}

// Counts a widget's paint events.
class Paints : public QObject {
public:
    int count = 0;
    bool eventFilter(QObject*, QEvent* event) override {
        count += event->type() == QEvent::Paint ? 1 : 0;
        return false;
    }
};

class ProfilePlotWidget : public ::testing::Test {
protected:
    void SetUp() override {
        plot.resize(420, 180);
        plot.setXRange(0.0, 175.0, 0.0);
        plot.setYRange(0.0, 150.0, 3);
        plot.setCurve(ProfilePlot::Curve::Current, {{0.0, 120.0}, {87.5, 60.0}, {175.0, 30.0}});
        plot.setCurve(ProfilePlot::Curve::Previous, {{0.0, 10.0}, {175.0, 10.0}});
        plot.setControlPoints({{0.0, 120.0}, {87.5, 60.0}, {175.0, 30.0}});
        plot.show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
        QCoreApplication::processEvents();
    }
    ProfilePlot plot{"ρ [°]", QColor(40, 90, 200)};
};

TEST_F(ProfilePlotWidget, ValuesAndPixelsMapBothWaysInsideTheWidget) {
    const QPointF origin = plot.toWidget({0.0, 0.0});
    const QPointF corner = plot.toWidget({175.0, 150.0});
    EXPECT_LT(origin.x(), corner.x());
    EXPECT_GT(origin.y(), corner.y()) << "values grow upwards";
    for (const QPointF& p : {origin, corner}) {
        EXPECT_TRUE(QRectF(plot.rect()).contains(p)) << p.x() << " " << p.y();
    }
    // The labels take room on the left and at the bottom.
    EXPECT_GT(origin.x(), 20.0);
    EXPECT_LT(origin.y(), plot.height() - 10.0);
    for (const QPointF value :
         {QPointF(0.0, 0.0), QPointF(33.3, 71.2), QPointF(175.0, 150.0), QPointF(-10.0, 200.0)}) {
        const QPointF back = plot.toValue(plot.toWidget(value));
        EXPECT_NEAR(back.x(), value.x(), 1e-9);
        EXPECT_NEAR(back.y(), value.y(), 1e-9);
    }
    // Linear: the middle value sits halfway.
    const QPointF middle = plot.toWidget({87.5, 75.0});
    EXPECT_NEAR(middle.x(), 0.5 * (origin.x() + corner.x()), 1e-9);
    EXPECT_NEAR(middle.y(), 0.5 * (origin.y() + corner.y()), 1e-9);
    // A new range moves the mapping, a resize too.
    plot.setYRange(0.0, 300.0, 3);
    EXPECT_NEAR(plot.toWidget({87.5, 150.0}).y(), middle.y(), 1.0);
    plot.resize(600, 180);
    EXPECT_GT(plot.toWidget({175.0, 0.0}).x(), corner.x() + 100.0);
}

TEST_F(ProfilePlotWidget, PaintsTheCurveAndItsMarksWhereTheyAre) {
    const QImage image = plot.grab().toImage();
    // Whether a pixel within `radius` has nearly `colour` (summed channel differences below
    // `tolerance`: a thin antialiased line's pixels are lighter).
    auto near = [&](const QPointF& at, const QColor& colour, int radius, int tolerance = 40) {
        for (int dy = -radius; dy <= radius; ++dy) {
            for (int dx = -radius; dx <= radius; ++dx) {
                const QColor c = image.pixelColor(at.toPoint() + QPoint(dx, dy));
                if (std::abs(c.red() - colour.red()) + std::abs(c.green() - colour.green()) +
                        std::abs(c.blue() - colour.blue()) <
                    tolerance) {
                    return true;
                }
            }
        }
        return false;
    };
    const QColor blue(40, 90, 200);
    // A mark's middle, the curve between two marks, nothing of the curve's colour far from it.
    EXPECT_TRUE(near(plot.toWidget({87.5, 60.0}), blue, 1));
    EXPECT_TRUE(near(plot.toWidget({43.75, 90.0}), blue, 2)) << "the curve between the marks";
    EXPECT_FALSE(near(plot.toWidget({43.75, 140.0}), blue, 3));
    EXPECT_FALSE(near(plot.toWidget({130.0, 120.0}), blue, 3));
    // The faint previous curve: grey, where it is (dashed: a dash within 3 px).
    EXPECT_TRUE(near(plot.toWidget({87.5, 10.0}), QColor(150, 150, 150), 3, 150));
    EXPECT_FALSE(near(plot.toWidget({87.5, 30.0}), QColor(150, 150, 150), 3, 150));
    // The background is white away from everything.
    EXPECT_EQ(image.pixelColor(plot.toWidget({150.0, 130.0}).toPoint() + QPoint(3, 3)),
              QColor(Qt::white));
}

TEST_F(ProfilePlotWidget, EqualDataRepaintsNothingAndAChangeRepaintsOnce) {
    Paints paints;
    plot.installEventFilter(&paints);
    plot.setXRange(0.0, 175.0, 0.0);
    plot.setYRange(0.0, 150.0, 3);
    plot.setCurve(ProfilePlot::Curve::Current, {{0.0, 120.0}, {87.5, 60.0}, {175.0, 30.0}});
    plot.setControlPoints({{0.0, 120.0}, {87.5, 60.0}, {175.0, 30.0}});
    QCoreApplication::processEvents();
    EXPECT_EQ(paints.count, 0);
    plot.setCurve(ProfilePlot::Curve::Current, {{0.0, 121.0}, {87.5, 60.0}, {175.0, 30.0}});
    plot.setControlPoints({{0.0, 121.0}, {87.5, 60.0}, {175.0, 30.0}});
    plot.setXRange(0.0, 176.0, 0.0);
    QCoreApplication::processEvents();
    EXPECT_EQ(paints.count, 1);
    EXPECT_EQ(plot.controlPoints().front(), QPointF(0.0, 121.0));
}

}  // namespace
