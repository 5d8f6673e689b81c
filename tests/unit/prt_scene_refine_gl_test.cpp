// The conforming refinement used by `daylight render`/`view` (apps/daylight/gl_prt_scene.hpp): every edge
// ends up no longer than the limit, the area is kept, and no T-junctions appear — on a closed mesh with
// faces of very different sizes every edge (keyed by its end positions) still has exactly two triangles;
// panes stay panes. PrtScene::prepare on a small file: a pane over an open quad reaches the transfer
// (the quad sees the sky through it, × its diffuse τ), and the back sides get their own transfer (an open
// quad's underside sees the ground only: T_g = 1, T_sky = 0 — exact, open points have no ray noise).

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>

#include "../../apps/daylight/gl_prt_scene.hpp"
#include "../support/transfer_test_scenes.hpp"

namespace {

using dl::Vec3;

dl::SceneGeometry tetrahedron() {
  // Faces of very different sizes so that neighbouring faces get different subdivision depths.
  const Vec3 p[4] = {{0, 0, 0}, {7.3, 0, 0}, {0.4, 2.1, 0}, {1.1, 0.7, 3.9}};
  const std::array<int, 3> faces[4] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  dl::SceneGeometry g;
  for (const auto& f : faces) {
    const Vec3 n = glm::normalize(glm::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]));
    const auto base = static_cast<std::uint32_t>(g.positions.size());
    for (int c : f) {
      g.positions.push_back(p[c]);
      g.normals.push_back(n);
    }
    g.triangles.push_back({base, base + 1, base + 2});
    g.triangle_reflectance.push_back(0.5);
  }
  return g;
}

double area(const dl::SceneGeometry& g) {
  double a = 0.0;
  for (const auto& t : g.triangles)
    a += 0.5 * glm::length(glm::cross(g.positions[t[1]] - g.positions[t[0]], g.positions[t[2]] - g.positions[t[0]]));
  return a;
}

TEST(ConformingRefine, ClosedMeshStaysWatertightWithShortEdges) {
  constexpr double kMaxEdge_m = 0.37;
  const dl::SceneGeometry g = tetrahedron();
  const dl::SceneGeometry r = apps::glprt::PrtScene::conforming_refine(g, kMaxEdge_m);
  EXPECT_GT(r.triangles.size(), 100u);
  EXPECT_NEAR(area(r), area(g), 1e-9 * area(g));
  using P = std::tuple<double, double, double>;
  std::map<std::pair<P, P>, int> edges;
  for (const auto& t : r.triangles)
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = r.positions[t[static_cast<std::size_t>(e)]], b = r.positions[t[static_cast<std::size_t>((e + 1) % 3)]];
      ASSERT_LE(glm::length(b - a), kMaxEdge_m + 1e-12);
      P pa{a.x, a.y, a.z}, pb{b.x, b.y, b.z};
      if (pb < pa) std::swap(pa, pb);
      ++edges[{pa, pb}];
    }
  for (const auto& [edge, count] : edges) ASSERT_EQ(count, 2) << "edge with " << count << " triangles: a T-junction";
  EXPECT_EQ(r.triangle_reflectance.size(), r.triangles.size());
}

// A closed 4 × 6 × 3 box whose y = 0 face is cut into three strips (z 0–0.9, 0.9–2.4, 2.4–3, as a wall
// around a window band): the strips' corners lie inside the vertical edges of the x = 0 and x = 4 faces —
// T-junctions of the input, where the rasteriser leaves cracks. After the refinement (none, or 0.37 m)
// every edge has exactly two triangles again and the area is kept.
dl::SceneGeometry box_with_t_junctions() {
  dl::SceneGeometry g;
  auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) { transfer_test::add_quad(g, a, b, c, d, 0.5); };
  const double X = 4, Y = 6, Z = 3;
  quad({0, 0, 0}, {0, Y, 0}, {X, Y, 0}, {X, 0, 0});  // floor
  quad({0, 0, Z}, {X, 0, Z}, {X, Y, Z}, {0, Y, Z});  // ceiling
  quad({0, Y, 0}, {0, Y, Z}, {X, Y, Z}, {X, Y, 0});  // back
  quad({0, 0, 0}, {0, 0, Z}, {0, Y, Z}, {0, Y, 0});  // x = 0
  quad({X, 0, 0}, {X, Y, 0}, {X, Y, Z}, {X, 0, Z});  // x = 4
  for (const auto& [z0, z1] : {std::pair{0.0, 0.9}, std::pair{0.9, 2.4}, std::pair{2.4, 3.0}})
    quad({0, 0, z0}, {X, 0, z0}, {X, 0, z1}, {0, 0, z1});  // y = 0, in three strips
  return g;
}

