#include "rotafold/repair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <numbers>
#include <sstream>

#include "band_problem.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"

namespace rotafold {

namespace {

using detail::kDegrees;
using detail::kTorsionUnit;
using detail::band::BandProblem;
using detail::band::kFoldSpread;

// A pattern that cannot be built (the crease leaves through a boundary crease, a field out of
// range) costs more than any buildable one.
constexpr double kUnbuildable = 100.0;
// Stage 1 drives the judged cost (MATH.md §10: 1 = the tolerances) below this, then only the
// distance counts; stage 2 keeps it below kKeptClosed, so that the state survives the judgement
// at the export sampling (finer than the search's).
constexpr double kClosedEnough = 0.8;
constexpr double kKeptClosed = 0.9;
// Stage 1's weight of the distance per boundary length: a change of a tenth of the boundary
// length is worth 0.02 tolerance. Small, so that closing dominates (at 2.0 the searches
// stopped at 1.05 tolerances, trading the last gap for 5 mm of crease); stage 2 draws back.
constexpr double kReachWeight = 0.2;
// Stage 2's weight of the cost above kKeptClosed, per boundary length of distance.
constexpr double kDrawBackPenalty = 10.0;
// Two alternatives nearer each other than this fraction of the nearer's distance are one.
constexpr double kSameAlternative = 0.1;
// Pattern variables (about mm of crease displacement) smaller than this are dropped: a quarter
// of a millimetre, what a designer cuts or scores to; when the pattern then no longer closes,
// a twentieth.
constexpr double kNegligible = 0.25;
constexpr double kNegligibleFine = 0.05;

enum class FieldKind : unsigned char {
    CreaseCurvature,
    StartAngle,
    BoundaryCurvature,
    BoundaryLength
};

// A spec field a family may change, and its scale: one unit of the search variable moves the
// flat creases by about a millimetre (a curvature change δκ bends a curve of length L by about
// δκ L²/8 at its middle; a turn δθ moves its points by δθ L/√3 in the RMS; a length change
// δL moves them by δL/√3).
struct Field {
    FieldKind kind = FieldKind::CreaseCurvature;
    std::size_t index = 0;  // the control point of a crease curvature
    double unit = 1.0;      // the spec change per variable unit
};

struct Family {
    std::string name;
    CreasePatternSpec start;  // the design, or it with another rim or N
    std::vector<Field> fields;
};

void apply(const Field& field, double value, CreasePatternSpec& spec) {
    switch (field.kind) {
        case FieldKind::CreaseCurvature:
            spec.creaseCurvature[field.index] += value * field.unit;
            break;
        case FieldKind::StartAngle:
            spec.creaseStartAngle += value * field.unit;
            break;
        case FieldKind::BoundaryCurvature:
            spec.boundaryCurvature += value * field.unit;
            break;
        case FieldKind::BoundaryLength:
            spec.boundaryLength += value * field.unit;
            break;
    }
}

std::vector<Field> creaseFields(const CreasePattern& design) {
    const double length = design.creaseLength();
    std::vector<Field> fields;
    for (std::size_t j = 0; j < design.spec().creaseCurvature.size(); ++j) {
        fields.push_back({FieldKind::CreaseCurvature, j, 8.0 / (length * length)});
    }
    fields.push_back({FieldKind::StartAngle, 0, std::sqrt(3.0) / length});
    return fields;
}

std::vector<Field> boundaryFields(const CreasePattern& design) {
    const double length = design.spec().boundaryLength;
    return {{FieldKind::BoundaryCurvature, 0, 8.0 / (length * length)},
            {FieldKind::BoundaryLength, 0, std::sqrt(3.0)}};
}

std::string segmentsName(int n) {
    return std::to_string(n) + " segments";
}

std::vector<Family> familiesOf(const CreasePattern& design, const RepairOptions& options) {
    const CreasePatternSpec& spec = design.spec();
    std::vector<Field> both = creaseFields(design);
    for (const Field& f : boundaryFields(design)) {
        both.push_back(f);
    }
    std::vector<Family> families{{"the crease", spec, creaseFields(design)},
                                 {"the boundary creases", spec, boundaryFields(design)},
                                 {"the crease and the boundary creases", spec, both}};
    if (options.allowRim) {
        CreasePatternSpec other = spec;
        other.rim = spec.rim == RimShape::Arc ? RimShape::Straight : RimShape::Arc;
        families.push_back(
            {other.rim == RimShape::Arc ? "an arc rim" : "a straight rim", other, both});
    }
    if (options.allowSegmentCount) {
        for (const int n : {spec.segmentCount - 1, spec.segmentCount + 1}) {
            if (n < 3) {
                continue;
            }
            CreasePatternSpec other = spec;
            other.segmentCount = n;
            families.push_back({segmentsName(n), other, both});
        }
    }
    return families;
}

// The crease and boundary crease points at `samples` equal fractions of their lengths.
std::vector<Eigen::Vector2d> creasePoints(const CreasePattern& pattern, int samples) {
    const FlatCrease crease = sampleFlatCrease(pattern, samples, 4);
    std::vector<Eigen::Vector2d> points = crease.position;
    const double length = pattern.spec().boundaryLength;
    for (int k = 0; k < samples; ++k) {
        points.push_back(
            pattern.boundaryPoint(length * k / static_cast<double>(samples - 1), true));
    }
    return points;
}

PatternDisplacement displacementBetween(const std::vector<Eigen::Vector2d>& a,
                                        const std::vector<Eigen::Vector2d>& b) {
    PatternDisplacement d;
    for (std::size_t k = 0; k < a.size(); ++k) {
        const double moved = (a[k] - b[k]).norm();
        d.rms += moved * moved;
        d.max = std::max(d.max, moved);
    }
    d.rms = std::sqrt(d.rms / static_cast<double>(a.size()));
    return d;
}

// One family's search over y = (the family's pattern variables, the closed-state search's
// variables: mean fold, fold deviations, torsion).
class RepairProblem {
public:
    RepairProblem(const Family& family, const CreasePattern& design, const Sampling& sampling,
                  const ShapeOptimizerOptions& shape, const PoseOptimizerOptions& pose,
                  const ClosedStateSearchOptions& band, const SegmentBuilder& anyBuilder,
                  const std::atomic<bool>* cancel, std::function<void()> counted)
        : m_family(family),
          m_designPoints(creasePoints(design, kDistanceSamples)),
          m_boundaryLength(design.spec().boundaryLength),
          m_sampling(sampling),
          m_judge(anyBuilder, shape, pose, band, cancel),
          m_verifier(anyBuilder, shape, shape.pose, band, nullptr),
          m_cancel(cancel),
          m_counted(std::move(counted)) {
        m_judge.setCollisionsContinuous(true);
    }

