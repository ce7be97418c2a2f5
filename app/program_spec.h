#pragma once
// What a program's command line accepts, written once: its commands and options with their
// arguments and help. The parser of rotafold-cli, both programs' --help and both manual pages
// (rotafold(1), rotafold-cli(1), made at build time) are generated from these tables, so they
// cannot drift apart. Plain C++: the manual-page tool links nothing else.

#include <span>
#include <string>
#include <string_view>

namespace rotafold::app {

// How an option's value is read (and checked when the command line is parsed).
enum class ValueKind {
    Flag,         // no value
    Text,         // any text (checked by the command that reads it)
    Choice,       // one of the words of the argument's placeholder, "all|keys"
    Length,       // a number ≥ 0 (mm, or a count like dpi and fps)
    PositiveInt,  // a whole number > 0
};

// Commands an option applies to: a bit per command, in the order of ProgramSpec::commands.
using CommandMask = unsigned;
inline constexpr CommandMask kEveryCommand = ~0u;
constexpr CommandMask commandBit(int command) {
    return 1u << command;
}

// Help texts are paragraphs separated by '\n'; a paragraph starting with "- " is an item of a
// list. No other markup: the help printer wraps them, the manual page writer turns them into
// roff.
struct OptionSpec {
    std::string_view name;      // "--frame"
    std::string_view alias;     // "-o", or empty
    std::string_view argument;  // the value's placeholder, "K"; empty for a flag
    ValueKind kind = ValueKind::Flag;
    CommandMask commands = kEveryCommand;
    std::string_view help;
};

struct CommandSpec {
    std::string_view name;       // "evaluate"
    std::string_view arguments;  // positional arguments, "FILE"
    std::string_view help;
};

// A further section of the manual page (and of --help when `inHelp`), e.g. EXIT STATUS.
struct SectionSpec {
    std::string_view title;
    std::string_view text;
    bool inHelp = true;
};

struct ProgramSpec {
    std::string_view name;         // "rotafold-cli"
    std::string_view summary;      // the manual page's NAME line: "rotafold-cli - ..."
    std::string_view synopsis;     // after the name: "COMMAND FILE [OPTIONS]"
    std::string_view description;  // paragraphs, as help texts
    std::span<const CommandSpec> commands;
    std::span<const OptionSpec> options;
    std::span<const SectionSpec> sections;
    std::string_view seeAlso;  // "rotafold(1)"
};

// "[--frame K]" for every option that applies to `command`, in table order (option and value
// joined by '\x1f', a space that the help and the manual page do not break lines at).
std::string commandSynopsis(const ProgramSpec& program, int command);

// The text of --help: usage, commands with their synopsis and help, options, further sections;
// wrapped to `width` columns.
std::string usageText(const ProgramSpec& program, int width = 95);

// The manual page in roff (man(7) macros), section 1. Throws std::invalid_argument for a help
// text with a character the page cannot show.
std::string manualPage(const ProgramSpec& program, std::string_view version, std::string_view date);

}  // namespace rotafold::app
