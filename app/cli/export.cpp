// rotafold-cli export FILE -o OUT: every export format.
#include <QGuiApplication>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <ostream>

#include "cli/common.h"
#include "rotafold/atomic_file.h"
#include "rotafold/crease_pattern_print.h"
#include "rotafold/data_export.h"
#include "rotafold/error.h"
#include "rotafold/export_frames.h"
#include "rotafold/fold_format.h"
#include "rotafold/mesh_export.h"
#include "rotafold/metrics_chart_page.h"
#include "rotafold/model/page_painter.h"
#include "rotafold/motion.h"
#include "rotafold/vector_page.h"
#ifdef ROTAFOLD_HAVE_RENDER
#include "rotafold/render/animation_export.h"
#endif

namespace rotafold::cli {

namespace {

// What to export, from --format or else from the output file's extension.
std::string exportFormat(const Arguments& arguments) {
    if (arguments.text(Option::Format)) {
        return *arguments.text(Option::Format);
    }
    std::string extension = std::filesystem::path(*arguments.text(Option::Output)).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* known : {".fold", ".obj", ".ply", ".stl", ".gltf", ".glb", ".svg", ".pdf"}) {
        if (extension == known) {
            return extension.substr(1);
        }
    }
    for (const char* video : {".gif", ".mp4", ".mkv", ".webm", ".ogv"}) {
        if (extension == video) {
            return extension == ".gif" ? "gif" : "video";
        }
    }
    if (extension == ".png") {
        throw UsageError(
            "a .png file can be the animation (a numbered sequence) or the metrics "
            "chart: give --format png or --format chart-png");
    }
    if (extension == ".csv") {
        throw UsageError(
            "a .csv file can hold the metrics or the parameters: give --format "
            "metrics-csv or --format parameters-csv");
    }
    throw UsageError("cannot tell the format from '" + *arguments.text(Option::Output) +
                     "': give --format (fold, obj, ply, stl, gltf, glb, svg, pdf, metrics-csv, "
                     "parameters-csv, chart-svg, chart-png)");
}

// The frames a FOLD or mesh export writes: --frame K, --frames all|keys (--all-frames), or
// by default the key frames.
void selectExportFrames(const Project& project, const Arguments& arguments, ExportOptions& exported) {
    if (arguments.flag(Option::AllFrames) || arguments.text(Option::Frames)) {
        exported.frames = selectedFrames(project, arguments);
    } else if (arguments.text(Option::Frame) && project.keyFrameAt(findFrame(project, *arguments.text(Option::Frame))) < 0) {
        exported.frames = {findFrame(project, *arguments.text(Option::Frame))};
    } else {
        exported.keyFrames = selectedKeyFrames(project, arguments);
    }
}

void evaluateAll(const Project& project, const Sampling& sampling, MotionEvaluator& evaluator) {
    MotionEvaluationOptions evaluation;
    evaluation.sampling = sampling;
    evaluator.evaluate(project, evaluation);
}

int exportAnimationCommand(const Project& project, const Sampling& sampling, const Arguments& arguments,
                           const std::string& format, const std::filesystem::path& target,
                           std::ostream& out) {
#ifdef ROTAFOLD_HAVE_RENDER
    render::AnimationOptions animation;
    if (arguments.text(Option::Resolution)) {
        const auto [width, height] = parseSize(*arguments.text(Option::Resolution), "--resolution");
        animation.width = static_cast<int>(width);
        animation.height = static_cast<int>(height);
        if (animation.width != width || animation.height != height) {
            throw UsageError("--resolution takes whole pixels, e.g. 960x720");
        }
    }
    animation.framesPerSecond = arguments.length(Option::Fps).value_or(animation.framesPerSecond);
    if (arguments.text(Option::Frame)) {
        throw UsageError("an animation shows several frames: use --frames all|keys");
    }
    animation.frames = selectedFrames(project, arguments);
    const render::AnimationFormat kind = format == "png"   ? render::AnimationFormat::PngSequence
                                         : format == "gif" ? render::AnimationFormat::Gif
                                                           : render::AnimationFormat::Video;
    if (kind == render::AnimationFormat::Video) {
        render::animationFormatFor(target);  // a video container the extension names
    }
    const auto paths = render::exportAnimation(project, kind, target, sampling, animation);
    out << "wrote "
        << (paths.size() == 1 ? paths.front().string()
                              : paths.front().string() + " … " + paths.back().string())
        << " (" << animation.frames.size() << " frames, " << animation.width << " x "
        << animation.height << " pixels, " << animation.framesPerSecond << " fps)\n";
    return kOk;
#else
    (void)project;
    (void)sampling;
    (void)arguments;
    (void)format;
    (void)target;
    (void)out;
    throw Error(
        "this build of rotafold-cli has no renderer (it was built without VTK): "
        "animations cannot be exported");
#endif
}
}  // namespace

