#include "rotafold/ruling_design.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rotafold/error.h"
#include "rotafold/pchip.h"
#include "rotafold/segment_builder.h"

namespace rotafold {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
// The builder's thresholds (segment_builder.cpp): flat below this |sin α| (§2.3), and the
// straight-piece rule (§2.2) below this size of both terms of cot β.
constexpr double kFlatSinAlpha = 1e-9;
constexpr double kStraightTolerance = 1e-12;
// Weight of the handle being dragged relative to the others: it is met first.
constexpr double kEmphasisWeight = 1000.0;
// The emphasised handle counts as reached within this [rad] (0.01°).
constexpr double kReachTolerance = 0.01 * kDegree;
// Folds the fit may visit: strictly inside ±180° (FoldParameters::validate) with a margin, and
// the torsion bound of FoldParameters::validate.
constexpr double kMaxFittedFold = kPi - 1e-6;
constexpr double kMaxTorsion = 1.0;
constexpr int kMaxIterations = 200;
// Quadrature grid of the inverse mode that seeds the fit, per ruling control interval.
constexpr int kInverseGridIntervals = 1280;

// β = atan2(|K|, sign(K)·numerator), with the straight-piece rule: MATH.md §1.7, §2.2.
double rulingAngle(double k, double numerator) {
    if (std::abs(k) < kStraightTolerance && std::abs(numerator) < kStraightTolerance) {
        return 0.5 * kPi;
    }
    return std::atan2(std::abs(k), k >= 0.0 ? numerator : -numerator);
}

// What the rulings at arc length s take from the fold angle curve ρ: sin α, κ sin α (κ = κ2D /
// cos α) and α', with α = ρ/2 (MATH.md §1.7).
struct FoldTerms {
    double sinAlpha = 0.0;
    double k = 0.0;
    double rate = 0.0;
};
FoldTerms foldTermsAt(const Pchip& rho, double s, double creaseCurvature) {
    double value = 0.0, rate = 0.0;
    rho.evaluate(s, value, rate);
    const double alpha = 0.5 * value;
    FoldTerms terms;
    terms.sinAlpha = std::sin(alpha);
    terms.k = creaseCurvature * terms.sinAlpha / std::cos(alpha);
    terms.rate = 0.5 * rate;
    return terms;
}
// Flat there (§2.3): the rulings are the limit along a direction, or perpendicular without one.
bool flatAt(const FoldTerms& fold, double torsion) {
    return std::abs(fold.sinAlpha) < kFlatSinAlpha && std::abs(torsion) < kStraightTolerance;
}
void rulingAnglesFrom(const FoldTerms& fold, double torsion, double& left, double& right) {
    left = rulingAngle(fold.k, fold.rate + torsion);
    right = rulingAngle(fold.k, torsion - fold.rate);
}

// The rulings of a fold at arc length s (what SegmentBuilder's sample angles give there).
struct FoldRulings {
    const CreasePattern& pattern;
    Pchip rho, tau;
    std::optional<Pchip> directionRho, directionTau;

    FoldRulings(const CreasePattern& p, const FoldParameters& fold,
                const std::optional<FoldParameters>& direction)
        : pattern(p), rho(fold.foldAngle, p.creaseLength()), tau(fold.torsion, p.creaseLength()) {
        if (direction) {
            directionRho.emplace(direction->foldAngle, p.creaseLength());
            directionTau.emplace(direction->torsion, p.creaseLength());
        }
    }

    void at(double s, double& left, double& right) const {
        const double k2d = pattern.creaseCurvature().value(s);
        const FoldTerms fold = foldTermsAt(rho, s, k2d);
        const double torsion = tau.value(s);
        if (!flatAt(fold, torsion)) {
            rulingAnglesFrom(fold, torsion, left, right);
            return;
        }
        if (!directionRho) {
            left = right = 0.5 * kPi;
            return;
        }
        double a = 0.0, aRate = 0.0;  // limit along (α, τ) = ε(a, t), §2.3
        directionRho->evaluate(s, a, aRate);
        const double k = k2d * 0.5 * a;
        const double numeratorRate = 0.5 * aRate;
        const double numeratorTorsion = directionTau->value(s);
        left = rulingAngle(k, numeratorRate + numeratorTorsion);
        right = rulingAngle(k, numeratorTorsion - numeratorRate);
    }
};

// The fit's unknowns: ρ_1 … ρ_{M−1} (ρ_0 is the anchor) and τ_0 … τ_{M−1}.
class FitProblem {
public:
    FitProblem(const CreasePattern& pattern, const RulingParameters& design, int controlValues,
               const RulingFitOptions& options)
        : m_pattern(pattern), m_design(design), m_controlValues(controlValues) {
        const int points = static_cast<int>(design.leftAngle.size());
        m_arcLength.resize(points);
        m_creaseCurvature.resize(points);
        for (int i = 0; i < points; ++i) {
            m_arcLength[i] = rulingControlArcLength(i, points, pattern.creaseLength());
            m_creaseCurvature[i] = pattern.creaseCurvature().value(m_arcLength[i]);
        }
        m_weight = Eigen::VectorXd::Ones(2 * points);
        if (options.emphasised) {
            m_weight[index(*options.emphasised)] = kEmphasisWeight;
        }
    }

