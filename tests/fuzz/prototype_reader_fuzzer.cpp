// libFuzzer target: the research prototype's readers (tests/fuzz/fuzz_checks.h says what is
// checked).
//   build/fuzz/tests/fuzz/prototype_reader_fuzzer tests/fuzz/corpus/prototype
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    rotafold::fuzz::checkPrototypeReaders(
        std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
