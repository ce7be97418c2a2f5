#pragma once
// rotafold-cli: the headless command-line tool. Kept out of main() so that the tests can run it
// in-process. Its commands and options are the tables of cli_spec.cpp; each command has its own
// file (info.cpp, evaluate.cpp, ...).

#include <iosfwd>
#include <string>
#include <vector>

namespace rotafold::cli {

enum ExitCode { kOk = 0, kBadInput = 1, kUsage = 2 };

// Runs the tool on `arguments` (without the program name); returns the exit code.
int run(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err);

// The text of --help, generated from the option table.
std::string usageText();

}  // namespace rotafold::cli
