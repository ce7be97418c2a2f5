#include "gui_spec.h"

#include <array>

namespace rotafold::app {

namespace {

constexpr std::array<OptionSpec, static_cast<std::size_t>(GuiOption::Count)> kOptions{{
    {"--key-frame", "-k", "KEY", ValueKind::Text, kEveryCommand,
     "show this key frame (its index or its name) first"},
    {"--frame", "-f", "K", ValueKind::Text, kEveryCommand,
     "show this frame of the motion first (0 is the first)"},
    {"--screenshots", "", "FOLDER", ValueKind::Text, kEveryCommand,
     "save a picture of the window and of each pane into FOLDER, then quit (for the "
     "documentation)"},
    {"--quit-after-first-frame", "", "", ValueKind::Flag, kEveryCommand,
     "print how long the 3D view took to show its first frame, then quit (start-up timing)"},
    {"--help", "-h", "", ValueKind::Flag, kEveryCommand, "this text"},
    {"--version", "-v", "", ValueKind::Flag, kEveryCommand, "the version"},
}};

constexpr SectionSpec kSections[] = {
    {"Files",
     "FILE is a Rotafold project (.rfold) or a FOLD file that Rotafold exported; without FILE "
     "the bundled origami sphere opens (installed in /usr/share/rotafold/examples).\n"
     "- ~/.config/Rotafold/Rotafold.conf: the settings (window layout, recent files, export "
     "options, the autosave interval in seconds, autosave/intervalSeconds, 0 to switch it "
     "off)\n"
     "- ~/.local/share/Rotafold/Rotafold/recovery: unsaved work, autosaved; offered back when "
     "Rotafold starts after a crash\n"
     "- /usr/share/doc/rotafold/user-guide: the user guide (Help > User Guide)",
     false},
    {"Environment",
     "Rotafold needs a display (X11 or Wayland) with OpenGL 3.2; without one it says so and "
     "exits. For pictures without a screen run it under xvfb-run -a.",
     false},
    {"Exit status",
     "0 success, 1 the file could not be opened or there is no display, 2 a bad "
     "option value.",
     false},
};

}  // namespace

const ProgramSpec& guiProgram() {
    static const ProgramSpec spec{
        .name = "rotafold",
        .summary = "design and inspect the folding motion of curved-crease origami",
        .synopsis = "[OPTIONS] [FILE]",
        .description =
            "Rotafold designs and inspects the folding motion of rotationally symmetric "
            "curved-crease origami: the origami sphere, lamp shades, bowls. One segment's "
            "crease pattern (a curved crease between two boundary creases) folds analytically "
            "into a developable surface; the other segments are rotated copies, posed to close "
            "the gaps between them. A motion is a list of key frames with interpolated frames "
            "between; every frame is measured (gaps, flatness, ruling crossings, collisions), "
            "and Generate Motion adds key frames where frames miss the tolerances.\n"
            "The window shows the 3D view, the crease editor, the parameter graphs, the "
            "timeline, the metrics chart and the control panel; every edit can be undone, and "
            "unsaved work is autosaved. File > Export writes FOLD files, meshes, printable "
            "crease patterns, tables, charts and animations; rotafold-cli(1) does the same "
            "without a display.",
        .commands = {},
        .options = kOptions,
        .sections = kSections,
        .seeAlso = "rotafold-cli(1)",
    };
    return spec;
}

const OptionSpec& spec(GuiOption option) {
    return kOptions[static_cast<std::size_t>(option)];
}

}  // namespace rotafold::app
