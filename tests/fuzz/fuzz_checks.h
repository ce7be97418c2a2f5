#pragma once
// What the fuzz targets check for every input (issue 8), shared by the libFuzzer executables
// (tests/fuzz/*_fuzzer.cpp, clang only) and the replay of the corpus and of every crash found
// (tests/fuzz/corpus_replay_test.cpp, in the normal and sanitizer test runs).
//
// An input must be either accepted, and then keep the invariants below, or rejected with one of
// the core's user-facing errors (InvalidInputError, GeometryError, FileFormatError). Anything
// else — another exception, an internal assertion (a plain rotafold::Error), a broken invariant
// (InvariantBroken), a crash or a sanitizer finding — is a bug.

#include <stdexcept>
#include <string_view>

namespace rotafold::fuzz {

// Thrown when an accepted input breaks an invariant. Deliberately not a rotafold::Error.
class InvariantBroken : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

enum class Outcome { Accepted, Rejected };

// The project reader: parseProject(); an accepted project survives serializeProject() and
// parseProject() unchanged, and its key frames build into segments that are isometric to the
// paper unless their rulings cross (a GeometryError there is a rejection: some valid files
// describe folds that cannot be built).
Outcome checkProjectReader(std::string_view bytes);

// The FOLD importer: importFold(); an accepted file's project passes validate() and survives
// the project file format unchanged.
Outcome checkFoldImporter(std::string_view bytes);

// The research prototype's readers: the same bytes as a curve-parameter file, a pose file and a
// ruling file. Accepted when any of them reads it; what is read is finite, within the formats'
// ranges (2 … 10 rows, |α| ≤ 90°, ruling angles in (0, π), two equal sides).
Outcome checkPrototypeReaders(std::string_view bytes);

}  // namespace rotafold::fuzz
