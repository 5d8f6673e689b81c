// Layering (DESIGN.md §2): daylight/ outside daylight/transfer includes no GL, GLFW, EGL, Embree or
// OpenEXR header; render/tone includes none either. Scans the sources as text.

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> forbidden_includes(const fs::path& root, const fs::path& skip) {
  static const std::regex kForbidden(
      R"(^\s*#\s*include\s*[<"](GL/|GLES\d?/|GLFW/|EGL/|KHR/|embree\d?/|OpenEXR/|Imf|Imath/|ImfRgba))");
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const auto ext = e.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    if (!skip.empty() && e.path().string().rfind(skip.string(), 0) == 0) continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (std::regex_search(line, kForbidden)) found.push_back(e.path().string() + ":" + std::to_string(n) + ": " + line);
    }
  }
  return found;
}

}  // namespace

TEST(Layering, CoreIncludesNoGraphicsOrEmbreeOrExrHeaders) {
  const fs::path root = fs::path(DAYLIGHT_SOURCE_DIR) / "daylight";
  ASSERT_TRUE(fs::exists(root / "include/daylight/conventions.hpp")) << "source tree not found at " << root;
  const auto found = forbidden_includes(root, root / "transfer");
  for (const auto& f : found) ADD_FAILURE() << f;
}

TEST(Layering, ToneIncludesNoGraphicsHeaders) {
  const fs::path root = fs::path(DAYLIGHT_SOURCE_DIR) / "render" / "tone";
  ASSERT_TRUE(fs::exists(root)) << root;
  const auto found = forbidden_includes(root, {});
  for (const auto& f : found) ADD_FAILURE() << f;
}

TEST(Layering, DetectorFindsAForbiddenInclude) {
  // The scanner itself must be able to fail: a temporary file with an Embree include is found.
  const fs::path dir = fs::temp_directory_path() / ("layering_probe_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(dir);
  { std::ofstream(dir / "probe.hpp") << "#include <embree3/rtcore.h>\n"; }
  const auto found = forbidden_includes(dir, {});
  fs::remove_all(dir);
  EXPECT_EQ(found.size(), 1u);
}

TEST(Layering, PipelineDoesNoFileIoAndHasNoCli) {
  // daylight::pipeline (DESIGN.md §2, issue 12 item 5): library types in, library types out; the programs
  // read and write files, a scripting binding calls the same code.
  static const std::regex kIo(R"(^\s*#\s*include\s*[<"](fstream|filesystem|cstdio|CLI/|nlohmann/|apps/))");
  const fs::path root = fs::path(DAYLIGHT_SOURCE_DIR) / "daylight" / "pipeline";
  ASSERT_TRUE(fs::exists(root / "include/daylight/pipeline/study.hpp")) << root;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || (e.path().extension() != ".hpp" && e.path().extension() != ".cpp")) continue;
    ++files;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (std::regex_search(line, kIo)) ADD_FAILURE() << e.path().string() << ":" << n << ": " << line;
    }
  }
  EXPECT_GE(files, 4u);
}
