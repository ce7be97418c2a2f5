// rotafold-cli repair FILE: Make It Fold (MATH.md §10, repair).
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>

#include "cli/common.h"
#include "rotafold/error.h"
#include "rotafold/project_file.h"
#include "rotafold/repair.h"

namespace rotafold::cli {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

nlohmann::json stateJson(const ClosedStateCandidate& state) {
    return {{"mean_fold_deg", state.meanFold * kDegrees},
            {"mean_gap_mm", state.gap},
            {"max_gap_mm", state.maxGap},
            {"collision_depth_mm", state.collisionDepth},
            {"rulings_valid", state.rulingsValid},
            {"focal_margin", state.focalMargin},
            {"closes", state.closes}};
}

nlohmann::json alternativeJson(const RepairAlternative& a) {
    nlohmann::json changes = nlohmann::json::array();
    for (const PatternChange& c : a.changes) {
        changes.push_back({{"what", c.what}, {"from", c.from}, {"to", c.to}, {"unit", c.unit}});
    }
    nlohmann::json state = stateJson(a.state);
    state["ruling_crossings"] = a.rulingCrossings;
    return {{"family", a.family},
            {"distance_mm", a.distance},
            {"max_displacement_mm", a.maxDisplacement},
            {"changes", changes},
            {"closed_state", state}};
}

}  // namespace

int repair(const Arguments& arguments, std::ostream& out) {
    const Project project = loadProject(arguments.file());
    RepairOptions options;
    options.allowSegmentCount = arguments.flag(Option::AllowSegments);
    options.allowRim = arguments.flag(Option::AllowRim);
    if (const auto band = arguments.text(Option::FoldBand)) {
        if (*band == "any") {
            options.freeFold = true;
        } else {
            const double degrees = parseLength(*band, "--fold-band");
            if (!(degrees <= 180.0)) {
                throw UsageError("--fold-band: 0 to 180 degrees, or any");
            }
            options.foldBand = degrees / kDegrees;
        }
    }
    MotionGenerationOptions& generation = options.generation;
    generation.meanGapTolerance =
        arguments.length(Option::Tolerance).value_or(generation.meanGapTolerance);
    generation.maxGapTolerance =
        arguments.length(Option::MaxTolerance).value_or(generation.maxGapTolerance);
    generation.contactTolerance = arguments.length(Option::ContactTolerance);
    const int chosen = arguments.count(Option::Alternative).value_or(1);
    const bool json = arguments.flag(Option::Json);
    const std::string target = projectTarget(arguments);

    const Repair result = repairDesign(project, options);
    const bool written =
        result.alreadyCloses || chosen <= static_cast<int>(result.alternatives.size());
    if (json) {
        nlohmann::json alternatives = nlohmann::json::array();
        for (const RepairAlternative& a : result.alternatives) {
            alternatives.push_back(alternativeJson(a));
        }
        nlohmann::json report{
            {"already_closes", result.alreadyCloses},
            {"design_state", stateJson(result.designState)},
            {"fold_band_deg",
             {result.lowestMeanFold * kDegrees, result.highestMeanFold * kDegrees}},
            {"alternatives", alternatives},
            {"least_open",
             result.leastOpen ? alternativeJson(*result.leastOpen) : nlohmann::json()},
            {"searched", result.searched},
            {"evaluations", result.evaluations},
            {"seconds", result.seconds},
            {"summary", result.summary()},
            {"written", written ? nlohmann::json(target) : nlohmann::json()}};
        out << report.dump(2) << '\n';
    } else {
        out << result.summary() << '\n';
        for (std::size_t k = 0; k < result.alternatives.size(); ++k) {
            out << "  " << k + 1 << ". " << result.alternatives[k].describe() << '\n';
        }
        if (!result.alreadyCloses) {
            out << "searched in " << std::fixed << std::setprecision(1) << result.seconds << " s ("
                << result.evaluations << " candidates)\n"
                << std::defaultfloat << std::setprecision(6);
        }
    }
    if (!written) {
        if (!result.alternatives.empty()) {
            throw InvalidInputError("--alternative " + std::to_string(chosen) + ": only " +
                                    std::to_string(result.alternatives.size()) +
                                    " alternative(s) found");
        }
        return kBadInput;
    }
    if (result.alreadyCloses) {
        // Unchanged: the very bytes of a project file (a FOLD file's project is written out).
        const std::filesystem::path from(arguments.file());
        if (std::filesystem::exists(target) && std::filesystem::equivalent(from, target)) {
            return kOk;
        }
        if (isFoldFile(arguments.file())) {
            writeProjectFile(target, project);
        } else {
            std::filesystem::copy_file(from, target,
                                       std::filesystem::copy_options::overwrite_existing);
        }
    } else {
        writeProjectFile(target, result.alternatives[static_cast<std::size_t>(chosen - 1)].project);
    }
    if (!json) {
        out << "wrote " << target << '\n';
    }
    return kOk;
}

}  // namespace rotafold::cli
