#include "cli/arguments.h"

#include <cmath>

namespace rotafold::cli {

namespace {

std::optional<Option> findOption(const std::string& given) {
    for (int k = 0; k < static_cast<int>(Option::Count); ++k) {
        const app::OptionSpec& option = spec(static_cast<Option>(k));
        if (given == option.name || (!option.alias.empty() && given == option.alias)) {
            return static_cast<Option>(k);
        }
    }
    return std::nullopt;
}

std::optional<Command> findCommand(const std::string& given) {
    for (int k = 0; k < static_cast<int>(Command::Count); ++k) {
        if (given == spec(static_cast<Command>(k)).name) {
            return static_cast<Command>(k);
        }
    }
    return std::nullopt;
}

// "all or keys" from "all|keys".
std::string choices(std::string_view argument) {
    std::string text(argument);
    const std::size_t bar = text.rfind('|');
    if (bar != std::string::npos) {
        text.replace(bar, 1, " or ");
    }
    for (std::size_t bar2 = text.find('|'); bar2 != std::string::npos; bar2 = text.find('|')) {
        text.replace(bar2, 1, ", ");
    }
    return text;
}

bool isChoice(std::string_view argument, const std::string& value) {
    std::size_t begin = 0;
    while (begin <= argument.size()) {
        const std::size_t end = std::min(argument.find('|', begin), argument.size());
        if (argument.substr(begin, end - begin) == value) {
            return true;
        }
        begin = end + 1;
    }
    return false;
}

// Checks a value when it is read from the command line, so that every command sees valid ones.
void checkValue(const app::OptionSpec& option, const std::string& value) {
    const std::string name(option.name);
    switch (option.kind) {
        case app::ValueKind::Length:
            parseLength(value, name);
            break;
        case app::ValueKind::PositiveInt:
            parsePositiveInt(value, name);
            break;
        case app::ValueKind::Choice:
            if (!isChoice(option.argument, value)) {
                throw UsageError(name + " takes " + choices(option.argument) + " (got '" + value +
                                 "')");
            }
            break;
        case app::ValueKind::Flag:
        case app::ValueKind::Text:
            break;
    }
}

}  // namespace

double parseLength(const std::string& text, const std::string& option) {
    try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size() && std::isfinite(value) && value >= 0.0) {
            return value;
        }
    } catch (const std::exception&) {
    }
    throw UsageError(option + " needs a length in mm, 0 or more (got '" + text + "')");
}

int parsePositiveInt(const std::string& text, const std::string& option) {
    try {
        std::size_t used = 0;
        const int value = std::stoi(text, &used);
        if (used == text.size() && value > 0) {
            return value;
        }
    } catch (const std::exception&) {
    }
    throw UsageError(option + " needs a positive whole number (got '" + text + "')");
}

Arguments Arguments::parse(const std::vector<std::string>& arguments) {
    Arguments parsed;
    std::vector<std::string> positional;
    std::vector<Option> given;
    for (std::size_t k = 0; k < arguments.size(); ++k) {
        const std::string& a = arguments[k];
        if (a.empty() || a[0] != '-') {
            positional.push_back(a);
            continue;
        }
        const std::optional<Option> option = findOption(a);
        if (!option) {
            throw UsageError("unknown option '" + a + "'");
        }
        const app::OptionSpec& optionSpec = spec(*option);
        std::string value;
        if (optionSpec.kind != app::ValueKind::Flag) {
            if (k + 1 >= arguments.size()) {
                throw UsageError(a + " needs a value");
            }
            value = arguments[++k];
            checkValue(optionSpec, value);
        }
        parsed.m_values[index(*option)] = value;
        given.push_back(*option);
    }
    if (positional.empty()) {
        throw UsageError("no command given");
    }
    const std::optional<Command> command = findCommand(positional[0]);
    if (!command) {
        throw UsageError("unknown command '" + positional[0] + "'");
    }
    parsed.m_command = *command;
    const std::string commandName(spec(*command).name);
    if (positional.size() < 2) {
        throw UsageError("'" + commandName + "' needs a project FILE");
    }
    if (positional.size() > 2) {
        throw UsageError("unexpected argument '" + positional[2] + "'");
    }
    parsed.m_file = positional[1];
    for (Option option : given) {
        if (!(spec(option).commands & app::commandBit(static_cast<int>(*command)))) {
            throw UsageError(std::string(spec(option).name) + " does not apply to " + commandName);
        }
    }
    if (parsed.has(Option::Frame) &&
        (parsed.has(Option::Frames) || parsed.has(Option::AllFrames))) {
        throw UsageError(
            "--frame selects one frame; it cannot be combined with --frames or --all-frames");
    }
    return parsed;
}

std::optional<double> Arguments::length(Option option) const {
    const auto& value = m_values[index(option)];
    return value ? std::optional<double>(parseLength(*value, std::string(spec(option).name)))
                 : std::nullopt;
}

std::optional<int> Arguments::count(Option option) const {
    const auto& value = m_values[index(option)];
    return value ? std::optional<int>(parsePositiveInt(*value, std::string(spec(option).name)))
                 : std::nullopt;
}

}  // namespace rotafold::cli
