#pragma once
// The connectivity (gap) metric between neighbouring segments (MATH.md §5.2): samples on B+ of
// segment 0, distance to B− of segment 1.

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

enum class GapDefinition : unsigned char {
    // The paper's metric: each sample of B+ to the nearest point of the neighbour's B− polyline.
    PointToPolyline,
    // Material correspondence: B+(u) of segment 0 and B−(u) of segment 1 are the same point of
    // paper in the flat sheet; their 3D distance. Never smaller than the paper's metric.
    Material,
};

struct GapMetrics {
    double mean = 0.0, max = 0.0, rms = 0.0;  // [mm]
    std::vector<double> arcLength;            // u_k of each sample [mm]
    std::vector<double> distance;             // per sample [mm]
};

// Distance from p to the polyline through `points` (projection clamped to each segment).
double pointToPolylineDistance(const Eigen::Vector3d& p,
                               const std::vector<Eigen::Vector3d>& points);

// K = `samples` points uniform in flat arc length, both ends included.
GapMetrics measureGap(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                      int samples, GapDefinition definition = GapDefinition::PointToPolyline);

// How a segment's two boundary creases fit each other in 3D. `rms` [mm] is the root mean square
// of |B+(u) − g B−(u)| over K samples uniform in flat arc length, for the rigid motion g that fits
// B− onto B+ best (Kabsch): the seam bound. Every pose P gives a material gap
// |P B+(u) − Rz(2π/N) P B−(u)| = |B+(u) − g B−(u)| with g = P⁻¹ Rz P, so no pose brings the
// material gap's RMS below it; 0 for the flat sheet. And because such a g is a turn by exactly
// 2π/N about some axis without a shift along it, the seam closes only when a g that fits is one:
// `turn` [rad] and `shift` [mm] (along its axis) are the screw parameters to compare with 2π/N
// and 0. A shape with congruent boundary creases (small rms) whose turn is not 2π/N is bound by
// that, not by the pose.
//
// The best fit is not unique where the creases are straight (a boundary crease on which no
// ruling ends stays a straight line in one flat face): any turn about their line fits as well,
// and Kabsch's answer among them is arbitrary. So the fits turned about the principal axis of B+
// by an angle φ are searched (MATH.md §10, seam fit): `turn`, `shift` and the motion
// (`rotation`, `translation`) are those of the fit nearest a closed seam's screw — least
// shift(φ) + turnWeight·(turn(φ) − 2π/N)² [mm, the turn in degrees] — among the fits whose RMS is
// within kSeamFitNoise of the bound (for curved creases, Kabsch's own); `closure` is the least
// rms(φ) + shift(φ) + turnWeight·(turn(φ) − 2π/N)² over all of them, 0 exactly when some rigid
// motion that is a turn by 2π/N without shift carries B− onto B+: how far the seam is from
// closing, for the searches.
struct SeamFit {
    double rms = 0.0;
    double turn = 0.0;
    double shift = 0.0;
    double closure = 0.0;
    // The reported fit: g(x) = rotation·x + translation carries B− onto B+.
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};
// mm of seam per (degree of turn error)²: a turn 3° off weighs like 0.09 mm of gap.
inline constexpr double kSeamTurnWeight = 0.01;
// Fits whose RMS exceeds the seam bound by less than this fit as well [mm].
inline constexpr double kSeamFitNoise = 0.01;
// `symmetryTurn` = 2π/N. Throws InvalidInputError for fewer than 3 samples or an empty crease.
SeamFit fitSeam(const SegmentShape& shape, int samples, double symmetryTurn,
                double turnWeight = kSeamTurnWeight);
// The same of given samples: B+(u_k) and B−(u_k) as columns (at least three).
SeamFit fitSeam(const Eigen::Matrix3Xd& left, const Eigen::Matrix3Xd& right, double symmetryTurn,
                double turnWeight = kSeamTurnWeight);

// Repeated gap evaluation of one shape under many poses (the pose optimiser's inner loop). It
// copies what it needs from the shape, keeps its buffers between calls, and finds the nearest
// polyline segment with bounding spheres over chunks of the polyline, warm-started from the
// previous call's nearest segment, or, where the pose has moved too little since a sample's last
// search to change its nearest segment (a proven bound, not a guess), without a search.
class GapEvaluator {
public:
    using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

