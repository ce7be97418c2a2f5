#include "cli/cli.h"

#include <ostream>

#include "cli/common.h"
#include "rotafold/error.h"

namespace rotafold::cli {

namespace {

using CommandFunction = int (*)(const Arguments&, std::ostream&);

// Each command of the table (cli_spec.cpp) and the function that runs it, in the same order.
constexpr CommandFunction kCommandFunctions[] = {
    info,             // Command::Info
    evaluate,         // Command::Evaluate
    optimizePose,     // Command::OptimizePose
    optimizeMotion,   // Command::OptimizeMotion
    addKeyFrame,      // Command::AddKeyFrame
    exportCommand,    // Command::Export
    rulings,          // Command::Rulings
    setRulings,       // Command::SetRulings
    importPrototype,  // Command::ImportPrototype
    repair,           // Command::Repair
};
static_assert(std::size(kCommandFunctions) == static_cast<std::size_t>(Command::Count),
              "every command of the table has its function");

}  // namespace

std::string usageText() {
    return app::usageText(program());
}

int run(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err) {
    for (const std::string& a : arguments) {
        if (a == spec(Option::Help).name || a == spec(Option::Help).alias) {
            out << usageText();
            return kOk;
        }
        if (a == spec(Option::Version).name) {
            out << "rotafold-cli " ROTAFOLD_VERSION "\n";
            return kOk;
        }
    }
    try {
        const Arguments parsed = Arguments::parse(arguments);
        return kCommandFunctions[static_cast<std::size_t>(parsed.command())](parsed, out);
    } catch (const UsageError& error) {
        err << "rotafold-cli: " << error.what() << "\n\n" << usageText();
        return kUsage;
    } catch (const Error& error) {
        err << "rotafold-cli: " << error.what() << '\n';
        return kBadInput;
    } catch (const std::exception& error) {
        err << "rotafold-cli: unexpected error: " << error.what() << '\n';
        return kBadInput;
    }
}

}  // namespace rotafold::cli
