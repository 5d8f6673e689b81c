// Materials: the MTL and glTF rules of apps/materials.hpp (ρ, τ, kind, n, sidedness and where each came
// from), the materials table (parsing, bad rows, overrides by name), the one warning per defaulted
// material, the JSON listing and the per-triangle accessors.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "../support/gltf_writer.hpp"
#include "apps/materials.hpp"
#include "apps/scene_io.hpp"
#include "daylight/error.hpp"

namespace {

namespace fs = std::filesystem;
using apps::MaterialKind;
using O = apps::ValueSource::Origin;

constexpr double kTol = 1e-12;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("materials_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

const apps::Material& named(const apps::Mesh& m, const std::string& name) {
  for (const auto& x : m.materials)
    if (x.name == name) return x;
  throw std::runtime_error("no material " + name);
}

std::size_t count_containing(const std::vector<std::string>& lines, const std::string& needle) {
  std::size_t n = 0;
  for (const auto& l : lines) n += l.find(needle) != std::string::npos;
  return n;
}

// Each material of `mtl` on one triangle of its own.
apps::Mesh load_mtl(const fs::path& d, const std::string& mtl, const std::vector<std::string>& names,
                    apps::SceneLoadReport* report = nullptr, const apps::SceneLoadOptions& options = {}) {
  write(d / "m.mtl", mtl);
  std::string obj = "mtllib m.mtl\n";
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double x = 2.0 * static_cast<double>(i);
    obj += "v " + std::to_string(x) + " 0 0\nv " + std::to_string(x + 1) + " 0 0\nv " + std::to_string(x) + " 1 0\n";
    obj += "usemtl " + names[i] + "\nf -3 -2 -1\n";
  }
  write(d / "m.obj", obj);
  return apps::load_scene(d / "m.obj", dl::UpAxis::PosZ, 0.0, options, report);
}

TEST(MaterialsMtl, DissolveTransparencyFilterAndIllumGiveKindAndValues) {
  const fs::path d = temp_dir();
  apps::SceneLoadReport report;
  const auto m = load_mtl(d,
                          "newmtl wall\nKd 0.5 0.5 0.5\n"
                          "newmtl pane\nKd 0.1 0.1 0.1\nd 0.2\nTf 0.9 0.9 0.9\nNi 1.52\n"
                          "newmtl frosted\nKd 0.6 0.6 0.6\nTr 0.5\nillum 1\n"
                          "newmtl clash\nKd 0.4 0.4 0.4\nd 0.5\nTr 0.7\nNi 1.4\n"
                          "newmtl blackfilter\nKd 0.5 0.5 0.5\nd 0.5\nTf 0 0 0\n"
                          "newmtl xyz\nKd xyz 0.3 0.25 0.2\n",
                          {"wall", "pane", "frosted", "clash", "blackfilter", "xyz"}, &report);
  const auto& wall = named(m, "wall");
  EXPECT_EQ(wall.kind, MaterialKind::Opaque);
  EXPECT_NEAR(wall.reflectance, 0.5, kTol);
  EXPECT_EQ(wall.transmittance, 0.0);
  EXPECT_EQ(wall.source.reflectance.origin, O::File);
  EXPECT_NE(wall.source.reflectance.detail.find("m.mtl:2"), std::string::npos) << wall.source.reflectance.detail;
  EXPECT_EQ(wall.source.transmittance.origin, O::FormatDefault);
  EXPECT_TRUE(wall.double_sided);
  // pane: a = 1 − d = 0.8; ρ = 0.2 · 0.1, τ = 0.8 · 0.9; Ni used.
  const auto& pane = named(m, "pane");
  EXPECT_EQ(pane.kind, MaterialKind::Glass);
  EXPECT_NEAR(pane.reflectance, 0.2 * 0.1, kTol);
  EXPECT_NEAR(pane.transmittance, 0.8 * 0.9, kTol);
  EXPECT_NEAR(pane.ior, 1.52, kTol);
  EXPECT_EQ(pane.source.ior.origin, O::File);
  EXPECT_NE(pane.source.transmittance.detail.find("d 0.2"), std::string::npos) << pane.source.transmittance.detail;
  EXPECT_NE(pane.source.transmittance.detail.find("Tf"), std::string::npos) << pane.source.transmittance.detail;
  // frosted: Tr = 0.5 (no d), illum 1 marks it diffuse → translucent.
  const auto& frosted = named(m, "frosted");
  EXPECT_EQ(frosted.kind, MaterialKind::Translucent);
  EXPECT_NEAR(frosted.transmittance, 0.5, kTol);
  EXPECT_NEAR(frosted.reflectance, 0.3, kTol);
  // clash: d and Tr disagree → d wins, one warning naming both.
  const auto& clash = named(m, "clash");
  EXPECT_NEAR(clash.transmittance, 0.5, kTol);
  EXPECT_EQ(count_containing(report.warnings, "'clash': d 0.5"), 1u);
  // A black filter transmits nothing: opaque.
  EXPECT_EQ(named(m, "blackfilter").kind, MaterialKind::Opaque);
  // Kd xyz: Y is the luminance factor.
  EXPECT_NEAR(named(m, "xyz").reflectance, 0.25, kTol);
  // ρ + τ ≤ 1 for every MTL material.
  for (const auto& x : m.materials) EXPECT_LE(x.reflectance + x.transmittance, 1.0 + kTol) << x.name;
  // Glass without a usable Ni: the default and one warning (opaque ones with no Ni: no warning).
  EXPECT_EQ(count_containing(report.warnings, "'wall'"), 0u);
  fs::remove_all(d);
}

TEST(MaterialsMtl, MissingValuesGetDefaultsAndExactlyOneWarningEach) {
  const fs::path d = temp_dir();
  apps::SceneLoadReport report;
  const auto m = load_mtl(d,
                          "newmtl nokd\nNs 10\n"
                          "newmtl glassnoni\nKd 0 0 0\nd 0.1\nNi 0\n"
                          "newmtl spectral\nKd spectral wood.rfl\n",
                          {"nokd", "glassnoni", "spectral", "undefined"}, &report);
  EXPECT_NEAR(named(m, "nokd").reflectance, apps::kDefaultReflectance, kTol);
  EXPECT_EQ(named(m, "nokd").source.reflectance.origin, O::Default);
  EXPECT_EQ(named(m, "glassnoni").kind, MaterialKind::Glass);
  EXPECT_NEAR(named(m, "glassnoni").ior, apps::kDefaultIor, kTol);
  EXPECT_EQ(named(m, "glassnoni").source.ior.origin, O::Default);
  EXPECT_NE(named(m, "glassnoni").source.ior.detail.find("outside [1, 5]"), std::string::npos);
  EXPECT_EQ(named(m, "undefined").source.reflectance.origin, O::Default);
  for (const char* name : {"'nokd'", "'glassnoni'", "'spectral'", "'undefined'"})
    EXPECT_EQ(count_containing(report.warnings, std::string("material ") + name), 1u) << name;
  EXPECT_NE(report.warnings.back().find("--materials"), std::string::npos);
  fs::remove_all(d);
}

TEST(MaterialsTable, OverridesByNameWithSources) {
  const fs::path d = temp_dir();
  write(d / "t.csv",
        "name,kind,reflectance,transmittance,ior,double_sided\n"
        "wall,opaque,0.7,0,,\n"
        "pane,glass,0.08,0.78,1.52,false\n"
        "ghost,opaque,0.3,0,,\n");
  apps::SceneLoadOptions o;
  o.material_table = apps::read_material_table(d / "t.csv");
  apps::SceneLoadReport report;
  const auto m = load_mtl(d, "newmtl wall\nKd 0.5 0.5 0.5\nnewmtl pane\nKd 0.5 0.5 0.5\n", {"wall", "pane"}, &report, o);
  EXPECT_NEAR(named(m, "wall").reflectance, 0.7, kTol);
  EXPECT_EQ(named(m, "wall").source.reflectance.origin, O::Table);
  EXPECT_NE(named(m, "wall").source.reflectance.detail.find("t.csv:2"), std::string::npos);
  EXPECT_EQ(named(m, "wall").source.ior.origin, O::Default);  // empty cell: the file's (here none)
  const auto& pane = named(m, "pane");
  EXPECT_EQ(pane.kind, MaterialKind::Glass);
  EXPECT_NEAR(pane.transmittance, 0.78, kTol);
  EXPECT_NEAR(pane.ior, 1.52, kTol);
  EXPECT_FALSE(pane.double_sided);
  EXPECT_EQ(pane.source.double_sided.origin, O::Table);
  EXPECT_EQ(count_containing(report.warnings, "no material named 'ghost'"), 1u);
  // Per-triangle data for the physics, in triangle order; ρ per triangle unchanged in meaning.
  const auto optics = m.triangle_optics();
  const auto rho = m.triangle_reflectances();
  const auto tau = m.triangle_transmittances();
  ASSERT_EQ(optics.size(), m.triangles.size());
  for (std::size_t t = 0; t < optics.size(); ++t) {
    EXPECT_EQ(optics[t].reflectance, rho[t]);
    EXPECT_EQ(optics[t].transmittance, tau[t]);
    EXPECT_EQ(optics[t].kind, m.material_of(t)->kind);
  }
  // The listing: every material with values and sources.
  const auto listing = apps::materials_listing(m.materials, m.material_use());
  ASSERT_EQ(listing.size(), m.materials.size());
  for (const auto& j : listing) {
    EXPECT_TRUE(j.contains("kind") && j.contains("reflectance") && j.contains("transmittance") && j.contains("ior"));
    EXPECT_TRUE(j["sources"]["reflectance"].contains("origin"));
    EXPECT_EQ(j["triangles"], 1);
  }
  fs::remove_all(d);
}

TEST(MaterialsTable, BadRowsNameFileLineFieldValueAndRange) {
  const std::string h = "name,kind,reflectance,transmittance\n";
  struct Case { std::string text; std::vector<std::string> needles; } cases[] = {
      {h + "a,opaque,1.2,0\n", {"t.csv:2", "reflectance", "'1.2'", "[0, 1]"}},
      {h + "a,opaque,0.5,0\n\nb,metal,0.5,0\n", {"t.csv:4", "kind", "'metal'", "opaque, glass, translucent"}},
      {h + "a,glass,0.1,nan\n", {"t.csv:2", "transmittance", "'nan'"}},
      {h + "a,opaque,0.5,0.2\n", {"t.csv:2", "transmittance", "'0.2'", "opaque"}},
      {h + "a,glass,0.5,0\n", {"t.csv:2", "transmittance", "(0, 1]"}},
      {h + "a,translucent,0.6,0.5\n", {"t.csv:2", "reflectance + transmittance", "1.1"}},
      {h + "a,opaque,0.5,0\na,opaque,0.4,0\n", {"t.csv:3", "'a'", "twice", "t.csv:2"}},
      {h + ",opaque,0.5,0\n", {"t.csv:2", "name", "empty"}},
      {"name,kind,reflectance,transmittance,ior\na,glass,0.1,0.8,0.5\n", {"t.csv:2", "ior", "'0.5'", "[1, 5]"}},
      {"name,kind,reflectance,transmittance,double_sided\na,opaque,0.1,0,maybe\n", {"t.csv:2", "double_sided", "'maybe'"}},
      {"name,kind,reflectance,transmitance\n", {"t.csv:1", "unknown column 'transmitance'"}},
      {"name,kind,reflectance\n", {"t.csv", "transmittance"}},
      {h + "a,opaque,0.5\n", {"t.csv:2", "3 fields"}},
  };
  for (const auto& c : cases) {
    try {
      (void)apps::parse_material_table(c.text, "t.csv");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const dl::InvalidArgument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      for (const auto& n : c.needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    }
  }
  EXPECT_THROW(apps::read_material_table("/nonexistent/t.csv"), dl::InvalidArgument);
}

TEST(MaterialsGltf, TransmissionIorSidednessAndBlendFallback) {
  // Four materials on four copies of the square (one node each).
  test_gltf::Bin bin;
  std::string members = test_gltf::unit_square(bin);
  members += ",\"meshes\":[";
  for (int i = 0; i < 5; ++i)
    members += std::string(i ? "," : "") + "{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,\"material\":" +
               std::to_string(i) + "}]}";
  members += "],\"nodes\":[";
  for (int i = 0; i < 5; ++i)
    members += std::string(i ? "," : "") + "{\"mesh\":" + std::to_string(i) + ",\"translation\":[" + std::to_string(2 * i) + ",0,0]}";
  members += "],\"scenes\":[{\"nodes\":[0,1,2,3,4]}],\"extensionsUsed\":[\"KHR_materials_transmission\",\"KHR_materials_ior\"],"
             "\"materials\":["
             "{\"name\":\"paint\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.8,0.8,0.8,1]},\"doubleSided\":true},"
             "{\"name\":\"glazing\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.9,0.9,0.9,1]},"
             "\"extensions\":{\"KHR_materials_transmission\":{\"transmissionFactor\":0.8},\"KHR_materials_ior\":{\"ior\":1.52}}},"
             "{\"name\":\"blend\",\"alphaMode\":\"BLEND\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,0.5,0.5,0.25]}},"
             "{\"name\":\"textured\",\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}},"
             "{\"name\":\"fabric\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.6,0.6,0.6,1]},"
             "\"extensions\":{\"KHR_materials_diffuse_transmission\":{\"diffuseTransmissionFactor\":0.3}}}]";
  const fs::path d = temp_dir();
  write(d / "m.gltf", test_gltf::gltf(members, bin));
  apps::SceneLoadReport report;
  const auto m = apps::load_scene(d / "m.gltf", dl::UpAxis::PosY, 0.0, {}, &report);
  const auto& paint = named(m, "paint");
  EXPECT_EQ(paint.kind, MaterialKind::Opaque);
  EXPECT_NEAR(paint.reflectance, 0.8, kTol);
  EXPECT_TRUE(paint.double_sided);
  EXPECT_EQ(paint.source.double_sided.origin, O::File);
  EXPECT_EQ(paint.source.ior.origin, O::FormatDefault);
  const auto& glazing = named(m, "glazing");
  EXPECT_EQ(glazing.kind, MaterialKind::Glass);
  EXPECT_NEAR(glazing.transmittance, 0.8 * 0.9, kTol);
  EXPECT_NEAR(glazing.reflectance, 0.2 * 0.9, kTol);
  EXPECT_NEAR(glazing.ior, 1.52, kTol);
  EXPECT_FALSE(glazing.double_sided);
  EXPECT_EQ(glazing.source.double_sided.origin, O::FormatDefault);
  EXPECT_NE(glazing.source.transmittance.detail.find("transmissionFactor"), std::string::npos);
  const auto& blend = named(m, "blend");
  EXPECT_EQ(blend.kind, MaterialKind::Glass);
  EXPECT_NEAR(blend.transmittance, 0.75 * 0.5, kTol);
  EXPECT_NE(blend.source.transmittance.detail.find("BLEND"), std::string::npos);
  const auto& textured = named(m, "textured");
  EXPECT_EQ(textured.source.reflectance.origin, O::Default);
  EXPECT_EQ(count_containing(report.warnings, "material 'textured'"), 1u);
  const auto& fabric = named(m, "fabric");
  EXPECT_EQ(fabric.kind, MaterialKind::Translucent);
  EXPECT_NEAR(fabric.transmittance, 0.3, kTol);
  EXPECT_NEAR(fabric.reflectance, 0.7 * 0.6, kTol);
  fs::remove_all(d);
}

TEST(MaterialsGltf, BadValuesNameTheMaterial) {
  test_gltf::Bin bin;
  const std::string geometry = test_gltf::unit_square(bin) +
                               ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,\"material\":0}]}],"
                               "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],";
  const fs::path d = temp_dir();
  struct Case { std::string materials, needle; } cases[] = {
      {"\"materials\":[{\"name\":\"m\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[1.5,0,0,1]}}]", "baseColorFactor[0] = 1.5"},
      {"\"materials\":[{\"name\":\"m\",\"extensions\":{\"KHR_materials_transmission\":{\"transmissionFactor\":2}}}]", "transmissionFactor = 2"},
      {"\"materials\":[{\"name\":\"m\",\"extensions\":{\"KHR_materials_ior\":{\"ior\":\"x\"}}}]", "ior is not a number"},
      {"\"materials\":[]", "material 0 is out of range"},
  };
  for (const auto& c : cases) {
    write(d / "b.gltf", test_gltf::gltf(geometry + c.materials, bin));
    try {
      (void)apps::load_scene(d / "b.gltf", dl::UpAxis::PosY, 0.0);
      ADD_FAILURE() << c.materials;
    } catch (const dl::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("b.gltf"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(d);
}

}  // namespace
