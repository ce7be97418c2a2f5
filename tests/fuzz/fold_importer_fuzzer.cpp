// libFuzzer target: the FOLD importer (tests/fuzz/fuzz_checks.h says what is checked).
//   build/fuzz/tests/fuzz/fold_importer_fuzzer tests/fuzz/corpus/fold
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // An escaping exception is a finding: libFuzzer reports the abort with the input.
    rotafold::fuzz::checkFoldImporter(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
