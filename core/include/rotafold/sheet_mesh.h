#pragma once
// The sheet mesh (MATH.md §8): one triangulation of the whole flat sheet, all N segments stitched
// along their boundary creases, fixed for a whole motion, whose vertices every frame places on its
// segments' developable surfaces. What exports give tools that expect one sheet whose vertices
// move (FOLD animations, glTF morph targets, watertight meshes for printing).

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <vector>

#include "rotafold/segment_builder.h"
#include "rotafold/segment_edges.h"
#include "rotafold/segment_pose.h"

namespace rotafold {

struct SheetMeshOptions {
    // Target length of the triangulation's edges inside the paper [mm].
    double edgeLength = 4.0;
    // Spacing of the vertices along the central and boundary creases [mm]; 0 for half of
    // edgeLength.
    double creaseEdgeLength = 0.0;
    // Where the frames bend the paper so much that an edge's straight chord is shorter than the
    // paper it spans by more than this [mm], the spacing is halved (MATH.md §8.2) …
    double isometryTolerance = 1e-3;
    // … at most this many times (edgeLength / 2^maxRefinement), never below a quarter of the
    // sampling's crease spacing (the ruling-aligned mesh's facets are that wide and fold at their
    // edges: a sheet mesh finer than them follows the facets, not the paper), and not beyond this
    // many vertices in the whole sheet.
    int maxRefinement = 4;
    int maxVertices = 150000;
    double creaseSpacing() const {
        return creaseEdgeLength > 0.0 ? creaseEdgeLength : 0.5 * edgeLength;
    }
    // Throws InvalidInputError naming the value and its range (0.2 … 100 mm, the crease spacing
    // not above the edge length, a tolerance above 0, 0 … 6 refinements, a budget of 1000 …
    // 10 000 000 vertices).
    void validate() const;
};

// Where the triangulation is finer than the edge length: a grid over one segment's flat bounding
// box, cells one edge length wide, each holding how often the spacing is halved there.
struct SheetSizing {
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double cell = 1.0;  // [mm]
    int columns = 0, rows = 0;
    std::vector<int> levels;  // row-major; empty: no refinement
    int levelAt(const Eigen::Vector2d& segmentPoint) const;
    int maxLevel() const;
};

// How a vertex of the sheet is placed in a frame.
enum class SheetVertexKind : unsigned char {
    Apex,    // the centre, shared by all N segments: the mean of their N copies
    Seam,    // on a boundary crease: the midpoint of its two segments' copies
    Crease,  // a sample of a central crease
    Free,    // inside a segment or on the rim: through the frame's ruling-aligned mesh
};

// The sheet's fixed triangulation and how each vertex is placed (MATH.md §8.1).
struct SheetTriangulation {
    int segmentCount = 0;
    SheetMeshOptions options;
    std::vector<Eigen::Vector2d> flat;       // [mm], the sheet's centre at the origin
    std::vector<Eigen::Vector3i> triangles;  // counter-clockwise in the flat sheet
    std::vector<int> triangleSegment;
    // Every edge once: a→b runs counter-clockwise in edgeTriangles[e][0] (its left triangle);
    // edgeTriangles[e][1] is the right one, −1 on the paper's edge.
    std::vector<std::array<int, 2>> edges;
    std::vector<EdgeKind> edgeKinds;  // CentralCrease, BoundaryCrease, PaperEdge or Join
    std::vector<std::array<int, 2>> edgeTriangles;
    std::vector<SheetVertexKind> vertexKind;
    std::vector<int> vertexSegment;  // a seam vertex: the segment whose B+ it lies on; apex: 0

    // One segment's part, in segment coordinates, which every frame places once and copies.
    struct SegmentVertex {
        SheetVertexKind kind = SheetVertexKind::Free;
        // Crease: between crease samples i and i + 1 at fraction t (0 at a sample).
        int creaseSample = 0;
        double creaseFraction = 0.0;
        Eigen::Vector2d flat = Eigen::Vector2d::Zero();
    };
    std::vector<double> seamArcLength;  // u_j of seam vertex j = 1 … K along a boundary crease
    std::vector<SegmentVertex> segmentVertices;  // crease and free vertices of one segment
    int vertexBlock = 0;  // per segment k: vertices 1 + k·block … (K seam, then segmentVertices)
    SheetSizing sizing;   // the refinement it was made with
    // The largest isometry error (sheetIsometryError away from the seam) over the frames it was
    // refined for [mm]; 0 when it was not refined for any.
    double refinedIsometryError = 0.0;

