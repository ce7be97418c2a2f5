#pragma once
// One export, whatever starts it: File ▸ Export… and `rotafold-cli export` both describe what to
// write as an ExportJob and hand it to runExport(), the only place that dispatches on the kind.
// Painting PDF and PNG pages needs QtGui and rendering an animation needs OpenGL, neither of
// which the core may use: the pages are written through PageWriters (model::pageWriters()), and
// an animation job stops after its frames are evaluated — the renderer
// (render::writeAnimation) draws them on the thread that owns the OpenGL context.

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rotafold/crease_pattern_print.h"
#include "rotafold/export_frames.h"
#include "rotafold/motion.h"
#include "rotafold/project.h"
#include "rotafold/sampling.h"
#include "rotafold/vector_page.h"

namespace rotafold {

// The order is that of File ▸ Export…'s list.
enum class ExportKind {
    Fold,             // FOLD 1.2: crease pattern + frames
    Mesh,             // OBJ, PLY, STL, glTF, GLB (by the file's extension)
    CreasePattern,    // PDF or SVG at 1:1 (by the extension)
    Animation,        // GIF, video (.mp4, .webm, .mkv, .ogv) or a PNG sequence (.png)
    MetricsTable,     // CSV
    ParametersTable,  // CSV
    MetricsChart,     // PNG or SVG (by the extension)
};

// The extensions (without the dot) a kind writes; the first is its default.
std::vector<std::string> exportExtensions(ExportKind kind);

struct AnimationSettings {
    int width = 960, height = 720;  // pixels
    double framesPerSecond = 24.0;
    bool loop = true;  // GIF: play forever
};

struct ExportJob {
    ExportKind kind = ExportKind::Fold;
    std::filesystem::path path;
    // The frames: key frames by index, or frames of the motion (evaluated as the motion shows
    // them; when given, keyFrames is ignored). Neither: every key frame (FOLD, meshes), the last
    // key frame (the crease pattern), every frame (animations). Tables and charts always cover
    // every frame.
    std::vector<int> keyFrames;
    std::vector<int> frames;
    Sampling sampling = exportSampling();
    std::string creator = "Rotafold";
    // FOLD and meshes: one sheet whose vertices move, or each segment's own mesh per frame; the
    // sheet's resolution; meshes of the sheet thickened by the paper (0: none) [mm]; the glTF
    // animation's crease lines (its rate is animation.framesPerSecond).
    MeshLayout mesh = MeshLayout::Sheet;
    SheetMeshOptions sheet;
    double thicknessMm = 0.0;
    bool creaseLines = true;
    // The printed crease pattern (orientation already applied to the page).
    PageSetup page;
    PrintStyle style;
    bool rulings = false;
    // The metrics chart [mm]; its resolution as PNG.
    double chartWidthMm = 160.0, chartHeightMm = 90.0, dotsPerInch = 150.0;
    AnimationSettings animation;
};

// What the core cannot write itself: PDF and PNG pages (QtGui's painter; the model library
// provides them as model::pageWriters()). Each writes its file atomically or throws Error.
struct PageWriters {
    std::function<void(const std::filesystem::path& path, const std::vector<VectorPage>& pages,
                       const std::string& title, const std::string& creator)>
        pdf;
    std::function<void(const std::filesystem::path& path, const VectorPage& page, double dotsPerMm)>
        png;
};

struct ExportResult {
    std::vector<std::filesystem::path> files;  // written, in order (none for an animation)
    int frameCount = 0;                        // frames exported (FOLD, meshes, animations)
    SheetReport sheet;                         // FOLD and meshes in the sheet layout
    // The printed crease pattern's pages.
    int pages = 0;
    double pageWidthMm = 0.0, pageHeightMm = 0.0;
    // An animation job's frames, evaluated at the job's sampling, for the renderer: the motion's
    // frame numbers in order and their results.
    std::vector<int> animationFrames;
    std::vector<FrameResult> animationResults;
};

// Throws InvalidInputError for a job that cannot be run: a path whose extension the kind cannot
// write, a bad page, an animation's size or rate (a video needs even sizes), no key frames.
void validate(const ExportJob& job, const Project& project);

// Called with work done and work in all (frames evaluated), from worker threads.
using ExportProgress = std::function<void(int done, int total)>;

// Runs the job: validates it, evaluates what it needs and writes its files (nothing when
// cancelled: CancelledError). An animation job only evaluates its frames (see above).
// Throws InvalidInputError for bad input, Error when a file cannot be written.
ExportResult runExport(const Project& project, const ExportJob& job, const PageWriters& writers,
                       const std::atomic<bool>* cancel = nullptr,
                       const ExportProgress& progress = {});

}  // namespace rotafold