    int unknowns() const { return 2 * m_controlValues - 1; }
    int points() const { return static_cast<int>(m_arcLength.size()); }
    int index(const RulingHandle& handle) const {
        return handle.side == Side::Left ? handle.index : points() + handle.index;
    }

    Eigen::VectorXd pack(const FoldParameters& fold) const {
        Eigen::VectorXd x(unknowns());
        for (int j = 1; j < m_controlValues; ++j) {
            x[j - 1] = fold.foldAngle[j];
        }
        for (int j = 0; j < m_controlValues; ++j) {
            x[m_controlValues - 1 + j] = fold.torsion[j];
        }
        return x;
    }
    FoldParameters unpack(const Eigen::VectorXd& x) const {
        FoldParameters fold;
        fold.foldAngle.resize(m_controlValues);
        fold.torsion.resize(m_controlValues);
        fold.foldAngle[0] = m_design.foldAngleAtStart;
        for (int j = 1; j < m_controlValues; ++j) {
            fold.foldAngle[j] = x[j - 1];
        }
        for (int j = 0; j < m_controlValues; ++j) {
            fold.torsion[j] = x[m_controlValues - 1 + j];
        }
        return fold;
    }
    // Inside the folds a key frame may have, on the anchor's side of flat (a fold cannot cross
    // flat between control values of a design, §1.8).
    bool admissible(const Eigen::VectorXd& x) const {
        const double sign = m_design.foldAngleAtStart > 0.0 ? 1.0 : -1.0;
        for (int j = 1; j < m_controlValues; ++j) {
            if (!(sign * x[j - 1] > 0.0 && sign * x[j - 1] < kMaxFittedFold)) {
                return false;
            }
        }
        for (int j = 0; j < m_controlValues; ++j) {
            if (!(std::abs(x[m_controlValues - 1 + j]) <= kMaxTorsion)) {
                return false;
            }
        }
        return true;
    }

    // Unweighted deviations achieved − design, left then right.
    Eigen::VectorXd deviations(const Eigen::VectorXd& x) const {
        const Pchip rho = foldAngleCurve(x, -1, 0.0), tau = torsionCurve(x, -1, 0.0);
        const int n = points();
        Eigen::VectorXd r(2 * n);
        for (int i = 0; i < n; ++i) {
            double left = 0.0, right = 0.0;
            angles(foldAt(rho, i), tau.value(m_arcLength[i]), left, right);
            r[i] = left - m_design.leftAngle[i];
            r[n + i] = right - m_design.rightAngle[i];
        }
        return r;
    }
    Eigen::VectorXd residuals(const Eigen::VectorXd& x) const {
        return deviations(x).cwiseProduct(m_weight);
    }

