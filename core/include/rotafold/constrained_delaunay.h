#pragma once
// Constrained Delaunay triangulation of points in the plane: the sheet mesh's triangulation of
// the flat paper, with the creases and the outline as edges (MATH.md §8.1).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace rotafold {

// Triangles over the convex hull of `points` (but for slivers along the hull that may stay with
// the enclosing triangle the points are inserted into), counter-clockwise, Delaunay except where
// a constraint segment forbids it, every constraint an edge. Points are inserted one by one and
// made Delaunay by Lawson's flips; then each constraint missing from the triangulation is
// recovered by flipping the edges it crosses (Sloan 1993, "A fast algorithm for generating
// constrained Delaunay triangulations") and the flipped region made Delaunay again.
// Constraints must not cross each other nor pass through a point other than their ends; points
// closer than 1e-9 of the input's extent are refused.
// Throws InvalidInputError for fewer than three points, repeated points, a constraint with an
// index out of range or of one point; GeometryError for crossing constraints or a constraint
// through another point.
std::vector<Eigen::Vector3i> constrainedDelaunay(
    const std::vector<Eigen::Vector2d>& points, const std::vector<std::array<int, 2>>& constraints);

}  // namespace rotafold
