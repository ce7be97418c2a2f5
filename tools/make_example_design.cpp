// Developer tool: makes a bundled design for Generate Motion — the pattern (the crease's start
// angle found so that it ends on the rim's middle), a flat key frame and a final key frame whose
// shape is optimised (optimiseShape, mean fold held, checked at the export sampling) from a
// constant fold angle and torsion. The bundled lamp shade and bowl were made with
//   mk resources/examples/lamp-shade-5.rfold "Lamp shade, 5 segments with curved boundary creases:
//   flat to final in 120 frames" 5 0.0015 0.002 arc 108 0 10000 mk resources/examples/bowl-8.rfold
//   "Bowl, 8 segments with an arc rim: flat to final in 120 frames" 8 0 0.002 arc 135 0 10000
// Build (after the dev build):
//   g++ -std=c++20 -O2 -I core/include -isystem /usr/include/eigen3 tools/make_example_design.cpp \
//       build/dev/core/librotafold_core.a -lnlopt -lpthread -o mk
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include "rotafold/crease_pattern.h"
#include "rotafold/evaluation.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"
#include "rotafold/shape_optimizer.h"
using namespace rotafold;
int main(int argc, char** argv) {
    // mk OUT TITLE N k2D kappa rim(arc|straight) foldDeg tau evals
    std::string out = argv[1], title = argv[2];
    int n = atoi(argv[3]);
    double k2d = atof(argv[4]), kappa = atof(argv[5]);
    std::string rim = argv[6];
    double foldDeg = atof(argv[7]), tau = atof(argv[8]);
    int evals = atoi(argv[9]);
    Project p;
    p.title = title;
    p.pattern.segmentCount = n;
    p.pattern.boundaryCurvature = k2d;
    p.pattern.rim = rim == "arc" ? RimShape::Arc : RimShape::Straight;
    p.pattern.creaseCurvature = {kappa};
    // θ0 so that the crease ends on the rim's middle (y = 0), by bisection.
    double lo = -std::numbers::pi / n + 0.02, hi = std::numbers::pi / n - 0.02;
    auto endY = [&](double theta) {
        CreasePatternSpec s = p.pattern;
        s.creaseStartAngle = theta;
        return CreasePattern(s).creaseEnd().y();
    };
    for (int i = 0; i < 80; ++i) {
        double mid = 0.5 * (lo + hi);
        if ((endY(lo) > 0) == (endY(mid) > 0))
            lo = mid;
        else
            hi = mid;
    }
    p.pattern.creaseStartAngle = 0.5 * (lo + hi);
    CreasePattern pattern(p.pattern);
    printf("theta0 %.6f deg, crease length %.3f, end (%.3f, %.3g)\n",
           p.pattern.creaseStartAngle * 180 / std::numbers::pi, pattern.creaseLength(),
           pattern.creaseEnd().x(), pattern.creaseEnd().y());
    p.motion.frameCount = 120;
    KeyFrame flat;
    flat.name = "flat";
    flat.frame = 0;
    flat.fold.foldAngle.assign(5, 0.0);
    flat.fold.torsion.assign(5, 0.0);
    KeyFrame last;
    last.name = "final";
    last.frame = 119;
    last.fold.foldAngle.assign(5, foldDeg * std::numbers::pi / 180);
    last.fold.torsion.assign(5, tau);
    p.keyFrames = {flat, last};
    SegmentBuilder search = makeBuilder(p, p.editSampling);
    SegmentBuilder verify = makeBuilder(p, p.exportSampling);
    PoseOptimizerOptions po;
    PoseOptimizer pose(po);
    SegmentShape shape = search.build(last.fold);
    PoseOptimization start = pose.optimize(shape, search.pattern(), SegmentPose{});
    printf("start: gap %.4f max %.4f\n", start.gapAfter, start.maxGapAfter);
    ShapeOptimizerOptions o;
    o.maxEvaluations = evals;
    o.pose.gapSamples = p.editSampling.gapSamples;
    ShapeOptimization r = optimiseShape(search, last.fold, start.pose, o, nullptr, &verify);
    printf("%s\n", r.summary().c_str());
    p.keyFrames[1].fold = r.fold;
    p.keyFrames[1].pose = r.pose;
    p.validate();
    writeProjectFile(out, p);
    FrameEvaluation e = evaluateKeyFrame(verify, p, 1);
    printf("final at n=161: gap %.4f max %.4f collisions %zu valid %d\n", e.gap.mean, e.gap.max,
           e.collisions.collisions.size(), (int)e.metrics.valid());
}