    std::size_t patternSize() const { return m_family.fields.size(); }
    std::size_t size() const { return patternSize() + m_judge.size(); }

    CreasePatternSpec specOf(const std::vector<double>& y) const {
        CreasePatternSpec spec = m_family.start;
        for (std::size_t i = 0; i < patternSize(); ++i) {
            apply(m_family.fields[i], y[i], spec);
        }
        if (std::abs(spec.boundaryCurvature) < 1e-12) {
            spec.boundaryCurvature = 0.0;  // snapped() made it straight; round-off aside
        }
        return spec;
    }
    FoldParameters foldOf(const std::vector<double>& y) const {
        return m_judge.foldOf(
            std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(patternSize()), y.end()));
    }

    // The pattern of y (none when it cannot be built) and its distance from the design.
    std::optional<CreasePattern> patternOf(const std::vector<double>& y, double& distance,
                                           int curveSegments) const {
        try {
            CreasePatternSpec spec = specOf(y);
            spec.validate();
            CreasePattern pattern(spec, curveSegments);
            distance = displacement(pattern).rms;
            return pattern;
        } catch (const Error&) {
            return std::nullopt;
        }
    }

    PatternDisplacement displacement(const CreasePattern& pattern) const {
        return displacementBetween(creasePoints(pattern, kDistanceSamples), m_designPoints);
    }