std::map<std::pair<std::tuple<double, double, double>, std::tuple<double, double, double>>, int> edge_counts(
    const dl::SceneGeometry& r) {
  using P = std::tuple<double, double, double>;
  std::map<std::pair<P, P>, int> edges;
  for (const auto& t : r.triangles)
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = r.positions[t[static_cast<std::size_t>(e)]], b = r.positions[t[static_cast<std::size_t>((e + 1) % 3)]];
      P pa{a.x, a.y, a.z}, pb{b.x, b.y, b.z};
      if (pb < pa) std::swap(pa, pb);
      ++edges[{pa, pb}];
    }
  return edges;
}

TEST(ConformingRefine, InputTJunctionsAreSplit) {
  const dl::SceneGeometry g = box_with_t_junctions();
  int unmatched = 0;
  for (const auto& [edge, count] : edge_counts(g)) unmatched += count != 2;
  EXPECT_GT(unmatched, 0);  // the input has T-junctions
  for (double edge_m : {std::numeric_limits<double>::infinity(), 0.37}) {
    const dl::SceneGeometry r = apps::glprt::PrtScene::conforming_refine(g, edge_m);
    EXPECT_NEAR(area(r), area(g), 1e-9 * area(g)) << edge_m;
    for (const auto& [edge, count] : edge_counts(r)) ASSERT_EQ(count, 2) << "a T-junction left at max edge " << edge_m;
  }
  // The budget: exactly the triangles of the mesh at twice the start edge → the start edge is over it, twice
  // the start is chosen.
  const double start_m = apps::glprt::PrtScene::kAutoMaxEdgeStart_m;
  const std::size_t budget = apps::glprt::PrtScene::conforming_refine(g, 2.0 * start_m).triangles.size();
  EXPECT_GT(apps::glprt::PrtScene::conforming_refine(g, start_m).triangles.size(), budget);
  EXPECT_FALSE(apps::glprt::PrtScene::conforming_refine(g, start_m, budget).has_value());
  double edge_m = 0.0;
  const dl::SceneGeometry r = apps::glprt::PrtScene::refine_within(g, budget, edge_m);
  EXPECT_EQ(edge_m, 2.0 * start_m);
  EXPECT_EQ(r.triangles.size(), budget);
  apps::glprt::PrtScene::refine_within(g, 10, edge_m);  // even the T-junction split alone is over 10
  EXPECT_TRUE(std::isinf(edge_m));
  apps::glprt::PrtSceneOptions o;
  for (const char* bad : {"-1", "abc", "0.25m", "1e9", ""}) {
    o.max_edge = bad;
    EXPECT_THROW(o.max_edge_m(), dl::InvalidArgument) << bad;
  }
  o.max_edge = "0";
  EXPECT_EQ(o.max_edge_m(), 0.0);
}

// A T-vertex on an edge that two triangles of one smooth surface share (they see it in opposite
// directions) must become one vertex of both: its normal comes from the edge's smaller end, whichever
// triangle splits first. A slanted quad with a different normal at each corner, its diagonal met by a
// corner of another triangle at 37 % of its length.
TEST(ConformingRefine, SharedEdgeGetsOneTVertex) {
  dl::SceneGeometry g;
  const Vec3 p[4] = {{0, 0, 0}, {1.3, 0.1, 0.2}, {1.4, 1.2, 0.5}, {0.1, 1.1, 0.3}};
  const Vec3 n[4] = {glm::normalize(Vec3{0.1, -0.3, 1}), glm::normalize(Vec3{0.2, 0.1, 1}), glm::normalize(Vec3{-0.1, 0.2, 1}),
                     glm::normalize(Vec3{0.3, 0.3, 1})};
  for (int k = 0; k < 4; ++k) {
    g.positions.push_back(p[k]);
    g.normals.push_back(n[k]);
  }
  g.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Vec3 t = p[0] + 0.37 * (p[2] - p[0]);  // on the shared diagonal 0–2
  const auto base = static_cast<std::uint32_t>(g.positions.size());
  for (const Vec3& q : {t, t + Vec3{0, 0, 1}, t + Vec3{0.2, 0, 1}}) {
    g.positions.push_back(q);
    g.normals.push_back({0, 1, 0});
  }
  g.triangles.push_back({base, base + 1, base + 2});
  g.triangle_reflectance.assign(3, 0.5);
  const dl::SceneGeometry r = apps::glprt::PrtScene::conforming_refine(g, std::numeric_limits<double>::infinity());
  int at_t = 0;
  for (std::size_t v = 0; v < r.positions.size(); ++v)
    if (r.positions[v] == t && r.normals[v] != Vec3{0, 1, 0}) ++at_t;
  EXPECT_EQ(at_t, 1) << "the two halves of the quad split the diagonal with different normals";
  EXPECT_EQ(r.triangles.size(), 5u);
}

