#pragma once
// FOLD 1.2 (https://github.com/edemaine/fold/blob/main/doc/spec.md): export of the crease
// pattern and folded frames, the spec's structural rules as a checker, and import of the FOLD
// files Rotafold writes (docs/user-guide/12-file-format.md, "FOLD").

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rotafold/export_frames.h"
#include "rotafold/project.h"

namespace rotafold {

// FOLD files larger than this are refused before parsing (an animation of 120 frames at the
// export sampling is about 60 MB).
inline constexpr std::size_t kMaxFoldFileBytes = std::size_t{1} << 30;

// FOLD 1.2 JSON text: the flat crease pattern of the whole sheet at the top level, one
// `file_frames` entry per exported frame (3D, inheriting from the crease pattern), Rotafold's own
// data under `rotafold:` keys (among them the project itself, for import). Throws like
// collectExportFrames.
std::string exportFold(const Project& project, const ExportOptions& options);

// The FOLD rules a file breaks, each with the JSON path of the offending field (empty when it
// follows them): JSON syntax; known standard keys, custom keys namespaced ("ns:key"); the
// allowed values of file_classes, frame_classes, frame_attributes, frame_unit and
// edges_assignment; frames inheriting from an existing, non-cyclic parent; within every frame
// (inheritance applied) equal lengths of the arrays sharing a prefix (vertices_, edges_,
// faces_); vertex indices in range; edges of two distinct vertices, none twice; faces of 3 or
// more vertices; coordinates finite, of one dimension; fold angles in [−180°, 180°] agreeing with
// the assignment (V ≥ 0, M ≤ 0, F/B/C/J = 0). Stops after `limit` violations.
std::vector<std::string> foldSpecViolations(std::string_view text, int limit = 20);

// The project a FOLD file that Rotafold exported carries (`rotafold:project`), after checking the
// file against the FOLD rules above and its crease pattern against the one the project
// describes (to 1e-6 mm), so that a file changed by another tool is not taken for its source.
// Throws FileFormatError naming the field and what is wrong.
Project importFold(std::string_view text, const std::string& sourceName = "FOLD file");
Project readFoldFile(const std::filesystem::path& path);

}  // namespace rotafold
