// libFuzzer target: sensors csv reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/sensors_csv/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::sensors_csv(data, size);
  return 0;
}
