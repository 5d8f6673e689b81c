// Scene and sensor loading: OBJ/MTL and glTF into the ENU frame, units, node transforms, reflectance,
// normals, and hostile input (each error names the file, the line or glTF object, and the value).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "../support/gltf_writer.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/error.hpp"

namespace {

namespace fs = std::filesystem;
using dl::Vec3;

constexpr double kTol = 1e-12;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("scene_io_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// The loader's error for `text` written as `file` (in a fresh temporary directory); "" when it loads.
std::string load_error(const std::string& file, const std::string& text, dl::UpAxis up = dl::UpAxis::PosZ,
                       const std::string& mtl = "") {
  const fs::path d = temp_dir();
  write(d / file, text);
  if (!mtl.empty()) write(d / "m.mtl", mtl);
  std::string message;
  try {
    (void)apps::load_scene(d / file, up, 0.0);
  } catch (const dl::InvalidArgument& e) {
    message = e.what();
  }
  fs::remove_all(d);
  return message;
}

// The message names every needle and is one line.
void expect_error(const std::string& message, std::initializer_list<std::string> needles) {
  ASSERT_FALSE(message.empty()) << "loaded without an error";
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const auto& n : needles) EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
}

double total_area(const apps::Mesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * glm::length(glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
  return a;
}

bool has_position(const apps::Mesh& m, const Vec3& p, double tol = 1e-9) {
  for (const Vec3& q : m.positions)
    if (glm::length(q - p) < tol) return true;
  return false;
}

TEST(SceneIo, SidelitRoomReference) {
  apps::SceneLoadReport report;
  const auto mesh = apps::load_scene(fs::path(DAYLIGHT_REFERENCES_DIR) / "scenes/sidelit_room.obj", dl::UpAxis::PosZ, 0.0,
                                     {}, &report);
  EXPECT_EQ(mesh.triangles.size(), 18u);  // 9 quads
  EXPECT_EQ(report.degenerate_triangles_skipped, 0u);
  const auto rho = mesh.triangle_reflectances();
  double floor_area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 a = mesh.positions[tri[0]], b = mesh.positions[tri[1]], c = mesh.positions[tri[2]];
    const Vec3 n = glm::cross(b - a, c - a);
    const Vec3 centre = (a + b + c) / 3.0;
    // Every face points into the room: toward the room's centre (2, 3, 1.5).
    EXPECT_GT(glm::dot(n, Vec3{2, 3, 1.5} - centre), 0.0) << t;
    if (a.z == 0 && b.z == 0 && c.z == 0) {
      floor_area += 0.5 * glm::length(n);
      EXPECT_NEAR(rho[t], 0.2, kTol);
      EXPECT_NEAR(mesh.normals[tri[0]].z, 1.0, kTol);
    }
    if (a.z == 3 && b.z == 3 && c.z == 3) {
      EXPECT_NEAR(rho[t], 0.7, kTol);
    }
  }
  EXPECT_NEAR(floor_area, 24.0, 1e-12);
}

TEST(SceneIo, UpAxisNorthOverridesAndDegenerates) {
  const fs::path d = temp_dir();
  write(d / "t.mtl", "newmtl red\nKd 1 0 0\n");
  // A y-up file: a triangle in the scene's x–z plane (the ground), one degenerate triangle.
  write(d / "t.obj",
        "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 0 -1\nv 2 0 0\nusemtl red\nf 1 2 3\nf 1 2 4\n");
  apps::SceneLoadReport report;
  apps::SceneLoadOptions opt;
  const auto m = apps::load_scene(d / "t.obj", dl::UpAxis::PosY, 0.0, opt, &report);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(report.degenerate_triangles_skipped, 1u);
  EXPECT_NEAR(m.triangle_reflectances()[0], 0.2126, kTol);  // photopic Y of pure red
  // Scene −z (glTF/OBJ "forward") is north: vertex 3 → (0, 1, 0); the face normal is up.
  bool found = false;
  for (const Vec3& p : m.positions) found |= std::abs(p.x) < kTol && std::abs(p.y - 1.0) < kTol && std::abs(p.z) < kTol;
  EXPECT_TRUE(found);
  EXPECT_NEAR(m.normals[0].z, 1.0, kTol);
  // North angle 90°: project north points to true east... (x, y) = (0, 1) → (1, 0).
  const auto r = apps::load_scene(d / "t.obj", dl::UpAxis::PosY, dl::deg_to_rad(90.0), opt, nullptr);
  found = false;
  for (const Vec3& p : r.positions) found |= std::abs(p.x - 1.0) < 1e-12 && std::abs(p.y) < 1e-12 && p.z == 0.0;
  EXPECT_TRUE(found);
  opt.reflectance_overrides["red"] = 0.9;
  EXPECT_NEAR(apps::load_scene(d / "t.obj", dl::UpAxis::PosY, 0.0, opt).triangle_reflectances()[0], 0.9, kTol);
  opt.reflectance_overrides["red"] = 1.5;
  EXPECT_THROW(apps::load_scene(d / "t.obj", dl::UpAxis::PosY, 0.0, opt), dl::InvalidArgument);
  fs::remove_all(d);
}

TEST(SceneIo, CreaseAngleSplitsNormals) {
  // A unit cube with shared corners: 8 vertices; sharp 90° creases split them into 24 (flat) unless the
  // smoothing angle exceeds 90°.
  const fs::path d = temp_dir();
  write(d / "cube.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  apps::SceneLoadOptions opt;
  opt.smoothing_angle_deg = 30.0;
  EXPECT_EQ(apps::load_scene(d / "cube.obj", dl::UpAxis::PosZ, 0.0, opt).positions.size(), 24u);
  opt.smoothing_angle_deg = 100.0;
  const auto smooth = apps::load_scene(d / "cube.obj", dl::UpAxis::PosZ, 0.0, opt);
  EXPECT_EQ(smooth.positions.size(), 8u);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_NEAR(glm::length(smooth.normals[v]), 1.0, kTol);
  fs::remove_all(d);
}

TEST(SceneIo, GltfEmbeddedBuffer) {
  // One triangle (0,0,0), (1,0,0), (0,1,0) as float32, base64-embedded; glTF is +Y up.
  const fs::path d = temp_dir();
  write(d / "t.gltf", R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"mesh":0,"name":"tri"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],
 "materials":[{"name":"grey","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1]}}],
 "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})");
  const auto m = apps::load_scene(d / "t.gltf", dl::UpAxis::PosY, 0.0);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_NEAR(m.triangle_reflectances()[0], 0.5, kTol);
  EXPECT_EQ(m.objects.at(0), "tri");
  // Scene +y (up) → world +z: vertex (0,1,0) → (0,0,1); the face normal scene +z → world −y (south).
  bool found = false;
  for (const Vec3& p : m.positions) found |= std::abs(p.z - 1.0) < 1e-7 && std::abs(p.x) < 1e-7;
  EXPECT_TRUE(found);
  EXPECT_NEAR(m.normals[0].y, -1.0, 1e-12);
  fs::remove_all(d);
}

TEST(SceneIo, UnreadableFilesGiveOneClearError) {
  EXPECT_THROW(apps::load_scene("/nonexistent/x.obj", dl::UpAxis::PosZ, 0.0), dl::InvalidArgument);
  const fs::path d = temp_dir();
  write(d / "bad.gltf", "{ not json");
  write(d / "x.stl", "solid");
  try {
    apps::load_scene(d / "bad.gltf", dl::UpAxis::PosY, 0.0);
    FAIL();
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.gltf"), std::string::npos);
  }
  EXPECT_THROW(apps::load_scene(d / "x.stl", dl::UpAxis::PosZ, 0.0), dl::InvalidArgument);
  fs::remove_all(d);
}

TEST(Sensors, CsvAndGrids) {
  const auto s = apps::read_sensors_csv(fs::path(DAYLIGHT_REFERENCES_DIR) / "scenes/sidelit_room_sensors.csv",
                                        dl::UpAxis::PosZ, 0.0);
  ASSERT_EQ(s.size(), 96u);
  EXPECT_NEAR(s[0].position.z, 0.85, kTol);
  const auto g = apps::grid_on_rectangle(0, 0, 4, 6, 0.85, 0.5);
  ASSERT_EQ(g.size(), 96u);
  EXPECT_NEAR(g.front().position.x, 0.25, kTol);
  EXPECT_NEAR(g.back().position.y, 5.75, kTol);
  const auto mesh = apps::load_scene(fs::path(DAYLIGHT_REFERENCES_DIR) / "scenes/sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto f = apps::grid_on_surface(mesh, "floor", 0.85, 0.5);
  ASSERT_EQ(f.size(), 96u);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(glm::length(f[i].position - s[i].position), 0.0, 1e-9) << i;
  EXPECT_THROW(apps::grid_on_surface(mesh, "roof", 0.85, 0.5), dl::InvalidArgument);
  EXPECT_THROW(apps::grid_on_rectangle(0, 0, 4, 6, 0.85, 0.0), dl::InvalidArgument);
  const fs::path d = temp_dir();
  write(d / "bad.csv", "x,y,z,nx,ny,nz\n0,0,0,0,0,0\n");
  EXPECT_THROW(apps::read_sensors_csv(d / "bad.csv", dl::UpAxis::PosZ, 0.0), dl::InvalidArgument);
  fs::remove_all(d);
}

// ---- OBJ: hostile input -------------------------------------------------------------------------------

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjHostile, NonFiniteOrMalformedNumbersNameLineAndValue) {
  expect_error(load_error("t.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), {"t.obj:2", "'nan'", "not finite"});
  expect_error(load_error("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n"), {"t.obj:3", "1e999", "not finite"});
  expect_error(load_error("t.obj", "v 0 0 inf\n"), {"t.obj:1", "inf"});
  expect_error(load_error("t.obj", "v 0 0 abc\n"), {"t.obj:1", "'abc'", "not a number"});
  expect_error(load_error("t.obj", "v 0 0\n"), {"t.obj:1", "2 coordinate"});
  expect_error(load_error("t.obj", kTri + "vn 0 0 -nan\nf 1//1 2//1 3//1\n"), {"t.obj:4", "-nan"});
  expect_error(load_error("t.obj", kTri + "vn 0 1\n"), {"t.obj:4", "vn has 2"});
}

TEST(ObjHostile, FaceIndicesOutOfRangeNameLineAndIndex) {
  expect_error(load_error("t.obj", kTri + "f 1 2 9\n"), {"t.obj:4", "vertex index 9", "3 vertices", "valid: 1 … 3"});
  // Relative indices resolve against the vertices read so far: −4 reaches before the first of 3.
  expect_error(load_error("t.obj", kTri + "f -1 -2 -4\n"), {"t.obj:4", "-4", "valid: −1 … −3"});
  expect_error(load_error("t.obj", kTri + "f 0 1 2\n"), {"t.obj:4", "index 0"});
  expect_error(load_error("t.obj", kTri + "vn 0 0 1\nf 1//1 2//2 3//1\n"), {"t.obj:5", "normal index 2", "valid: 1 … 1"});
  expect_error(load_error("t.obj", kTri + "vt 0 0\nf 1/1 2/3 3/1\n"), {"t.obj:5", "texture-coordinate index 3"});
  expect_error(load_error("t.obj", kTri + "vt 0 0\nf 1/-2 2/1 3/1\n"), {"t.obj:5", "-2"});
  expect_error(load_error("t.obj", kTri + "f 1 2 x\n"), {"t.obj:4", "'x'", "not an integer"});
  expect_error(load_error("t.obj", kTri + "f 1 2\n"), {"t.obj:4", "2 corner"});
  expect_error(load_error("t.obj", kTri + "vn 0 0 1\nf 1//1 2 3//1\n"), {"t.obj:5", "only some corners"});
}

TEST(ObjHostile, FilesThatAreNotObj) {
  expect_error(load_error("t.obj", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10)), {"t.obj", "binary", "byte 7"});
  expect_error(load_error("t.obj", std::string("glTF\x02\0\0\0", 8)), {"t.obj", "GLB", ".glb"});
  expect_error(load_error("t.obj", "{\"asset\":{\"version\":\"2.0\"}}"), {"t.obj", "JSON"});
  expect_error(load_error("t.obj", "v 0 0 0\n%%% 1 2\n"), {"t.obj:2", "'%%%'", "not an OBJ statement"});
  // A text file with no face at all, and one whose faces are all degenerate.
  expect_error(load_error("t.obj", "# only a comment\nv 0 0 0\n"), {"t.obj", "no triangles"});
  expect_error(load_error("t.obj", kTri + "v 2 0 0\nf 1 2 4\n"), {"t.obj", "no triangles", "degenerate"});
  expect_error(load_error("t.obj", ""), {"t.obj", "no triangles"});
}

TEST(ObjHostile, MtlValuesNameFileLineAndRange) {
  const std::string obj = "mtllib m.mtl\n" + kTri + "usemtl a\nf 1 2 3\n";
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nKd 1.5 0 0\n"), {"m.mtl:2", "1.5", "[0, 1]"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nKd 0.5 nan 0.5\n"), {"m.mtl:2", "nan"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nd -0.1\n"), {"m.mtl:2", "d = -0.1", "[0, 1]"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nTr x\n"), {"m.mtl:2", "'x'"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nNi inf\n"), {"m.mtl:2", "Ni", "inf"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, "newmtl a\nillum 12\n"), {"m.mtl:2", "illum", "12"});
  expect_error(load_error("t.obj", obj, dl::UpAxis::PosZ, std::string("newmtl a\n\0\0", 11)), {"m.mtl", "binary"});
}

TEST(ObjReader, PolygonsIndicesContinuationAndForwardReferences) {
  const fs::path d = temp_dir();
  // An L-shaped (concave) hexagon of area 3, a concave quad (a dart) of area 1, relative indices,
  // a continuation line and a face that refers to vertices defined after it.
  write(d / "p.obj",
        "f 7 8 9\n"
        "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
        "f -6 -5 -4 -3 \\\n -2 -1\n"
        "v 10 0 0\nv 11 0 0\nv 10 1 0\n"
        "v 20 0 0\nv 22 -1 0\nv 21 0 0\nv 22 1 0\n"
        "f 10 11 12 13\n");
  const apps::Mesh m = apps::load_scene(d / "p.obj", dl::UpAxis::PosZ, 0.0);
  EXPECT_EQ(m.triangles.size(), 4u + 1u + 2u);
  EXPECT_NEAR(total_area(m), 3.0 + 0.5 + 1.0, 1e-12);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 n = glm::cross(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]);
    EXPECT_GT(n.z, 0.0) << "triangle " << t << " folded";
  }
  fs::remove_all(d);
}

TEST(ObjReader, DoublePrecisionAndUnits) {
  const fs::path d = temp_dir();
  // Georeferenced coordinates: float would step by 3 cm at 5e5 m; a millimetre must survive.
  write(d / "g.obj", "v 512000.001 5400000.002 0\nv 512001.001 5400000.002 0\nv 512000.001 5400001.002 0\nf 1 2 3\n");
  apps::SceneLoadReport report;
  const auto m = apps::load_scene(d / "g.obj", dl::UpAxis::PosZ, 0.0, {}, &report);
  EXPECT_TRUE(has_position(m, {512000.001, 5400000.002, 0.0}, 1e-9));
  bool far_warning = false;
  for (const auto& w : report.warnings) far_warning |= w.find("from the origin") != std::string::npos;
  EXPECT_TRUE(far_warning);
  // Units: the same triangle in centimetres, inches and feet.
  write(d / "u.obj", "v 0 0 0\nv 100 0 0\nv 0 100 0\nf 1 2 3\n");
  for (const auto& [unit, metres] : {std::pair{"cm", 1.0}, {"mm", 0.1}, {"in", 2.54}, {"ft", 30.48}, {"m", 100.0}}) {
    apps::SceneLoadOptions o;
    o.unit_m = apps::length_unit_m(unit);
    const auto b = apps::load_scene(d / "u.obj", dl::UpAxis::PosZ, 0.0, o).bounds();
    EXPECT_NEAR(b.size().x, metres, 1e-12) << unit;
    EXPECT_NEAR(b.size().y, metres, 1e-12) << unit;
  }
  EXPECT_THROW(apps::length_unit_m("yd"), dl::InvalidArgument);
  fs::remove_all(d);
}

// ---- glTF ----------------------------------------------------------------------------------------------

std::string square_scene(test_gltf::Bin& bin, const std::string& nodes, const std::string& scene_nodes = "[0]") {
  return test_gltf::unit_square(bin) + ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}]," +
         "\"nodes\":" + nodes + ",\"scenes\":[{\"nodes\":" + scene_nodes + "}],\"scene\":0";
}

