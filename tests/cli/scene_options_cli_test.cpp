// The scene options every program shares (apps::SceneFrameOptions): one spelling and one default in
// study, transfer, render, view and animate (and --sun-bounce-lit-samples, one default too); hostile scene
// files and materials tables fail with exit 2, one line naming the file and the line/value, and nothing
// written; --units and the bounding box; the materials listing of summary.json.

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "apps/transfer_cache.hpp"
#include "../support/gltf_writer.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {

const std::string kScenes = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes";
const std::string kFastStudy = " --rays 64 --bounce-rays 16 --bounces 1 --lat 48.1 --lon 11.6 "
                               "--time 2026-06-21T12:00:00+02:00 --sky cie-overcast ";
const std::string kFastTransfer = " --rays 64 --bounce-rays 16 --bounces 1 --max-edge 2 --sky cie-overcast ";

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// 'path' (built by appending: GCC 12 warns falsely on "'" + std::string).
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

// A 2 × 2 m ground square (file units) far below nothing: an open sky for every sensor above it.
fs::path ground(const fs::path& dir, const std::string& extra_mtl = "") {
  write(dir / "g.mtl", "newmtl ground\nKd 0.2 0.2 0.2\n" + extra_mtl);
  write(dir / "g.obj", "mtllib g.mtl\nv 0 0 0\nv 200 0 0\nv 200 200 0\nv 0 200 0\nusemtl ground\nf 1 2 3 4\n");
  return dir / "g.obj";
}

std::vector<std::string> programs() {
  const auto r = run_daylight("--help");
  std::vector<std::string> out;
  for (const char* p : {"study", "transfer", "render", "view", "animate"})
    if (r.out.find(p) != std::string::npos) out.push_back(p);
  return out;
}

}  // namespace

TEST(SceneOptionsCli, OneSpellingAndOneDefaultInEveryProgram) {
  const auto progs = programs();
  ASSERT_GE(progs.size(), 2u);  // study and transfer are always built
  for (const auto& p : progs) {
    const auto r = run_daylight(p + " --help");
    EXPECT_EQ(r.status, 0) << p;
    for (const char* s : {"--scene", "--up TEXT=auto", "--north FLOAT=0", "--units TEXT=m", "--materials", "glTF 2.0 spec",
                          "--sun-bounce-lit-samples INT=64"})
      EXPECT_NE(r.out.find(s), std::string::npos) << p << ": " << s;
  }
}

TEST(SceneOptionsCli, HostileScenesFailWithOneLineAndWriteNothing) {
  const auto dir = cli_test::scratch("scene_hostile");
  test_gltf::Bin bin;
  const std::string square = test_gltf::unit_square(bin) +
                             ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                             "\"nodes\":[{\"mesh\":0,\"children\":[0]}],\"scenes\":[{\"nodes\":[0]}]";
  struct Case { std::string file, content, needle; } cases[] = {
      {"nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", "nan.obj:3"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -7\n", "index.obj:4"},
      {"binary.obj", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0\0", 12), "binary"},
      {"empty.obj", "# nothing\n", "no triangles"},
      {"notglb.glb", "{\"asset\":{\"version\":\"2.0\"}}", "not a GLB file"},
      {"notgltf.gltf", "{\"hello\":1}", "notgltf.gltf"},
      {"cycle.gltf", test_gltf::gltf(square, bin), "reached twice"},
  };
  for (const auto& c : cases) {
    write(dir / c.file, c.content);
    for (const bool quiet : {true, false}) {
      const std::string flags = quiet ? " --quiet" : "";
      const auto study = run_daylight("study " + q(dir / c.file) + " --grid-rect 0,0,1,1" + kFastStudy + "--out " +
                                      q(dir / "study_out") + flags);
      EXPECT_EQ(study.status, 2) << c.file << "\n" << study.err;
      EXPECT_EQ(std::count(study.err.begin(), study.err.end(), '\n'), 1) << study.err;
      EXPECT_NE(study.err.find(c.needle), std::string::npos) << study.err;
      EXPECT_FALSE(fs::exists(dir / "study_out")) << c.file;
      const auto transfer = run_daylight("transfer " + q(dir / c.file) + " --grid-rect 0,0,1,1" + kFastTransfer + "--out " +
                                         q(dir / "t.dltransfer") + " --csv " + q(dir / "t.csv") + flags);
      EXPECT_EQ(transfer.status, 2) << c.file << "\n" << transfer.err;
      EXPECT_EQ(std::count(transfer.err.begin(), transfer.err.end(), '\n'), 1) << transfer.err;
      EXPECT_NE(transfer.err.find(c.needle), std::string::npos) << transfer.err;
      EXPECT_FALSE(fs::exists(dir / "t.dltransfer")) << c.file;
      EXPECT_FALSE(fs::exists(dir / "t.csv")) << c.file;
    }
  }
  // Bad option values and a bad materials table row.
  const auto obj = ground(dir);
  write(dir / "bad_table.csv", "name,kind,reflectance,transmittance\nground,glass,0.2,1.5\n");
  for (const auto& [args, needle] : {std::pair{std::string(" --units furlong"), std::string("--units = 'furlong'")},
                                     {" --up x", "--up = 'x'"},
                                     {" --materials " + q(dir / "bad_table.csv"), "bad_table.csv:2: transmittance = '1.5'"},
                                     {" --materials " + q(dir / "missing.csv"), "missing.csv"}}) {
    const auto r = run_daylight("study " + q(obj) + " --grid-rect 0,0,1,1" + kFastStudy + "--out " + q(dir / "study_out") + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "study_out")) << args;
  }
  // No scene at all.
  const auto none = run_daylight("transfer --grid-rect 0,0,1,1");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("SCENE"), std::string::npos) << none.err;
}

