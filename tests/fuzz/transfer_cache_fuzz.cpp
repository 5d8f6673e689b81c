// libFuzzer target: transfer cache reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/transfer_cache/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::transfer_cache(data, size);
  return 0;
}
