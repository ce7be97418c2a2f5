#include "closure_oracle.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/segment_builder.h"

namespace rotafold::test {

namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;
constexpr double kTorsionUnit = 1e-3;  // the torsion variables are in 1e-3 /mm

// Uniform doubles in [0, 1) from the standard's fully specified 64-bit Mersenne twister, mapped
// by hand (std::uniform_real_distribution differs between libraries).
class Draws {
public:
    explicit Draws(std::uint64_t seed) : m_engine(seed) {}
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
    int below(int count) { return std::min(count - 1, static_cast<int>(uniform() * count)); }

private:
    std::mt19937_64 m_engine;
};

// What a candidate costs: openness of the gap in units of the tolerances (≤ 1: closed), plus a
// penalty for every broken requirement, so that a closed state with valid rulings and no
// collision is < 1 and nothing else is.
struct Judged {
    double cost = std::numeric_limits<double>::infinity();
    bool closes = false;
    double gap = 0.0, maxGap = 0.0, collisionDepth = 0.0, focalMargin = 0.0;
    bool rulingsValid = false;
    SegmentPose pose;
};

class Judge {
public:
    Judge(const SegmentBuilder& builder, const ClosureOracleOptions& options, int gapSamples,
          int poseIterations)
        : m_builder(builder), m_options(options) {
        PoseOptimizerOptions pose;
        pose.gapSamples = gapSamples;
        pose.maxIterations = poseIterations;
        pose.maxSeconds = 600.0;  // the iterations bound the work: reproducible
        m_poses.setOptions(pose);
        m_collisions.contactTolerance = options.contactTolerance;
    }

    Judged operator()(const FoldParameters& fold) {
        Judged judged;
        double meanFold = 0.0;
        for (double rho : fold.foldAngle) {
            meanFold += rho / static_cast<double>(fold.foldAngle.size());
        }
        const double outside = std::max(
            {0.0, m_options.lowestMeanFold - meanFold, meanFold - m_options.highestMeanFold});
        try {
            m_builder.build(fold, {}, m_shape);
        } catch (const Error&) {
            return judged;
        }
        const SegmentMetrics rulings = measureRulings(m_shape);
        judged.rulingsValid = rulings.valid();
        judged.focalMargin = rulings.focal.margin;
        const PoseOptimization posed =
            m_poses.optimize(m_shape, m_builder.pattern(), SegmentPose{});
        judged.pose = posed.pose;
        judged.gap = posed.gapAfter;
        judged.maxGap = posed.maxGapAfter;
        double cost = std::max(judged.gap / m_options.meanGapTolerance,
                               judged.maxGap / m_options.maxGapTolerance);
        // Broken rulings: 1 + how far, so that any valid state is preferred.
        if (!judged.rulingsValid) {
            cost += 2.0 + 0.1 * rulings.rulingCrossingCount();
        } else if (judged.focalMargin < m_options.focalMargin) {
            cost += 1.0 + 10.0 * (m_options.focalMargin - judged.focalMargin);
        }
        cost += outside * kDegrees;
        // Collisions only matter for a state that is otherwise closed (they cost 3 ms a check).
        if (cost <= 1.0) {
            judged.collisionDepth = findCollisions(m_shape, judged.pose,
                                                   m_builder.pattern().segmentCount(), m_collisions)
                                        .maxDepth;
            if (judged.collisionDepth > 0.0) {
                cost += 1.0 + judged.collisionDepth / m_options.contactTolerance;
            }
        }
        judged.cost = cost;
        judged.closes = cost <= 1.0;
        return judged;
    }

private:
    const SegmentBuilder& m_builder;
    const ClosureOracleOptions& m_options;
    PoseOptimizer m_poses;
    CollisionOptions m_collisions;
    SegmentShape m_shape;
};

// y = (ρ_j [deg], τ_j [1e-3/mm]).
FoldParameters foldOf(const std::vector<double>& y, int controls) {
    FoldParameters fold;
    fold.foldAngle.clear();
    fold.torsion.clear();
    for (int j = 0; j < controls; ++j) {
        fold.foldAngle.push_back(y[static_cast<std::size_t>(j)] / kDegrees);
        fold.torsion.push_back(y[static_cast<std::size_t>(controls + j)] * kTorsionUnit);
    }
    return fold;
}

}  // namespace

std::string ClosureOracleResult::describe() const {
    std::ostringstream out;
    out.precision(4);
    out << (closes ? "closed" : "open") << " state at a mean fold of " << meanFold * kDegrees
        << "°: mean gap " << gap << " mm, max " << maxGap << " mm, collisions " << collisionDepth
        << " mm deep, rulings " << (rulingsValid ? "valid" : "invalid") << ", focal margin "
        << focalMargin << "; fold";
    for (double rho : fold.foldAngle) {
        out << ' ' << rho * kDegrees;
    }
    out << " deg, torsion";
    for (double tau : fold.torsion) {
        out << ' ' << tau;
    }
    out << " /mm (" << evaluations << " evaluations, " << seconds << " s)";
    return out.str();
}

