// Self-collision: the exact triangle test, the symmetry reduction against brute force over all
// copies, constructed collisions, the bundled example's key frames, degenerate inputs.
#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <set>

#include "core/test_support.h"
#include "rotafold/collision.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

using test::kDeg;
using Tri = Eigen::Vector3d[3];

// Independent of the interval test: a non-coplanar pair intersects iff an edge of one passes
// through the other (segment–triangle test by barycentric coordinates).
bool edgePierces(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Tri& t) {
    const Eigen::Vector3d normal = (t[1] - t[0]).cross(t[2] - t[0]);
    const double dp = normal.dot(p - t[0]), dq = normal.dot(q - t[0]);
    if (dp * dq >= 0.0) {
        return false;
    }
    const Eigen::Vector3d x = p + dp / (dp - dq) * (q - p);
    for (int k = 0; k < 3; ++k) {
        if (normal.dot((t[(k + 1) % 3] - t[k]).cross(x - t[k])) < 0.0) {
            return false;
        }
    }
    return true;
}

bool bruteIntersect(const Tri& a, const Tri& b) {
    for (int k = 0; k < 3; ++k) {
        if (edgePierces(a[k], a[(k + 1) % 3], b) || edgePierces(b[k], b[(k + 1) % 3], a)) {
            return true;
        }
    }
    return false;
}

TEST(TriangleIntersection, CrossingTouchingDisjointCoplanar) {
    const Tri base = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
    double depth = -1;
    Eigen::Vector3d point;
    bool coplanar = true;
    // A vertical triangle poking 0.5 mm below the base and 4 mm above it.
    const Tri pierce = {{2, 2, -0.5}, {3, 2, 4}, {2, 3, 4}};
    ASSERT_TRUE(trianglesIntersect(base, pierce, &depth, &point, &coplanar));
    EXPECT_FALSE(coplanar);
    EXPECT_NEAR(depth, 0.5, 1e-12);
    EXPECT_NEAR(point.z(), 0.0, 1e-12);
    EXPECT_TRUE(bruteIntersect(base, pierce));
    // Resting on the plane at a vertex, or lying beside the base: no collision.
    const Tri resting = {{2, 2, 0}, {3, 2, 4}, {2, 3, 4}};
    EXPECT_FALSE(trianglesIntersect(base, resting, &depth, &point));
    const Tri beside = {{11, 0, -1}, {12, 0, 1}, {11, 1, 1}};
    EXPECT_FALSE(trianglesIntersect(base, beside, &depth, &point));
    const Tri above = {{0, 0, 1}, {10, 0, 1}, {0, 10, 2}};
    EXPECT_FALSE(trianglesIntersect(base, above, &depth, &point));
    // Sharing an edge (a fold): touching only.
    const Tri folded = {{0, 0, 0}, {10, 0, 0}, {0, 5, 5}};
    EXPECT_FALSE(trianglesIntersect(base, folded, &depth, &point));
    // Coplanar: overlapping interiors are reported (depth 0), a shared edge is not.
    const Tri overlapping = {{1, 1, 0}, {8, 1, 0}, {1, 8, 0}};
    ASSERT_TRUE(trianglesIntersect(base, overlapping, &depth, &point, &coplanar));
    EXPECT_TRUE(coplanar);
    EXPECT_EQ(depth, 0.0);
    const Tri neighbour = {{10, 0, 0}, {0, 10, 0}, {10, 10, 0}};
    EXPECT_FALSE(trianglesIntersect(base, neighbour, &depth, &point));
    // A zero-area triangle pierces nothing.
    const Tri needle = {{1, 1, -1}, {1, 1, 1}, {1, 1, 1}};
    EXPECT_FALSE(trianglesIntersect(base, needle, &depth, &point));
}

TEST(TriangleIntersection, AgreesWithEdgePiercingOnRandomPairs) {
    std::mt19937 random(5);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    int agreeing = 0, hits = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Tri a, b;
        for (int k = 0; k < 3; ++k) {
            a[k] = Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
            b[k] = Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
        }
        const bool ours = trianglesIntersect(a, b, nullptr, nullptr);
        agreeing += ours == bruteIntersect(a, b);
        hits += ours;
    }
    EXPECT_EQ(agreeing, 20000);
    EXPECT_GT(hits, 1000);  // the sample exercises both answers
}

