// Generate Motion over the seeded design corpus (design_corpus.h): one row per design — key
// frames, worst mean and largest gap, crossings, colliding frames, seconds, the stop — measured
// by an evaluation of its own at the export sampling, and the share that meets the defaults.
//   rotafold_corpus_report [--seed S] [--count N] [--jobs J] [--only K] [--write DIR]
//                          [--export-samples n] [--max-key-frames K] [--list] [--threads T]
//                          [--final-tolerance DEG] [--final-samples S] [--final-starts K]
//                          [--max-control-values M] [--final-path-valid] [--evaluations E]
//                          [--least-squares I] [--verbose] [--focal-margin F]
//                          [--perturb-length MM] [--key-starts K] [--key-samples S] [--repair]
// --jobs runs that many designs at once (each generation single-threaded); --write saves each
// design and its generated motion as .rfold files; --repair runs Make It Fold (repair.h) on each
// design said not to close and Generate Motion on its nearest alternative (a second row).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rotafold/design_corpus.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"
#include "rotafold/repair.h"

namespace {

using namespace rotafold;

struct Row {
    std::string name;
    int keys = 0;
    double worstMean = 0.0, worstMax = 0.0, seconds = 0.0;
    int crossings = 0, invalid = 0, colliding = 0;
    std::string stop;
    bool pass = false;
    // --repair, for a design said not to close: the nearest alternative's generated motion.
    bool repairTried = false;
    std::shared_ptr<const Row> repaired;
    double repairSeconds = 0.0;
    std::string change;
};

bool verbose = false;
double lengthPerturbation = 0.0;  // added to every design's boundary length [mm]

bool repairOpen = false;

// Generate Motion on `project`, measured by an evaluation of our own at the export sampling.
Row generateAndMeasure(const std::string& name, const Project& project,
                       const MotionGenerationOptions& options, MotionGeneration& generated) {
    const auto began = std::chrono::steady_clock::now();
    generated = generateMotion(project, options, nullptr, [&](const std::string& stage) {
        if (verbose) {
            std::fprintf(
                stderr, "  %7.2f s  %s: %s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(),
                name.c_str(), stage.c_str());
        }
    });
    Row row;
    row.name = name;
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    row.keys = static_cast<int>(generated.project.keyFrames.size());
    row.stop = generated.summary() + "\n    final state: " + generated.finalSearch + ", " +
               std::to_string(generated.controlValues) + " control values";
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = project.exportSampling;
    evaluation.contactTolerance = options.contactTolerance;  // unset: the design's paper
    evaluation.threads = 1;
    evaluator.evaluate(generated.project, evaluation);
    for (const FrameResult& frame : evaluator.frames()) {
        row.worstMean = std::max(row.worstMean, frame.evaluation.gap.mean);
        row.worstMax = std::max(row.worstMax, frame.evaluation.gap.max);
        row.crossings += frame.evaluation.metrics.rulingCrossingCount() > 0 ? 1 : 0;
        row.invalid += frame.valid() ? 0 : 1;
        row.colliding += frame.evaluation.collisions.empty() ? 0 : 1;
    }
    row.pass = row.worstMean <= options.meanGapTolerance &&
               row.worstMax <= options.maxGapTolerance && row.crossings == 0 && row.invalid == 0 &&
               row.colliding == 0 && row.keys <= options.maxKeyFrames;
    return row;
}

Row run(const CorpusDesign& design, const MotionGenerationOptions& options, int exportSamples,
        const std::string& writeDir) {
    Project project = design.project;
    project.pattern.boundaryLength += lengthPerturbation;
    if (exportSamples > 0) {
        project.exportSampling.creaseSamples = exportSamples;
    }
    MotionGeneration generated;
    Row row = generateAndMeasure(design.name, project, options, generated);
    if (repairOpen && generated.stop == MotionGenerationStop::FinalStateOpen) {
        RepairOptions repair;
        repair.threads = 1;
        repair.generation = options;
        const Repair found = repairDesign(project, repair);
        row.repairTried = true;
        row.repairSeconds = found.seconds;
        row.change = found.summary();
        if (!found.alternatives.empty()) {
            row.change = found.alternatives.front().describe();
            MotionGeneration again;
            row.repaired = std::make_shared<const Row>(generateAndMeasure(
                design.name + " repaired", found.alternatives.front().project, options, again));
            if (!writeDir.empty()) {
                writeProjectFile(writeDir + "/" + design.name + "-repaired.rfold", again.project);
            }
        }
        row.stop += "\n    repair (" + std::to_string(found.seconds) + " s): " + row.change;
    }
    if (!writeDir.empty()) {
        writeProjectFile(writeDir + "/" + design.name + ".rfold", design.project);
        writeProjectFile(writeDir + "/" + design.name + "-generated.rfold", generated.project);
    }
    return row;
}

}  // namespace

