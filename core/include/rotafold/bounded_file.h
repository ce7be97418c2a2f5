#pragma once
// Reading a whole input file whose size is bounded by what it can be: a larger file is refused
// before anything is read, so that a wrong file (a video, a disk image) costs nothing.

#include <cstdint>
#include <filesystem>
#include <string>

namespace rotafold {

// The file's bytes. Throws FileFormatError naming the file when it cannot be opened or read, or
// is larger than `maxBytes` ("the file is larger than <tooLarge>").
std::string readBoundedFile(const std::filesystem::path& path, std::uintmax_t maxBytes,
                            const std::string& tooLarge);

}  // namespace rotafold
