#pragma once
// The versioned JSON project file (.rfold), docs/user-guide/12-file-format.md.

#include <filesystem>
#include <string>
#include <string_view>

#include "rotafold/atomic_file.h"
#include "rotafold/project.h"

namespace rotafold {

// The newest format version this build writes; it reads every version up to it.
inline constexpr int kProjectFormatVersion = 3;
// Files larger than this are rejected before parsing.
inline constexpr std::size_t kMaxProjectFileBytes = 64u << 20;

// Parses a project; throws FileFormatError naming the source, the field and what is wrong.
Project parseProject(std::string_view text, const std::string& sourceName = "project");
// Serialises a project; parseProject(serializeProject(p)) == p exactly.
std::string serializeProject(const Project& project);

// Throws FileFormatError when the file cannot be read or is malformed.
Project readProjectFile(const std::filesystem::path& path);
// Writes next to the target and renames over it, so a failure never leaves a half-written
// file behind. Throws Error when the file cannot be written.
// `fault` is for tests that interrupt the save at each step (atomic_file.h).
void writeProjectFile(const std::filesystem::path& path, const Project& project,
                      const WriteFaultInjector& fault = {});

}  // namespace rotafold
