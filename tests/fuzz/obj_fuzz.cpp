// libFuzzer target: obj reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/obj/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::obj(data, size);
  return 0;
}
