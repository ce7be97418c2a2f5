// Replays the fuzz corpus and every input a fuzzer ever crashed on (tests/fuzz/regressions/)
// through the fuzz targets' checks, in every test run: a fixed crash stays fixed, also in builds
// without libFuzzer (g++, the sanitizer preset).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz_checks.h"

namespace rotafold::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> filesIn(const std::string& folder) {
    std::vector<fs::path> files;
    const fs::path root = fs::path(ROTAFOLD_FUZZ_DIR) / folder;
    if (fs::is_directory(root)) {
        for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
            if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') {
                files.push_back(entry.path());
            }
        }
    }
    return files;
}

std::string contents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Tally {
    int accepted = 0, rejected = 0;
};

template <typename Check>
Tally replay(const std::string& folder, Check check) {
    Tally tally;
    for (const fs::path& file : filesIn(folder)) {
        try {
            (check(contents(file)) == Outcome::Accepted ? tally.accepted : tally.rejected)++;
        } catch (const std::exception& error) {
            ADD_FAILURE() << file << ": " << typeid(error).name() << ": " << error.what();
        }
    }
    return tally;
}

TEST(FuzzCorpus, EveryProjectInputIsReadOrRejectedWithAMessage) {
    const Tally corpus = replay("corpus/project", checkProjectReader);
    // The seeds cover both ways out: the bundled examples are read, the malformed files rejected.
    EXPECT_GE(corpus.accepted, 4);
    EXPECT_GE(corpus.rejected, 20);
    replay("regressions/project", checkProjectReader);
}

TEST(FuzzCorpus, EveryFoldInputIsImportedOrRejectedWithAMessage) {
    const Tally corpus = replay("corpus/fold", checkFoldImporter);
    EXPECT_GE(corpus.accepted, 2);
    EXPECT_GE(corpus.rejected, 2);
    replay("regressions/fold", checkFoldImporter);
}

TEST(FuzzCorpus, EveryPrototypeInputIsReadOrRejectedWithAMessage) {
    const Tally corpus = replay("corpus/prototype", checkPrototypeReaders);
    EXPECT_GE(corpus.accepted, 3);  // a curve, a pose and a ruling file
    EXPECT_GE(corpus.rejected, 3);
    replay("regressions/prototype", checkPrototypeReaders);
}

}  // namespace
}  // namespace rotafold::fuzz