    // The judged cost (closed-state search units) and distance of y.
    // `verifying`: judged as the closed-state search verifies its runs' bests (the pose optimised
    // with the full options, its gap at the full gap sampling), not as the candidates are.
    double cost(const std::vector<double>& y, double& distance, const Sampling& sampling,
                ClosedStateCandidate* judged = nullptr, bool verifying = false) {
        const std::optional<CreasePattern> pattern = patternOf(y, distance, sampling.curveSegments);
        if (!pattern) {
            distance = std::numeric_limits<double>::infinity();
            return kUnbuildable;
        }
        double value = kUnbuildable;
        try {
            const SegmentBuilder builder(*pattern, sampling);
            ClosedStateCandidate c =
                (verifying ? m_verifier : m_judge).judge(builder, foldOf(y), value);
            if (judged) {
                *judged = std::move(c);
            }
        } catch (const Error&) {
            return kUnbuildable;
        }
        return std::min(value, kUnbuildable);
    }

    // Stage 1: close (cost below kClosedEnough), then be near.
    double reach(const std::vector<double>& y) {
        return stage(y, [this](double c, double distance) {
            return std::max(c, kClosedEnough) + kReachWeight * distance / m_boundaryLength;
        });
    }
    // Stage 2: be near, staying closed.
    double drawBack(const std::vector<double>& y) {
        return stage(y, [this](double c, double distance) {
            return distance / m_boundaryLength + kDrawBackPenalty * std::max(0.0, c - kKeptClosed);
        });
    }

    // y with the pattern variables below `threshold` set to 0, and a boundary curvature whose
    // bend over the boundary (k2D Lb²/8) is below it set to a straight boundary crease.
    std::vector<double> snapped(const std::vector<double>& y, double threshold) const {
        std::vector<double> rounded = y;
        for (std::size_t i = 0; i < patternSize(); ++i) {
            const Field& field = m_family.fields[i];
            if (std::abs(rounded[i]) < threshold) {
                rounded[i] = 0.0;
            }
            if (field.kind == FieldKind::BoundaryCurvature) {
                const double k2D = m_family.start.boundaryCurvature + rounded[i] * field.unit;
                if (std::abs(k2D) / field.unit < threshold) {
                    rounded[i] = -m_family.start.boundaryCurvature / field.unit;
                }
            }
        }
        return rounded;
    }

    void resetBest() {
        m_bestValue = std::numeric_limits<double>::infinity();
        m_bestCost = std::numeric_limits<double>::infinity();
        m_best.clear();
    }
    const std::vector<double>& best() const { return m_best; }
    double bestCost() const { return m_bestCost; }
    int evaluations() const { return m_evaluations; }

private:
    static constexpr int kDistanceSamples = 33;

    // A stage's objective of the judged cost c and the distance from the design [mm].
    template <class Objective>
    double stage(const std::vector<double>& y, Objective objective) {
        count();
        double distance = 0.0;
        const double c = cost(y, distance, m_sampling);
        if (c >= kUnbuildable) {
            return kUnbuildable;
        }
        return track(y, objective(c, distance), c);
    }

    void count() {
        if (m_cancel && m_cancel->load()) {
            throw nlopt::forced_stop();
        }
        ++m_evaluations;
        if (m_counted) {
            m_counted();
        }
    }
    double track(const std::vector<double>& y, double value, double c) {
        if (value < m_bestValue) {
            m_bestValue = value;
            m_bestCost = c;
            m_best = y;
        }
        return value;
    }

