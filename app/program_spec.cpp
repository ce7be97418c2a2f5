#include "program_spec.h"

#include <cctype>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rotafold::app {

namespace {

// Between an option and its value in a synopsis: a space no line breaks at.
constexpr char kUnbreakableSpace = '\x1f';

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    std::size_t begin = 0;
    while (begin <= text.size()) {
        const std::size_t end = text.find(separator, begin);
        if (end == std::string_view::npos) {
            parts.push_back(text.substr(begin));
            break;
        }
        parts.push_back(text.substr(begin, end - begin));
        begin = end + 1;
    }
    return parts;
}

// Columns a UTF-8 text takes: its code points (every byte but the continuation bytes).
std::size_t columns(std::string_view text) {
    std::size_t count = 0;
    for (unsigned char c : text) {
        count += (c & 0xC0) != 0x80;
    }
    return count;
}

// `text` wrapped at `width` columns, every line starting with `indent`, the first with
// `firstIndent` (a list item's bullet hangs out of its text's indent).
std::string wrap(std::string_view text, const std::string& firstIndent, const std::string& indent,
                 std::size_t width) {
    std::string result;
    std::string line = firstIndent;
    bool lineHasWord = false;
    for (std::string_view word : split(text, ' ')) {
        if (word.empty()) {
            continue;
        }
        if (lineHasWord && columns(line) + 1 + columns(word) > width) {
            result += line + '\n';
            line = indent;
            lineHasWord = false;
        }
        if (lineHasWord) {
            line += ' ';
        }
        line += word;
        lineHasWord = true;
    }
    result += line + '\n';
    for (char& c : result) {
        if (c == kUnbreakableSpace) {
            c = ' ';
        }
    }
    return result;
}

// Help paragraphs as wrapped text at `indent`; list items hang their "- ".
std::string helpText(std::string_view help, const std::string& indent, std::size_t width) {
    std::string result;
    for (std::string_view paragraph : split(help, '\n')) {
        if (paragraph.starts_with("- ")) {
            result += wrap(paragraph.substr(2), indent + "- ", indent + "  ", width);
        } else {
            result += wrap(paragraph, indent, indent, width);
        }
    }
    return result;
}

std::string optionLabel(const OptionSpec& option) {
    std::string label;
    if (!option.alias.empty()) {
        label += std::string(option.alias) + ", ";
    }
    label += option.name;
    if (!option.argument.empty()) {
        label += ' ';
        label += option.argument;
    }
    return label;
}

std::string commandList(const ProgramSpec& program, CommandMask mask) {
    std::string names;
    for (std::size_t c = 0; c < program.commands.size(); ++c) {
        if (mask & commandBit(static_cast<int>(c))) {
            names += (names.empty() ? "" : ", ") + std::string(program.commands[c].name);
        }
    }
    return names;
}

bool appliesToEveryCommand(const ProgramSpec& program, CommandMask mask) {
    for (std::size_t c = 0; c < program.commands.size(); ++c) {
        if (!(mask & commandBit(static_cast<int>(c)))) {
            return false;
        }
    }
    return true;
}

// ---- roff -----------------------------------------------------------------------------------

// Characters outside ASCII that the help texts use, as groff escapes (groff_char(7)).
constexpr std::pair<std::string_view, std::string_view> kGroffCharacters[] = {
    {"…", "\\&..."}, {"→", "\\(->"}, {"←", "\\(<-"}, {"°", "\\(de"}, {"—", "\\(em"},
    {"–", "\\(en"},  {"×", "\\(mu"}, {"≤", "\\(<="}, {"≥", "\\(>="}, {"±", "\\(+-"},
    {"π", "\\(*p"},  {"ρ", "\\(*r"}, {"τ", "\\(*t"}, {"κ", "\\(*k"}, {"α", "\\(*a"},
    {"β", "\\(*b"},  {"θ", "\\(*h"}, {"’", "\\(cq"}, {"“", "\\(lq"}, {"”", "\\(rq"},
    {"▸", "\\(->"},  {"²", "\\(S2"}, {"³", "\\(S3"}, {"·", "\\(pc"}, {"−", "\\-"},
};

// `text` with roff's special characters escaped: backslashes, a hyphen that starts a word (an
// option: a minus sign, \-), characters outside ASCII.
std::string roff(std::string_view text) {
    std::string result;
    for (std::size_t k = 0; k < text.size();) {
        const char c = text[k];
        if (c == '\\') {
            result += "\\e";
            ++k;
            continue;
        }
        if (c == kUnbreakableSpace) {
            result += "\\ ";
            ++k;
            continue;
        }
        if (c == '-') {
            const bool startsWord = k == 0 || text[k - 1] == ' ' || text[k - 1] == '[' ||
                                    text[k - 1] == '|' || text[k - 1] == '(' ||
                                    text[k - 1] == '-' || text[k - 1] == '/';
            result += startsWord ? "\\-" : "-";
            ++k;
            continue;
        }
        if (static_cast<unsigned char>(c) < 0x80) {
            result += c;
            ++k;
            continue;
        }
        bool known = false;
        for (const auto& [utf8, escape] : kGroffCharacters) {
            if (text.substr(k).starts_with(utf8)) {
                result += escape;
                k += utf8.size();
                known = true;
                break;
            }
        }
        if (!known) {
            throw std::invalid_argument("the manual page cannot show a character of '" +
                                        std::string(text) + "': add it to kGroffCharacters");
        }
    }
    return result;
}

// A line of roff text: one that would start with a control character is protected.
std::string roffLine(std::string_view text) {
    std::string line = roff(text);
    if (!line.empty() && (line[0] == '.' || line[0] == '\'')) {
        line.insert(0, "\\&");
    }
    return line + '\n';
}

