#pragma once
// Exports of folded states: FOLD 1.2 (crease pattern plus folded forms) and Wavefront OBJ.

#include <filesystem>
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
};

// FOLD 1.2 JSON text (docs/file-format.md, "FOLD export"). Throws Error for bad indices.
std::string exportFold(const Project& project, const ExportOptions& options);
// OBJ text of one key frame: all N segments posed, one group per segment, per-face normals.
std::string exportObj(const Project& project, int keyFrame, const Sampling& sampling);

}  // namespace rotafold