TEST(FlatTouch, SharedEdgeVertexAndGap) {
    using T2 = std::array<Eigen::Vector2d, 3>;
    const T2 a{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)};
    EXPECT_TRUE(flatTrianglesTouch(
        a, T2{Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1)}, 1e-9));
    EXPECT_TRUE(flatTrianglesTouch(
        a, T2{Eigen::Vector2d(1, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(2, 1)}, 1e-9));
    EXPECT_FALSE(flatTrianglesTouch(
        a, T2{Eigen::Vector2d(1.1, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(2, 1)}, 1e-9));
}

// All face pairs of all N copies, tested directly: what the symmetry reduction must reproduce.
std::set<std::tuple<int, int, int, int>> bruteForcePairs(const SegmentShape& shape,
                                                         const SegmentPose& pose, int n,
                                                         double contactTolerance = 1e-6) {
    const Triangulation triangulation = triangulate(shape);
    std::set<std::tuple<int, int, int, int>> pairs;  // (copy i, face, copy j, face), i<j or i==j
    const auto& tris = triangulation.triangles;
    for (int i = 0; i < n; ++i) {
        for (int j = i; j < n; ++j) {
            const Eigen::Isometry3d ti = segmentCopyTransform(pose, i, n);
            const Eigen::Isometry3d tj = segmentCopyTransform(pose, j, n);
            const Eigen::Matrix2d ri =
                rotationAboutZ(2 * std::numbers::pi * i / n).topLeftCorner<2, 2>();
            const Eigen::Matrix2d rj =
                rotationAboutZ(2 * std::numbers::pi * j / n).topLeftCorner<2, 2>();
            for (std::size_t s = 0; s < tris.size(); ++s) {
                for (std::size_t t = (i == j ? s + 1 : 0); t < tris.size(); ++t) {
                    Tri a, b;
                    std::array<Eigen::Vector2d, 3> fa, fb;
                    for (int k = 0; k < 3; ++k) {
                        a[k] = ti * shape.vertices3d[tris[s][k]];
                        b[k] = tj * shape.vertices3d[tris[t][k]];
                        fa[k] = ri * shape.vertices2d[tris[s][k]];
                        fb[k] = rj * shape.vertices2d[tris[t][k]];
                    }
                    double depth = 0;
                    bool coplanar = false;
                    if (trianglesIntersect(a, b, &depth, nullptr, &coplanar) &&
                        (coplanar || depth >= contactTolerance) &&
                        !flatTrianglesTouch(fa, fb, 1e-6)) {
                        int fs = triangulation.faceOfTriangle[s],
                            ft = triangulation.faceOfTriangle[t];
                        if (i == j && fs > ft) {
                            std::swap(fs, ft);
                        }
                        pairs.insert({i, fs, j, ft});
                    }
                }
            }
        }
    }
    return pairs;
}

class ExampleCollisions : public ::testing::Test {
protected:
    void SetUp() override { project = readProjectFile(ROTAFOLD_HANDMADE_SPHERE_FILE); }
    int frame(const std::string& name) const {
        for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
            if (project.keyFrames[k].name == name) {
                return static_cast<int>(k);
            }
        }
        return -1;
    }
    Project project;
};

TEST_F(ExampleCollisions, FlatAndDomeHaveNone) {
    for (const Sampling& sampling : {project.editSampling, project.exportSampling}) {
        const SegmentBuilder builder = makeBuilder(project, sampling);
        for (const char* name : {"flat", "dome"}) {
            const int k = frame(name);
            const CollisionReport report =
                findCollisions(buildKeyFrame(builder, project, k), project.keyFrames[k].pose, 6);
            EXPECT_TRUE(report.empty())
                << name << " n = " << sampling.creaseSamples << ": " << report.collisions.size()
                << " pairs, depth " << report.maxDepth;
            EXPECT_GT(report.triangleTests, 0);
        }
    }
}