    const Family& m_family;
    std::vector<Eigen::Vector2d> m_designPoints;
    double m_boundaryLength;
    Sampling m_sampling;
    BandProblem m_judge;     // the candidates'
    BandProblem m_verifier;  // the results', at the export sampling
    const std::atomic<bool>* m_cancel;
    std::function<void()> m_counted;
    int m_evaluations = 0;
    double m_bestValue = std::numeric_limits<double>::infinity();
    double m_bestCost = std::numeric_limits<double>::infinity();
    std::vector<double> m_best;
};

// The closed-state search's variables of a found state (the inverse of BandProblem::foldOf).
std::vector<double> bandVariables(const FoldParameters& fold, double lowest, double highest,
                                  double torsionBound) {
    const std::size_t m = fold.foldAngle.size();
    double mean = 0.0;
    for (double rho : fold.foldAngle) {
        mean += rho / static_cast<double>(m);
    }
    std::vector<double> x(1 + 2 * m);
    x[0] = std::clamp(mean * kDegrees, lowest * kDegrees, highest * kDegrees);
    for (std::size_t j = 0; j < m; ++j) {
        x[1 + j] = std::clamp((fold.foldAngle[j] - mean) * kDegrees, -kFoldSpread, kFoldSpread);
        x[1 + m + j] = std::clamp(fold.torsion[j] / kTorsionUnit, -torsionBound, torsionBound);
    }
    return x;
}

std::vector<PatternChange> changesBetween(const CreasePatternSpec& from,
                                          const CreasePatternSpec& to) {
    std::vector<PatternChange> changes;
    auto differs = [](double a, double b, double scale) {
        return std::abs(a - b) > 1e-9 * std::max(1.0, scale);
    };
    if (from.segmentCount != to.segmentCount) {
        changes.push_back({"segments N", static_cast<double>(from.segmentCount),
                           static_cast<double>(to.segmentCount), ""});
    }
    if (from.rim != to.rim) {
        changes.push_back({to.rim == RimShape::Arc ? "rim: straight → arc" : "rim: arc → straight",
                           0.0, 0.0, ""});
    }
    const std::size_t m = from.creaseCurvature.size();
    for (std::size_t j = 0; j < m && j < to.creaseCurvature.size(); ++j) {
        if (differs(from.creaseCurvature[j], to.creaseCurvature[j], 1e-3)) {
            changes.push_back({"crease curvature at control point " + std::to_string(j + 1) +
                                   " of " + std::to_string(m),
                               from.creaseCurvature[j], to.creaseCurvature[j], "1/mm"});
        }
    }
    if (differs(from.creaseStartAngle, to.creaseStartAngle, 1.0)) {
        changes.push_back({"crease start angle", from.creaseStartAngle * kDegrees,
                           to.creaseStartAngle * kDegrees, "°"});
    }
    if (differs(from.boundaryCurvature, to.boundaryCurvature, 1e-3)) {
        changes.push_back(
            {"boundary curvature k2D", from.boundaryCurvature, to.boundaryCurvature, "1/mm"});
    }
    if (differs(from.boundaryLength, to.boundaryLength, 100.0)) {
        changes.push_back({"boundary length", from.boundaryLength, to.boundaryLength, "mm"});
    }
    return changes;
}

std::string formatFold(double radians) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << radians * kDegrees << "°";
    return s.str();
}

