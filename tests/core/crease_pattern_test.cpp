// The flat segment pattern: crease length by root finding, outline, ray casting (MATH.md §1.1–1.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/frenet.h"

namespace rotafold {
namespace {

TEST(CreasePattern, CreaseLengthsMatchReference) {
    const CreasePattern a(test::creaseA());
    EXPECT_NEAR(a.creaseLength(), 174.74059916106762, 1e-8);
    EXPECT_NEAR(a.creaseEnd().x(), 173.20508075688772, 1e-9);
    EXPECT_NEAR(a.creaseEnd().y(), 0.0, 1e-9);
    const CreasePattern b(test::creaseB());
    const auto& ref = test::referenceValues()["caseC_n81"];
    EXPECT_NEAR(b.creaseLength(), ref["L"].get<double>(), 1e-8);
    EXPECT_NEAR(b.creaseEnd().x(), ref["gamma_end"][0].get<double>(), 1e-8);
    EXPECT_NEAR(b.creaseEnd().y(), ref["gamma_end"][1].get<double>(), 1e-8);
}

// The crease end the root finding settles on is the plain Magnus-4 integration's (512 steps of
// κ = κ2D, τ = 0 from the start angle's frame), bit for bit: the pattern integrates with the
// vectorised passes of MATH.md §3.2.
TEST(CreasePattern, CreaseEndIsThePlainIntegrationsBitForBit) {
    for (const CreasePatternSpec& spec : {test::creaseA(), test::creaseB()}) {
        const CreasePattern pattern(spec);
        FrenetFrame start;
        const double c = std::cos(spec.creaseStartAngle), s = std::sin(spec.creaseStartAngle);
        start.frame << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
        const Pchip& curvature = pattern.creaseCurvature();
        const FrenetFrame end = integrateFrenet(start, 0.0, pattern.creaseLength(), 512,
                                                [&](double at, double& kappa, double& tau) {
                                                    kappa = curvature.value(at);
                                                    tau = 0.0;
                                                });
        EXPECT_EQ(pattern.creaseEnd(), end.position.head<2>());
    }
}

TEST(CreasePattern, EndSnapShrinksWithSampling) {
    const CreasePattern b(test::creaseB());
    const double snap41 = sampleFlatCrease(b, 41, 4).endSnapDistance;
    const double snap81 = sampleFlatCrease(b, 81, 4).endSnapDistance;
    EXPECT_LT(snap41, 1e-8);
    EXPECT_LT(snap81, snap41);
}

TEST(CreasePattern, OutlineOfTheHexagonSegment) {
    const CreasePattern a(test::creaseA());
    const BoundaryLoop& loop = a.loop();
    ASSERT_EQ(loop.points.size(), 3u);  // apex, C−, C+
    EXPECT_NEAR(loop.perimeter, 600.0, 1e-9);
    EXPECT_NEAR(a.creaseEndSigma(), 300.0, 1e-6);
    EXPECT_TRUE(a.contains({100.0, 0.0}));
    EXPECT_FALSE(a.contains({100.0, 80.0}));
    const auto hit = a.castRay({100.0, 0.0}, {0.0, 1.0});
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->label, LoopLabel::LeftBoundary);
    EXPECT_NEAR(hit->distance, 100.0 * std::tan(std::numbers::pi / 6.0), 1e-12);
    const Eigen::Vector2d centroid = a.areaCentroid();
    EXPECT_NEAR(centroid.y(), 0.0, 1e-12);
    EXPECT_NEAR(centroid.x(), 2.0 / 3.0 * 173.20508075688772, 1e-9);
}

TEST(CreasePattern, CurvedBoundariesAndArcRim) {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = 5;
    spec.boundaryCurvature = 0.002;
    spec.rim = RimShape::Arc;
    spec.creaseStartAngle = 0.0;
    spec.creaseCurvature = {0.002};
    const CreasePattern pattern(spec, 32);
    const BoundaryLoop& loop = pattern.loop();
    EXPECT_EQ(loop.points.size(), 1u + 31u + 1u + 31u + 1u + 31u);
    // C+ is C− turned by 2π/N and both ends lie on the arc about the apex.
    const Eigen::Vector2d cMinus = loop.points[loop.cornerMinus];
    const Eigen::Vector2d cPlus = loop.points[loop.cornerPlus];
    EXPECT_NEAR(cMinus.norm(), cPlus.norm(), 1e-9);
    EXPECT_NEAR(std::atan2(cPlus.y(), cPlus.x()) - std::atan2(cMinus.y(), cMinus.x()),
                2.0 * std::numbers::pi / 5.0, 1e-12);
    EXPECT_NEAR(pattern.creaseEnd().norm(), cMinus.norm(), 1e-9);
    EXPECT_GT(pattern.creaseLength(), 0.0);
}

// castRay skips runs of outline edges by their bounding boxes; it must find exactly the hit that
// testing every edge finds (MATH.md §3.4), from inside, from the outline and from outside.
TEST(CreasePattern, RayCastingFindsTheSameHitAsTestingEveryEdge) {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = 5;
    spec.boundaryCurvature = 0.003;
    spec.rim = RimShape::Arc;
    spec.creaseCurvature = {0.002};
    const CreasePattern pattern(spec, 64);
    const BoundaryLoop& loop = pattern.loop();
    const auto count = static_cast<int>(loop.points.size());
    ASSERT_GT(count, 150);
    auto everyEdge = [&](const Eigen::Vector2d& origin, const Eigen::Vector2d& direction) {
        std::optional<RayHit> best;
        for (int k = 0; k < count; ++k) {
            const Eigen::Vector2d a = loop.points[k];
            const Eigen::Vector2d e = loop.points[(k + 1) % count] - a;
            const double det = direction.x() * e.y() - direction.y() * e.x();
            if (std::abs(det) < 1e-15) {
                continue;
            }
            const Eigen::Vector2d w = a - origin;
            const double t = (w.x() * e.y() - w.y() * e.x()) / det;
            const double s = (w.x() * direction.y() - w.y() * direction.x()) / det;
            if (t > 1e-7 && s >= -1e-12 && s <= 1.0 + 1e-12 && (!best || t < best->distance)) {
                best = RayHit{t, loop.edgeLabels[k],
                              loop.sigma[k] + std::clamp(s, 0.0, 1.0) * e.norm(), k};
            }
        }
        return best;
    };
    std::uint64_t state = 12345;  // a fixed linear congruential sequence: reproducible
    auto uniform = [&state] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    const double radius = loop.points[loop.cornerMinus].norm();
    int hits = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Eigen::Vector2d origin;
        if (trial % 4 == 3) {
            origin = loop.points[trial % count];  // on the outline, as the crease ends are
        } else {
            origin = Eigen::Vector2d(uniform() * 1.2 * radius, (uniform() - 0.5) * radius);
        }
        const double angle = 2.0 * std::numbers::pi * uniform();
        const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
        const std::optional<RayHit> fast = pattern.castRay(origin, direction);
        const std::optional<RayHit> slow = everyEdge(origin, direction);
        ASSERT_EQ(fast.has_value(), slow.has_value()) << trial;
        if (fast) {
            ++hits;
            ASSERT_NEAR(fast->distance, slow->distance, 1e-12 * (1.0 + slow->distance)) << trial;
            ASSERT_EQ(fast->edge, slow->edge) << trial;
            ASSERT_EQ(fast->label, slow->label) << trial;
            ASSERT_NEAR(fast->sigma, slow->sigma, 1e-12 * loop.perimeter) << trial;
        }
    }
    EXPECT_GT(hits, 10000);
}

