#pragma once
// The discrete folded segment: a ruling-aligned polygon mesh of the left and right surfaces of
// the central crease, with its flat development (MATH.md §3).

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "rotafold/crease_pattern.h"

namespace rotafold {

enum class Side : unsigned char { Left, Right };

enum class VertexKind : unsigned char {
    Crease,     // a sample X_i of the central crease (vertex index i)
    RulingEnd,  // the far end E_i of a ruling on the segment outline
    Corner,     // a corner of the segment outline inserted into a face
};

enum class FaceKind : unsigned char {
    Ruling,     // between rulings i and i+1
    StartFill,  // the planar region before ruling 0
    EndFill,    // the planar region beyond the last ruling
};

struct Ruling {
    // β ∈ [0, π] from the forward tangent towards the face, kept as its cosine and sine: the
    // rebuild needs only these, and an atan2 per ruling was an eighth of its time.
    double cosAngle = 0.0;
    double sinAngle = 1.0;
    double angle() const { return std::atan2(sinAngle, cosAngle); }  // β [rad]
    double length = 0.0;  // clipped length ℓ [mm]; 0 when the ruling leaves the paper at once
    std::optional<LoopLabel> endLabel;  // outline part it ends on; empty when length is 0
    double endSigma = 0.0;              // loop position of its end
    int endEdge = -1;    // outline edge (BoundaryLoop edge index) its end lies on; −1 if length 0
    int endVertex = -1;  // mesh vertex of E_i (the crease vertex when length is 0)
    Eigen::Vector2d direction2d = Eigen::Vector2d::Zero();
    Eigen::Vector3d direction3d = Eigen::Vector3d::Zero();
    bool tangent = false;  // sin β < sin 2°: the ruling is (nearly) tangent to the crease
};

// Its vertex indices are a slice of SegmentShape::faceVertexIndices (SegmentShape::vertices):
// one allocation for all faces instead of one per face.
struct Face {
    int firstIndex = 0;   // into SegmentShape::faceVertexIndices
    int vertexCount = 0;  // counter-clockwise seen from the front in the flat pattern
    Side side = Side::Left;
    FaceKind kind = FaceKind::Ruling;
    int interval = 0;  // crease interval i (Ruling), or the adjacent ruling (fills)
};

// A boundary crease in 3D: mesh vertices on it, sorted by flat arc length u from the apex.
struct BoundaryCrease {
    std::vector<double> arcLength;        // u [mm]
    std::vector<int> vertices;            // mesh vertex indices
    std::vector<Eigen::Vector3d> points;  // their 3D positions (segment coordinates)
    // Point at flat arc length u by linear interpolation between the vertices.
    Eigen::Vector3d pointAt(double u) const;
};

struct SegmentShape {
    int creaseSampleCount = 0;  // n; mesh vertices 0..n-1 are the crease samples
    std::vector<Eigen::Vector2d> vertices2d;
    std::vector<Eigen::Vector3d> vertices3d;
    std::vector<VertexKind> vertexKinds;
    // Loop position σ of vertices on the segment outline, NaN for interior vertices; the apex
    // (vertex 0) has σ = 0 on B− and σ = P on B+.
    std::vector<double> vertexSigma;
    std::vector<Face> faces;
    std::vector<int> faceVertexIndices;

    // Per crease sample i.
    std::vector<double> arcLength;        // s_i
    std::vector<double> foldAngle;        // ρ(s_i)
    std::vector<double> torsion;          // τ(s_i)
    std::vector<double> curvature2d;      // κ2D(s_i)
    std::vector<Eigen::Matrix3d> frames;  // [T N B] at X_i
    // Front-face normals of the left and right surfaces at X_i (MATH.md §1.6):
    // n_L = cos α B − sin α N, n_R = cos α B + sin α N; n_L·n_R = cos ρ.
    std::vector<Eigen::Vector3d> surfaceNormalLeft;
    std::vector<Eigen::Vector3d> surfaceNormalRight;
    std::vector<Ruling> rulingsLeft;
    std::vector<Ruling> rulingsRight;
    // ρ at the midpoint of each crease interval, for the fold-reproduction metric.
    std::vector<double> foldAngleMidpoint;

    BoundaryCrease leftBoundary;   // B+
    BoundaryCrease rightBoundary;  // B−
    bool foldInfeasible = false;   // inverse mode: the rulings demand a fold >= 180°

    const std::vector<Ruling>& rulings(Side side) const {
        return side == Side::Left ? rulingsLeft : rulingsRight;
    }
    int tangentRulingCount() const;
    // Empties every array but keeps its memory.
    void clear();
    // Empties only what a rebuild appends to (vertices, faces, boundary creases); the per-sample
    // arrays keep their elements for the builder to overwrite.
    void clearMesh();
    // The vertex indices of a face, counter-clockwise on the flat pattern.
    std::span<const int> vertices(const Face& face) const {
        return {faceVertexIndices.data() + face.firstIndex,
                static_cast<std::size_t>(face.vertexCount)};
    }
};

// Triangles for rendering: quads split along the shorter 3D diagonal, other polygons fanned.
// Each triangle also names the face it came from.
struct Triangulation {
    std::vector<Eigen::Vector3i> triangles;
    std::vector<int> faceOfTriangle;
};
Triangulation triangulate(const SegmentShape& shape);

// Newell normal of a face in 3D (unit; the front-face normal for our orientation).
Eigen::Vector3d faceNormal(const SegmentShape& shape, const Face& face);

}  // namespace rotafold
