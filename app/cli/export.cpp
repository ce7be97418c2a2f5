// rotafold-cli export FILE -o OUT: the command line made into an export job (export_job.h), run
// by the same runExport as File ▸ Export….
#include <QGuiApplication>
#include <algorithm>
#include <filesystem>
#include <ostream>

#include "cli/common.h"
#include "rotafold/crease_pattern_print.h"
#include "rotafold/error.h"
#include "rotafold/export_job.h"
#include "rotafold/file_extension.h"
#include "rotafold/model/page_painter.h"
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
    const std::string extension = lowerCaseExtension(*arguments.text(Option::Output));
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

// --format's kind of export, and whether OUT's extension is one it writes.
ExportKind exportKind(const std::string& format) {
    if (format == "fold") {
        return ExportKind::Fold;
    }
    if (format == "obj" || format == "ply" || format == "stl" || format == "gltf" ||
        format == "glb") {
        return ExportKind::Mesh;
    }
    if (format == "svg" || format == "pdf") {
        return ExportKind::CreasePattern;
    }
    if (format == "metrics-csv") {
        return ExportKind::MetricsTable;
    }
    if (format == "parameters-csv") {
        return ExportKind::ParametersTable;
    }
    if (format == "chart-svg" || format == "chart-png") {
        return ExportKind::MetricsChart;
    }
    if (format == "png" || format == "gif" || format == "video") {
        return ExportKind::Animation;
    }
    throw UsageError("unknown export format '" + format +
                     "' (use fold, obj, ply, stl, gltf, glb, svg, pdf, metrics-csv, "
                     "parameters-csv, chart-svg, chart-png, png, gif or video)");
}

// An explicit --format must agree with OUT's extension: the job's format is the extension's.
void checkExtension(const std::string& format, const std::filesystem::path& target) {
    const std::string extension = lowerCaseExtension(target);
    const std::string wanted = format == "chart-svg"      ? ".svg"
                               : format == "chart-png"    ? ".png"
                               : format.ends_with("-csv") ? ".csv"
                                                          : "." + format;
    const bool video =
        extension == ".mp4" || extension == ".mkv" || extension == ".webm" || extension == ".ogv";
    if (format == "video" ? !video : extension != wanted) {
        throw UsageError("--format " + format + " writes " +
                         (format == "video" ? std::string(".mp4, .mkv, .webm or .ogv") : wanted) +
                         " files, not '" + target.string() + "'");
    }
}

// The frames a FOLD or mesh export writes: --frame K, --frames all|keys (--all-frames), or
// by default the key frames.
void selectExportFrames(const Project& project, const Arguments& arguments, ExportJob& job) {
    if (arguments.flag(Option::AllFrames) || arguments.has(Option::Frames)) {
        job.frames = selectedFrames(project, arguments);
    } else if (const auto frame = arguments.text(Option::Frame);
               frame && project.keyFrameAt(findFrame(project, *frame)) < 0) {
        job.frames = {findFrame(project, *frame)};
    } else {
        job.keyFrames = selectedKeyFrames(project, arguments);
    }
}

// The crease pattern's page and style options.
void setPage(const Arguments& arguments, ExportJob& job) {
    PageSetup setup = pageSetupFromName(arguments.text(Option::Page).value_or("A4"));
    if (arguments.flag(Option::Landscape)) {
        std::swap(setup.widthMm, setup.heightMm);
    }
    setup.marginMm = arguments.length(Option::Margin).value_or(setup.marginMm);
    setup.overlapMm = arguments.length(Option::Overlap).value_or(setup.overlapMm);
    job.page = setup;
    const std::string styleName = arguments.text(Option::Style).value_or("colour");
    if (styleName == "dashes") {
        job.style.mountainValley = MountainValleyStyle::Dashes;
    } else if (styleName != "colour" && styleName != "color") {
        throw UsageError("--style takes colour or dashes (got '" + styleName + "')");
    }
    job.rulings = arguments.flag(Option::Rulings);
}

void setAnimation(const Arguments& arguments, ExportJob& job) {
    if (const auto resolution = arguments.text(Option::Resolution)) {
        const auto [width, height] = parseSize(*resolution, "--resolution");
        job.animation.width = static_cast<int>(width);
        job.animation.height = static_cast<int>(height);
        if (job.animation.width != width || job.animation.height != height) {
            throw UsageError("--resolution takes whole pixels, e.g. 960x720");
        }
    }
    job.animation.framesPerSecond =
        arguments.length(Option::Fps).value_or(job.animation.framesPerSecond);
}

// The animation: the renderer first (without a display nothing is evaluated in vain), the
// frames evaluated by runExport, drawn by the render loop every animation export shares.
int exportAnimation(const Project& project, const ExportJob& job, std::ostream& out) {
#ifdef ROTAFOLD_HAVE_RENDER
    validate(job, project);
    render::OffscreenRenderer renderer(job.animation.width, job.animation.height);
    const ExportResult evaluated = runExport(project, job, {});
    const auto paths = render::writeAnimation(renderer, project, evaluated.animationFrames,
                                              evaluated.animationResults, job.path, job.animation,
                                              {}, job.sampling.curveSegments);
    out << "wrote "
        << (paths.size() == 1 ? paths.front().string()
                              : paths.front().string() + " … " + paths.back().string())
        << " (" << evaluated.animationFrames.size() << " frames, " << job.animation.width << " x "
        << job.animation.height << " pixels, " << job.animation.framesPerSecond << " fps)\n";
    return kOk;
#else
    (void)project;
    (void)job;
    (void)out;
    throw Error(
        "this build of rotafold-cli has no renderer (it was built without VTK): "
        "animations cannot be exported");
#endif
}

}  // namespace