    GapEvaluator() = default;
    // Throws InvalidInputError for fewer than 2 samples or an empty boundary crease.
    void reset(const SegmentShape& shape, int segmentCount, int samples,
               GapDefinition definition = GapDefinition::PointToPolyline);

    // Per-sample distances for the pose; returns the mean.
    double evaluate(const SegmentPose& pose);
    // The same for the reduced pose (ψ = tz = 0, the gap does not depend on them), and, when
    // `jacobian` is given, ∂distance_k/∂(a, b, tx, ty) (exact for the current nearest points).
    double evaluate(const ReducedPose& pose, Jacobian* jacobian);
    // The Jacobian of the last evaluation, which was of `pose` (what evaluate(pose, jacobian)
    // gives, to the bit): for an optimiser that needs it only for the trials it accepts.
    void jacobianOfLast(const ReducedPose& pose, Jacobian* jacobian) const;

    const std::vector<double>& distances() const { return m_distance; }
    const std::vector<double>& arcLengths() const { return m_arcLength; }
    GapMetrics metrics() const;  // of the last evaluation
    int sampleCount() const { return static_cast<int>(m_arcLength.size()); }
    int segmentCount() const { return m_segmentCount; }
    GapDefinition definition() const { return m_definition; }

    // How the nearest polyline segments of the evaluations since reset() were found: by a search
    // over the bounding spheres, or kept by a certificate (see evaluateWorld in gap.cpp).
    struct SearchCounts {
        long searched = 0, certified = 0;  // samples
    };
    SearchCounts searchCounts() const { return m_searchCounts; }

    // Boundary samples in segment coordinates: B+(u_k) and B−(u_k).
    const std::vector<Eigen::Vector3d>& leftSamples() const { return m_left; }
    const std::vector<Eigen::Vector3d>& rightSamples() const { return m_rightAtSamples; }

private:
    struct Chunk {
        int first = 0, last = 0;  // polyline points first..last (a group: chunks first..last−1)
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        double radius = 0.0;
    };
    double evaluateWorld(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

    int m_segmentCount = 0;
    GapDefinition m_definition = GapDefinition::PointToPolyline;
    std::vector<double> m_arcLength;
    std::vector<Eigen::Vector3d> m_left;            // B+(u_k), segment coordinates
    std::vector<Eigen::Vector3d> m_rightAtSamples;  // B−(u_k), segment coordinates
    std::vector<Eigen::Vector3d> m_rightPolyline;   // the B− vertices, segment coordinates
    std::vector<double> m_inverseLengthSquared;     // 1/|segment|² (0 for a degenerate one)
    std::vector<Chunk> m_chunks;
    std::vector<Chunk> m_groups;
    // Per-call buffers.
    std::vector<Eigen::Vector3d> m_rightWorld;
    std::vector<Eigen::Vector3d> m_chunkCentreWorld;
    std::vector<Eigen::Vector3d> m_groupCentreWorld;
    std::vector<int> m_nearestSegment;  // warm start of the next call
    std::vector<double> m_distance;
    std::vector<Eigen::Vector3d> m_difference;   // world: sample minus its nearest point
    std::vector<Eigen::Vector3d> m_sampleWorld;  // world: the sample

    // Certificates that a sample's nearest segment has not changed since the pose of its last
    // search (its reference): the pose moved every point by at most δ, and at the reference
    // every other segment was farther than the nearest by more than 4δ.
    struct Reference {
        Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
        Eigen::Vector3d translation = Eigen::Vector3d::Zero();
        long serial = -1;  // the evaluation that stored it; -1: empty
    };
    static constexpr int kReferenceCount = 8;  // the poses of the last searching evaluations
    std::array<Reference, kReferenceCount> m_references;
    int m_nextReference = 0;
    long m_evaluationSerial = 0;
    std::vector<int> m_referenceSlot;     // per sample: its reference, -1 none
    std::vector<long> m_referenceSerial;  // per sample: the serial the slot had then
    std::vector<int> m_referenceCentre;   // per sample: its nearest segment at the reference
    // Per sample, at the reference: how much farther than the nearest segment all others were,
    // and those outside the three around it [mm].
    std::vector<double> m_leadOfAll, m_leadOfRest;
    std::vector<std::pair<int, double>> m_measured;  // a search's segments and squared distances
    double m_pointRadius = 0.0;   // largest |x| of the samples and polyline points [mm]
    double m_searchMargin = 0.0;  // the spheres' extra reach in a search [mm]
    SearchCounts m_searchCounts;
};

}  // namespace rotafold
