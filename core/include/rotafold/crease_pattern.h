#pragma once
// The flat crease pattern of one segment (MATH.md §1.1, §1.2): two boundary creases 2π/N apart,
// the rim between their far ends, and the central curved crease from the apex to the rim.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "rotafold/pchip.h"

namespace rotafold {

enum class RimShape {
    Straight,  // a straight rim: a regular-polygon sheet
    Arc,       // a circular arc about the apex: a disk sheet (lamp shades, bowls)
};

// What the user edits and the project file stores.
struct CreasePatternSpec {
    int segmentCount = 6;            // N
    double boundaryLength = 200.0;   // Lb, arc length of each boundary crease [mm]
    double boundaryCurvature = 0.0;  // k2D of the boundary creases [1/mm]
    RimShape rim = RimShape::Straight;
    double creaseStartAngle = 0.0;             // θ0, direction of the crease at the apex [rad]
    std::vector<double> creaseCurvature{0.0};  // κ2D at evenly spaced control points [1/mm]

    bool operator==(const CreasePatternSpec&) const = default;
    // Throws InvalidInputError naming the field and the valid range.
    void validate() const;
};

// Which part of the segment outline an outline edge belongs to.
enum class LoopLabel : unsigned char {
    RightBoundary,  // B−, the boundary crease at angle −π/N
    Edge,           // the rim (paper edge)
    LeftBoundary,   // B+, the boundary crease at angle +π/N
};

const char* loopLabelName(LoopLabel label);  // "B-", "edge", "B+"

// The counter-clockwise outline A → B− → C− → rim → C+ → B+ reversed → A (MATH.md §1.1).
struct BoundaryLoop {
    std::vector<Eigen::Vector2d> points;  // points[0] is the apex A; the loop closes back to it
    std::vector<LoopLabel> edgeLabels;    // edge k runs from points[k] to points[k+1 mod size]
    std::vector<double> sigma;            // arc length of points[k] along the loop
    double perimeter = 0.0;               // P
    int cornerMinus = 0;                  // index of C−
    int cornerPlus = 0;                   // index of C+
};

// A ray's first exit through the outline.
struct RayHit {
    double distance = 0.0;  // along the (unit) direction [mm]
    LoopLabel label = LoopLabel::Edge;
    double sigma = 0.0;
    int edge = -1;  // the loop edge crossed (from points[edge] to points[edge + 1 mod size])
};

// A validated pattern with its derived geometry: the crease length L (root found so that the
// crease ends on the rim) and the discretised outline. Cheap to copy.
class CreasePattern {
public:
    // Throws InvalidInputError for bad parameters, GeometryError when the crease leaves the
    // segment through a boundary crease or never reaches the rim.
    explicit CreasePattern(CreasePatternSpec spec, int curveSegments = kDefaultCurveSegments);
    static constexpr int kDefaultCurveSegments = 64;

    const CreasePatternSpec& spec() const { return m_spec; }
    int segmentCount() const { return m_spec.segmentCount; }
    double segmentAngle() const;                            // 2π/N
    double creaseLength() const { return m_creaseLength; }  // L [mm]
    const Pchip& creaseCurvature() const { return m_creaseCurvature; }
    const BoundaryLoop& loop() const { return m_loop; }
    int curveSegments() const { return m_curveSegments; }

    // Point of B− (right) or B+ (left) at arc length u from the apex.
    Eigen::Vector2d boundaryPoint(double u, bool left) const;
    // Flat arc length u along a boundary crease of a loop position σ on it.
    double boundaryArcLength(double sigma, bool left) const;
    Eigen::Vector2d creaseEnd() const { return m_creaseEnd; }
    double creaseEndSigma() const { return m_creaseEndSigma; }

    // First crossing of the outline by the ray origin + t·direction, t > minDistance.
    std::optional<RayHit> castRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                  double minDistance = 1e-7) const;
    bool contains(const Eigen::Vector2d& point) const;
    // The outline part nearest to a point (for points on the outline: the part they lie on).
    LoopLabel nearestOutlinePart(const Eigen::Vector2d& point) const;
    // Loop edges' corner points strictly inside (sigmaFrom, sigmaTo), in increasing σ.
    void cornersBetween(double sigmaFrom, double sigmaTo, std::vector<int>& corners) const;
    // Area-weighted centroid of the flat segment.
    Eigen::Vector2d areaCentroid() const;

private:
    // A run of consecutive outline edges and their bounding box: castRay skips the runs a ray
    // cannot reach before its nearest hit so far, nearestOutlinePart those no nearer than its
    // nearest edge so far (a curved outline has ~200 edges).
    struct EdgeRun {
        Eigen::Vector2d lower, upper;
        int first = 0, end = 0;  // edges [first, end)
    };

    void buildLoop();
    void buildEdgeRuns();
    double rimSignedDistance(const Eigen::Vector2d& p) const;
    void findCreaseLength();

    CreasePatternSpec m_spec;
    int m_curveSegments = 64;
    BoundaryLoop m_loop;
    double m_creaseLength = 0.0;
    Pchip m_creaseCurvature;
    Eigen::Vector2d m_creaseEnd = Eigen::Vector2d::Zero();
    double m_creaseEndSigma = 0.0;
    std::vector<Eigen::Vector2d> m_edgeVectors;  // points[k + 1 mod size] − points[k]
    std::vector<double> m_edgeLengths;
    std::vector<EdgeRun> m_edgeRuns;
};

// The 2D crease by the same integrator as the 3D one (κ = κ2D, τ = 0), MATH.md §3.2: positions,
// unit tangents t and left normals n2 at n evenly spaced arc lengths, the last one snapped onto
// the rim.
struct FlatCrease {
    std::vector<double> arcLength;
    std::vector<Eigen::Vector2d> position;
    std::vector<Eigen::Vector2d> tangent;
    std::vector<Eigen::Vector2d> normal;
    std::vector<double> curvature;  // κ2D at the samples
    double endSnapDistance = 0.0;   // how far the last vertex was moved onto the rim [mm]
};
FlatCrease sampleFlatCrease(const CreasePattern& pattern, int samples, int substeps);

}  // namespace rotafold