// Help paragraphs as roff: the first as it stands (after a .TP tag), the others as indented
// paragraphs, list items as bullets.
std::string roffHelp(std::string_view help, bool inTaggedParagraph) {
    std::string result;
    bool first = true;
    bool inList = false;
    for (std::string_view paragraph : split(help, '\n')) {
        const bool item = paragraph.starts_with("- ");
        if (item) {
            if (!inList && inTaggedParagraph) {
                result += ".RS\n";
            }
            result += ".IP \\(bu 2\n" + roffLine(paragraph.substr(2));
            inList = true;
        } else {
            if (inList && inTaggedParagraph) {
                result += ".RE\n";
            }
            inList = false;
            if (!first) {
                result += inTaggedParagraph ? ".IP\n" : ".PP\n";
            }
            result += roffLine(paragraph);
        }
        first = false;
    }
    if (inList && inTaggedParagraph) {
        result += ".RE\n";
    }
    return result;
}

std::string upper(std::string_view text) {
    std::string result(text);
    for (char& c : result) {
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return result;
}

}  // namespace

std::string commandSynopsis(const ProgramSpec& program, int command) {
    // An option and its value stay on one line.
    std::string synopsis;
    for (const OptionSpec& option : program.options) {
        if (!(option.commands & commandBit(command)) ||
            appliesToEveryCommand(program, option.commands)) {
            continue;
        }
        synopsis += (synopsis.empty() ? "[" : " [") + std::string(option.name);
        if (!option.argument.empty()) {
            synopsis += kUnbreakableSpace;
            synopsis += option.argument;
        }
        synopsis += ']';
    }
    return synopsis;
}

std::string usageText(const ProgramSpec& program, int width) {
    const std::size_t w = static_cast<std::size_t>(width);
    std::string text = "Usage: " + std::string(program.name) + ' ' + std::string(program.synopsis) +
                       "\n\n" + helpText(program.description, "", w);
    if (!program.commands.empty()) {
        text += "\nCommands:\n";
        for (std::size_t c = 0; c < program.commands.size(); ++c) {
            const CommandSpec& command = program.commands[c];
            const std::string head = std::string(command.name) + ' ' +
                                     std::string(command.arguments) + ' ' +
                                     commandSynopsis(program, static_cast<int>(c));
            text += wrap(head, "  ", "      ", w);
            text += helpText(command.help, "        ", w);
        }
    }
    text += "\nOptions:\n";
    for (const OptionSpec& option : program.options) {
        text += "  " + optionLabel(option) + '\n';
        std::string help(option.help);
        if (!program.commands.empty() && !appliesToEveryCommand(program, option.commands)) {
            help += " (" + commandList(program, option.commands) + ")";
        }
        text += helpText(help, "        ", w);
    }
    for (const SectionSpec& section : program.sections) {
        if (!section.inHelp) {
            continue;
        }
        std::string title(section.title);
        for (std::size_t k = 1; k < title.size(); ++k) {
            title[k] = static_cast<char>(std::tolower(static_cast<unsigned char>(title[k])));
        }
        text += '\n' + title + ":\n" + helpText(section.text, "  ", w);
    }
    return text;
}

std::string manualPage(const ProgramSpec& program, std::string_view version,
                       std::string_view date) {
    std::string page;
    page += ".\\\" Generated from Rotafold's option tables (app/program_spec.h); do not edit.\n";
    page += ".TH " + upper(program.name) + " 1 \"" + std::string(date) + "\" \"Rotafold " +
            std::string(version) + "\" \"User Commands\"\n";
    page += ".nh\n.ad l\n";  // no hyphenated option names, no stretched synopses
    page += ".SH NAME\n" + roff(program.name) + " \\- " + roff(program.summary) + '\n';
    page += ".SH SYNOPSIS\n.B " + roff(program.name) + '\n' + roffLine(program.synopsis);
    page += ".SH DESCRIPTION\n" + roffHelp(program.description, false);
    if (!program.commands.empty()) {
        page += ".SH COMMANDS\n";
        for (std::size_t c = 0; c < program.commands.size(); ++c) {
            const CommandSpec& command = program.commands[c];
            page += ".TP\n\\fB" + roff(command.name) + "\\fR " + roff(command.arguments) + ' ' +
                    roff(commandSynopsis(program, static_cast<int>(c))) + '\n';
            page += roffHelp(command.help, true);
        }
    }
    page += ".SH OPTIONS\n";
    for (const OptionSpec& option : program.options) {
        page += ".TP\n";
        if (!option.alias.empty()) {
            page += "\\fB" + roff(option.alias) + "\\fR, ";
        }
        page += "\\fB" + roff(option.name) + "\\fR";
        if (!option.argument.empty()) {
            page += " \\fI" + roff(option.argument) + "\\fR";
        }
        page += '\n';
        std::string help(option.help);
        if (!program.commands.empty() && !appliesToEveryCommand(program, option.commands)) {
            help += " (" + commandList(program, option.commands) + ")";
        }
        page += roffHelp(help, true);
    }
    for (const SectionSpec& section : program.sections) {
        page += ".SH " + upper(section.title) + '\n' + roffHelp(section.text, false);
    }
    if (!program.seeAlso.empty()) {
        page += ".SH SEE ALSO\n";
        bool first = true;
        for (std::string_view reference : split(program.seeAlso, ',')) {
            while (reference.starts_with(' ')) {
                reference.remove_prefix(1);
            }
            const std::size_t parenthesis = reference.find('(');
            page += std::string(first ? "" : ",\n") + ".BR " +
                    roff(reference.substr(0, parenthesis)) + ' ' +
                    std::string(reference.substr(parenthesis));
            first = false;
        }
        page += '\n';
    }
    return page;
}

}  // namespace rotafold::app