TEST(ConformingRefine, PanesStayPanes) {
  dl::SceneGeometry g = tetrahedron();
  g.glazings = {dl::Glazing{dl::GlazingModel::Neutral, 0.5, 1.52}};
  g.triangle_glazing = {-1, 0, -1, -1};  // face 1 is a pane
  const dl::SceneGeometry r = apps::glprt::PrtScene::conforming_refine(g, 0.5);
  ASSERT_EQ(r.triangle_glazing.size(), r.triangles.size());
  ASSERT_EQ(r.glazings.size(), 1u);
  dl::SceneGeometry pane_part = r, face = g;
  pane_part.triangles.clear();
  for (std::size_t t = 0; t < r.triangles.size(); ++t)
    if (r.triangle_glazing[t] == 0) pane_part.triangles.push_back(r.triangles[t]);
  face.triangles = {g.triangles[1]};
  EXPECT_GT(pane_part.triangles.size(), 10u);
  EXPECT_NEAR(area(pane_part), area(face), 1e-9 * area(face));
}

TEST(PrtScene, PanesReachTheTransferAndBackSidesGetTheirOwn) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("prt_scene_panes_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // A 2 m × 2 m floor quad at z = 0 (normal +z) under a 40 m × 40 m clear pane at z = 1 (Fresnel, τ_n 0.88).
  std::ofstream(dir / "s.mtl") << "newmtl floor\nKd 0.3 0.3 0.3\nnewmtl glazing\nKd 0 0 0\nTf 0.88 0.88 0.88\nd 0\nNi 1.52\n";
  std::ofstream(dir / "s.obj") << "mtllib s.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl floor\nf 1 2 3 4\n"
                                  "v -20 -20 1\nv 20 -20 1\nv 20 20 1\nv -20 20 1\nusemtl glazing\nf 5 6 7 8\n";
  apps::glprt::PrtSceneOptions o;
  o.scene = (dir / "s.obj").string();
  o.up = "z";
  o.quiet = true;
  o.bands = 1;
  o.rays = 1024;
  o.bounces = 0;
  o.sun_bounce_rays = 0;
  o.max_edge = "0";  // the two pane triangles stay two
  apps::glprt::PrtScene scene;
  scene.prepare(o);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(scene.triangle_pane.size(), scene.indices.size() / 3);
  EXPECT_EQ(std::count(scene.triangle_pane.begin(), scene.triangle_pane.end(), 0), 2);
  ASSERT_EQ(scene.panes.size(), 1u);
  EXPECT_EQ(scene.panes[0].model, dl::GlazingModel::Fresnel);
  const render::gl::SceneBuffers b = scene.buffers();
  EXPECT_EQ(b.triangle_pane.size(), scene.triangle_pane.size());
  ASSERT_EQ(scene.back_transfer.size(), scene.transfer.size());
  const double y00 = 0.5 / std::sqrt(dl::kPi);  // T_00 of an open upward plane: Y_00 · (1/π)∫cos dω = Y_00
  // The pane covers the sky to 87° from the zenith: T_00 ≈ Y_00 · τ_diffuse = Y_00 · 0.80 (Fresnel 0.88).
  const double tau_diffuse = scene.panes[0].diffuse_transmittance();
  for (std::size_t v = 0; v < scene.positions.size() / 3; ++v) {
    if (scene.positions[3 * v + 2] > 0.5f) continue;  // the pane's vertices carry nothing
    EXPECT_NEAR(scene.transfer[v], y00 * tau_diffuse, 0.02 * y00) << v;
    EXPECT_NEAR(scene.back_transfer[v], 0.0, 1e-6) << v;
    EXPECT_NEAR(scene.back_ground[v], 1.0, 1e-6) << v;
  }
  o.back_sides = "front";
  apps::glprt::PrtScene front_only;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.mtl") << "newmtl floor\nKd 0.3 0.3 0.3\n";
  std::ofstream(dir / "s.obj") << "mtllib s.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl floor\nf 1 2 3 4\n";
  front_only.prepare(o);
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(front_only.back_transfer.empty());
  EXPECT_TRUE(front_only.triangle_pane.empty());
  EXPECT_NEAR(front_only.transfer[0], y00, 1e-6);  // open: exact (stored as float)
}

}  // namespace
