#pragma once
// Self-collision of the folded model: faces that pass through each other, between the N
// segments and within one (the paper names it; MATH.md §10: Rotafold's addition).
//
// Faces that touch in the flat sheet (the same face, faces sharing a vertex or an edge, and the
// faces of neighbouring segments along their common boundary crease) meet at a fold, not in a
// collision, and are never reported. By the rotational symmetry only segment 0 against copies
// 0 … ⌊N/2⌋ is tested: every other pair is a rotation of one of those.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

struct CollisionOptions {
    // Pairs that pierce each other by less than this are contact, not collision [mm]. The
    // surfaces have no thickness; a near-flat fold puts neighbouring layers within rounding.
    double contactTolerance = 1e-6;
    // Flat-sheet distance under which two faces count as touching (folded neighbours) [mm].
    double touchTolerance = 1e-6;

    void validate() const;  // throws InvalidInputError
};

// Face `faceA` of segment 0 passes through face `faceB` of segment copy `copy` (0: itself).
struct FaceCollision {
    int faceA = 0;
    int copy = 0;
    int faceB = 0;
    double depth = 0.0;  // penetration: how far the shallower face pokes through the other [mm]
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the intersection, world [mm]
};

struct CollisionReport {
    std::vector<FaceCollision> collisions;  // segment 0 against copies 0 … ⌊N/2⌋
    double maxDepth = 0.0;                  // [mm]
    int modelPairCount = 0;  // colliding face pairs in the whole model (all N segments)
    // Faces of the segment (of every copy, by symmetry) in some collision, sorted, unique.
    std::vector<int> collidingFaces;
    int triangleTests = 0;  // exact triangle–triangle tests run after the bounding boxes

    bool empty() const { return collisions.empty(); }
};

// `threads`: the copies are tested side by side on that many threads; the same report for any.
CollisionReport findCollisions(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                               const CollisionOptions& options = {}, int threads = 1);
// Whether findCollisions() reports any collision, stopping at the first colliding pair: the
// searches' check of a shape whose depth does not matter.
bool collides(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
              const CollisionOptions& options = {}, int threads = 1);

// Exact test of two triangles in 3D. Returns false when they are disjoint, only touch, or are
// coplanar without overlapping interiors; otherwise the penetration depth and a point on the
// intersection. Coplanar triangles whose interiors overlap (layers lying in each other) are
// reported with depth 0 and *coplanar set.
bool trianglesIntersect(const Eigen::Vector3d (&first)[3], const Eigen::Vector3d (&second)[3],
                        double* depth, Eigen::Vector3d* point, bool* coplanar = nullptr);

// Whether two triangles of the flat sheet share a point (within `tolerance` [mm]): the rule by
// which findCollisions() tells folded neighbours from colliding faces.
bool flatTrianglesTouch(const std::array<Eigen::Vector2d, 3>& first,
                        const std::array<Eigen::Vector2d, 3>& second, double tolerance);

}  // namespace rotafold
