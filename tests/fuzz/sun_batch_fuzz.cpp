// libFuzzer target: sun batch reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/sun_batch/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::sun_batch(data, size);
  return 0;
}