ClosureOracleResult searchClosedState(const Project& design, const ClosureOracleOptions& options,
                                      const std::atomic<bool>* cancel) {
    const auto began = std::chrono::steady_clock::now();
    const CreasePattern pattern(design.pattern);
    Sampling searchSampling = design.exportSampling;
    searchSampling.creaseSamples = options.searchCreaseSamples;
    const SegmentBuilder search(pattern, searchSampling);
    const SegmentBuilder verification(pattern, design.exportSampling);
    const int controls = options.controlValues;
    const auto size = static_cast<std::size_t>(2 * controls);
    std::vector<double> lower(size), upper(size);
    for (int j = 0; j < controls; ++j) {
        lower[static_cast<std::size_t>(j)] = options.foldAngleMin * kDegrees;
        upper[static_cast<std::size_t>(j)] = options.foldAngleMax * kDegrees;
        lower[static_cast<std::size_t>(controls + j)] = -options.torsionBound / kTorsionUnit;
        upper[static_cast<std::size_t>(controls + j)] = options.torsionBound / kTorsionUnit;
    }
    const int threads = threadCount(options.threads);
    std::vector<Judge> judges;
    judges.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
        judges.emplace_back(search, options, 50, 60);
    }
    Judge verify(verification, options, design.exportSampling.gapSamples, 200);

    ClosureOracleResult result;
    double bestCost = std::numeric_limits<double>::infinity();
    const auto population = static_cast<std::size_t>(options.population);
    for (int restart = 0; restart < options.restarts && !result.closes; ++restart) {
        Draws draws(options.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(restart));
        // The first population: fold profiles of a mean inside the band (a uniform box would
        // put most of them at the band's middle), each value spread around it, torsion uniform.
        std::vector<std::vector<double>> members(population, std::vector<double>(size));
        for (std::vector<double>& y : members) {
            const double level =
                (options.lowestMeanFold +
                 draws.uniform() * (options.highestMeanFold - options.lowestMeanFold)) *
                kDegrees;
            const double spread = 60.0 * draws.uniform();
            for (std::size_t j = 0; j < size; ++j) {
                y[j] = j < static_cast<std::size_t>(controls)
                           ? level + spread * (2.0 * draws.uniform() - 1.0)
                           : lower[j] + draws.uniform() * (upper[j] - lower[j]);
                y[j] = std::clamp(y[j], lower[j], upper[j]);
            }
        }
        std::vector<double> cost(population);
        auto evaluate = [&](const std::vector<std::vector<double>>& ys, std::vector<Judged>& out) {
            out.assign(ys.size(), Judged{});
            parallelFor(static_cast<int>(ys.size()), threads, cancel, [&](int k, int worker) {
                out[static_cast<std::size_t>(k)] = judges[static_cast<std::size_t>(worker)](
                    foldOf(ys[static_cast<std::size_t>(k)], controls));
            });
            result.evaluations += static_cast<int>(ys.size());
        };
        std::vector<Judged> judged;
        evaluate(members, judged);
        for (std::size_t k = 0; k < population; ++k) {
            cost[k] = judged[k].cost;
        }
        // DE/rand/1/bin with the scale dithered per generation, the crossover rate 0.9.
        for (int generation = 0; generation < options.generations; ++generation) {
            if (cancel && cancel->load()) {
                break;
            }
            if (*std::min_element(cost.begin(), cost.end()) <= 1.0) {
                break;  // closed at the search sampling: verify
            }
            const double scale = 0.5 + 0.5 * draws.uniform();
            std::vector<std::vector<double>> trials(population);
            for (std::size_t k = 0; k < population; ++k) {
                int a, b, c;
                do {
                    a = draws.below(options.population);
                } while (a == static_cast<int>(k));
                do {
                    b = draws.below(options.population);
                } while (b == static_cast<int>(k) || b == a);
                do {
                    c = draws.below(options.population);
                } while (c == static_cast<int>(k) || c == a || c == b);
                std::vector<double> trial = members[k];
                const int forced = draws.below(static_cast<int>(size));
                for (std::size_t j = 0; j < size; ++j) {
                    if (static_cast<int>(j) == forced || draws.uniform() < 0.9) {
                        double v = members[static_cast<std::size_t>(a)][j] +
                                   scale * (members[static_cast<std::size_t>(b)][j] -
                                            members[static_cast<std::size_t>(c)][j]);
                        // Beyond a bound: halfway between the parent and the bound.
                        if (v < lower[j]) {
                            v = 0.5 * (members[k][j] + lower[j]);
                        } else if (v > upper[j]) {
                            v = 0.5 * (members[k][j] + upper[j]);
                        }
                        trial[j] = v;
                    }
                }
                trials[k] = std::move(trial);
            }
            evaluate(trials, judged);
            for (std::size_t k = 0; k < population; ++k) {
                if (judged[k].cost <= cost[k]) {
                    cost[k] = judged[k].cost;
                    members[k] = std::move(trials[k]);
                }
            }
        }
        // The restart's best few verified at the export sampling (its gap optimised again there).
        std::vector<std::size_t> order(population);
        for (std::size_t k = 0; k < population; ++k) {
            order[k] = k;
        }
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t x, std::size_t y) { return cost[x] < cost[y]; });
        for (std::size_t r = 0; r < std::min<std::size_t>(3, population); ++r) {
            const FoldParameters fold = foldOf(members[order[r]], controls);
            const Judged verdict = verify(fold);
            ++result.evaluations;
            if (verdict.cost < bestCost) {
                bestCost = verdict.cost;
                result.closes = verdict.closes;
                result.fold = fold;
                result.pose = verdict.pose;
                result.gap = verdict.gap;
                result.maxGap = verdict.maxGap;
                result.collisionDepth = verdict.collisionDepth;
                result.focalMargin = verdict.focalMargin;
                result.rulingsValid = verdict.rulingsValid;
                double mean = 0.0;
                for (double rho : fold.foldAngle) {
                    mean += rho / static_cast<double>(controls);
                }
                result.meanFold = mean;
            }
            if (result.closes) {
                break;
            }
        }
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return result;
}

}  // namespace rotafold::test