TEST(GltfReader, NodeTransformsThroughTheHierarchy) {
  // Parent: translation (10, 0, 0) and a 90° rotation about +z; child: scale 2; grandchild: a matrix
  // translation (0, 0, 3) holding the mesh. The square's corner (1, 1, 0) → (1, 1, 3) → scale 2 →
  // (2, 2, 6) → rotate +90° about z → (−2, 2, 6) → translate → (8, 2, 6). Up z (no frame change).
  test_gltf::Bin bin;
  const double s = std::sqrt(0.5);
  const std::string nodes =
      "[{\"translation\":[10,0,0],\"rotation\":[0,0," + std::to_string(s) + "," + std::to_string(s) + "],\"children\":[1]},"
      "{\"name\":\"child\",\"children\":[2],\"scale\":[2,2,2]},"
      "{\"mesh\":0,\"matrix\":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,3,1]}]";
  const fs::path d = temp_dir();
  write(d / "h.gltf", test_gltf::gltf(square_scene(bin, nodes), bin));
  const auto m = apps::load_scene(d / "h.gltf", dl::UpAxis::PosZ, 0.0);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_TRUE(has_position(m, {8, 2, 6}, 1e-6));
  EXPECT_TRUE(has_position(m, {10, 0, 6}, 1e-6));
  EXPECT_NEAR(total_area(m), 4.0, 1e-6);  // scaled by 2 in both directions
  // The same file as GLB, with --units cm and y up: (8, 2, 6) scene → 0.01 × (8, −6, 2) world.
  write(d / "h.glb", test_gltf::glb(square_scene(bin, nodes), bin));
  apps::SceneLoadOptions o;
  o.unit_m = 0.01;
  const auto g = apps::load_scene(d / "h.glb", dl::UpAxis::PosY, 0.0, o);
  EXPECT_TRUE(has_position(g, {0.08, -0.06, 0.02}, 1e-8));
  fs::remove_all(d);
}

