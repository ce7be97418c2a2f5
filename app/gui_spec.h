#pragma once
// The desktop application's command line, once: its --help (through QCommandLineParser) and
// rotafold(1) are made from this table.

#include "program_spec.h"

namespace rotafold::app {

// In the order of the table; --help and --version come last (Qt's parser provides them).
enum class GuiOption { KeyFrame, Frame, Screenshots, QuitAfterFirstFrame, Help, Version, Count };

const ProgramSpec& guiProgram();
const OptionSpec& spec(GuiOption option);

}  // namespace rotafold::app
