#include "rotafold/export_job.h"

#include <algorithm>
#include <cmath>

#include "rotafold/atomic_file.h"
#include "rotafold/crease_pattern.h"
#include "rotafold/data_export.h"
#include "rotafold/error.h"
#include "rotafold/export_frames.h"
#include "rotafold/file_extension.h"
#include "rotafold/fold_format.h"
#include "rotafold/mesh_export.h"
#include "rotafold/metrics_chart_page.h"

namespace rotafold {

namespace fs = std::filesystem;

namespace {

// Without its dot, as exportExtensions() lists them.
std::string lowerExtension(const fs::path& path) {
    const std::string extension = lowerCaseExtension(path);
    return extension.empty() ? extension : extension.substr(1);
}

const char* kindName(ExportKind kind) {
    switch (kind) {
        case ExportKind::Fold:
            return "a FOLD file";
        case ExportKind::Mesh:
            return "a mesh";
        case ExportKind::CreasePattern:
            return "a crease pattern";
        case ExportKind::Animation:
            return "an animation";
        case ExportKind::MetricsTable:
            return "the metrics table";
        case ExportKind::ParametersTable:
            return "the parameters table";
        case ExportKind::MetricsChart:
            return "the metrics chart";
    }
    return "this export";
}

// The job's frames as the frame-collecting exports take them (FOLD, meshes, crease pattern).
ExportOptions frameOptions(const Project& project, const ExportJob& job,
                           const std::atomic<bool>* cancel, const ExportProgress& progress) {
    ExportOptions options;
    options.keyFrames = job.keyFrames;
    options.frames = job.frames;
    options.sampling = job.sampling;
    options.creator = job.creator;
    options.mesh = job.mesh;
    options.sheet = job.sheet;
    options.cancel = cancel;
    options.progress = progress;
    if (options.frames.empty() && options.keyFrames.empty()) {
        const int keys = static_cast<int>(project.keyFrames.size());
        if (job.kind == ExportKind::CreasePattern) {
            options.keyFrames = {keys - 1};  // the folded target's rulings
        } else {
            for (int k = 0; k < keys; ++k) {
                options.keyFrames.push_back(k);
            }
        }
    }
    return options;
}

// The motion's frames an animation shows, in order.
std::vector<int> animationFrames(const Project& project, const ExportJob& job) {
    if (!job.frames.empty()) {
        return job.frames;
    }
    std::vector<int> frames;
    if (!job.keyFrames.empty()) {
        for (int key : job.keyFrames) {
            if (key < 0 || key >= static_cast<int>(project.keyFrames.size())) {
                throw InvalidInputError("there is no key frame " + std::to_string(key));
            }
            frames.push_back(project.keyFrames[key].frame);
        }
        return frames;
    }
    for (int f = 0; f < project.motion.frameCount; ++f) {
        frames.push_back(f);
    }
    return frames;
}

// Every frame (or `frames`) of the motion measured at the job's sampling.
std::vector<FrameResult> evaluateFrames(const Project& project, const ExportJob& job,
                                        std::vector<int> frames, const std::atomic<bool>* cancel,
                                        const ExportProgress& progress) {
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = job.sampling;
    evaluation.onlyFrames = std::move(frames);
    if (evaluator.evaluate(project, evaluation, cancel, progress).cancelled) {
        throw CancelledError();
    }
    return std::vector<FrameResult>(evaluator.frames());
}

// A Cancel that arrives after the frames are done but before a file is written still writes
// nothing, so that "cancelled: nothing written" is true whenever it is reported.
void stopIfCancelled(const std::atomic<bool>* cancel) {
    if (cancel && cancel->load()) {
        throw CancelledError();
    }
}

void requireWriter(bool present, const char* what) {
    if (!present) {
        throw Error(std::string("this program cannot write ") + what +
                    " (no page writer was given to the export)");
    }
}

}  // namespace

std::vector<std::string> exportExtensions(ExportKind kind) {
    switch (kind) {
        case ExportKind::Fold:
            return {"fold"};
        case ExportKind::Mesh:
            return {"obj", "ply", "stl", "gltf", "glb"};
        case ExportKind::CreasePattern:
            return {"pdf", "svg"};
        case ExportKind::Animation:
            return {"gif", "mp4", "webm", "mkv", "ogv", "png"};
        case ExportKind::MetricsTable:
        case ExportKind::ParametersTable:
            return {"csv"};
        case ExportKind::MetricsChart:
            return {"png", "svg"};
    }
    return {"fold"};
}

void validate(const ExportJob& job, const Project& project) {
    if (project.keyFrames.empty()) {
        throw InvalidInputError("the project has no key frames");
    }
    if (job.path.empty()) {
        throw InvalidInputError("choose a file to export to");
    }
    const std::string extension = lowerExtension(job.path);
    const std::vector<std::string> accepted = exportExtensions(job.kind);
    if (std::find(accepted.begin(), accepted.end(), extension) == accepted.end()) {
        std::string list;
        for (std::size_t k = 0; k < accepted.size(); ++k) {
            list += (k == 0 ? "." : k + 1 == accepted.size() ? " or ." : ", .") + accepted[k];
        }
        throw InvalidInputError((extension.empty() ? std::string("a file without an extension")
                                                   : "a ." + extension + " file") +
                                " cannot hold " + kindName(job.kind) + "; use " + list);
    }
    if (job.kind == ExportKind::CreasePattern) {
        job.page.validate();
    }
    if (job.kind == ExportKind::Animation) {
        const AnimationSettings& a = job.animation;
        if (a.width < 16 || a.height < 16 || a.width > 8192 || a.height > 8192) {
            throw InvalidInputError(
                "an animation's frames must be 16 to 8192 pixels wide and high");
        }
        if (extension != "gif" && extension != "png" && (a.width % 2 != 0 || a.height % 2 != 0)) {
            throw InvalidInputError("a video needs an even width and height");
        }
        if (!(a.framesPerSecond >= 1.0 && a.framesPerSecond <= 120.0)) {
            throw InvalidInputError("the frame rate must be from 1 to 120 frames per second");
        }
    }
    if (job.kind == ExportKind::Fold || job.kind == ExportKind::Mesh) {
        if (job.mesh == MeshLayout::Sheet) {
            job.sheet.validate();
        }
        if (!std::isfinite(job.thicknessMm) || job.thicknessMm < 0.0 || job.thicknessMm > 50.0) {
            throw InvalidInputError("the paper thickness must be 0 (none) to 50 mm");
        }
        if (job.thicknessMm > 0.0 &&
            (job.kind != ExportKind::Mesh || job.mesh != MeshLayout::Sheet || extension == "gltf" ||
             extension == "glb")) {
            throw InvalidInputError(
                "a thickness makes a closed solid of the sheet: export the sheet layout as "
                "OBJ, PLY or STL");
        }
        if (job.kind == ExportKind::Mesh && job.mesh == MeshLayout::Sheet &&
            (extension == "gltf" || extension == "glb") &&
            !(job.animation.framesPerSecond >= 1.0 && job.animation.framesPerSecond <= 120.0)) {
            throw InvalidInputError("the frame rate must be from 1 to 120 frames per second");
        }
    }
    if (job.kind == ExportKind::MetricsChart) {
        if (!(job.chartWidthMm > 0.0 && job.chartHeightMm > 0.0)) {
            throw InvalidInputError("the chart needs a width and a height above 0 mm");
        }
        if (!(job.dotsPerInch > 0.0)) {
            throw InvalidInputError("the chart's resolution must be above 0 dpi");
        }
    }
}

ExportResult runExport(const Project& project, const ExportJob& job, const PageWriters& writers,
                       const std::atomic<bool>* cancel, const ExportProgress& progress) {
    validate(job, project);
    const std::string extension = lowerExtension(job.path);
    ExportResult result;
    auto writeTheFile = [&](std::string_view bytes) {
        stopIfCancelled(cancel);
        writeFileAtomically(job.path, bytes);
        result.files.push_back(job.path);
    };
    switch (job.kind) {
        case ExportKind::Fold: {
            ExportOptions options = frameOptions(project, job, cancel, progress);
            options.sheetReport = &result.sheet;
            result.frameCount = static_cast<int>(options.frames.empty() ? options.keyFrames.size()
                                                                        : options.frames.size());
            writeTheFile(exportFold(project, options));
            break;
        }
        case ExportKind::Mesh: {
            ExportOptions options = frameOptions(project, job, cancel, progress);
            options.sheetReport = &result.sheet;
            MeshExportSettings settings;
            settings.thickness = job.thicknessMm;
            settings.framesPerSecond = job.animation.framesPerSecond;
            settings.creaseLines = job.creaseLines;
            result.files = exportMeshFiles(project, options, meshFormatFromName(extension),
                                           job.path, settings);
            result.frameCount = static_cast<int>(options.frames.empty() ? options.keyFrames.size()
                                                                        : options.frames.size());
            break;
        }
        case ExportKind::CreasePattern: {
            const ExportOptions options = frameOptions(project, job, cancel, progress);
            const ExportedFrame frame = collectExportFrames(project, options).front();
            stopIfCancelled(cancel);
            const std::vector<VectorPage> pages =
                composePrintPages(creasePatternDrawing(project, frame, job.sampling, job.rulings),
                                  job.page, job.style);
            const std::string title = project.title + " — crease pattern";
            result.pages = static_cast<int>(pages.size());
            result.pageWidthMm = pages.front().widthMm;
            result.pageHeightMm = pages.front().heightMm;
            result.frameCount = 1;
            if (extension == "pdf") {
                requireWriter(static_cast<bool>(writers.pdf), "PDF");
                writers.pdf(job.path, pages, title, job.creator);
                result.files = {job.path};
                break;
            }
            // One SVG per page: OUT-0001.svg … when there are several.
            std::vector<int> numbers;
            for (std::size_t k = 0; k < pages.size(); ++k) {
                numbers.push_back(static_cast<int>(k) + 1);
            }
            result.files = seriesPaths(job.path, numbers, static_cast<int>(pages.size()) + 1);
            for (std::size_t k = 0; k < pages.size(); ++k) {
                writeTextFileAtomically(result.files[k], vectorPageToSvg(pages[k], title));
            }
            break;
        }
        case ExportKind::MetricsTable:
            writeTheFile(metricsCsv(project, evaluateFrames(project, job, {}, cancel, progress)));
            result.frameCount = project.motion.frameCount;
            break;
        case ExportKind::ParametersTable: {
            const CreasePattern pattern(project.pattern, job.sampling.curveSegments);
            writeTheFile(parametersCsv(project, evaluateFrames(project, job, {}, cancel, progress),
                                       pattern.creaseLength()));
            result.frameCount = project.motion.frameCount;
            break;
        }
        case ExportKind::MetricsChart: {
            const VectorPage chart =
                metricsChartPage(project, evaluateFrames(project, job, {}, cancel, progress),
                                 job.chartWidthMm, job.chartHeightMm);
            result.frameCount = project.motion.frameCount;
            if (extension == "svg") {
                writeTheFile(vectorPageToSvg(chart, project.title + " — metrics"));
            } else {
                requireWriter(static_cast<bool>(writers.png), "PNG");
                stopIfCancelled(cancel);
                writers.png(job.path, chart, job.dotsPerInch / 25.4);
                result.files.push_back(job.path);
            }
            break;
        }
        case ExportKind::Animation: {
            result.animationFrames = animationFrames(project, job);
            for (int f : result.animationFrames) {
                if (f < 0 || f >= project.motion.frameCount) {
                    throw InvalidInputError("frame " + std::to_string(f) + " is not in the motion");
                }
            }
            const std::vector<FrameResult> evaluated =
                evaluateFrames(project, job, result.animationFrames, cancel, progress);
            for (int f : result.animationFrames) {
                result.animationResults.push_back(evaluated[f]);
            }
            result.frameCount = static_cast<int>(result.animationFrames.size());
            break;
        }
    }
    return result;
}

}  // namespace rotafold
