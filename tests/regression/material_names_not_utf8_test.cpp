// Guards the fuzzer's first find (fuzz_obj, tests/regression/inputs/obj/material_name_invalid_utf8.obj):
// a material name that is not UTF-8 (a Windows-1252 "Wand_Weiß" from a CAD export) made
// nlohmann::json::dump throw type_error 316 while `daylight study` wrote summary.json — after the whole
// computation. The listing now carries valid UTF-8 (U+FFFD for each bad byte).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/materials.hpp"
#include "apps/scene_io.hpp"

namespace {

TEST(MaterialNamesNotUtf8, ListingDumpsAsValidJson) {
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Wand_Wei\xDF\nf 1 2 3\n";
  const std::string mtl = "newmtl Wand_Wei\xDF\nKd 0.5 0.5 0.5\nnewmtl bad\xC3\x28seq\xF0\x9F\x98\nKd 0.2 0.2 0.2\n";
  const apps::Mesh mesh = apps::load_scene_from_memory(obj, apps::SceneFormat::Obj, "latin1.obj", dl::UpAxis::PosZ, 0.0, {},
                                                       nullptr, [&](const std::string&) { return std::optional<std::string>(mtl); });
  ASSERT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.materials[0].name, "Wand_Wei\xDF");  // the name itself is kept for matching a table
  std::string json;
  ASSERT_NO_THROW(json = apps::materials_listing(mesh.materials, mesh.material_use()).dump());
  EXPECT_NE(json.find("Wand_Wei\xEF\xBF\xBD"), std::string::npos) << json;
  EXPECT_NE(json.find("bad\xEF\xBF\xBD(seq\xEF\xBF\xBD"), std::string::npos) << json;
}

TEST(MaterialNamesNotUtf8, ValidUtf8IsKept) {
  const std::string name = "Glas \xC3\xA4 \xE2\x82\xAC \xF0\x9F\x8F\xA0";  // ä € 🏠
  std::vector<apps::Material> m(1);
  m[0].name = name;
  EXPECT_NE(apps::materials_listing(m, {}).dump().find(name), std::string::npos);
}

}  // namespace