// The closed fan of MATH.md §5.7 passes through itself: the boundary fold crosses ±180° near
// u = 68 mm (ρ_b −179.8° → +179.7°), and the inner parts of neighbouring fins, 20 mm from the
// axis, intersect by up to 0.45 mm. It is the reference state's geometry, not a detector
// artefact: the symmetry-reduced report equals a brute-force test of all copies.
TEST_F(ExampleCollisions, ClosedStateInterpenetratesAndSymmetryReductionIsExact) {
    const SegmentBuilder builder = makeBuilder(project, project.editSampling);
    const int k = frame("closed");
    const SegmentShape shape = buildKeyFrame(builder, project, k);
    const SegmentPose& pose = project.keyFrames[k].pose;
    const CollisionReport report = findCollisions(shape, pose, 6);
    ASSERT_FALSE(report.empty());
    EXPECT_GT(report.maxDepth, 0.3);
    EXPECT_LT(report.maxDepth, 0.6);
    const auto brute = bruteForcePairs(shape, pose, 6);
    EXPECT_EQ(report.modelPairCount, static_cast<int>(brute.size()));
    // Every reported pair is in the brute-force set (as copy 0 against copy `copy`).
    for (const FaceCollision& c : report.collisions) {
        const bool found = brute.count({0, c.faceA, c.copy, c.faceB}) > 0 ||
                           (c.copy == 0 && brute.count({0, c.faceB, 0, c.faceA}) > 0);
        EXPECT_TRUE(found) << c.faceA << " / copy " << c.copy << " face " << c.faceB;
    }
}

// The copies are tested side by side: the same report, pair for pair, on any thread count,
// for colliding and free key frames of the hand-made sphere at the export sampling.
TEST_F(ExampleCollisions, SameReportOnAnyThreadCount) {
    const SegmentBuilder builder = makeBuilder(project, project.exportSampling);
    int colliding = 0;
    for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
        const SegmentShape shape = buildKeyFrame(builder, project, static_cast<int>(k));
        const SegmentPose& pose = project.keyFrames[k].pose;
        CollisionOptions options;
        options.contactTolerance = 0.1;
        const CollisionReport one = findCollisions(shape, pose, 6, options, 1);
        colliding += one.empty() ? 0 : 1;
        for (const int threads : {2, 3}) {
            const CollisionReport many = findCollisions(shape, pose, 6, options, threads);
            ASSERT_EQ(many.collisions.size(), one.collisions.size()) << k << ", " << threads;
            for (std::size_t c = 0; c < one.collisions.size(); ++c) {
                EXPECT_EQ(many.collisions[c].faceA, one.collisions[c].faceA);
                EXPECT_EQ(many.collisions[c].copy, one.collisions[c].copy);
                EXPECT_EQ(many.collisions[c].faceB, one.collisions[c].faceB);
                EXPECT_EQ(many.collisions[c].depth, one.collisions[c].depth);
                EXPECT_EQ(many.collisions[c].point, one.collisions[c].point);
            }
            EXPECT_EQ(many.maxDepth, one.maxDepth);
            EXPECT_EQ(many.modelPairCount, one.modelPairCount);
            EXPECT_EQ(many.collidingFaces, one.collidingFaces);
            EXPECT_EQ(many.triangleTests, one.triangleTests);
        }
    }
    EXPECT_GT(colliding, 0);  // the closed state passes through itself
}

// collides() stops at the first colliding pair: the same verdict as a full report, on every key
// frame of the hand-made sphere at both samplings and contact tolerances, on 1 and 2 threads.
TEST_F(ExampleCollisions, CollidesAgreesWithTheFullReport) {
    int colliding = 0, free = 0;
    for (const Sampling& sampling : {project.editSampling, project.exportSampling}) {
        const SegmentBuilder builder = makeBuilder(project, sampling);
        for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
            const SegmentShape shape = buildKeyFrame(builder, project, static_cast<int>(k));
            for (const double tolerance : {1e-6, 0.1, 0.5}) {
                CollisionOptions options;
                options.contactTolerance = tolerance;
                const SegmentPose& pose = project.keyFrames[k].pose;
                const bool expected = !findCollisions(shape, pose, 6, options).empty();
                (expected ? colliding : free) += 1;
                for (const int threads : {1, 2}) {
                    EXPECT_EQ(collides(shape, pose, 6, options, threads), expected)
                        << "key " << k << ", n = " << sampling.creaseSamples << ", tolerance "
                        << tolerance << ", " << threads << " threads";
                }
            }
        }
    }
    EXPECT_GT(colliding, 0);
    EXPECT_GT(free, 0);
}