int exportCommand(const Arguments& arguments, std::ostream& out) {
    if (!arguments.text(Option::Output)) {
        throw UsageError("export needs an output file: -o OUT");
    }
    const std::string format = exportFormat(arguments);
    const Project project = loadProject(arguments.file());
    const Sampling sampling = samplingFor(project, arguments);
    const std::filesystem::path target(*arguments.text(Option::Output));
    ExportOptions exportOptions;
    exportOptions.sampling = sampling;
    exportOptions.creator = "Rotafold " ROTAFOLD_VERSION;

    if (format == "fold") {
        selectExportFrames(project, arguments, exportOptions);
        writeTextFileAtomically(target, exportFold(project, exportOptions));
        out << "wrote " << target.string() << " (FOLD 1.2, "
            << exportOptions.frames.size() + exportOptions.keyFrames.size()
            << " folded frame(s))\n";
        return kOk;
    }
    if (format == "obj" || format == "ply" || format == "stl" || format == "gltf" ||
        format == "glb") {
        selectExportFrames(project, arguments, exportOptions);
        for (const auto& path :
             exportMeshFiles(project, exportOptions, meshFormatFromName(format), target)) {
            out << "wrote " << path.string() << '\n';
        }
        return kOk;
    }
    if (format == "svg" || format == "pdf") {
        if (arguments.text(Option::Frames) || arguments.flag(Option::AllFrames)) {
            throw UsageError("a crease pattern shows one frame's rulings: use --frame K");
        }
        PageSetup setup = pageSetupFromName(arguments.text(Option::Page).value_or("A4"));
        if (arguments.flag(Option::Landscape)) {
            std::swap(setup.widthMm, setup.heightMm);
        }
        setup.marginMm = arguments.length(Option::Margin).value_or(setup.marginMm);
        setup.overlapMm = arguments.length(Option::Overlap).value_or(setup.overlapMm);
        PrintStyle style;
        const std::string styleName = arguments.text(Option::Style).value_or("colour");
        if (styleName == "dashes") {
            style.mountainValley = MountainValleyStyle::Dashes;
        } else if (styleName != "colour" && styleName != "color") {
            throw UsageError("--style takes colour or dashes (got '" + styleName + "')");
        }
        // The rulings of --frame K, by default of the last key frame (the folded target).
        if (arguments.text(Option::Frame)) {
            exportOptions.frames = {findFrame(project, *arguments.text(Option::Frame))};
        } else {
            exportOptions.keyFrames = {static_cast<int>(project.keyFrames.size()) - 1};
        }
        const ExportedFrame frame = collectExportFrames(project, exportOptions).front();
        const auto gui = format == "pdf" ? guiApplication() : nullptr;
        const model::CreasePatternFiles written = model::writeCreasePatternFiles(
            target, project, frame, sampling, setup, style, arguments.flag(Option::Rulings),
            QStringLiteral("Rotafold " ROTAFOLD_VERSION));
        for (const auto& path : written.files) {
            out << "wrote " << path.string() << '\n';
        }
        out << "(" << written.pages << " page(s) of " << written.pageWidthMm << " x "
            << written.pageHeightMm << " mm)\n";
        return kOk;
    }
    if (format == "metrics-csv" || format == "parameters-csv" || format == "chart-svg" ||
        format == "chart-png") {
        if (arguments.text(Option::Frame) || arguments.text(Option::Frames) || arguments.flag(Option::AllFrames)) {
            throw UsageError(
                "tables and charts cover every frame of the motion: drop --frame "
                "and --frames");
        }
        MotionEvaluator evaluator;
        evaluateAll(project, sampling, evaluator);
        if (format == "metrics-csv") {
            writeTextFileAtomically(target, metricsCsv(project, evaluator.frames()));
        } else if (format == "parameters-csv") {
            const CreasePattern pattern(project.pattern, sampling.curveSegments);
            writeTextFileAtomically(
                target, parametersCsv(project, evaluator.frames(), pattern.creaseLength()));
        } else {
            const auto [width, height] = parseSize(arguments.text(Option::Size).value_or("160x90"), "--size");
            const VectorPage chart = metricsChartPage(project, evaluator.frames(), width, height);
            if (format == "chart-svg") {
                writeTextFileAtomically(target,
                                        vectorPageToSvg(chart, project.title + " — metrics"));
            } else {
                const auto gui = guiApplication();
                model::writeVectorPagePng(target, chart, arguments.length(Option::Dpi).value_or(150.0) / 25.4);
            }
        }
        out << "wrote " << target.string() << " (" << project.motion.frameCount << " frames)\n";
        return kOk;
    }
    if (format == "png" || format == "gif" || format == "video") {
        return exportAnimationCommand(project, sampling, arguments, format, target, out);
    }
    throw UsageError("unknown export format '" + format +
                     "' (use fold, obj, ply, stl, gltf, glb, svg, pdf, metrics-csv, "
                     "parameters-csv, chart-svg, chart-png, png, gif or video)");
}

}  // namespace rotafold::cli