// A family's result judged at the export sampling, as the alternative it proposes: the project
// with the new pattern, the flat key and the closed state as its final key (the keys in between
// were shapes of the old pattern).
std::optional<RepairAlternative> judgeAtExportSampling(RepairProblem& problem,
                                                       const std::vector<double>& y,
                                                       const Family& family, const Project& project,
                                                       const SegmentBuilder& verification) {
    double distance = 0.0;
    const std::optional<CreasePattern> pattern =
        problem.patternOf(y, distance, verification.sampling().curveSegments);
    if (!pattern) {
        return std::nullopt;
    }
    RepairAlternative alternative;
    alternative.family = family.name;
    if (problem.cost(y, distance, verification.sampling(), &alternative.state, true) >=
        kUnbuildable) {
        return std::nullopt;
    }
    const PatternDisplacement moved = problem.displacement(*pattern);
    alternative.distance = moved.rms;
    alternative.maxDisplacement = moved.max;
    alternative.changes = changesBetween(project.pattern, pattern->spec());
    try {
        const SegmentBuilder judge(*pattern, verification.sampling());
        alternative.rulingCrossings =
            measureRulings(judge.build(alternative.state.fold)).rulingCrossingCount();
    } catch (const Error&) {
        return std::nullopt;
    }
    alternative.project = project;
    alternative.project.pattern = pattern->spec();
    KeyFrame closed = project.keyFrames.back();
    closed.fold = alternative.state.fold;
    closed.pose = alternative.state.pose;
    alternative.project.keyFrames = {project.keyFrames.front(), closed};
    return alternative;
}

}  // namespace

void RepairOptions::validate() const {
    if (!(std::isfinite(foldBand) && foldBand >= 0.0 && foldBand <= std::numbers::pi)) {
        throw InvalidInputError("repair: the fold band must be 0°–180° around the asked fold");
    }
    if (alternatives < 1 || alternatives > 10) {
        throw InvalidInputError("repair: 1 … 10 alternatives");
    }
    if (evaluationsToClose < 10 || evaluationsToDrawBack < 0) {
        throw InvalidInputError(
            "repair: at least 10 evaluations to close and none negative to draw back");
    }
    if (threads < 0) {
        throw InvalidInputError("repair: the thread count must be >= 0");
    }
    generation.closedStateSearch.validate();
    generation.shape.validate();
}

PatternDisplacement patternDistance(const CreasePattern& a, const CreasePattern& b, int samples) {
    if (samples < 2) {
        throw InvalidInputError("pattern distance: at least 2 samples");
    }
    return displacementBetween(creasePoints(a, samples), creasePoints(b, samples));
}

std::string RepairAlternative::describe() const {
    std::ostringstream s;
    s.precision(3);
    s << family << ": ";
    for (std::size_t k = 0; k < changes.size(); ++k) {
        const PatternChange& c = changes[k];
        s << (k ? "; " : "") << c.what;
        if (c.unit == "mm" || c.unit == "°") {
            s << std::fixed << std::setprecision(c.unit == "mm" ? 1 : 2) << " " << c.from << " → "
              << c.to << " " << c.unit << std::defaultfloat << std::setprecision(3);
        } else if (!c.unit.empty()) {
            s << std::setprecision(4) << " " << c.from << " → " << c.to << " " << c.unit
              << std::setprecision(3);
        } else if (c.what == "segments N") {
            s << " " << c.from << " → " << c.to;
        }
    }
    s << " (creases moved " << distance << " mm RMS, " << maxDisplacement << " mm at most); "
      << (state.closes ? "closes" : "nearest closing") << " at a mean fold of "
      << formatFold(state.meanFold) << ": mean gap " << state.gap << " mm, largest " << state.maxGap
      << " mm, " << rulingCrossings << " ruling crossings, "
      << (state.collisionDepth > 0.0 ? "colliding" : "no collisions");
    if (!state.closes) {
        s << " — does not close: ";
        if (state.openness > 1.0) {
            s << "gaps beyond the tolerances";
        } else if (!state.rulingsValid) {
            s << "its rulings cross";
        } else if (state.collisionDepth > 0.0) {
            s << "its segments pass through each other";
        } else {
            s << "its rulings end within the focal margin (" << state.focalMargin << ")";
        }
    }
    return s.str();
}