    // Central differences; the steps are scaled to each unknown's kind (radians, 1/mm). A fold
    // angle's step leaves the torsion curve as it is and a torsion's the fold angle curve, so
    // each column makes only the curve its unknown is in and takes the other's values at the
    // points from x: the same operations on the same numbers as residuals(x ± step), a
    // third of the work (the fold angle's sine and cosine and its curve's making dominated).
    Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const {
        const int n = points();
        const Pchip rho = foldAngleCurve(x, -1, 0.0), tau = torsionCurve(x, -1, 0.0);
        std::vector<FoldTerms> foldAtX(n);
        std::vector<double> torsionAtX(n);
        for (int i = 0; i < n; ++i) {
            foldAtX[i] = foldAt(rho, i);
            torsionAtX[i] = tau.value(m_arcLength[i]);
        }
        Eigen::MatrixXd j(2 * n, unknowns());
        for (int c = 0; c < unknowns(); ++c) {
            const bool foldAngle = c < m_controlValues - 1;
            const double step = foldAngle ? 1e-6 : 1e-8;
            // The curve of the column's unknown at x + step and at x − step.
            const Pchip plus = foldAngle ? foldAngleCurve(x, c, step) : torsionCurve(x, c, step);
            const Pchip minus = foldAngle ? foldAngleCurve(x, c, -step) : torsionCurve(x, c, -step);
            for (int i = 0; i < n; ++i) {
                double leftPlus = 0.0, rightPlus = 0.0, leftMinus = 0.0, rightMinus = 0.0;
                if (foldAngle) {
                    angles(foldAt(plus, i), torsionAtX[i], leftPlus, rightPlus);
                    angles(foldAt(minus, i), torsionAtX[i], leftMinus, rightMinus);
                } else {
                    angles(foldAtX[i], plus.value(m_arcLength[i]), leftPlus, rightPlus);
                    angles(foldAtX[i], minus.value(m_arcLength[i]), leftMinus, rightMinus);
                }
                // As (residuals(plus) − residuals(minus)) / (2 step), entry by entry.
                j(i, c) = ((leftPlus - m_design.leftAngle[i]) * m_weight[i] -
                           (leftMinus - m_design.leftAngle[i]) * m_weight[i]) /
                          (2.0 * step);
                j(n + i, c) = ((rightPlus - m_design.rightAngle[i]) * m_weight[n + i] -
                               (rightMinus - m_design.rightAngle[i]) * m_weight[n + i]) /
                              (2.0 * step);
            }
        }
        return j;
    }

private:
    FoldTerms foldAt(const Pchip& rho, int i) const {
        return foldTermsAt(rho, m_arcLength[i], m_creaseCurvature[i]);
    }
    // FoldRulings::at without a flat-limit direction: a flat point's rulings are perpendicular.
    static void angles(const FoldTerms& fold, double torsion, double& left, double& right) {
        if (flatAt(fold, torsion)) {
            left = right = 0.5 * kPi;
            return;
        }
        rulingAnglesFrom(fold, torsion, left, right);
    }
    // The fold angle (torsion) curve of x, its unknown `changed` (an index into x; −1: none)
    // moved by `step`.
    Pchip foldAngleCurve(const Eigen::VectorXd& x, int changed, double step) const {
        std::vector<double> values(m_controlValues);
        values[0] = m_design.foldAngleAtStart;
        for (int j = 1; j < m_controlValues; ++j) {
            values[j] = j - 1 == changed ? x[j - 1] + step : x[j - 1];
        }
        return Pchip(std::move(values), m_pattern.creaseLength());
    }
    Pchip torsionCurve(const Eigen::VectorXd& x, int changed, double step) const {
        std::vector<double> values(m_controlValues);
        for (int j = 0; j < m_controlValues; ++j) {
            const int index = m_controlValues - 1 + j;
            values[j] = index == changed ? x[index] + step : x[index];
        }
        return Pchip(std::move(values), m_pattern.creaseLength());
    }

    const CreasePattern& m_pattern;
    const RulingParameters& m_design;
    int m_controlValues;
    std::vector<double> m_arcLength;
    std::vector<double> m_creaseCurvature;  // κ2D at the ruling control points
    Eigen::VectorXd m_weight;
};

struct Solution {
    Eigen::VectorXd x;
    double cost = std::numeric_limits<double>::infinity();
    int iterations = 0;
};

// Levenberg–Marquardt with Marquardt's diagonal scaling: the unknowns differ in kind and size
// (fold angles ~1 rad, torsions ~0.01 /mm).
Solution levenbergMarquardt(const FitProblem& problem, Eigen::VectorXd x) {
    Solution best;
    if (!problem.admissible(x)) {
        return best;
    }
    Eigen::VectorXd r = problem.residuals(x);
    double cost = r.squaredNorm();
    double lambda = 1e-3;
    int iteration = 0;
    // Met to round-off: nothing to improve (also keeps a consistent start exactly).
    const double exact = 1e-26 * static_cast<double>(r.size());
    for (; iteration < kMaxIterations && cost > exact; ++iteration) {
        const Eigen::MatrixXd j = problem.jacobian(x);
        const Eigen::MatrixXd normal = j.transpose() * j;
        const Eigen::VectorXd gradient = j.transpose() * r;
        const Eigen::VectorXd scale = normal.diagonal().cwiseMax(1e-12);
        bool accepted = false;
        double newCost = cost;
        while (lambda < 1e16) {
            Eigen::MatrixXd damped = normal;
            damped.diagonal() += lambda * scale;
            const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
            const Eigen::VectorXd candidate = x + step;
            if (step.allFinite() && problem.admissible(candidate)) {
                const Eigen::VectorXd candidateResiduals = problem.residuals(candidate);
                newCost = candidateResiduals.squaredNorm();
                if (newCost < cost) {
                    x = candidate;
                    r = candidateResiduals;
                    accepted = true;
                    lambda = std::max(lambda / 3.0, 1e-12);
                    break;
                }
            }
            lambda *= 4.0;
        }
        if (!accepted) {
            break;  // no step lowers the cost: a minimum
        }
        const double gain = cost - newCost;
        cost = newCost;
        if (gain <= 1e-15 * cost) {
            break;
        }
    }
    best.x = x;
    best.cost = cost;
    best.iterations = iteration;
    return best;
}

double degrees(double radians) {
    return radians / kDegree;
}

}  // namespace

