// Curved boundary creases (k2D ≠ 0) and a circular rim: outline corners inside faces (§3.6).
#include <gtest/gtest.h>

#include "core/test_support.h"
#include "rotafold/gap.h"
#include "rotafold/metrics.h"

namespace rotafold {
namespace {

using test::kDeg;

CreasePatternSpec lampShade() {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = 5;
    spec.boundaryCurvature = 0.002;
    spec.rim = RimShape::Arc;
    spec.creaseStartAngle = 0.0;
    spec.creaseCurvature = {0.003};
    return spec;
}

double maxFlatDeviation(const SegmentShape& shape) {
    double worst = 0.0;
    for (std::size_t v = 0; v < shape.vertices2d.size(); ++v) {
        worst =
            std::max(worst, (shape.vertices3d[v] -
                             Eigen::Vector3d(shape.vertices2d[v].x(), shape.vertices2d[v].y(), 0.0))
                                .norm());
    }
    return worst;
}

TEST(CurvedPattern, FlatStateTilesTheDisk) {
    const SegmentBuilder builder = test::builderFor(lampShade(), 81);
    const SegmentShape flat = builder.build(FoldParameters{});
    EXPECT_LT(maxFlatDeviation(flat), 1e-8);
    EXPECT_LT(measureGap(flat, SegmentPose{}, 5, 100).max, 1e-9);
    // Every corner of the outline is a mesh vertex of exactly one face.
    int corners = 0;
    for (VertexKind kind : flat.vertexKinds) {
        corners += kind == VertexKind::Corner ? 1 : 0;
    }
    EXPECT_EQ(corners, static_cast<int>(builder.pattern().loop().points.size()) - 1);
    // The faces cover the segment: their flat areas add up to the outline's.
    double area = 0.0;
    for (const Face& face : flat.faces) {
        for (std::size_t k = 0; k < static_cast<std::size_t>(face.vertexCount); ++k) {
            const Eigen::Vector2d& a = flat.vertices2d[flat.vertices(face)[k]];
            const Eigen::Vector2d& b = flat.vertices2d[flat.vertices(
                face)[(k + 1) % static_cast<std::size_t>(face.vertexCount)]];
            area += 0.5 * (a.x() * b.y() - a.y() * b.x());
        }
    }
    double outline = 0.0;
    const auto& points = builder.pattern().loop().points;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector2d& a = points[k];
        const Eigen::Vector2d& b = points[(k + 1) % points.size()];
        outline += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    EXPECT_NEAR(area, outline, 1e-6 * outline);
}

TEST(CurvedPattern, FoldedStateIsDevelopable) {
    const SegmentShape folded =
        test::builderFor(lampShade(), 81).build(test::constantFold(70, 0.0));
    const SegmentMetrics metrics = measureSegment(folded);
    EXPECT_TRUE(metrics.valid());
    EXPECT_LT(metrics.flatnessMax, 1e-10);  // τ = α' = 0: both sides are cones
    EXPECT_LT(metrics.isometryMax, 1e-4);
    EXPECT_LT(metrics.angleSumErrorMax, 1e-9);
    EXPECT_GT(folded.leftBoundary.points.size(), 60u);  // the curved B+ has all its corners
    EXPECT_GT(folded.rightBoundary.points.size(), 60u);
    for (const Eigen::Vector3d& v : folded.vertices3d) {
        EXPECT_TRUE(v.allFinite());
    }
    // Boundary creases keep their flat length in 3D (they lie in planar faces between rulings).
    auto length = [](const BoundaryCrease& crease) {
        double total = 0.0;
        for (std::size_t k = 0; k + 1 < crease.points.size(); ++k) {
            total += (crease.points[k + 1] - crease.points[k]).norm();
        }
        return total;
    };
    EXPECT_NEAR(length(folded.leftBoundary), folded.leftBoundary.arcLength.back(), 1e-3);
    EXPECT_NEAR(length(folded.rightBoundary), folded.rightBoundary.arcLength.back(), 1e-3);
}

}  // namespace
}  // namespace rotafold