std::string Repair::summary() const {
    std::ostringstream s;
    s.precision(3);
    if (alreadyCloses) {
        s << "the design already closes, at a mean fold of " << formatFold(designState.meanFold)
          << " (mean gap " << designState.gap << " mm, largest " << designState.maxGap
          << " mm): nothing to repair";
        return s.str();
    }
    if (!alternatives.empty()) {
        if (alternatives.size() == 1) {
            s << "a pattern near the design closes";
        } else {
            s << alternatives.size() << " patterns near the design close";
        }
        s << "; the nearest changes " << alternatives.front().family << ", its creases moved "
          << alternatives.front().distance << " mm RMS";
        return s.str();
    }
    s << "no pattern near the design closes within mean folds of " << formatFold(lowestMeanFold)
      << "–" << formatFold(highestMeanFold) << " (searched: ";
    for (std::size_t k = 0; k < searched.size(); ++k) {
        s << (k ? ", " : "") << searched[k];
    }
    s << ")";
    if (leastOpen) {
        s << "; the least open: " << leastOpen->family << " moved " << leastOpen->distance
          << " mm RMS, mean gap " << leastOpen->state.gap << " mm, largest "
          << leastOpen->state.maxGap << " mm at " << formatFold(leastOpen->state.meanFold);
    } else {
        s << "; the design's least open state: mean gap " << designState.gap << " mm, largest "
          << designState.maxGap << " mm at " << formatFold(designState.meanFold);
    }
    return s.str();
}

