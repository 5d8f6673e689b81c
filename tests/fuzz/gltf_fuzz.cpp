// libFuzzer target: gltf reader (tests/fuzz/fuzz_targets.hpp). Seed corpus: tests/fuzz/corpus/gltf/.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::gltf(data, size);
  return 0;
}