// Five segments, an arc rim and straight (0) or curved boundary creases: a curved outline has
// ~200 edges in many runs, a straight one a single run.
CreasePattern arcRimPattern(double boundaryCurvature) {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = 5;
    spec.boundaryCurvature = boundaryCurvature;
    spec.rim = RimShape::Arc;
    spec.creaseCurvature = {0.002};
    return CreasePattern(spec, 64);
}

// Portable uniform draws in [0, 1) (a 64-bit LCG): the same points on every compiler.
class UniformDraws {
public:
    explicit UniformDraws(std::uint64_t seed) : m_state(seed) {}
    double operator()() {
        m_state = m_state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(m_state >> 11) / 9007199254740992.0;
    }

private:
    std::uint64_t m_state;
};

// nearestOutlinePart skips runs of outline edges by their bounding boxes too; it must name the
// part of the first nearest edge, as testing every edge in order does: for points inside and
// outside, on the outline (edge midpoints, as segmentEdges asks) and at its corners.
TEST(CreasePattern, TheNearestOutlinePartIsTheOneTestingEveryEdgeFinds) {
    for (const double boundaryCurvature : {0.0, 0.003, -0.002}) {
        const CreasePattern pattern = arcRimPattern(boundaryCurvature);
        const BoundaryLoop& loop = pattern.loop();
        const auto count = loop.points.size();
        auto everyEdge = [&](const Eigen::Vector2d& point) {
            double best = std::numeric_limits<double>::infinity();
            LoopLabel label = LoopLabel::Edge;
            for (std::size_t k = 0; k < count; ++k) {
                const Eigen::Vector2d& a = loop.points[k];
                const Eigen::Vector2d e = loop.points[(k + 1) % count] - a;
                const double t = std::clamp((point - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
                const double distance = (a + t * e - point).squaredNorm();
                if (distance < best) {
                    best = distance;
                    label = loop.edgeLabels[k];
                }
            }
            return label;
        };
        UniformDraws uniform(4242);
        const double radius = loop.points[loop.cornerMinus].norm();
        for (int trial = 0; trial < 20000; ++trial) {
            Eigen::Vector2d point;
            const std::size_t k = static_cast<std::size_t>(trial) % count;
            switch (trial % 3) {
                case 0:
                    point = 0.5 * (loop.points[k] + loop.points[(k + 1) % count]);
                    break;
                case 1:
                    point = loop.points[k];
                    break;
                default:
                    point = Eigen::Vector2d(uniform() * 1.3 * radius - 0.1 * radius,
                                            (uniform() - 0.5) * 1.2 * radius);
            }
            ASSERT_EQ(pattern.nearestOutlinePart(point), everyEdge(point))
                << "k2D " << boundaryCurvature << ", trial " << trial;
        }
    }
}

// contains() skips the runs of edges whose boxes cannot hold a crossing: the same answer as the
// crossing test over every edge, for points on and next to the outline's vertices and edges and
// anywhere around it, on straight and curved outlines.
TEST(CreasePattern, ContainmentIsTheCrossingTestOverEveryEdge) {
    for (const double boundaryCurvature : {0.0, 0.003, -0.002}) {
        const CreasePattern pattern = arcRimPattern(boundaryCurvature);
        const BoundaryLoop& loop = pattern.loop();
        const auto count = loop.points.size();
        auto everyEdge = [&](const Eigen::Vector2d& point) {
            bool inside = false;
            for (std::size_t k = 0, previous = count - 1; k < count; previous = k++) {
                const Eigen::Vector2d& a = loop.points[k];
                const Eigen::Vector2d& b = loop.points[previous];
                if ((a.y() > point.y()) != (b.y() > point.y())) {
                    const double x =
                        a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
                    if (point.x() < x) {
                        inside = !inside;
                    }
                }
            }
            return inside;
        };
        UniformDraws uniform(99);
        const double radius = loop.points[loop.cornerMinus].norm();
        int insideCount = 0;
        for (int trial = 0; trial < 30000; ++trial) {
            const std::size_t k = static_cast<std::size_t>(trial) % count;
            const Eigen::Vector2d nudge(1e-9 * (uniform() - 0.5), 1e-9 * (uniform() - 0.5));
            Eigen::Vector2d point;
            switch (trial % 4) {
                case 0:
                    point = 0.5 * (loop.points[k] + loop.points[(k + 1) % count]) + nudge;
                    break;
                case 1:
                    point = loop.points[k];
                    break;
                case 2:
                    point = loop.points[k] + nudge;
                    break;
                default:
                    point = Eigen::Vector2d(uniform() * 1.3 * radius - 0.1 * radius,
                                            (uniform() - 0.5) * 1.2 * radius);
            }
            const bool expected = everyEdge(point);
            insideCount += expected ? 1 : 0;
            ASSERT_EQ(pattern.contains(point), expected)
                << "k2D " << boundaryCurvature << ", trial " << trial;
        }
        EXPECT_GT(insideCount, 3000);  // both answers were asked for
        EXPECT_LT(insideCount, 27000);
    }
}

TEST(CreasePattern, RejectsInvalidInputWithClearMessages) {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = 2;
    EXPECT_THROW(CreasePattern{spec}, InvalidInputError);
    spec = test::creaseA();
    spec.boundaryLength = 0.0;
    EXPECT_THROW(CreasePattern{spec}, InvalidInputError);
    spec = test::creaseA();
    spec.boundaryLength = std::nan("");
    EXPECT_THROW(CreasePattern{spec}, InvalidInputError);
    spec = test::creaseA();
    spec.creaseCurvature = {std::numeric_limits<double>::infinity()};
    EXPECT_THROW(CreasePattern{spec}, InvalidInputError);
    spec = test::creaseA();
    spec.creaseStartAngle = 0.6;  // outside ±30°
    try {
        CreasePattern pattern(spec);
        FAIL() << "expected an error";
    } catch (const InvalidInputError& error) {
        EXPECT_NE(std::string(error.what()).find("start angle"), std::string::npos);
    }
    spec = test::creaseA();
    spec.creaseCurvature = {0.02};  // turns into B+ long before the rim
    EXPECT_THROW(CreasePattern{spec}, GeometryError);
}

}  // namespace
}  // namespace rotafold