Repair repairDesign(const Project& project, const RepairOptions& options,
                    const std::atomic<bool>* cancel) {
    options.validate();
    project.validate();
    if (project.keyFrames.size() < 2 || project.keyFrames.back().fold.isFlat()) {
        throw InvalidInputError(
            "repair: the design needs a folded final key frame (the fold it is meant to reach)");
    }
    const auto began = std::chrono::steady_clock::now();
    const MotionGenerationOptions& generation = options.generation;
    ShapeOptimizerOptions shape = generation.shape;
    shape.collisions.contactTolerance =
        generation.contactTolerance.value_or(project.motion.paperThickness);
    shape.pose.definition = generation.gap;
    shape.pose.gapSamples = project.editSampling.gapSamples;
    shape.threads = 1;
    const KeyFrame& final = project.keyFrames.back();
    double asked = 0.0;
    for (double rho : final.fold.foldAngle) {
        asked += rho / static_cast<double>(final.fold.foldAngle.size());
    }
    Repair repair;
    repair.lowestMeanFold = options.freeFold
                                ? std::max(generation.seamClosure.lowestLevel, shape.foldAngleMin)
                                : std::max(asked - options.foldBand, shape.foldAngleMin);
    repair.highestMeanFold = options.freeFold
                                 ? shape.foldAngleMax
                                 : std::min(asked + options.foldBand, shape.foldAngleMax);
    ClosedStateSearchOptions band = generation.closedStateSearch;
    band.lowestMeanFold = repair.lowestMeanFold;
    band.highestMeanFold = repair.highestMeanFold;
    band.preferredMeanFold = asked;
    band.controlValues = final.fold.foldAngle.size();
    band.meanGapTolerance = generation.meanGapTolerance;
    band.maxGapTolerance = generation.maxGapTolerance;
    band.threads = options.threads;
    band.seed = options.seed;
    band.pathPenalty = {};

    const SegmentBuilder search = makeBuilder(project, project.editSampling);
    const SegmentBuilder verification = makeBuilder(project, project.exportSampling);
    const std::vector<Family> families = familiesOf(search.pattern(), options);
    // Progress: the design's own search, then every family's stages (stage 1 from both starts:
    // an upper bound, so that the bar moves on rather than waits at its end).
    std::mutex progressMutex;
    int done = 0;
    const int designPlanned = band.runs * band.evaluationsPerRun;
    const int planned =
        designPlanned + static_cast<int>(families.size()) *
                            (2 * options.evaluationsToClose + options.evaluationsToDrawBack);
    auto report = [&](int value) {
        if (options.progress) {
            const std::lock_guard lock(progressMutex);
            done = std::max(done, std::min(value, planned - 1));
            options.progress(done, planned);
        }
    };
    if (options.progress) {
        band.progress = [&](int d, int) { report(d); };
    }
    // The design as it is: its final key frame, then its least open state in the band.
    {
        BandProblem asItIs(verification, shape, shape.pose, band, cancel);
        double cost = 0.0;
        repair.designState = asItIs.judge(verification, final.fold, cost);
        if (repair.designState.closes) {
            repair.alreadyCloses = true;
            repair.evaluations = 1;
            repair.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
            return repair;
        }
    }
    const ClosedStateSearch designSearch =
        searchClosedState(search, &verification, shape, band, cancel);
    repair.designState = designSearch.best;
    repair.evaluations = designSearch.evaluations;
    repair.alreadyCloses = designSearch.best.closes;
    if (repair.alreadyCloses || designSearch.cancelled) {
        repair.cancelled = designSearch.cancelled;
        repair.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        return repair;
    }
    report(designPlanned);

    // Every family from the design's least open state, side by side.
    const Sampling coarse = detail::band::candidateSampling(verification.sampling(), band);
    const PoseOptimizerOptions searchPose = detail::band::candidatePoseOptions(shape.pose, band);
    const double torsionBound = shape.torsionBound / kTorsionUnit;
    const std::vector<double> startState = bandVariables(
        designSearch.best.fold, band.lowestMeanFold, band.highestMeanFold, torsionBound);
    const std::vector<double> askedState =
        bandVariables(final.fold, band.lowestMeanFold, band.highestMeanFold, torsionBound);
    struct Found {
        std::optional<RepairAlternative> alternative;
        int evaluations = 0;
        bool cancelled = false;
    };
    std::vector<Found> found(families.size());
    std::atomic<int> familyWork{0};
    parallelFor(
        static_cast<int>(families.size()), threadCount(options.threads), cancel, [&](int f, int) {
            const Family& family = families[static_cast<std::size_t>(f)];
            RepairProblem problem(family, search.pattern(), coarse, shape, searchPose, band, search,
                                  cancel, [&] { report(designPlanned + ++familyWork); });
            const std::size_t p = problem.patternSize();
            const double reachMm = 0.3 * family.start.boundaryLength;  // ± 30 % of the boundary
            std::vector<double> lower(p, -reachMm), upper(p, reachMm);
            detail::band::appendBandBox(band, torsionBound, lower, upper);
            std::vector<double> y;
            Found& result = found[static_cast<std::size_t>(f)];
            auto minimise = [&](double (RepairProblem::*stage)(const std::vector<double>&),
                                int evaluations) {
                if (evaluations <= 0) {
                    return;
                }
                nlopt::opt solver(nlopt::LN_SBPLX, static_cast<unsigned>(problem.size()));
                solver.set_lower_bounds(lower);
                solver.set_upper_bounds(upper);
                solver.set_maxeval(evaluations);
                solver.set_xtol_rel(1e-6);
                struct Call {
                    RepairProblem* problem;
                    double (RepairProblem::*stage)(const std::vector<double>&);
                } call{&problem, stage};
                solver.set_min_objective(
                    [](const std::vector<double>& v, std::vector<double>&, void* data) {
                        auto* c = static_cast<Call*>(data);
                        return (c->problem->*(c->stage))(v);
                    },
                    &call);
                problem.resetBest();
                std::vector<double> x = y;
                double value = 0.0;
                try {
                    solver.optimize(x, value);
                } catch (const nlopt::forced_stop&) {
                    result.cancelled = true;
                } catch (const nlopt::roundoff_limited&) {
                }
                if (!problem.best().empty()) {
                    y = problem.best();
                }
            };
            // Stage 1, restarted from its best while it improves and evaluations remain (a
            // simplex search collapses before a kink of the cost: a collision or a ruling bound).
            // From the design's least open state; when that does not close, again from the final
            // key frame as the designer asked it (another basin), the better kept.
            double reachedCost = std::numeric_limits<double>::infinity();
            std::vector<double> reached;
            for (const std::vector<double>* state :
                 std::initializer_list<const std::vector<double>*>{&startState, &askedState}) {
                if (result.cancelled || reachedCost <= 1.0) {
                    break;
                }
                y.assign(p, 0.0);
                y.insert(y.end(), state->begin(), state->end());
                problem.resetBest();
                double cost = std::numeric_limits<double>::infinity();
                for (int used = 0; used < options.evaluationsToClose && cost > kClosedEnough;) {
                    const int before = problem.evaluations();
                    const double was = cost;
                    minimise(&RepairProblem::reach, options.evaluationsToClose - used);
                    used += problem.evaluations() - before;
                    cost = problem.bestCost();
                    if (result.cancelled || !(cost < was - 1e-6)) {
                        break;
                    }
                }
                if (cost < reachedCost) {
                    reachedCost = cost;
                    reached = y;
                }
            }
            y = reached.empty() ? y : reached;
            if (!result.cancelled && reachedCost <= 1.0) {
                minimise(&RepairProblem::drawBack, options.evaluationsToDrawBack);
            }
            result.evaluations = problem.evaluations();
            // Changes that move the creases by less than a cutting accuracy are dropped, and a
            // boundary curvature that nearly vanishes becomes a straight boundary crease: the
            // pattern a designer gets changes only what matters. The coarser rounding first.
            const std::vector<double> rounded = problem.snapped(y, kNegligible);
            const std::vector<double> fine = problem.snapped(y, kNegligibleFine);
            // Judged at the export sampling: the rounded states, else the drawn-back one, else the
            // one stage 1 reached (farther, with more room to the tolerances and the focal margin).
            for (const std::vector<double>* candidate :
                 std::initializer_list<const std::vector<double>*>{&rounded, &fine, &y, &reached}) {
                std::optional<RepairAlternative> judged =
                    judgeAtExportSampling(problem, *candidate, family, project, verification);
                if (!judged) {
                    continue;
                }
                if (judged->state.closes) {
                    result.alternative = std::move(judged);
                    break;
                }
                if (!result.alternative ||
                    judged->state.openness < result.alternative->state.openness) {
                    result.alternative = std::move(judged);
                }
            }
        });
    repair.searched.reserve(families.size());
    std::vector<RepairAlternative> closing;
    for (std::size_t f = 0; f < families.size(); ++f) {
        repair.searched.push_back(families[f].name);
        repair.evaluations += found[f].evaluations;
        repair.cancelled = repair.cancelled || found[f].cancelled;
        if (!found[f].alternative) {
            continue;
        }
        RepairAlternative& a = *found[f].alternative;
        if (a.state.closes) {
            closing.push_back(std::move(a));
        } else if (!repair.leastOpen || a.state.openness < repair.leastOpen->state.openness) {
            repair.leastOpen = std::move(a);
        }
    }
    std::stable_sort(closing.begin(), closing.end(),
                     [](const RepairAlternative& a, const RepairAlternative& b) {
                         return a.distance < b.distance;
                     });
    for (RepairAlternative& a : closing) {
        if (static_cast<int>(repair.alternatives.size()) >= options.alternatives) {
            break;
        }
        const CreasePattern candidate(a.project.pattern);
        const bool same = std::any_of(
            repair.alternatives.begin(), repair.alternatives.end(),
            [&](const RepairAlternative& b) {
                return b.project.pattern.segmentCount == a.project.pattern.segmentCount &&
                       patternDistance(CreasePattern(b.project.pattern), candidate).rms <
                           kSameAlternative * std::min(a.distance, b.distance);
            });
        if (!same) {
            repair.alternatives.push_back(std::move(a));
        }
    }
    if (!repair.alternatives.empty()) {
        repair.leastOpen.reset();
    }
    repair.cancelled = repair.cancelled || (cancel && cancel->load());
    repair.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return repair;
}

}  // namespace rotafold
