// Guards a crash found while fuzzing the glTF reader: tinygltf (the Debian library) converts JSON to its
// Value recursively, so ~30 000 nested arrays in `extras` (a 60 kB file,
// tests/regression/inputs/gltf/extras_nested_30000_deep.gltf) overflowed the stack: `daylight transfer`
// died with SIGSEGV instead of one line and exit 2. The reader now rejects JSON nested deeper than 512
// levels before tinygltf sees it (.gltf and the JSON chunk of a .glb).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/gltf_writer.hpp"
#include "apps/scene_io.hpp"
#include "daylight/error.hpp"

namespace {

std::string error_of(const std::string& bytes, apps::SceneFormat format) {
  try {
    (void)apps::load_scene_from_memory(bytes, format, "deep", dl::UpAxis::PosY, 0.0);
  } catch (const dl::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

std::string nested(int depth) { return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']'); }

TEST(GltfDeepJsonNesting, TheCrashInputIsAnError) {
  const auto path = std::filesystem::path(DAYLIGHT_SOURCE_DIR) / "tests/regression/inputs/gltf/extras_nested_30000_deep.gltf";
  try {
    (void)apps::load_scene(path, dl::UpAxis::PosY, 0.0);
    FAIL();
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nests JSON deeper than 512 levels"), std::string::npos) << e.what();
  }
}

TEST(GltfDeepJsonNesting, GlbJsonChunkIsCheckedTooAndModestNestingLoads) {
  test_gltf::Bin bin;
  const std::string square = test_gltf::unit_square(bin) +
                             ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                             "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"extras\":";
  EXPECT_NE(error_of(test_gltf::glb(square + nested(20000), bin), apps::SceneFormat::Glb).find("deeper than 512"), std::string::npos);
  EXPECT_NE(error_of(test_gltf::gltf(square + nested(600), bin), apps::SceneFormat::Gltf).find("deeper than 512"), std::string::npos);
  // Brackets inside strings do not count; 100 levels of application extras are fine.
  EXPECT_EQ(error_of(test_gltf::gltf(square + "[\"" + std::string(2000, '[') + "\"," + nested(100) + "]", bin), apps::SceneFormat::Gltf), "");
}

}  // namespace
