// rotafold-cli: headless inspection and export of Rotafold projects (no display needed).
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
    const std::vector<std::string> arguments(argv + 1, argv + argc);
    return rotafold::cli::run(arguments, std::cout, std::cerr);
}