TEST(SceneOptionsCli, UnitsScaleTheSceneAndTheBoundingBoxShowsIt) {
  const auto dir = cli_test::scratch("scene_units");
  const auto obj = ground(dir);  // 200 × 200 file units
  const auto cm = run_daylight("study " + q(obj) + " --units cm --grid-rect 0,0,2,2 --grid-spacing 1 --grid-height 0.5" +
                               kFastStudy + "--out " + q(dir / "cm"));
  ASSERT_EQ(cm.status, 0) << cm.err;
  EXPECT_NE(cm.err.find("bounding box x [0, 2] y [0, 2] z [0, 0] m"), std::string::npos) << cm.err;
  EXPECT_NE(cm.err.find("units cm"), std::string::npos) << cm.err;
  const auto s = nlohmann::json::parse(cli_test::slurp(dir / "cm" / "summary.json"));
  EXPECT_EQ(s["scene"]["units"], "cm");
  EXPECT_EQ(s["scene"]["up"], "z");
  EXPECT_EQ(s["scene"]["up_option"], "auto");
  EXPECT_NEAR(s["scene"]["bounding_box_m"]["size"][0].get<double>(), 2.0, 1e-12);
  // In metres the same file is 200 m wide; --quiet prints nothing.
  const auto m = run_daylight("study " + q(obj) + " --quiet --grid-rect 0,0,2,2 --grid-spacing 1 --grid-height 0.5" + kFastStudy +
                              "--out " + q(dir / "m"));
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_TRUE(m.err.empty()) << m.err;
  const auto sm = nlohmann::json::parse(cli_test::slurp(dir / "m" / "summary.json"));
  EXPECT_NEAR(sm["scene"]["bounding_box_m"]["size"][1].get<double>(), 200.0, 1e-12);
  // transfer records the frame and the bounds in its CSV header.
  const auto t = run_daylight("transfer --quiet --scene " + q(obj) + " --units mm --grid-rect 0,0,0.2,0.2 --grid-spacing 0.1" +
                              kFastTransfer);
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("# scene frame: up z, north 0 deg, units mm; bounding box x [0, 0.2] y [0, 0.2]"), std::string::npos) << t.out;
}

TEST(SceneOptionsCli, MaterialsTableOverridesAndIsListedWithSources) {
  const auto dir = cli_test::scratch("scene_materials");
  const auto obj = ground(dir);
  write(dir / "table.csv", "name,kind,reflectance,transmittance\nground,opaque,0.35,0\nnothing,opaque,0.1,0\n");
  const auto r = run_daylight("study " + q(obj) + " --materials " + q(dir / "table.csv") +
                              " --units cm --grid-rect 0,0,1,1 --grid-height 0.5" + kFastStudy + "--out " + q(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("no material named 'nothing'"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(cli_test::slurp(dir / "out" / "summary.json"));
  ASSERT_EQ(s["materials"].size(), 1u);
  const auto& g = s["materials"][0];
  EXPECT_EQ(g["name"], "ground");
  EXPECT_NEAR(g["reflectance"].get<double>(), 0.35, 1e-12);
  EXPECT_EQ(g["sources"]["reflectance"]["origin"], "table");
  EXPECT_NE(g["sources"]["reflectance"]["detail"].get<std::string>().find("table.csv:2"), std::string::npos);
  EXPECT_EQ(g["sources"]["ior"]["origin"], "default");
  EXPECT_EQ(s["scene"]["materials_table"], (dir / "table.csv").string());
}

TEST(SceneOptionsCli, SceneAliasIsThePositional) {
  const auto dir = cli_test::scratch("scene_alias");
  const std::string args = " --sensors '" + kScenes + "/sidelit_room_sensors.csv' --no-illuminance" + kFastTransfer;
  const auto a = run_daylight("transfer --quiet '" + kScenes + "/sidelit_room.obj'" + args + "--out " + q(dir / "a.dltransfer"));
  const auto b = run_daylight("transfer --quiet --scene '" + kScenes + "/sidelit_room.obj'" + args + "--out " + q(dir / "b.dltransfer"));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto fa = apps::read_transfer_file(dir / "a.dltransfer", 0), fb = apps::read_transfer_file(dir / "b.dltransfer", 0);
  ASSERT_EQ(fa.status, apps::CacheStatus::Valid) << fa.message;
  ASSERT_EQ(fb.status, apps::CacheStatus::Valid) << fb.message;
  EXPECT_EQ(fa.file.key, fb.file.key);  // same geometry, sensors and settings
  EXPECT_TRUE(fa.file.field("sensors").sky == fb.file.field("sensors").sky);
}

TEST(SceneOptionsCli, StudySummaryIsValidJsonWhateverTheNamesEncoding) {
  // A Windows-1252 material name (and directory name) from a CAD export: summary.json stays valid UTF-8.
  const auto dir = cli_test::scratch("scene_latin1");
  const fs::path sub = dir / "Entw\xFCrfe";
  fs::create_directories(sub);
  write(sub / "w.mtl", "newmtl Wand_Wei\xDF\nKd 0.2 0.2 0.2\n");
  write(sub / "w.obj", "mtllib w.mtl\nv 0 0 0\nv 200 0 0\nv 200 200 0\nv 0 200 0\nusemtl Wand_Wei\xDF\nf 1 2 3 4\n");
  const auto r = run_daylight("study --quiet " + q(sub / "w.obj") + " --units cm --grid-rect 0,0,1,1 --grid-height 0.5" +
                              kFastStudy + "--out " + q(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(cli_test::slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(s["materials"][0]["name"], "Wand_Wei\xEF\xBF\xBD");
}