int main(int argc, char** argv) {
    DesignCorpusOptions corpusOptions;
    MotionGenerationOptions options;
    int jobs = 2, only = -1, exportSamples = 0;
    bool list = false;
    std::string writeDir;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", arg.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (arg == "--seed") {
            corpusOptions.seed = std::stoull(value());
        } else if (arg == "--count") {
            corpusOptions.count = std::stoi(value());
        } else if (arg == "--jobs") {
            jobs = std::max(1, std::stoi(value()));
        } else if (arg == "--verbose") {
            verbose = true;
        } else if (arg == "--list") {
            list = true;
        } else if (arg == "--only") {
            only = std::stoi(value());
        } else if (arg == "--write") {
            writeDir = value();
            std::filesystem::create_directories(writeDir);
        } else if (arg == "--export-samples") {
            exportSamples = std::stoi(value());
        } else if (arg == "--final-tolerance") {
            options.finalMeanFoldTolerance = std::stod(value()) * 3.14159265358979323846 / 180.0;
        } else if (arg == "--final-samples") {
            options.finalGlobalSamples = std::stoi(value());
        } else if (arg == "--final-starts") {
            options.finalLocalStarts = std::stoi(value());
        } else if (arg == "--max-control-values") {
            options.maxControlValues = std::stoi(value());
        } else if (arg == "--final-path-valid") {
            options.finalKeepsPathValid = true;
        } else if (arg == "--evaluations") {
            options.shape.maxEvaluations = std::stoi(value());
        } else if (arg == "--least-squares") {
            options.shape.leastSquaresIterations = std::stoi(value());
        } else if (arg == "--perturb-length") {
            lengthPerturbation = std::stod(value());
        } else if (arg == "--key-starts") {
            options.keyLocalStarts = std::stoi(value());
        } else if (arg == "--key-samples") {
            options.keyGlobalSamples = std::stoi(value());
        } else if (arg == "--focal-margin") {
            options.shape.focalMargin = std::stod(value());
        } else if (arg == "--threads") {
            options.threads = std::stoi(value());
        } else if (arg == "--repair") {
            repairOpen = true;
        } else if (arg == "--max-key-frames") {
            options.maxKeyFrames = std::stoi(value());
        } else {
            std::fprintf(stderr, "unknown option %s\n", arg.c_str());
            return 2;
        }
    }
    const std::vector<CorpusDesign> corpus = makeDesignCorpus(corpusOptions);
    if (list) {
        for (const CorpusDesign& design : corpus) {
            std::printf("%s  theta0 %.2f deg, crease curvature", design.name.c_str(),
                        design.project.pattern.creaseStartAngle * 180.0 / 3.14159265358979323846);
            for (double kappa : design.project.pattern.creaseCurvature) {
                std::printf(" %.5f", kappa);
            }
            std::printf(" /mm\n");
        }
        return 0;
    }
    std::vector<int> selected;
    for (int k = 0; k < static_cast<int>(corpus.size()); ++k) {
        if (only < 0 || only == k) {
            selected.push_back(k);
        }
    }
    std::vector<Row> rows(corpus.size());
    std::atomic<int> next{0};
    std::mutex printing;
    auto work = [&] {
        for (int i = next++; i < static_cast<int>(selected.size()); i = next++) {
            const int k = selected[static_cast<std::size_t>(i)];
            rows[static_cast<std::size_t>(k)] =
                run(corpus[static_cast<std::size_t>(k)], options, exportSamples, writeDir);
            const std::lock_guard lock(printing);
            std::fprintf(stderr, "%s: %s\n", corpus[static_cast<std::size_t>(k)].name.c_str(),
                         rows[static_cast<std::size_t>(k)].stop.c_str());
        }
    };
    {
        std::vector<std::jthread> pool;
        for (int j = 1; j < jobs; ++j) {
            pool.emplace_back(work);
        }
        work();
    }
    std::printf(
        "| design | keys | worst mean mm | worst max mm | crossing frames | colliding frames | s | "
        "|\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    int passed = 0;
    double total = 0.0;
    for (int k : selected) {
        const Row& r = rows[static_cast<std::size_t>(k)];
        passed += r.pass ? 1 : 0;
        total += r.seconds;
        std::printf("| %s | %d | %.3f | %.3f | %d | %d | %.1f | %s |\n", r.name.c_str(), r.keys,
                    r.worstMean, r.worstMax, r.crossings, r.colliding, r.seconds,
                    r.pass ? "ok" : "miss");
    }
    std::printf("%d of %zu designs within the defaults; %.1f s of generation in all\n", passed,
                selected.size(), total);
    if (repairOpen) {
        std::printf(
            "\n| design said not to close | repair s | change | keys | worst mean mm | "
            "worst max mm | s | |\n|---|---|---|---|---|---|---|---|\n");
        int tried = 0, repaired = 0;
        for (int k : selected) {
            const Row& r = rows[static_cast<std::size_t>(k)];
            if (!r.repairTried) {
                continue;
            }
            ++tried;
            repaired += r.repaired && r.repaired->pass ? 1 : 0;
            if (r.repaired) {
                std::printf("| %s | %.1f | %s | %d | %.3f | %.3f | %.1f | %s |\n", r.name.c_str(),
                            r.repairSeconds, r.change.c_str(), r.repaired->keys,
                            r.repaired->worstMean, r.repaired->worstMax, r.repaired->seconds,
                            r.repaired->pass ? "ok" : "miss");
            } else {
                std::printf("| %s | %.1f | %s | | | | | not repaired |\n", r.name.c_str(),
                            r.repairSeconds, r.change.c_str());
            }
        }
        std::printf("%d of %d designs said not to close repaired and then within the defaults\n",
                    repaired, tried);
    }
    return 0;
}
