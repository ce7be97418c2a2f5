#include "cli/cli_spec.h"

#include <array>

namespace rotafold::cli {

namespace {

using app::CommandMask;
using app::ValueKind;

constexpr CommandMask on(Command command) {
    return app::commandBit(static_cast<int>(command));
}
template <typename... More>
constexpr CommandMask on(Command command, More... more) {
    return on(command) | on(more...);
}

constexpr std::array<app::CommandSpec, static_cast<std::size_t>(Command::Count)> kCommands{{
    {"info", "FILE", "pattern, sampling, motion and key frames of a project"},
    {"evaluate", "FILE",
     "developability, ruling crossings, gaps and collisions of every frame of the motion "
     "(default), of the key frames (--frames keys), or of frame K (--frame K), each with the "
     "pose the motion gives it; --detail adds the gap at every sample, each crossing and each "
     "colliding face pair"},
    {"optimize-pose", "FILE",
     "optimise the segment pose of key frame K (default: every key frame) to close the gaps "
     "(the paper's metric, or with --material-gap the distance of the same point of paper seen "
     "from both segments); writes the project back to FILE, or to OUT"},
    {"optimize-motion", "FILE",
     "generate the motion from the flat and the final key frame: key frames with optimised "
     "shapes are added where frames exceed the mean gap (default 0.25 mm) or the largest gap "
     "(1 mm), have invalid rulings or collide (deeper than the contact tolerance, default: the "
     "paper's thickness), all checked at the export sampling (--material-gap: the tolerances "
     "judge the material gap); a final state that does not close near its fold is folded to "
     "the nearest mean fold where its seam closes (--keep-final-fold: kept, and where it would "
     "close is reported); writes FILE back, or OUT; exit status 1 when the tolerances are not "
     "reached"},
    {"add-keyframe", "FILE",
     "turn interpolated frame K (--frame K) into a key frame (its shape and its evaluated "
     "pose); writes FILE back, or OUT"},
    {"export", "FILE",
     "write what the project shows to OUT (-o) in format F (--format; default: from OUT's "
     "extension):\n"
     "- fold: FOLD 1.2 with the key frames (default), frame K, or every frame (--frames all: "
     "an animation)\n"
     "- obj, ply, stl, gltf, glb: the folded mesh of frame K, or a numbered series "
     "OUT-FFFF.ext (default: the key frames)\n"
     "- svg, pdf: the crease pattern at 1:1 with the rulings of frame K (default: the last key "
     "frame), on pages of --page with --margin and --overlap; several pages when the sheet is "
     "larger (SVG: OUT-NNNN.svg)\n"
     "- metrics-csv, parameters-csv: a table of every frame\n"
     "- chart-svg, chart-png: the metrics chart (--size, --dpi)\n"
     "- png (a numbered sequence), gif, video (.mp4, .mkv, .webm, .ogv): the motion rendered "
     "from the default view (--resolution, --fps, --frames all|keys); needs a display: run "
     "under xvfb-run -a"},
    {"rulings", "FILE",
     "the ruling angles of frame K (default: every key frame) at the project's ruling control "
     "points, in degrees from the crease tangent towards each side; for a key frame designed by "
     "its rulings also the design and how far the fold meets it"},
    {"set-rulings", "FILE",
     "design frame K (--frame K) by its rulings: the ruling angles at evenly spaced ruling "
     "control points on the left and right of the crease (--left and --right, radians or with "
     "--degrees degrees; or --from a ruling file of the research prototype); the fold angle and "
     "torsion are derived (the fold at the crease start stays), an interpolated frame becomes a "
     "key frame; refused with the reason when the rulings need a fold of 180° or more or cross "
     "inside the paper; writes FILE back, or OUT"},
    {"import-prototype", "P.txt",
     "a project from the research prototype's curve-parameter file (modes A and B) and its "
     "pose file (--pose P_m2m3.txt), laid out for N segments (--segments N): a flat and the "
     "file's state as key frames of a 41-frame motion; prints how the file was mapped and the "
     "imported state's gap, crossings and collisions; writes OUT (default P.rfold)"},
    {"repair", "FILE",
     "make a design that cannot close fold: the patterns nearest to it (the flat creases moved "
     "least, in mm RMS) whose final state closes within the tolerances, with valid rulings and "
     "no collisions, with its mean fold within --fold-band of the final key frame's; the crease "
     "curvature, its start angle, the boundary curvature and length may change, the rim and the "
     "segment count only when allowed; lists up to three alternatives (what changed, where it "
     "closes, its gaps, crossings, collisions) and writes the nearest (or --alternative K) with "
     "its closed state as the final key frame to OUT (-o); a design that already closes is said "
     "so and written unchanged; exit status 1 when nothing near closes"},
}};

constexpr CommandMask kFrameCommands =
    on(Command::Evaluate, Command::OptimizePose, Command::AddKeyFrame, Command::Export,
       Command::Rulings, Command::SetRulings);
constexpr CommandMask kWriters =
    on(Command::OptimizePose, Command::OptimizeMotion, Command::AddKeyFrame, Command::Export,
       Command::SetRulings, Command::ImportPrototype, Command::Repair);
constexpr CommandMask kSampled = on(Command::Evaluate, Command::OptimizePose, Command::Export);

constexpr std::array<app::OptionSpec, static_cast<std::size_t>(Option::Count)> kOptions{{
    {"--frame", "", "K", ValueKind::Text, kFrameCommands,
     "one frame: its number (0 is the first) or the name of a key frame; optimize-pose and "
     "add-keyframe: the key frame to optimise, the frame to turn into a key frame"},
    {"--frames", "", "all|keys", ValueKind::Choice, on(Command::Evaluate, Command::Export),
     "every frame of the motion, or only the key frames"},
    {"--all-frames", "", "", ValueKind::Flag, on(Command::Evaluate, Command::Export),
     "the same as --frames all"},
    {"--format", "", "F", ValueKind::Text, on(Command::Export),
     "the export format (see export); default: from OUT's extension"},
    {"--output", "-o", "OUT", ValueKind::Text, kWriters,
     "the file to write; commands that change the project write FILE back without it (a FOLD "
     "FILE needs -o OUT.rfold)"},
    {"--samples", "", "N", ValueKind::PositiveInt, kSampled,
     "crease samples n (default: the project's export sampling)"},
    {"--gap-samples", "", "COUNT", ValueKind::PositiveInt, kSampled,
     "samples along the boundary crease for the gap (default: the project's, normally 100; "
     "compare gaps at the same count)"},
    {"--json", "", "", ValueKind::Flag, on(Command::Evaluate, Command::Rulings, Command::Repair),
     "the results as JSON"},
    {"--detail", "", "", ValueKind::Flag, on(Command::Evaluate),
     "also the gap at every sample, each ruling crossing and each colliding face pair"},
    {"--contact-tolerance", "", "MM", ValueKind::Length,
     on(Command::Evaluate, Command::OptimizeMotion, Command::Repair),
     "faces piercing each other by less than this count as touching, not colliding (default: "
     "the project's paper thickness)"},
    {"--apex-on-axis", "", "", ValueKind::Flag, on(Command::OptimizePose),
     "hold the sheet's centre on the symmetry axis"},
    {"--material-gap", "", "", ValueKind::Flag, on(Command::OptimizePose, Command::OptimizeMotion),
     "judge the material gap (the same point of paper seen from both segments) instead of the "
     "paper's point-to-crease gap"},
    {"--tolerance", "", "MM", ValueKind::Length, on(Command::OptimizeMotion, Command::Repair),
     "the largest mean gap of a frame (default 0.25)"},
    {"--max-tolerance", "", "MM", ValueKind::Length, on(Command::OptimizeMotion, Command::Repair),
     "the largest gap anywhere in a frame (default 1)"},
    {"--max-key-frames", "", "N", ValueKind::PositiveInt, on(Command::OptimizeMotion),
     "at most this many key frames (default 8)"},
    {"--evaluations", "", "N", ValueKind::PositiveInt, on(Command::OptimizeMotion),
     "simplex evaluations per local search of each key frame's shape search (default 1000)"},
    {"--keep-final-fold", "", "", ValueKind::Flag, on(Command::OptimizeMotion),
     "keep the final key frame's mean fold even where its seam does not close (and report "
     "where it would)"},
    {"--page", "", "SIZE", ValueKind::Text, on(Command::Export),
     "crease pattern pages: A4 (default), A3, Letter, ..., fit (one page the size of the "
     "sheet) or WxH in mm"},
    {"--landscape", "", "", ValueKind::Flag, on(Command::Export), "turn the pages"},
    {"--margin", "", "MM", ValueKind::Length, on(Command::Export), "the pages' margin"},
    {"--overlap", "", "MM", ValueKind::Length, on(Command::Export),
     "how far neighbouring pages overlap, for gluing"},
    {"--rulings", "", "", ValueKind::Flag, on(Command::Export),
     "draw the rulings on the crease pattern"},
    {"--style", "", "colour|dashes", ValueKind::Text, on(Command::Export),
     "mountain and valley creases by colour (default) or by dash pattern"},
    {"--size", "", "WxH", ValueKind::Text, on(Command::Export),
     "the metrics chart's size in mm (default 160x90)"},
    {"--dpi", "", "D", ValueKind::Length, on(Command::Export),
     "the metrics chart's resolution as PNG (default 150)"},
    {"--resolution", "", "WxH", ValueKind::Text, on(Command::Export),
     "the animation's size in pixels (default 960x720)"},
    {"--fps", "", "F", ValueKind::Length, on(Command::Export),
     "the animation's frames per second (default 24), also a glTF animation's"},
    {"--mesh", "", "sheet|pieces", ValueKind::Choice, on(Command::Export),
     "FOLD and meshes: one sheet whose vertices move (default; a glTF holds the frames as one "
     "animation), or each segment's own mesh in each frame"},
    {"--edge-length", "", "MM", ValueKind::Length, on(Command::Export),
     "the sheet mesh's edge length inside the paper (default 4; half of it along the creases, "
     "finer where the frames bend the paper)"},
    {"--isometry-tolerance", "", "MM", ValueKind::Length, on(Command::Export),
     "refine the sheet mesh until no edge away from the seam is shorter or longer than the "
     "paper it spans by more than this (default 0.001)"},
    {"--thickness", "", "MM", ValueKind::Length, on(Command::Export),
     "OBJ, PLY, STL of the sheet: thicken it by this much into a closed solid for printing "
     "(e.g. the project's paper thickness)"},
    {"--no-crease-lines", "", "", ValueKind::Flag, on(Command::Export),
     "a glTF animation without its crease lines"},
    {"--left", "", "A1,...,An", ValueKind::Text, on(Command::SetRulings),
     "the left ruling angles at n evenly spaced ruling control points from the crease start to "
     "its end (radians; degrees with --degrees)"},
    {"--right", "", "B1,...,Bn", ValueKind::Text, on(Command::SetRulings),
     "the right ruling angles, as many as --left"},
    {"--degrees", "", "", ValueKind::Flag, on(Command::SetRulings),
     "--left and --right are in degrees"},
    {"--from", "", "RULINGS.txt", ValueKind::Text, on(Command::SetRulings),
     "the rulings from a ruling file of the research prototype (left angles on the first line, "
     "right ones on the second, radians) instead of --left and --right"},
    {"--pose", "", "P_m2m3.txt", ValueKind::Text, on(Command::ImportPrototype),
     "the prototype's pose file of the curve-parameter file; without it the imported state's "
     "pose is the identity"},
    {"--segments", "", "N", ValueKind::PositiveInt, on(Command::ImportPrototype),
     "the number of segments N (3 or more) of the imported design"},
    {"--allow-segments", "", "", ValueKind::Flag, on(Command::Repair),
     "repair: the segment count may become N - 1 or N + 1"},
    {"--allow-rim", "", "", ValueKind::Flag, on(Command::Repair),
     "repair: the rim may change between straight and arc"},
    {"--fold-band", "", "DEG|any", ValueKind::Text, on(Command::Repair),
     "repair: the closed state's mean fold within this many degrees of the final key frame's "
     "(default 10), or any mean fold the generator searches (40° up to the fold bound)"},
    {"--alternative", "", "K", ValueKind::PositiveInt, on(Command::Repair),
     "repair: write the K-th alternative (1 is the nearest, the default)"},
    {"--help", "-h", "", ValueKind::Flag, app::kEveryCommand, "this text"},
    {"--version", "", "", ValueKind::Flag, app::kEveryCommand, "the version"},
}};

constexpr app::SectionSpec kSections[] = {
    {"Files",
     "FILE is a project (.rfold) or a FOLD file that Rotafold exported (.fold: its project is "
     "imported; commands that change the project then need -o OUT.rfold)."},
    {"Exit status", "0 success, 1 bad input (the message says why), 2 usage error."},
    {"Examples",
     "- rotafold-cli info sphere.rfold\n"
     "- rotafold-cli evaluate sphere.rfold --frames keys --json\n"
     "- rotafold-cli optimize-motion sphere.rfold -o generated.rfold\n"
     "- rotafold-cli repair design.rfold --allow-rim --fold-band 15 -o folds.rfold\n"
     "- rotafold-cli export sphere.rfold -o pattern.pdf --page A3 --rulings\n"
     "- rotafold-cli set-rulings sphere.rfold --frame closed --from rulings000.txt -o "
     "by-rulings.rfold\n"
     "- rotafold-cli import-prototype P1.txt --pose P1_m2m3.txt --segments 6 -o p1.rfold\n"
     "- xvfb-run -a rotafold-cli export sphere.rfold -o motion.mp4 --fps 30",
     false},
};

}  // namespace

const app::ProgramSpec& program() {
    static const app::ProgramSpec spec{
        .name = "rotafold-cli",
        .summary = "inspect, generate and export Rotafold folding motions",
        .synopsis = "COMMAND FILE [OPTIONS]",
        .description =
            "rotafold-cli works on Rotafold projects without a display: it reports a project "
            "and the measures of its frames, optimises poses, generates motions and exports "
            "FOLD files, meshes, printable crease patterns, tables, charts and animations. It "
            "uses the same geometry as the desktop application rotafold.",
        .commands = kCommands,
        .options = kOptions,
        .sections = kSections,
        .seeAlso = "rotafold(1)",
    };
    return spec;
}

const app::OptionSpec& spec(Option option) {
    return kOptions[static_cast<std::size_t>(option)];
}

const app::CommandSpec& spec(Command command) {
    return kCommands[static_cast<std::size_t>(command)];
}

}  // namespace rotafold::cli