double rulingControlArcLength(int index, int count, double length) {
    return count <= 1 ? 0.0 : length * index / (count - 1);
}

std::string describeHandle(const RulingHandle& handle) {
    return std::string(handle.side == Side::Left ? "left" : "right") + " ruling " +
           std::to_string(handle.index + 1);
}

void validateRulingDesign(const RulingParameters& design) {
    if (design.leftAngle.empty() || design.leftAngle.size() != design.rightAngle.size()) {
        throw InvalidInputError(
            "a ruling design needs as many left as right ruling angles, at "
            "least one each (got " +
            std::to_string(design.leftAngle.size()) + " left and " +
            std::to_string(design.rightAngle.size()) + " right)");
    }
    if (design.leftAngle.size() > static_cast<std::size_t>(kMaxRulingControlPoints)) {
        throw InvalidInputError("a ruling design may have at most " +
                                std::to_string(kMaxRulingControlPoints) + " control points (got " +
                                std::to_string(design.leftAngle.size()) + ")");
    }
    // A hair of slack: 178° converted to radians and back is 178.00000000000003°.
    const double low = kMinRulingAngleDegrees * kDegree - 1e-12, high = kPi - low;
    for (Side side : {Side::Left, Side::Right}) {
        const auto& angles = side == Side::Left ? design.leftAngle : design.rightAngle;
        for (std::size_t i = 0; i < angles.size(); ++i) {
            if (!(angles[i] >= low && angles[i] <= high)) {
                throw InvalidInputError(
                    describeHandle({static_cast<int>(i), side}) + " is " +
                    formatNumber(degrees(angles[i])) + "°: ruling angles must lie between " +
                    formatNumber(kMinRulingAngleDegrees) + "° and " +
                    formatNumber(180.0 - kMinRulingAngleDegrees) +
                    "° from the crease tangent (closer to the crease the paper would have to "
                    "bend infinitely sharply)");
            }
        }
    }
    if (!std::isfinite(design.foldAngleAtStart) || design.foldAngleAtStart == 0.0 ||
        std::abs(design.foldAngleAtStart) >= kPi) {
        throw InvalidInputError(
            "the fold angle at the crease start must be between -180° and 180° and not 0 (got " +
            formatNumber(degrees(design.foldAngleAtStart)) +
            "°): rulings do not determine how far a flat sheet is folded");
    }
}

RulingParameters rulingsOfFold(const CreasePattern& pattern, const FoldParameters& fold, int count,
                               const std::optional<FoldParameters>& flatLimitDirection) {
    if (count < 1 || count > kMaxRulingControlPoints) {
        throw InvalidInputError("the number of ruling control points must be between 1 and " +
                                std::to_string(kMaxRulingControlPoints) + " (got " +
                                std::to_string(count) + ")");
    }
    fold.validate();
    const FoldRulings rulings(pattern, fold, flatLimitDirection);
    RulingParameters result;
    result.leftAngle.resize(count);
    result.rightAngle.resize(count);
    for (int i = 0; i < count; ++i) {
        rulings.at(rulingControlArcLength(i, count, pattern.creaseLength()), result.leftAngle[i],
                   result.rightAngle[i]);
    }
    result.foldAngleAtStart = rulings.rho.value(0.0);
    return result;
}

