// Build-time tool: writes rotafold.1 and rotafold-cli.1 from the programs' option tables
// (gui_spec.cpp, cli/cli_spec.cpp), so that the manual pages say what the parsers accept.
//   make_manual_pages OUTPUT_FOLDER VERSION DATE
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "cli/cli_spec.h"
#include "gui_spec.h"

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: make_manual_pages OUTPUT_FOLDER VERSION DATE\n");
        return 2;
    }
    try {
        const std::string folder = argv[1];
        for (const rotafold::app::ProgramSpec* program :
             {&rotafold::app::guiProgram(), &rotafold::cli::program()}) {
            const std::string path = folder + "/" + std::string(program->name) + ".1";
            std::ofstream file(path, std::ios::binary);
            file << rotafold::app::manualPage(*program, argv[2], argv[3]);
            if (!file) {
                std::fprintf(stderr, "make_manual_pages: cannot write %s\n", path.c_str());
                return 1;
            }
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "make_manual_pages: %s\n", error.what());
        return 1;
    }
    return 0;
}
