#pragma once
// A file's extension as the exports and readers compare it: lower case, with its dot (".fold";
// empty when there is none). Case never decides a format: "Pattern.PDF" is a PDF.

#include <filesystem>
#include <string>

namespace rotafold {

std::string lowerCaseExtension(const std::filesystem::path& path);

}  // namespace rotafold