RulingParameters resampleRulings(const RulingParameters& design, int count) {
    if (count < 1 || count > kMaxRulingControlPoints) {
        throw InvalidInputError("the number of ruling control points must be between 1 and " +
                                std::to_string(kMaxRulingControlPoints) + " (got " +
                                std::to_string(count) + ")");
    }
    // Over [0, 1]: the positions are fractions of the crease, whatever its length.
    const Pchip left(design.leftAngle, 1.0), right(design.rightAngle, 1.0);
    RulingParameters result;
    result.foldAngleAtStart = design.foldAngleAtStart;
    for (int i = 0; i < count; ++i) {
        const double u = rulingControlArcLength(i, count, 1.0);
        result.leftAngle.push_back(left.value(u));
        result.rightAngle.push_back(right.value(u));
    }
    return result;
}

RulingFit fitFoldToRulings(const CreasePattern& pattern, const RulingParameters& design,
                           const FoldParameters& start, const RulingFitOptions& options) {
    validateRulingDesign(design);
    start.validate();
    const int controlValues = static_cast<int>(start.foldAngle.size());
    if (start.torsion.size() != start.foldAngle.size()) {
        throw InvalidInputError(
            "the fold to start from needs as many torsion as fold angle "
            "control values");
    }
    if (controlValues > kMaxFittedFoldControlValues) {
        throw InvalidInputError(
            "designing by rulings supports up to " + std::to_string(kMaxFittedFoldControlValues) +
            " fold control values (the project has " + std::to_string(controlValues) + ")");
    }
    const int points = static_cast<int>(design.leftAngle.size());
    if (options.emphasised &&
        (options.emphasised->index < 0 || options.emphasised->index >= points)) {
        throw InvalidInputError("there is no " + describeHandle(*options.emphasised));
    }

    // Feasibility by the continuous inverse mode (§1.8): sin α = sin α(0)·exp(∫…) must stay
    // below 1, or the rulings ask for the paper to be folded through itself.
    const InverseFold inverse(pattern, design, kInverseGridIntervals);
    if (inverse.infeasible()) {
        throw GeometryError(
            "these rulings need a fold of 180° or more (sin α reaches " +
            formatNumber(std::round(inverse.maxSinAlpha() * 1000.0) / 1000.0) +
            " at s = " + formatNumber(std::round(inverse.maxSinAlphaArcLength() * 10.0) / 10.0) +
            " mm, it must stay below 1): turn the rulings the other way or "
            "fold less at the crease start");
    }

    const FitProblem problem(pattern, design, controlValues, options);
    FoldParameters anchored = start;
    anchored.foldAngle[0] = design.foldAngleAtStart;
    Solution best = levenbergMarquardt(problem, problem.pack(anchored));
    if (best.cost > 0.0) {
        const Solution seeded =
            levenbergMarquardt(problem, problem.pack(inverse.toFoldParameters(controlValues)));
        if (seeded.cost < best.cost) {
            best = seeded;
        }
    }
    if (!std::isfinite(best.cost)) {
        throw GeometryError("no fold of the key frame's " + std::to_string(controlValues) +
                            " control values makes these rulings");
    }

    RulingFit fit;
    fit.fold = problem.unpack(best.x);
    fit.iterations = best.iterations;
    fit.achieved = rulingsOfFold(pattern, fit.fold, points);
    const Eigen::VectorXd deviations = problem.deviations(best.x);
    Eigen::Index worst = 0;
    fit.worstDeviation = deviations.cwiseAbs().maxCoeff(&worst);
    fit.worstHandle = {static_cast<int>(worst % points), worst < points ? Side::Left : Side::Right};
    if (options.emphasised) {
        const double missed = std::abs(deviations[problem.index(*options.emphasised)]);
        if (missed > kReachTolerance) {
            const int i = options.emphasised->index;
            const double wanted =
                options.emphasised->side == Side::Left ? design.leftAngle[i] : design.rightAngle[i];
            const double reached = options.emphasised->side == Side::Left
                                       ? fit.achieved.leftAngle[i]
                                       : fit.achieved.rightAngle[i];
            throw GeometryError(
                "the fold's " + std::to_string(controlValues) + " control values cannot turn " +
                describeHandle(*options.emphasised) + " to " +
                formatNumber(std::round(degrees(wanted) * 10.0) / 10.0) + "° (the nearest is " +
                formatNumber(std::round(degrees(reached) * 10.0) / 10.0) +
                "°); more fold control values give the rulings more freedom");
        }
    }
    return fit;
}

}  // namespace rotafold