// A constructed collision: the flat sheet with segment 0 pushed 40 mm across the axis, so that the
// copies overlap, and tilted by 10° so that they pass through each other.
TEST(Collisions, ConstructedOverlapIsFoundAndMatchesBruteForce) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 21);
    const SegmentShape flat = builder.build(FoldParameters{});
    SegmentPose pose;
    pose.rotation = Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitY());
    pose.translation = Eigen::Vector3d(-40, 0, 0);
    const CollisionReport report = findCollisions(flat, pose, 6);
    ASSERT_FALSE(report.empty());
    EXPECT_GT(report.maxDepth, 1.0);
    EXPECT_EQ(report.modelPairCount, static_cast<int>(bruteForcePairs(flat, pose, 6).size()));
    // Without the tilt the copies overlap in their plane: coplanar layers.
    pose.rotation = Eigen::Quaterniond::Identity();
    const CollisionReport coplanar = findCollisions(flat, pose, 6);
    ASSERT_FALSE(coplanar.empty());
    EXPECT_EQ(coplanar.maxDepth, 0.0);
    // Odd N exercises the symmetry classes without a half turn; N = 4 one with it.
    for (const int n : {3, 4, 5}) {
        CreasePatternSpec spec = test::creaseA();
        spec.segmentCount = n;
        const SegmentBuilder b(CreasePattern(spec, 64), test::samplingWith(21));
        const SegmentShape shape = b.build(FoldParameters{});
        SegmentPose tilted;
        tilted.rotation = Eigen::AngleAxisd(8 * kDeg, Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitX());
        tilted.translation = Eigen::Vector3d(-25, 3, 0);
        const CollisionReport r = findCollisions(shape, tilted, n);
        EXPECT_FALSE(r.empty()) << "N = " << n;
        EXPECT_EQ(r.modelPairCount, static_cast<int>(bruteForcePairs(shape, tilted, n).size()))
            << "N = " << n;
    }
}

// The broad phase (bounding volumes along the axes and the diagonals over a tree of the flat
// sheet) drops no pair the exact test reports: over seeded designs nobody tuned it on, folded
// to their final state and beyond, at their own pose and at the identity (the segments
// overlapping), the report equals a test of every pair of triangles of all copies; at the
// default contact tolerance and at a paper's thickness (the boxes are not widened by it).
// Under AddressSanitizer the brute-force reference takes ~6 minutes for six designs: one there.
TEST(Collisions, BroadPhaseMissesNoPairOverADesignCorpus) {
    DesignCorpusOptions corpusOptions;
    corpusOptions.seed = 23;
    corpusOptions.count = test::kSanitizedBuild ? 1 : 6;
    corpusOptions.maxSegments = 9;
    int colliding = 0, free = 0;
    for (const CorpusDesign& design : makeDesignCorpus(corpusOptions)) {
        Sampling sampling = design.project.editSampling;
        sampling.creaseSamples = 25;
        const SegmentBuilder builder = makeBuilder(design.project, sampling);
        const int n = design.project.pattern.segmentCount;
        for (const double scale : {0.6, 1.0, 1.25}) {
            FoldParameters fold = design.project.keyFrames.back().fold;
            for (double& angle : fold.foldAngle) {
                angle = std::clamp(angle * scale, -3.1, 3.1);
            }
            SegmentShape shape;
            try {
                shape = builder.build(fold);
            } catch (const Error&) {
                continue;  // not buildable this far
            }
            PoseOptimizer optimizer;
            const SegmentPose optimised = optimizer.optimize(shape, builder.pattern(), {}).pose;
            for (const SegmentPose& pose : {SegmentPose{}, optimised}) {
                for (const double contact : {1e-6, 0.1}) {
                    CollisionOptions options;
                    options.contactTolerance = contact;
                    const CollisionReport report = findCollisions(shape, pose, n, options);
                    const auto brute = bruteForcePairs(shape, pose, n, contact);
                    EXPECT_EQ(report.modelPairCount, static_cast<int>(brute.size()))
                        << design.name << ", fold × " << scale << ", contact " << contact;
                    (report.empty() ? free : colliding) += 1;
                }
            }
        }
    }
    EXPECT_GT(colliding, 3);
    EXPECT_GT(free, 3);
}

TEST(Collisions, DegenerateInputs) {
    // Every vertex in one point: every copy coincides, but nothing has area to pierce with.
    SegmentShape point = test::builderFor(test::creaseA(), 21).build(FoldParameters{});
    for (Eigen::Vector3d& v : point.vertices3d) {
        v = Eigen::Vector3d(1, 2, 3);
    }
    EXPECT_TRUE(findCollisions(point, SegmentPose{}, 6).empty());
    // No faces at all.
    EXPECT_TRUE(findCollisions(SegmentShape{}, SegmentPose{}, 6).empty());
    EXPECT_THROW(findCollisions(point, SegmentPose{}, 0), InvalidInputError);
    CollisionOptions bad;
    bad.contactTolerance = -1;
    EXPECT_THROW(findCollisions(point, SegmentPose{}, 6, bad), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
