// Developer probe: adaptive key-framing of the sphere (it made the hand-made motion that is now the
// tests' fixture tests/data/origami-sphere-6-handmade.rfold). Starts from the reference keys
// (flat, dome, closed) on a 120-frame motion; while some frame's pose-optimised gap exceeds the
// tolerance (or its rulings are invalid), optimises the shape of the worst frame near its
// interpolated state and adds it as a key frame.
#include <cmath>
#include <cstdio>
#include <nlopt.hpp>
#include "core/test_support.h"
#include "rotafold/metrics.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"
using namespace rotafold;
constexpr double D = M_PI / 180;

struct Search {
    const SegmentBuilder* builder;
    PoseOptimizer opt;
    SegmentPose start;
    SegmentShape shape;
    std::vector<double> x0;
    double target, minMargin, weight;
    int evals = 0;
    double best = 1e18;
    std::vector<double> bestX;
    SegmentPose bestPose;
    double bestGap = 0;
    static FoldParameters fold(const std::vector<double>& x) {
        FoldParameters f;
        f.foldAngle.resize(5);
        f.torsion.resize(5);
        for (int j = 0; j < 5; ++j) {
            f.foldAngle[j] = x[j] * D;
            f.torsion[j] = x[5 + j] * 1e-3;
        }
        return f;
    }
    double cost(const std::vector<double>& x) {
        ++evals;
        // hold the mean fold progress
        double m = 0, m0 = 0;
        for (int j = 0; j < 5; ++j) {
            m += x[j];
            m0 += x0[j];
        }
        std::vector<double> y = x;
        for (int j = 0; j < 5; ++j)
            y[j] += (m0 - m) / 5;
        FoldParameters f = fold(y);
        for (double r : f.foldAngle)
            if (r > 176 * D || r < 1 * D)
                return 1e3;
        builder->build(f, {}, shape);
        SegmentMetrics mm = measureSegment(shape);
        double pen = 0;
        if (!mm.valid())
            pen += 5 + 0.01 * mm.rulingCrossingCount() + mm.focal.violations * 0.1;
        if (mm.focal.margin < minMargin)
            pen += 20 * (minMargin - mm.focal.margin);
        auto r = opt.optimize(shape, builder->pattern(), start);
        double dev = 0;
        for (int j = 0; j < 5; ++j)
            dev += std::pow((y[j] - x0[j]) / 10.0, 2) + std::pow(y[5 + j] - x0[5 + j], 2);
        double c = 10 * std::max(0.0, r.gapAfter - target) + weight * dev + pen;
        if (c < best) {
            best = c;
            bestX = y;
            bestPose = r.pose;
            bestGap = r.gapAfter;
        }
        return c;
    }
};

int main(int argc, char** argv) {
    Project ref = readProjectFile(argv[1]);
    const double tolerance = atof(argv[2]);
    const int sampling = atoi(argv[3]);
    Project p = ref;
    p.title = "Origami sphere, 6 segments";
    p.motion.frameCount = 120;
    p.keyFrames[1].frame = 60;
    p.keyFrames[2].frame = 119;
    MotionEvaluationOptions o;
    o.sampling = test::samplingWith(sampling);
    o.measureCollisions = false;
    const SegmentBuilder builder = test::builderFor(p.pattern, sampling);
    for (int round = 0; round < 30; ++round) {
        MotionEvaluator e;
        e.evaluate(p, o);
        int worst = -1;
        double worstGap = tolerance;
        for (int f = 0; f < 120; ++f) {
            const auto& fr = e.frames()[f];
            double g = fr.evaluation.gap.mean + (fr.valid() ? 0 : 100);
            if (fr.state.keyIndex < 0 && g > worstGap) {
                worstGap = g;
                worst = f;
            }
        }
        printf("round %d keys %zu worst frame %d gap %.4f\n", round, p.keyFrames.size(), worst,
               worstGap);
        if (worst < 0)
            break;
        const auto& fr = e.frames()[worst];
        Search s{&builder, PoseOptimizer{}, fr.state.pose, {}, {}, 0.5 * tolerance, 0.06, 0.01};
        s.x0.resize(10);
        for (int j = 0; j < 5; ++j) {
            s.x0[j] = fr.state.fold.foldAngle[j] / D;
            s.x0[5 + j] = fr.state.fold.torsion[j] * 1e3;
        }
        nlopt::opt opt(nlopt::LN_SBPLX, 10);
        opt.set_min_objective([](const std::vector<double>& v, std::vector<double>&,
                                 void* d) { return static_cast<Search*>(d)->cost(v); },
                              &s);
        opt.set_maxeval(2500);
        opt.set_xtol_abs(1e-5);
        std::vector<double> step(10);
        for (int j = 0; j < 5; ++j) {
            step[j] = 2;
            step[5 + j] = 0.5;
        }
        opt.set_initial_step(step);
        std::vector<double> x = s.x0;
        double c;
        try {
            opt.optimize(x, c);
        } catch (...) {
        }
        KeyFrame key;
        key.name = "";
        key.frame = worst;
        key.fold = Search::fold(s.bestX);
        key.pose = s.bestPose;
        printf("  frame %d: gap %.4f -> %.4f  cost %.4f evals %d\n  rho", worst,
               fr.evaluation.gap.mean, s.bestGap, s.best, s.evals);
        for (double r : key.fold.foldAngle)
            printf(" %.3f", r / D);
        printf("\n  tau");
        for (double t : key.fold.torsion)
            printf(" %.5f", t * 1e3);
        printf("\n");
        fflush(stdout);
        p.keyFrames.insert(p.keyFrames.begin() + p.keyFrameInsertionIndex(worst), key);
    }
    writeProjectFile(argv[4], p);
    MotionEvaluator e;
    e.evaluate(p, o);
    for (int f = 0; f < 120; ++f) {
        const auto& fr = e.frames()[f];
        printf("%3d key %2d gap %.4f max %.3f valid %d margin %.3f\n", f, fr.state.keyIndex,
               fr.evaluation.gap.mean, fr.evaluation.gap.max, fr.valid(),
               fr.evaluation.metrics.focal.margin);
    }
}
