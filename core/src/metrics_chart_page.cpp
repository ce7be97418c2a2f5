#include "rotafold/metrics_chart_page.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "rotafold/error.h"

namespace rotafold {

namespace {

// A round step giving about `count` intervals up to `maximum`.
double niceStep(double maximum, int count) {
    const double raw = maximum / count;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double factor : {1.0, 2.0, 2.5, 5.0, 10.0}) {
        if (factor * power >= raw) {
            return factor * power;
        }
    }
    return 10.0 * power;
}

std::string format(double value, double step) {
    std::ostringstream out;
    int decimals = 0;
    while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                    std::round(step * std::pow(10.0, decimals))) > 1e-6) {
        ++decimals;
    }
    out << std::fixed << std::setprecision(decimals) << value;
    return out.str();
}

}  // namespace

VectorPage metricsChartPage(const Project& project, const std::vector<FrameResult>& frames,
                            double widthMm, double heightMm) {
    if (static_cast<int>(frames.size()) != project.motion.frameCount) {
        throw InvalidInputError("the evaluated motion does not belong to this project (" +
                                std::to_string(frames.size()) + " frames, the project has " +
                                std::to_string(project.motion.frameCount) + ")");
    }
    if (!(widthMm >= 60.0 && heightMm >= 40.0 && widthMm <= 2000.0 && heightMm <= 2000.0)) {
        throw InvalidInputError("a chart must be from 60 × 40 mm to 2 × 2 m");
    }
    const Rgb gapColour{40, 90, 200}, maxGapColour{120, 160, 230}, flatnessColour{200, 110, 20};
    VectorPage page;
    page.widthMm = widthMm;
    page.heightMm = heightMm;
    page.background = Rgb{255, 255, 255};
    const double left = 18.0, right = widthMm - 20.0, top = 14.0, bottom = heightMm - 12.0;
    page.drawingArea =
        Eigen::AlignedBox2d(Eigen::Vector2d(left, top), Eigen::Vector2d(right, bottom));

    std::vector<int> shown;
    double gapMax = 0.0, flatnessMax = 0.0;
    for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
        if (frames[f].evaluation.shape.vertices3d.empty()) {
            continue;
        }
        shown.push_back(f);
        gapMax = std::max(gapMax, frames[f].evaluation.gap.max);
        flatnessMax = std::max(flatnessMax, frames[f].evaluation.metrics.flatnessMax);
    }
    const int lastFrame = std::max(1, project.motion.frameCount - 1);
    const double gapStep = niceStep(std::max(gapMax, 1e-6), 5);
    const double gapTop = gapStep * std::ceil(std::max(gapMax, 1e-6) / gapStep);
    const double flatStep = niceStep(std::max(flatnessMax, 1e-9), 5);
    const double flatTop = flatStep * std::ceil(std::max(flatnessMax, 1e-9) / flatStep);
    auto x = [&](double frame) { return left + (right - left) * frame / lastFrame; };
    auto yGap = [&](double v) { return bottom - (bottom - top) * v / gapTop; };
    auto yFlat = [&](double v) { return bottom - (bottom - top) * v / flatTop; };

    // Key frames under the curves.
    for (const KeyFrame& key : project.keyFrames) {
        page.sheet.push_back({"key-frame",
                              Stroke{{170, 170, 170}, 0.2, {1.0, 1.0}},
                              {{x(key.frame), top}, {x(key.frame), bottom}},
                              false});
    }
    // Curves, broken where a frame was not evaluated.
    auto curve = [&](const char* role, const Stroke& stroke, auto value, auto y) {
        PagePath path{role, stroke, {}, false};
        int previous = -2;
        for (int f : shown) {
            if (f != previous + 1 && path.points.size() > 0) {
                page.sheet.push_back(path);
                path.points.clear();
            }
            path.points.emplace_back(x(f), y(value(frames[f])));
            previous = f;
        }
        if (path.points.size() == 1) {
            path.points.push_back(path.points.front() + Eigen::Vector2d(0.2, 0.0));
        }
        if (!path.points.empty()) {
            page.sheet.push_back(path);
        }
    };
    curve(
        "max-gap", Stroke{maxGapColour, 0.3, {1.2, 0.8}},
        [](const FrameResult& r) { return r.evaluation.gap.max; }, yGap);
    curve(
        "mean-gap", Stroke{gapColour, 0.5, {}},
        [](const FrameResult& r) { return r.evaluation.gap.mean; }, yGap);
    curve(
        "flatness", Stroke{flatnessColour, 0.35, {}},
        [](const FrameResult& r) { return r.evaluation.metrics.flatnessMax; }, yFlat);

    // Axes, ticks and labels.
    const Stroke axis{{0, 0, 0}, 0.25, {}}, grid{{225, 225, 225}, 0.15, {}};
    page.furniture.push_back(
        {"axis", axis, {{left, top}, {left, bottom}, {right, bottom}, {right, top}}, false});
    const double label = 2.6;
    for (int k = 0; k * gapStep <= gapTop + 1e-12; ++k) {
        const double y = yGap(k * gapStep);
        page.sheet.insert(page.sheet.begin(), {"grid", grid, {{left, y}, {right, y}}, false});
        page.furniture.push_back({"axis", axis, {{left - 1.2, y}, {left, y}}, false});
        page.texts.push_back({{left - 1.8, y + 0.9},
                              label,
                              format(k * gapStep, gapStep),
                              TextAnchor::End,
                              gapColour});
    }
    for (int k = 0; k * flatStep <= flatTop * (1.0 + 1e-9); ++k) {
        const double y = yFlat(k * flatStep);
        page.furniture.push_back({"axis", axis, {{right, y}, {right + 1.2, y}}, false});
        std::ostringstream text;
        text << std::setprecision(2) << k * flatStep;
        page.texts.push_back(
            {{right + 1.8, y + 0.9}, label, text.str(), TextAnchor::Start, flatnessColour});
    }
    const double frameStep = std::max(1.0, niceStep(lastFrame, 8));
    for (double f = 0.0; f <= lastFrame + 1e-9; f += frameStep) {
        page.furniture.push_back({"axis", axis, {{x(f), bottom}, {x(f), bottom + 1.2}}, false});
        page.texts.push_back({{x(f), bottom + 4.2}, label, format(f, 1.0), TextAnchor::Middle});
    }
    page.texts.push_back(
        {{0.5 * (left + right), heightMm - 2.0}, label, "frame", TextAnchor::Middle});
    page.texts.push_back(
        {{5.0, 0.5 * (top + bottom)}, label, "gap [mm]", TextAnchor::Middle, gapColour, true});
    page.texts.push_back({{widthMm - 2.0, 0.5 * (top + bottom)},
                          label,
                          "max quad flatness [mm]",
                          TextAnchor::Middle,
                          flatnessColour,
                          true});
    // Title and legend.
    const std::string title =
        (project.title.empty() ? std::string("Motion") : project.title) + " — metrics per frame";
    page.texts.push_back({{left, 6.0}, 3.4, title});
    double legendX = left;
    const std::pair<const char*, Stroke> legend[] = {
        {"mean gap", Stroke{gapColour, 0.5, {}}},
        {"max gap", Stroke{maxGapColour, 0.3, {1.2, 0.8}}},
        {"max quad flatness", Stroke{flatnessColour, 0.35, {}}},
        {"key frames", Stroke{{170, 170, 170}, 0.2, {1.0, 1.0}}}};
    for (const auto& [name, stroke] : legend) {
        page.furniture.push_back(
            {"legend", stroke, {{legendX, 10.6}, {legendX + 6.0, 10.6}}, false});
        page.texts.push_back({{legendX + 7.0, 11.5}, label, name});
        legendX += 7.0 + 0.56 * label * std::string(name).size() + 5.0;
    }
    return page;
}

}  // namespace rotafold
