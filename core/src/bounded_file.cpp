#include "rotafold/bounded_file.h"

#include <fstream>
#include <sstream>

#include "rotafold/error.h"

namespace rotafold {

std::string readBoundedFile(const std::filesystem::path& path, std::uintmax_t maxBytes,
                            const std::string& tooLarge) {
    const std::string source = path.string();
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) {
        throw FileFormatError(source, "", "cannot open the file (" + error.message() + ")");
    }
    if (size > maxBytes) {
        throw FileFormatError(source, "", "the file is larger than " + tooLarge);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw FileFormatError(source, "", "cannot open the file for reading");
    }
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace rotafold