TEST(GltfReader, MirroringTransformKeepsFacesAndNormalsConsistent) {
  // scale (−1, 1, 1) mirrors the square: winding reversed so the face still points along +z.
  test_gltf::Bin bin;
  const fs::path d = temp_dir();
  write(d / "m.gltf", test_gltf::gltf(square_scene(bin, "[{\"mesh\":0,\"scale\":[-1,1,1]}]"), bin));
  const auto m = apps::load_scene(d / "m.gltf", dl::UpAxis::PosZ, 0.0);
  for (const auto& t : m.triangles) {
    const Vec3 n = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    EXPECT_GT(n.z, 0.0);
  }
  for (const Vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0, 1e-12);
  fs::remove_all(d);
}

TEST(GltfHostile, ErrorsNameTheObjectAndValue) {
  const fs::path d = temp_dir();
  auto error_of = [&](const std::string& file, const std::string& bytes) {
    write(d / file, bytes);
    try {
      (void)apps::load_scene(d / file, dl::UpAxis::PosY, 0.0);
    } catch (const dl::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  test_gltf::Bin bin;
  // An index ≥ the vertex count.
  test_gltf::Bin b1;
  const std::string bad_index = test_gltf::unit_square(b1, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, {0, 1, 2, 0, 2, 7}) +
                                ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                                "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}]";
  expect_error(error_of("i.gltf", test_gltf::gltf(bad_index, b1)), {"i.gltf", "accessor 1", "mesh 0 primitive 0 indices", "element 5 = 7", "valid: 0 … 3"});
  // A NaN coordinate in the buffer.
  test_gltf::Bin b2;
  const std::string nan_pos = test_gltf::unit_square(b2, {0, 0, 0, std::nanf(""), 0, 0, 1, 1, 0, 0, 1, 0}) +
                              ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                              "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}]";
  expect_error(error_of("n.glb", test_gltf::glb(nan_pos, b2)), {"n.glb", "accessor 0", "POSITION", "element 1 component 0 = nan"});
  // A node cycle, a node out of range, a mesh out of range, a non-finite transform.
  test_gltf::Bin b3;
  expect_error(error_of("c.gltf", test_gltf::gltf(square_scene(b3, "[{\"mesh\":0,\"children\":[1]},{\"children\":[0]}]"), b3)),
               {"c.gltf", "node 0", "reached twice"});
  test_gltf::Bin b4;
  expect_error(error_of("r.gltf", test_gltf::gltf(square_scene(b4, "[{\"mesh\":0,\"children\":[5]}]"), b4)),
               {"r.gltf", "node 5", "out of range", "1 nodes"});
  test_gltf::Bin b5;
  expect_error(error_of("s.gltf", test_gltf::gltf(square_scene(b5, "[{\"mesh\":3}]"), b5)), {"s.gltf", "mesh 3", "out of range"});
  test_gltf::Bin b6;
  expect_error(error_of("t.gltf", test_gltf::gltf(square_scene(b6, "[{\"scale\":[1e200,1e200,1e200],\"children\":[1]},{\"mesh\":0,\"scale\":[1e200,1,1]}]"), b6)),
               {"t.gltf", "node 1", "not finite"});
  // An accessor that reaches past its bufferView.
  test_gltf::Bin b7;
  std::string over = square_scene(b7, "[{\"mesh\":0}]");
  over.replace(over.find("\"count\":4"), 9, "\"count\":40");
  expect_error(error_of("o.gltf", test_gltf::gltf(over, b7)), {"o.gltf", "accessor 0", "count 40", "exceeds its bufferView"});
  // Files that are not what their extension says.
  expect_error(error_of("x.glb", "{\"asset\":{\"version\":\"2.0\"}}"), {"x.glb", "not a GLB file", "'{\"as'"});
  expect_error(error_of("y.gltf", test_gltf::glb(square_scene(bin, "[{\"mesh\":0}]"), bin)), {"y.gltf", "binary GLB", ".glb"});
  expect_error(error_of("z.gltf", "[1, 2, 3]"), {"z.gltf", "not a glTF JSON file"});
  expect_error(error_of("j.gltf", "{\"hello\": 1}"), {"j.gltf", "not a readable glTF file"});
  expect_error(error_of("k.gltf", std::string("\x89PNG\r\n\x1a\n\0\0", 10)), {"k.gltf", "not a glTF JSON file"});
  // No triangle: a scene with only a points primitive.
  test_gltf::Bin b8;
  std::string points = square_scene(b8, "[{\"mesh\":0}]");
  points.replace(points.find("\"indices\":1"), 11, "\"mode\":0");
  expect_error(error_of("p.gltf", test_gltf::gltf(points, b8)), {"p.gltf", "no triangles"});
  fs::remove_all(d);
}

TEST(SceneIo, ExtensionChecks) {
  EXPECT_EQ(apps::scene_format_of("a/B.GLB"), apps::SceneFormat::Glb);
  EXPECT_EQ(apps::scene_format_of("x.Obj"), apps::SceneFormat::Obj);
  EXPECT_FALSE(apps::scene_format_of("x.stl"));
  EXPECT_EQ(apps::conventional_up_axis(apps::SceneFormat::Gltf), dl::UpAxis::PosY);
  EXPECT_EQ(apps::conventional_up_axis(apps::SceneFormat::Obj), dl::UpAxis::PosZ);
}

TEST(Sensors, CsvErrorsNameFileAndLine) {
  const fs::path d = temp_dir();
  write(d / "s.csv", "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n\n1,nan,0,0,0,1\n");
  try {
    (void)apps::read_sensors_csv(d / "s.csv", dl::UpAxis::PosZ, 0.0);
    FAIL();
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("s.csv:4 y = 'nan'"), std::string::npos) << e.what();
  }
  write(d / "e.csv", "x,y,z,nx,ny,nz\n");
  EXPECT_THROW(apps::read_sensors_csv(d / "e.csv", dl::UpAxis::PosZ, 0.0), dl::InvalidArgument);
  fs::remove_all(d);
}

}  // namespace
