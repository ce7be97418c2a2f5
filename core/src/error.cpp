#include "rotafold/error.h"

#include <charconv>
#include <sstream>

namespace rotafold {

namespace {
std::string describe(const std::string& source, const std::string& field,
                     const std::string& message) {
    std::string text = source.empty() ? std::string() : source + ": ";
    if (!field.empty()) {
        text += "field '" + field + "': ";
    }
    return text + message;
}
}  // namespace

std::string formatNumber(double value) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    return std::string(text, end);
}

FileFormatError::FileFormatError(std::string source, std::string field, const std::string& message)
    : Error(describe(source, field, message)),
      m_source(std::move(source)),
      m_field(std::move(field)) {}

namespace detail {
void assertionFailed(const char* condition, const char* file, int line,
                     const std::string& message) {
    std::ostringstream text;
    text << "internal error: " << message << " (" << condition << " failed at " << file << ':'
         << line << "); please report this with the file you were working on";
    throw Error(text.str());
}
}  // namespace detail

}  // namespace rotafold
