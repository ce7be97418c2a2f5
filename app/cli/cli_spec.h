#pragma once
// rotafold-cli's commands and options, once: the parser, --help and rotafold-cli(1) read them.

#include "program_spec.h"

namespace rotafold::cli {

// In the order of the command table (cli_spec.cpp).
enum class Command {
    Info,
    Evaluate,
    OptimizePose,
    OptimizeMotion,
    AddKeyFrame,
    Export,
    Rulings,
    SetRulings,
    ImportPrototype,
    Repair,
    Count
};

// In the order of the option table; -h/--help and --version come last.
enum class Option {
    Frame,
    Frames,
    AllFrames,
    Format,
    Output,
    Samples,
    GapSamples,
    Json,
    Detail,
    ContactTolerance,
    ApexOnAxis,
    MaterialGap,
    Tolerance,
    MaxTolerance,
    MaxKeyFrames,
    Evaluations,
    KeepFinalFold,
    Page,
    Landscape,
    Margin,
    Overlap,
    Rulings,
    Style,
    Size,
    Dpi,
    Resolution,
    Fps,
    Mesh,
    EdgeLength,
    IsometryTolerance,
    Thickness,
    NoCreaseLines,
    Left,
    Right,
    Degrees,
    From,
    Pose,
    Segments,
    AllowSegments,
    AllowRim,
    FoldBand,
    Alternative,
    Help,
    Version,
    Count
};

const app::ProgramSpec& program();
const app::OptionSpec& spec(Option option);
const app::CommandSpec& spec(Command command);

}  // namespace rotafold::cli
