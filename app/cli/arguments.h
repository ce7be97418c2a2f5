#pragma once
// A parsed rotafold-cli command line: the command, its FILE and the options given, each checked
// against the option table (cli_spec.cpp) for its value and for the command it applies to.

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/cli_spec.h"

namespace rotafold::cli {

// A command line that cannot be run as given: exit status 2 and the usage text.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Arguments {
public:
    // Throws UsageError with a message naming the offending argument.
    static Arguments parse(const std::vector<std::string>& arguments);

    Command command() const { return m_command; }
    const std::string& file() const { return m_file; }

    bool has(Option option) const { return m_values[index(option)].has_value(); }
    bool flag(Option option) const { return has(option); }
    // The option's value as given (Text and Choice options).
    std::optional<std::string> text(Option option) const { return m_values[index(option)]; }
    // The value of a Length option (checked when parsed: a number, 0 or more).
    std::optional<double> length(Option option) const;
    // The value of a PositiveInt option.
    std::optional<int> count(Option option) const;

private:
    static std::size_t index(Option option) { return static_cast<std::size_t>(option); }

    Command m_command = Command::Info;
    std::string m_file;
    std::array<std::optional<std::string>, static_cast<std::size_t>(Option::Count)> m_values;
};

// The value of a length option, or a UsageError naming the option.
double parseLength(const std::string& text, const std::string& option);
int parsePositiveInt(const std::string& text, const std::string& option);

}  // namespace rotafold::cli