    int seamVertex(int segment, int j) const;     // on B+ of `segment`, j = 1 … K
    int segmentVertex(int segment, int v) const;  // segmentVertices[v] of `segment`
    int vertexCount() const { return static_cast<int>(flat.size()); }
};

// Triangulates the flat sheet of the builder's pattern: a constrained Delaunay triangulation of
// one segment (the central crease and the rim at the local spacing, the boundary creases in K
// equal pieces no longer than the finest spacing along them, a triangular lattice inside), copied
// N times (MATH.md §8.1). `sizing` refines it locally (none: edgeLength everywhere).
// Throws InvalidInputError for bad options, GeometryError when the segment cannot be meshed.
SheetTriangulation triangulateSheet(const SegmentBuilder& builder, const SheetMeshOptions& options,
                                    const SheetSizing* sizing = nullptr);

// The sheet mesh for a set of frames (the shapes the builder made): triangulated, placed on every
// frame, and refined where an edge away from the seam misses options.isometryTolerance, until
// none does, options.maxRefinement is reached or the next refinement would exceed
// options.maxVertices (MATH.md §8.2). Throws like triangulateSheet, and CancelledError when
// `cancel` is set (checked between frames).
SheetTriangulation sheetMeshForFrames(const SegmentBuilder& builder,
                                      const SheetMeshOptions& options,
                                      const std::vector<const SegmentShape*>& frames,
                                      const std::atomic<bool>* cancel = nullptr);

// One frame of the sheet mesh.
struct SheetPlacement {
    std::vector<Eigen::Vector3d> vertices;  // [mm], posed
    std::vector<double> edgeFoldAngles;     // [rad], creases only (MATH.md §1.6 sign), else 0
    // The seam error: the largest displacement of a seam vertex from its segments' copies, half
    // the material gap there [mm]; the apex's from the N copies of the segment's apex.
    double seamError = 0.0;
    double apexError = 0.0;
    // How far the vertex farthest outside every face of the ruling-aligned mesh was from the
    // nearest one (0 when every free vertex fell inside a face) [mm]: large only for a frame whose
    // rulings cross, which leaves parts of the paper uncovered.
    double outsideDistance = 0.0;
};

// Places the sheet's vertices on the frame's surfaces: a crease vertex at its crease sample, a
// free vertex by its barycentric coordinates in the face of the segment's ruling-aligned mesh
// (triangulate(shape)) that contains it in the flat pattern, then the segment's copies by the pose.
// `shape` must be built by a builder with the triangulation's pattern and sampling.
SheetPlacement placeSheet(const SheetTriangulation& sheet, const SegmentShape& shape,
                          const SegmentPose& pose);

// The largest |3D length − flat length| of the sheet's edges [mm]; `awayFromSeam` leaves out
// edges with an end on a boundary crease (whose vertices the seam closure moved).
double sheetIsometryError(const SheetTriangulation& sheet, const SheetPlacement& placement,
                          bool awayFromSeam);

// A closed triangle mesh: the sheet thickened for printing.
struct SolidMesh {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Eigen::Vector3i> triangles;  // outward
};

// The sheet mesh offset by half the thickness to either side along its vertex normals (scaled so
// that each incident triangle's plane moves by half the thickness, at most 4×), the two layers
// joined along the paper's edge by a wall. Throws InvalidInputError for a thickness that is not
// positive and finite.
SolidMesh thickenSheet(const SheetTriangulation& sheet, const SheetPlacement& placement,
                       double thickness);

// Edge-manifold and closed: every undirected edge in exactly two triangles, which run it in
// opposite directions (so the orientation is consistent).
struct MeshTopologyReport {
    int edges = 0;
    int boundaryEdges = 0;        // in one triangle
    int nonManifoldEdges = 0;     // in three or more
    int misorientedEdges = 0;     // two triangles running it the same way
    int degenerateTriangles = 0;  // a repeated vertex
    bool closedManifold() const {
        return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0 &&
               degenerateTriangles == 0;
    }
};
MeshTopologyReport meshTopology(const std::vector<Eigen::Vector3i>& triangles);

}  // namespace rotafold
