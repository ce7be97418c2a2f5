#pragma once
// rotafold-cli run in-process for the tests: its exit code and what it printed, and a scratch
// folder per test program.

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli.h"

namespace rotafold::test {

struct CliResult {
    int code = 0;
    std::string out, err;
};

inline CliResult runCli(const std::vector<std::string>& arguments) {
    std::ostringstream out, err;
    CliResult result;
    result.code = cli::run(arguments, out, err);
    result.out = out.str();
    result.err = err.str();
    return result;
}

// A file name in this test program's own scratch folder (created on first use).
inline std::filesystem::path cliScratch(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("rotafold-cli-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / name;
}

}  // namespace rotafold::test
