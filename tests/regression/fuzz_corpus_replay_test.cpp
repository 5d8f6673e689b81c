// Replays the fuzzers' seed corpora (tests/fuzz/corpus/<target>/) and every input a fuzzer ever crashed
// on (tests/regression/inputs/<target>/) through the same reader entry points the libFuzzer targets use
// (tests/fuzz/fuzz_targets.hpp), in every build — so the sanitizer build of CI checks them too, and a
// fixed crash stays fixed. The seeds that are valid files must also load.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "../fuzz/fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::map<std::string, std::function<void(const std::uint8_t*, std::size_t)>>& targets() {
  static const std::map<std::string, std::function<void(const std::uint8_t*, std::size_t)>> t{
      {"obj", fuzz::obj},
      {"gltf", fuzz::gltf},
      {"sensors_csv", fuzz::sensors_csv},
      {"sun_batch", fuzz::sun_batch},
      {"transfer_cache", fuzz::transfer_cache},
      {"materials_table", fuzz::materials_table}};
  return t;
}

std::size_t replay(const fs::path& root) {
  std::size_t n = 0;
  for (const auto& [name, run] : targets()) {
    const fs::path dir = root / name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      SCOPED_TRACE(e.path().string());
      const std::string b = bytes_of(e.path());
      run(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
      ++n;
    }
  }
  return n;
}

}  // namespace

TEST(FuzzCorpusReplay, SeedCorporaRunCleanly) {
  EXPECT_GE(replay(fs::path(DAYLIGHT_SOURCE_DIR) / "tests/fuzz/corpus"), 15u);
}

TEST(FuzzCorpusReplay, CrashInputsStayFixed) {
  (void)replay(fs::path(DAYLIGHT_SOURCE_DIR) / "tests/regression/inputs");
}

TEST(FuzzCorpusReplay, ValidSeedsLoad) {
  const fs::path c = fs::path(DAYLIGHT_SOURCE_DIR) / "tests/fuzz/corpus";
  for (const char* f : {"sidelit_room.obj", "cube_on_ground.obj", "features.obj"}) {
    SCOPED_TRACE(f);
    const std::string all = bytes_of(c / "obj" / f);
    const auto sep = all.find("\n#MTL\n");
    const std::string mtl = sep == std::string::npos ? std::string() : all.substr(sep + 6);
    const auto mesh = apps::load_scene_from_memory(std::string_view(all).substr(0, sep), apps::SceneFormat::Obj, f, dl::UpAxis::PosZ,
                                                   0.0, {}, nullptr, [&](const std::string&) { return std::optional<std::string>(mtl); });
    fuzz::check_mesh(mesh);
  }
  for (const char* f : {"square.gltf", "square.glb", "hierarchy.gltf", "noscene.gltf", "external.gltf", "quantized.gltf"}) {
    SCOPED_TRACE(f);
    const std::string all = bytes_of(c / "gltf" / f);
    const auto sep = all.find("\n#BIN\n");
    const std::string bin = sep == std::string::npos ? std::string() : all.substr(sep + 6);
    const bool glb = all.substr(0, 4) == "glTF";
    const auto mesh = apps::load_scene_from_memory(std::string_view(all).substr(0, sep), glb ? apps::SceneFormat::Glb : apps::SceneFormat::Gltf,
                                                   f, dl::UpAxis::PosY, 0.0, {}, nullptr,
                                                   [&](const std::string&) { return std::optional<std::string>(bin); });
    fuzz::check_mesh(mesh);
  }
}
