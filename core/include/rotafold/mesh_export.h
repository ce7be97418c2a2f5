#pragma once
// Exports of folded states: FOLD 1.2 (crease pattern plus folded forms) and Wavefront OBJ.

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rotafold/atomic_file.h"
#include "rotafold/project.h"
#include "rotafold/sampling.h"

namespace rotafold {

struct ExportOptions {
    std::vector<int> keyFrames;  // indices into project.keyFrames, in export order
    // Or frames of the motion (0 … frameCount − 1), evaluated as the motion shows them; when
    // given, keyFrames is ignored.
    std::vector<int> frames;
    Sampling sampling = exportSampling();
    std::string creator = "Rotafold";
    // Long exports (every frame of a motion): a flag that stops them with CancelledError, and
    // the frames evaluated so far (called from worker threads).
    const std::atomic<bool>* cancel = nullptr;
    std::function<void(int done, int total)> progress;
};

// FOLD 1.2 JSON text (docs/file-format.md, "FOLD export"). Throws Error for bad indices,
// CancelledError when options.cancel was set.
std::string exportFold(const Project& project, const ExportOptions& options);
// OBJ text of one key frame: all N segments posed, one group per segment, per-face normals.
std::string exportObj(const Project& project, int keyFrame, const Sampling& sampling);

}  // namespace rotafold