namespace {

// The mesh layout and the sheet mesh's resolution, thickness and crease lines.
void setMesh(const Arguments& arguments, ExportJob& job) {
    job.mesh = meshLayoutFromName(arguments.text(Option::Mesh).value_or("sheet"));
    job.sheet.edgeLength = arguments.length(Option::EdgeLength).value_or(job.sheet.edgeLength);
    job.sheet.isometryTolerance =
        arguments.length(Option::IsometryTolerance).value_or(job.sheet.isometryTolerance);
    job.thicknessMm = arguments.length(Option::Thickness).value_or(0.0);
    job.creaseLines = !arguments.flag(Option::NoCreaseLines);
    job.animation.framesPerSecond =
        arguments.length(Option::Fps).value_or(job.animation.framesPerSecond);
    if (job.mesh == MeshLayout::Pieces &&
        (arguments.has(Option::EdgeLength) || arguments.has(Option::IsometryTolerance) ||
         arguments.has(Option::Thickness))) {
        throw UsageError(
            "--edge-length, --isometry-tolerance and --thickness shape the sheet "
            "mesh: drop them or --mesh pieces");
    }
}

// What the sheet layout made: its size and how well it holds the frames.
void reportSheet(const ExportResult& result, std::ostream& out) {
    if (result.sheet.vertices == 0) {
        return;
    }
    out << "one sheet: " << result.sheet.vertices << " vertices, " << result.sheet.triangles
        << " triangles; edges away from the seam within " << result.sheet.isometryError
        << " mm of the paper; seam closed by moving its vertices up to " << result.sheet.seamError
        << " mm (half the material gap)\n";
}

}  // namespace

int exportCommand(const Arguments& arguments, std::ostream& out) {
    if (!arguments.has(Option::Output)) {
        throw UsageError("export needs an output file: -o OUT");
    }
    const std::string format = exportFormat(arguments);
    ExportJob job;
    job.kind = exportKind(format);
    job.path = *arguments.text(Option::Output);
    if (arguments.has(Option::Format)) {
        checkExtension(format, job.path);
    }
    const Project project = loadProject(arguments.file());
    job.sampling = samplingFor(project, arguments);
    job.creator = "Rotafold " ROTAFOLD_VERSION;
    const bool someFrames = arguments.has(Option::Frames) || arguments.flag(Option::AllFrames);
    const bool meshOptions = arguments.has(Option::Mesh) || arguments.has(Option::EdgeLength) ||
                             arguments.has(Option::IsometryTolerance) ||
                             arguments.has(Option::Thickness) ||
                             arguments.flag(Option::NoCreaseLines);
    if (meshOptions && job.kind != ExportKind::Fold && job.kind != ExportKind::Mesh) {
        throw UsageError(
            "--mesh, --edge-length, --isometry-tolerance, --thickness and --no-crease-lines "
            "are for FOLD files and meshes");
    }
    switch (job.kind) {
        case ExportKind::Fold:
        case ExportKind::Mesh:
            selectExportFrames(project, arguments, job);
            setMesh(arguments, job);
            break;
        case ExportKind::CreasePattern:
            if (someFrames) {
                throw UsageError("a crease pattern shows one frame's rulings: use --frame K");
            }
            // The rulings of --frame K, by default of the last key frame (the folded target).
            if (const auto frame = arguments.text(Option::Frame)) {
                job.frames = {findFrame(project, *frame)};
            }
            setPage(arguments, job);
            break;
        case ExportKind::MetricsTable:
        case ExportKind::ParametersTable:
        case ExportKind::MetricsChart: {
            if (arguments.has(Option::Frame) || someFrames) {
                throw UsageError(
                    "tables and charts cover every frame of the motion: drop --frame "
                    "and --frames");
            }
            const auto [width, height] =
                parseSize(arguments.text(Option::Size).value_or("160x90"), "--size");
            job.chartWidthMm = width;
            job.chartHeightMm = height;
            job.dotsPerInch = arguments.length(Option::Dpi).value_or(job.dotsPerInch);
            break;
        }
        case ExportKind::Animation:
            if (arguments.has(Option::Frame)) {
                throw UsageError("an animation shows several frames: use --frames all|keys");
            }
            job.frames = selectedFrames(project, arguments);
            setAnimation(arguments, job);
            return exportAnimation(project, job, out);
    }
    // PDF pages and PNG charts are painted by QPainter, which needs a QGuiApplication.
    const bool painted = format == "pdf" || format == "chart-png";
    const auto gui = painted ? guiApplication() : nullptr;
    const ExportResult result = runExport(project, job, model::pageWriters());
    switch (job.kind) {
        case ExportKind::Fold:
            out << "wrote " << job.path.string() << " (FOLD 1.2, " << result.frameCount
                << " folded frame(s))\n";
            reportSheet(result, out);
            break;
        case ExportKind::Mesh:
            for (const auto& path : result.files) {
                out << "wrote " << path.string() << '\n';
            }
            if (result.files.size() == 1 && result.frameCount > 1) {
                out << "(" << result.frameCount << " frames as one glTF animation at "
                    << job.animation.framesPerSecond << " fps)\n";
            }
            reportSheet(result, out);
            break;
        case ExportKind::CreasePattern:
            for (const auto& path : result.files) {
                out << "wrote " << path.string() << '\n';
            }
            out << "(" << result.pages << " page(s) of " << result.pageWidthMm << " x "
                << result.pageHeightMm << " mm)\n";
            break;
        default:
            out << "wrote " << job.path.string() << " (" << project.motion.frameCount
                << " frames)\n";
            break;
    }
    return kOk;
}

}  // namespace rotafold::cli
