// The sheet mesh (MATH.md §8): the constrained Delaunay triangulation on seeded random inputs, and
// the sheet over the seeded design corpus and the bundled examples — one disc-shaped sheet,
// conforming to every crease, isometric away from the seam to 1e-3 mm, the seam error half the
// material gap, and a thickened sheet a closed, edge-manifold solid.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "core/test_support.h"
#include "rotafold/constrained_delaunay.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/export_frames.h"
#include "rotafold/gap.h"
#include "rotafold/project_file.h"
#include "rotafold/sheet_mesh.h"

namespace rotafold {
namespace {

double signedArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

std::set<std::pair<int, int>> edgeSet(const std::vector<Eigen::Vector3i>& triangles) {
    std::set<std::pair<int, int>> edges;
    for (const Eigen::Vector3i& t : triangles) {
        for (int i = 0; i < 3; ++i) {
            edges.emplace(std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3]));
        }
    }
    return edges;
}

// === The triangulation ======================================================================

TEST(ConstrainedDelaunay, SeededRandomPointsWithAConstrainedPolylineGiveAValidTriangulation) {
    std::mt19937_64 random(20261218);
    std::uniform_real_distribution<double> coordinate(-100.0, 100.0);
    for (int trial = 0; trial < 12; ++trial) {
        std::vector<Eigen::Vector2d> points;
        // A constrained zigzag across the square (no crossings), then random points kept away
        // from it.
        std::vector<std::array<int, 2>> constraints;
        const int zigzag = 20;
        for (int k = 0; k <= zigzag; ++k) {
            points.emplace_back(-90.0 + 180.0 * k / zigzag, k % 2 ? 25.0 : -25.0);
            if (k > 0) {
                constraints.push_back({k - 1, k});
            }
        }
        while (points.size() < 400) {
            const Eigen::Vector2d p(coordinate(random), coordinate(random));
            bool clear = true;
            for (const auto& [a, b] : constraints) {
                const Eigen::Vector2d ab = points[b] - points[a];
                const double t = std::clamp((p - points[a]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
                clear = clear && (p - points[a] - t * ab).norm() > 0.5;
            }
            if (clear) {
                points.push_back(p);
            }
        }
        const std::vector<Eigen::Vector3i> triangles = constrainedDelaunay(points, constraints);
        // Every triangle counter-clockwise; together they tile the convex hull (Euler: a
        // triangulation of n points with h on the hull has 2n − h − 2 triangles).
        double area = 0.0;
        for (const Eigen::Vector3i& t : triangles) {
            const double a = signedArea(points[t[0]], points[t[1]], points[t[2]]);
            ASSERT_GT(a, 0.0) << "trial " << trial;
            area += a;
        }
        std::vector<Eigen::Vector2d> sorted = points;
        std::sort(sorted.begin(), sorted.end(), [](const auto& p, const auto& q) {
            return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
        });
        std::vector<Eigen::Vector2d> hull;  // Andrew's monotone chain
        for (int pass = 0; pass < 2; ++pass) {
            const std::size_t start = hull.size();
            for (const Eigen::Vector2d& p : sorted) {
                while (hull.size() >= start + 2 &&
                       signedArea(hull[hull.size() - 2], hull.back(), p) <= 0.0) {
                    hull.pop_back();
                }
                hull.push_back(p);
            }
            hull.pop_back();
            std::reverse(sorted.begin(), sorted.end());
        }
        double hullArea = 0.0;
        for (std::size_t k = 1; k + 1 < hull.size(); ++k) {
            hullArea += signedArea(hull[0], hull[k], hull[k + 1]);
        }
        // Slivers along the hull may stay with the enclosing triangle that is removed (the
        // sheet constrains its whole outline, so none of its triangles is among them).
        EXPECT_LE(area, hullArea * (1.0 + 1e-12)) << "trial " << trial;
        EXPECT_GT(area, 0.99 * hullArea) << "trial " << trial;
        EXPECT_LE(triangles.size(), 2 * points.size() - hull.size() - 2) << "trial " << trial;
        // Every constraint is an edge; every other edge is locally Delaunay.
        const std::set<std::pair<int, int>> edges = edgeSet(triangles);
        std::set<std::pair<int, int>> constrained;
        for (const auto& [a, b] : constraints) {
            EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << "trial " << trial;
            constrained.emplace(std::min(a, b), std::max(a, b));
        }
        std::map<std::pair<int, int>, std::vector<int>> opposite;
        for (const Eigen::Vector3i& t : triangles) {
            for (int i = 0; i < 3; ++i) {
                const int a = t[(i + 1) % 3], b = t[(i + 2) % 3];
                opposite[{std::min(a, b), std::max(a, b)}].push_back(t[i]);
            }
        }
        int notDelaunay = 0;
        for (const auto& [edge, across] : opposite) {
            if (across.size() != 2 || constrained.count(edge)) {
                continue;
            }
            // d inside the circle through a, b, c (counter-clockwise) breaks Delaunay.
            const Eigen::Vector2d& a = points[edge.first];
            const Eigen::Vector2d& b = points[edge.second];
            Eigen::Vector2d c = points[across[0]];
            const Eigen::Vector2d& d = points[across[1]];
            Eigen::Vector2d p = a, q = b;
            if (signedArea(p, q, c) < 0.0) {
                std::swap(p, q);
            }
            Eigen::Matrix3d m;
            m << p.x() - d.x(), p.y() - d.y(), (p - d).squaredNorm(), q.x() - d.x(), q.y() - d.y(),
                (q - d).squaredNorm(), c.x() - d.x(), c.y() - d.y(), (c - d).squaredNorm();
            notDelaunay += m.determinant() > 1e-6 ? 1 : 0;
        }
        EXPECT_EQ(notDelaunay, 0) << "trial " << trial;
    }
}

TEST(ConstrainedDelaunay, RefusesTooFewOrCoincidentPointsAndCrossingConstraints) {
    EXPECT_THROW(constrainedDelaunay({{0, 0}, {1, 0}}, {}), InvalidInputError);
    EXPECT_THROW(constrainedDelaunay({{0, 0}, {1, 0}, {0, 1}, {0, 0}}, {}), InvalidInputError);
    EXPECT_THROW(constrainedDelaunay({{0, 0}, {1, 0}, {0, 1}}, {{0, 3}}), InvalidInputError);
    // The two diagonals of a square cross.
    EXPECT_THROW(constrainedDelaunay({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 2}, {1, 3}}),
                 GeometryError);
    // A constraint through another point.
    EXPECT_THROW(constrainedDelaunay({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {1, -1}}, {{0, 1}}),
                 GeometryError);
}

// === The sheet ==============================================================================

struct SheetCase {
    std::string name;
    Project project;
    std::vector<ExportedFrame> frames;
};

// Designs the sheet mesh was not tuned on: the seeded corpus (naive final key frames, N 4 … 16,
// straight and arc rims, curved boundary creases), at the flat frame, the middle and the end, and
// the bundled sphere's motion at a few frames.
const std::vector<SheetCase>& sheetCases() {
    static const std::vector<SheetCase> cases = [] {
        std::vector<SheetCase> result;
        DesignCorpusOptions corpusOptions;
        corpusOptions.seed = 22;
        corpusOptions.count = 6;
        for (const CorpusDesign& design : makeDesignCorpus(corpusOptions)) {
            ExportOptions options;
            options.sampling = design.project.exportSampling;
            options.frames = {0, design.project.motion.frameCount / 2,
                              design.project.motion.frameCount - 1};
            result.push_back(
                {design.name, design.project, collectExportFrames(design.project, options)});
        }
        const Project sphere = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
        ExportOptions options;
        options.sampling = sphere.exportSampling;
        options.frames = {0, 30, 60, 90, sphere.motion.frameCount - 1};
        result.push_back({"origami-sphere-6", sphere, collectExportFrames(sphere, options)});
        return result;
    }();
    return cases;
}

SheetTriangulation sheetFor(const SheetCase& c, const SheetMeshOptions& options = {}) {
    std::vector<const SegmentShape*> shapes;
    for (const ExportedFrame& frame : c.frames) {
        shapes.push_back(&frame.shape);
    }
    return sheetMeshForFrames(makeBuilder(c.project, c.project.exportSampling), options, shapes);
}

TEST(SheetMesh, IsOneDiscThatTilesThePaperAndConformsToEveryCrease) {
    for (const SheetCase& c : sheetCases()) {
        SCOPED_TRACE(c.name);
        const SegmentBuilder builder = makeBuilder(c.project, c.project.exportSampling);
        const SheetTriangulation sheet = sheetFor(c);
        const int segments = c.project.pattern.segmentCount;
        // Counter-clockwise triangles covering N segments' area.
        double area = 0.0;
        for (const Eigen::Vector3i& t : sheet.triangles) {
            const double a = signedArea(sheet.flat[t[0]], sheet.flat[t[1]], sheet.flat[t[2]]);
            ASSERT_GT(a, 0.0);
            area += a;
        }
        const BoundaryLoop& loop = builder.pattern().loop();
        double segmentArea = 0.0;
        for (std::size_t k = 0; k < loop.points.size(); ++k) {
            segmentArea += signedArea(Eigen::Vector2d::Zero(), loop.points[k],
                                      loop.points[(k + 1) % loop.points.size()]);
        }
        // The rim's chords cut the outline polyline's corners (an arc rim) by a little.
        EXPECT_NEAR(area, segments * segmentArea, 2e-4 * segments * segmentArea);
        // One sheet: edge-manifold, its border only the paper's edge, a disc (V − E + F = 1).
        const int vertices = sheet.vertexCount();
        const auto edges = static_cast<int>(sheet.edges.size());
        const auto faces = static_cast<int>(sheet.triangles.size());
        EXPECT_EQ(vertices - edges + faces, 1);
        const MeshTopologyReport topology = meshTopology(sheet.triangles);
        EXPECT_EQ(topology.nonManifoldEdges, 0);
        EXPECT_EQ(topology.misorientedEdges, 0);
        int paperEdges = 0, central = 0, boundary = 0;
        for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
            const EdgeKind kind = sheet.edgeKinds[e];
            paperEdges += kind == EdgeKind::PaperEdge ? 1 : 0;
            central += kind == EdgeKind::CentralCrease ? 1 : 0;
            boundary += kind == EdgeKind::BoundaryCrease ? 1 : 0;
            EXPECT_EQ(sheet.edgeTriangles[e][1] < 0, kind == EdgeKind::PaperEdge);
        }
        EXPECT_EQ(topology.boundaryEdges, paperEdges);
        // The creases are chains of edges: N central creases from the apex to the rim along the
        // flat crease, N boundary creases of K pieces each (one vertex per point: shared).
        const auto seamPieces = static_cast<int>(sheet.seamArcLength.size());
        EXPECT_EQ(boundary, segments * seamPieces);
        int creaseVertices = 0;
        for (const auto& vertex : sheet.segmentVertices) {
            creaseVertices += vertex.kind == SheetVertexKind::Crease ? 1 : 0;
        }
        EXPECT_EQ(central, segments * creaseVertices);
        const FlatCrease& crease = builder.flatCrease();
        double offCrease = 0.0;
        for (int v = 0; v < vertices; ++v) {
            if (sheet.vertexKind[v] != SheetVertexKind::Crease) {
                continue;
            }
            const Eigen::Vector2d p =
                Eigen::Rotation2Dd(-builder.pattern().segmentAngle() * sheet.vertexSegment[v]) *
                sheet.flat[v];
            double nearest = 1e300;
            for (std::size_t i = 0; i + 1 < crease.position.size(); ++i) {
                const Eigen::Vector2d ab = crease.position[i + 1] - crease.position[i];
                const double t =
                    std::clamp((p - crease.position[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
                nearest = std::min(nearest, (p - crease.position[i] - t * ab).norm());
            }
            offCrease = std::max(offCrease, nearest);
        }
        EXPECT_LT(offCrease, 1e-9);
        // Seam vertices lie on both neighbours' boundary creases, B+ of their segment: on the
        // outline polyline that the ruling-aligned mesh has there (a curved boundary's chords,
        // within their sagitta of the arc).
        const double k2d = std::abs(c.project.pattern.boundaryCurvature);
        const double piece =
            c.project.pattern.boundaryLength / (k2d > 0.0 ? builder.pattern().curveSegments() : 1);
        const double sagitta = piece * piece * k2d / 8.0;
        for (int k = 0; k < segments; ++k) {
            for (int j = 1; j <= seamPieces; ++j) {
                const Eigen::Vector2d p =
                    Eigen::Rotation2Dd(-builder.pattern().segmentAngle() * k) *
                    sheet.flat[sheet.seamVertex(k, j)];
                const double u = sheet.seamArcLength[j - 1];
                EXPECT_LT((p - builder.pattern().boundaryPoint(u, true)).norm(),
                          1.01 * sagitta + 1e-9);
                if (j < seamPieces) {  // the last is the corner C+, on the rim too
                    EXPECT_EQ(builder.pattern().nearestOutlinePart(p), LoopLabel::LeftBoundary);
                }
            }
        }
    }
}

TEST(SheetMesh, EveryFrameIsIsometricAwayFromTheSeamAndTheSeamErrorIsHalfTheMaterialGap) {
    for (const SheetCase& c : sheetCases()) {
        SCOPED_TRACE(c.name);
        const SheetTriangulation sheet = sheetFor(c);
        EXPECT_LE(sheet.refinedIsometryError, 1e-3);
        const int segments = c.project.pattern.segmentCount;
        const auto seamPieces = static_cast<int>(sheet.seamArcLength.size());
        for (const ExportedFrame& frame : c.frames) {
            SCOPED_TRACE("frame " + std::to_string(frame.frame));
            const SheetPlacement placement = placeSheet(sheet, frame.shape, frame.pose);
            EXPECT_LE(sheetIsometryError(sheet, placement, true), 1e-3);
            EXPECT_EQ(placement.outsideDistance, 0.0);
            // The gap module's material gap at the same K + 1 points (u_0 = 0 is the apex,
            // which N segments share, not two).
            const GapMetrics gap = measureGap(frame.shape, frame.pose, segments, seamPieces + 1,
                                              GapDefinition::Material);
            double halfGap = 0.0;
            for (int k = 1; k <= seamPieces; ++k) {
                halfGap = std::max(halfGap, 0.5 * gap.distance[k]);
            }
            EXPECT_NEAR(placement.seamError, halfGap, 1e-6);
            // Each seam vertex halfway between its two segments' copies of the paper there.
            const Eigen::Isometry3d own = segmentCopyTransform(frame.pose, 0, segments);
            const Eigen::Isometry3d next = segmentCopyTransform(frame.pose, 1, segments);
            for (int j = 1; j <= seamPieces; ++j) {
                const double u = sheet.seamArcLength[j - 1];
                const Eigen::Vector3d a = own * frame.shape.leftBoundary.pointAt(u);
                const Eigen::Vector3d b = next * frame.shape.rightBoundary.pointAt(u);
                const Eigen::Vector3d& v = placement.vertices[sheet.seamVertex(0, j)];
                EXPECT_NEAR((v - a).norm(), 0.5 * (a - b).norm(), 1e-9);
                EXPECT_NEAR((v - b).norm(), 0.5 * (a - b).norm(), 1e-9);
            }
            // The flat frame gives the flat sheet back, as far as the segment's own mesh does
            // (its 3D flat state is integrated in SE(3), its flat pattern in the plane); a seam
            // vertex of a curved boundary crease to 1e-5 mm (BoundaryCrease::pointAt interpolates
            // between ruling ends, across the outline polyline's corners).
            if (frame.frame == 0) {
                double ownFlatError = 0.0;
                for (std::size_t v = 0; v < frame.shape.vertices2d.size(); ++v) {
                    const Eigen::Vector3d flat(frame.shape.vertices2d[v].x(),
                                               frame.shape.vertices2d[v].y(), 0.0);
                    ownFlatError =
                        std::max(ownFlatError, (frame.shape.vertices3d[v] - flat).norm());
                }
                // (Its pose is the optimiser's, within ~1e-8 of the identity.)
                const double angle = 2.0 * std::numbers::pi / segments;
                for (int v = 1; v < sheet.vertexCount(); ++v) {
                    const int k = sheet.vertexSegment[v];
                    const Eigen::Vector2d local = Eigen::Rotation2Dd(-angle * k) * sheet.flat[v];
                    const Eigen::Vector3d expected = segmentCopyTransform(frame.pose, k, segments) *
                                                     Eigen::Vector3d(local.x(), local.y(), 0.0);
                    ASSERT_LT(
                        (placement.vertices[v] - expected).norm(),
                        sheet.vertexKind[v] == SheetVertexKind::Seam ? 1e-5 : ownFlatError + 1e-9)
                        << "vertex " << v << " kind " << static_cast<int>(sheet.vertexKind[v]);
                }
            }
        }
    }
}

TEST(SheetMesh, RefinesWhereTheFramesBendThePaperAndTheFinerMeshMeetsATighterTolerance) {
    const SheetCase& sphere = sheetCases().back();
    SheetMeshOptions coarse;
    coarse.maxRefinement = 0;
    const SheetTriangulation unrefined = sheetFor(sphere, coarse);
    EXPECT_GT(unrefined.refinedIsometryError, 1e-3);  // 4 mm chords on the folded sphere
    const SheetTriangulation refined = sheetFor(sphere);
    EXPECT_LE(refined.refinedIsometryError, 1e-3);
    EXPECT_GT(refined.sizing.maxLevel(), 0);
    EXPECT_GT(refined.vertexCount(), unrefined.vertexCount());
    SheetMeshOptions tight;
    tight.isometryTolerance = 3e-4;
    const SheetTriangulation tighter = sheetFor(sphere, tight);
    EXPECT_LE(tighter.refinedIsometryError, 3e-4);
    EXPECT_GT(tighter.vertexCount(), refined.vertexCount());
}

TEST(SheetMesh, ThickenedItIsAClosedEdgeManifoldSolidOfTheSheetsVolume) {
    for (const SheetCase& c : sheetCases()) {
        SCOPED_TRACE(c.name);
        const SheetTriangulation sheet = sheetFor(c);
        for (const ExportedFrame& frame : c.frames) {
            const SheetPlacement placement = placeSheet(sheet, frame.shape, frame.pose);
            const double thickness = 0.3;
            const SolidMesh solid = thickenSheet(sheet, placement, thickness);
            const MeshTopologyReport topology = meshTopology(solid.triangles);
            EXPECT_TRUE(topology.closedManifold())
                << "frame " << frame.frame << ": " << topology.boundaryEdges << " border, "
                << topology.nonManifoldEdges << " non-manifold, " << topology.misorientedEdges
                << " misoriented edges";
            // Outward: a positive volume, the paper's area times its thickness (the offset
            // grows where the sheet is creased, so a little more).
            double volume = 0.0, area = 0.0;
            for (const Eigen::Vector3i& t : solid.triangles) {
                volume +=
                    solid.vertices[t[0]].dot(solid.vertices[t[1]].cross(solid.vertices[t[2]])) /
                    6.0;
            }
            for (const Eigen::Vector3i& t : sheet.triangles) {
                area += signedArea(sheet.flat[t[0]], sheet.flat[t[1]], sheet.flat[t[2]]);
            }
            EXPECT_GT(volume, 0.97 * area * thickness) << "frame " << frame.frame;
            // Where the seam stays open (the corpus' naive final poses open it by centimetres),
            // closing it crumples the sheet along it and the layers spread there.
            if (placement.seamError < 1.0) {
                EXPECT_LT(volume, 1.10 * area * thickness) << "frame " << frame.frame;
            }
        }
    }
}

TEST(SheetMesh, RefusesBadOptions) {
    const SheetCase& c = sheetCases().front();
    const SegmentBuilder builder = makeBuilder(c.project, c.project.exportSampling);
    for (const double length : {0.0, 0.1, -4.0, 1e9, std::nan("")}) {
        SheetMeshOptions options;
        options.edgeLength = length;
        EXPECT_THROW(triangulateSheet(builder, options), InvalidInputError) << length;
    }
    SheetMeshOptions options;
    options.creaseEdgeLength = 8.0;  // above the edge length
    EXPECT_THROW(triangulateSheet(builder, options), InvalidInputError);
    options = {};
    options.isometryTolerance = 0.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.maxRefinement = 7;
    EXPECT_THROW(options.validate(), InvalidInputError);
    const SheetTriangulation sheet = triangulateSheet(builder, {});
    const SheetPlacement placement = placeSheet(sheet, c.frames.back().shape, c.frames.back().pose);
    EXPECT_THROW(thickenSheet(sheet, placement, 0.0), InvalidInputError);
    EXPECT_THROW(thickenSheet(sheet, placement, -1.0), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
