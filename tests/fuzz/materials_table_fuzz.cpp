// libFuzzer target: materials table reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/materials_table/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::materials_table(data, size);
  return 0;
}
