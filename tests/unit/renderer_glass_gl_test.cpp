// render::gl with thin panes (SceneBuffers::panes) and both sides of opaque surfaces (label gl):
//  - the per-pane optics table the shader interpolates agrees with dl::Glazing (CPU, no context);
//  - a neutral pane of τ = 0.5 halves the sky behind it, one of τ = 1 changes no pixel (sun, shadow map and
//    the sun-transmittance map included), a Fresnel pane passes τ(θ) at the view angle (τ_n at normal
//    incidence) and reflects R(θ) × the sky in the mirror direction;
//  - the direct sun on a floor behind a horizontal or vertical pane is τ(θ_sun) of that without it, two
//    panes in a row multiply;
//  - a surface seen from its back is shaded with −n: its back transfer (or the front's without one) and
//    the sun for −n; the side follows the normals, not the winding.
// Without a usable headless context the GL tests are skipped with the reason.

#include <cmath>
#include <cstdint>
#include <ostream>
#include <vector>

#include <gtest/gtest.h>

#include "daylight/error.hpp"
#include "daylight/glazing.hpp"
#include "daylight/sh.hpp"
#include "gl_test_support.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_shader.hpp"

namespace {

using dl::Vec3;
using render::gl::Camera;
using render::gl::Lighting;
using render::gl::Renderer;
using render::gl::RenderSettings;
using render::gl::SunShadow;

// Float arithmetic on the GPU (blending, dot products): measured ≤ 1.1e-7 relative on llvmpipe.
constexpr double kFloatRelTol = 1e-5;
// τ or R read through the 257-node table at a float cos θ (table error ≤ 3e-5 for c ≥ 0.02, float c ~1e-7):
// measured ≤ 8.2e-6 on llvmpipe.
constexpr double kTableAbsTol = 1e-4;
// Sky evaluated in float on the GPU vs double on the CPU (prt_gl_test: ≤ 2e-6 relative).
constexpr double kSkyRelTol = 1e-4;

const dl::Glazing kNeutralHalf{dl::GlazingModel::Neutral, 0.5, 1.52};
const dl::Glazing kNeutralOne{dl::GlazingModel::Neutral, 1.0, 1.52};
const dl::Glazing kClear{dl::GlazingModel::Fresnel, 0.88, 1.52};

// A mesh plus which of its triangles are panes (of which type).
struct GlazedMesh {
  gltest::TestMesh mesh;
  std::vector<std::int32_t> triangle_pane;
  std::vector<dl::Glazing> panes;

  render::gl::SceneBuffers buffers() const {
    render::gl::SceneBuffers b = mesh.buffers();
    b.triangle_pane = triangle_pane;
    b.panes = panes;
    return b;
  }
  /// Appends an opaque mesh (same bands).
  void add_opaque(const gltest::TestMesh& m) {
    mesh.append(m);
    triangle_pane.resize(mesh.indices.size() / 3, -1);
  }
  /// Appends the quad a, a + u, a + u + v, a + v (two triangles) as a pane of type `pane`.
  void add_pane(const Vec3& a, const Vec3& u, const Vec3& v, const dl::Glazing& pane) {
    gltest::TestMesh q;
    q.bands = mesh.bands;
    const Vec3 n = glm::normalize(glm::cross(u, v));
    for (const Vec3& p : {a, a + u, a + u + v, a + v}) q.add_vertex(p, n, 0.0f);
    q.indices = {0, 1, 2, 0, 2, 3};
    q.set_clamped_cosine_transfer();
    mesh.append(q);
    panes.push_back(pane);
    triangle_pane.resize(mesh.indices.size() / 3, static_cast<std::int32_t>(panes.size() - 1));
  }
  /// The same vertices (so the same bounds, camera planes and shadow-map frustum) without the panes' triangles.
  GlazedMesh without_panes() const {
    GlazedMesh out = *this;
    out.mesh.indices.clear();
    out.triangle_pane.clear();
    for (std::size_t t = 0; t < triangle_pane.size(); ++t)
      if (triangle_pane[t] < 0)
        out.mesh.indices.insert(out.mesh.indices.end(), mesh.indices.begin() + static_cast<std::ptrdiff_t>(3 * t),
                                mesh.indices.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
    return out;
  }
};

GlazedMesh empty_glazed(int bands) {
  GlazedMesh g;
  g.mesh.bands = bands;
  return g;
}

// A CIE clear sky (sun at 35°, azimuth 150°) for the background, no sun term unless asked.
Lighting sky_lighting(int bands, double e_vn_lx = 0.0) {
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(35.0), dl::deg_to_rad(150.0));
  Lighting light;
  light.sky = render::gl::cie_clear_sky_params(false, 6000.0, sun, 2000.0);
  light.sky_coefficients.assign(static_cast<std::size_t>(bands * bands), 0.0);
  light.sky_coefficients[0] = 3000.0 * std::sqrt(4.0 * dl::kPi);
  light.ground_luminance_cd_m2 = 2000.0;
  light.sun_direction = sun;
  light.sun_normal_illuminance_lx = e_vn_lx;
  return light;
}

render::ImageF render_luminance(render::gl::HeadlessContext& ctx, const GlazedMesh& scene, const Lighting& light,
                                const RenderSettings& settings, const Camera& cam, int w, int h) {
  Renderer renderer(ctx, w, h);
  renderer.set_scene(scene.buffers());
  renderer.set_lighting(light);
  renderer.set_settings(settings);
  renderer.render(cam);
  return renderer.read_luminance();
}

TEST(PaneOpticsTable, InterpolatesDlGlazingWithinThreeE5) {
  for (const dl::Glazing& g : {kClear, dl::Glazing{dl::GlazingModel::Fresnel, 0.3, 1.52},
                               dl::Glazing{dl::GlazingModel::TregenzaSharples, 0.8788, 1.52}, kNeutralHalf}) {
    const std::vector<float> table = render::gl::pane_optics_table(g);
    ASSERT_EQ(table.size(), 2u * render::gl::kPaneTableNodes);
    double worst = 0.0, worst_grazing = 0.0;  // c ≥ 0.02; c < 0.02
    for (int i = 0; i <= 200000; ++i) {
      const double c = i / 200000.0;
      const double e = std::max(std::abs(render::gl::pane_optics_at(table, c, 0) - g.transmittance(c)),
                                std::abs(render::gl::pane_optics_at(table, c, 1) - g.reflectance(c)));
      (c >= 0.02 ? worst : worst_grazing) = std::max(c >= 0.02 ? worst : worst_grazing, e);
    }
    EXPECT_LT(worst, 3e-5) << dl::to_string(g.model) << " " << g.normal_transmittance;
    EXPECT_LT(worst_grazing, 6e-4) << dl::to_string(g.model) << " " << g.normal_transmittance;
    EXPECT_FLOAT_EQ(static_cast<float>(render::gl::pane_optics_at(table, 1.0, 0)), static_cast<float>(g.normal_transmittance));
  }
  EXPECT_THROW(render::gl::pane_optics_at(std::vector<float>(3), 0.5, 0), dl::InvalidArgument);
}

TEST(Panes, BadPaneDataThrowsNamingIt) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  GlazedMesh g = empty_glazed(1);
  g.add_pane({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, kNeutralHalf);
  Renderer renderer(ctx, 8, 8);
  GlazedMesh bad = g;
  bad.triangle_pane.pop_back();
  EXPECT_THROW(renderer.set_scene(bad.buffers()), dl::InvalidArgument);
  bad = g;
  bad.triangle_pane[0] = 1;  // only pane 0 exists
  EXPECT_THROW(renderer.set_scene(bad.buffers()), dl::InvalidArgument);
  bad = g;
  bad.panes[0].normal_transmittance = 1.5;
  EXPECT_THROW(renderer.set_scene(bad.buffers()), dl::InvalidArgument);
  renderer.set_scene(g.buffers());
  EXPECT_EQ(renderer.pane_triangle_count(), 2u);
  g.triangle_pane.assign(2, -1);  // the same quad, opaque
  renderer.set_scene(g.buffers());
  EXPECT_EQ(renderer.pane_triangle_count(), 0u);
}

// (a) A neutral pane of τ = 0.5 filling the view: every sky pixel is half the open sky's.
TEST(Panes, NeutralHalfPaneHalvesTheSkyBehindIt) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  GlazedMesh g = empty_glazed(1);
  g.add_pane({-50.0, 3.0, -50.0}, {100.0, 0.0, 0.0}, {0.0, 0.0, 100.0}, kNeutralHalf);
  Camera cam;
  cam.position = {0.0, 0.0, 0.0};
  cam.target = {0.2, 1.0, 0.5};
  cam.vertical_fov_rad = dl::deg_to_rad(60.0);
  const Lighting light = sky_lighting(1);
  const RenderSettings settings;
  const int w = 48, h = 32;
  const render::ImageF glazed = render_luminance(ctx, g, light, settings, cam, w, h);
  const render::ImageF open = render_luminance(ctx, g.without_panes(), light, settings, cam, w, h);
  int checked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double l0 = open.at(x, y);
      ASSERT_GT(l0, 0.0);
      EXPECT_NEAR(glazed.at(x, y), 0.5 * l0, kFloatRelTol * l0) << x << "," << y;
      ++checked;
    }
  EXPECT_EQ(checked, w * h);
}

// A floor of ρ = 0.5 (analytic transfer) at z = 0 with the sun; the shadow map is on.
GlazedMesh sunlit_floor(int bands) {
  GlazedMesh g = empty_glazed(bands);
  g.add_opaque(gltest::make_rectangle(bands, -5.0, 5.0, -5.0, 5.0, 0.0, 4, 0.5f));
  return g;
}

// (b) A neutral pane of τ = 1 between the camera and a sunlit floor, and between the floor and the sun:
// the picture is the one without it (so the pane is not in the opaque shadow map either).
TEST(Panes, NeutralOnePaneChangesNoPixel) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  GlazedMesh g = sunlit_floor(2);
  g.add_pane({-3.0, -3.0, 1.0}, {6.0, 0.0, 0.0}, {0.0, 6.0, 0.0}, kNeutralOne);
  Camera cam;
  cam.position = {0.5, -7.0, 4.0};
  cam.target = {0.0, 0.0, 0.0};
  cam.vertical_fov_rad = dl::deg_to_rad(60.0);
  const Lighting light = sky_lighting(2, 60000.0);
  const RenderSettings settings;
  const int w = 64, h = 48;
  const render::ImageF glazed = render_luminance(ctx, g, light, settings, cam, w, h);
  const render::ImageF open = render_luminance(ctx, g.without_panes(), light, settings, cam, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      ASSERT_NEAR(glazed.at(x, y), open.at(x, y), kFloatRelTol * static_cast<double>(open.at(x, y))) << x << "," << y;
  // The same quad with the pane table but marked opaque everywhere is an ordinary scene (no pane pass).
  GlazedMesh none = g;
  none.triangle_pane.assign(none.triangle_pane.size(), -1);
  none.mesh.indices.resize(none.mesh.indices.size() - 6);  // without the quad: the floor alone
  none.triangle_pane.resize(none.mesh.indices.size() / 3);
  const render::ImageF plain = render_luminance(ctx, none, light, settings, cam, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(plain.at(x, y), open.at(x, y)) << x << "," << y;
}

// (c) A Fresnel pane (n = 1.52, τ_n = 0.88) across the view: the pixel through its normal passes τ_n, the
// others τ(|cos θ|) of dl::Glazing at their angle; with the reflection on, a pane in front of a black wall
// shows R(θ) × the sky in the mirror direction.
TEST(Panes, FresnelPanePassesTauOfTheViewAngleAndReflectsTheSky) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const Vec3 n = glm::normalize(Vec3{0.0, 1.0, 1.0});  // the pane faces the camera's view axis
  const Vec3 u{1.0, 0.0, 0.0}, v = glm::cross(n, u);
  const Vec3 centre = 3.0 * n;
  GlazedMesh g = empty_glazed(1);
  g.add_pane(centre - 10.0 * u - 10.0 * v, 20.0 * u, 20.0 * v, kClear);
  Camera cam;
  cam.position = {0.0, 0.0, 0.0};
  cam.target = n;
  cam.vertical_fov_rad = dl::deg_to_rad(110.0);
  const Lighting light = sky_lighting(1);
  RenderSettings settings;
  settings.pane_reflection = false;
  const int w = 33, h = 33;  // odd: the centre pixel looks along the pane's normal
  const render::ImageF glazed = render_luminance(ctx, g, light, settings, cam, w, h);
  const render::ImageF open = render_luminance(ctx, g.without_panes(), light, settings, cam, w, h);
  EXPECT_NEAR(glazed.at(16, 16) / open.at(16, 16), kClear.normal_transmittance, kTableAbsTol);
  Renderer probe(ctx, w, h);
  probe.set_scene(g.buffers());
  double min_c = 1.0;
  for (int y = 0; y < h; y += 4)
    for (int x = 0; x < w; x += 4) {
      const double c = std::abs(glm::dot(probe.pixel_direction(cam, x, y), n));
      min_c = std::min(min_c, c);
      EXPECT_NEAR(glazed.at(x, y) / open.at(x, y), kClear.transmittance(c), kTableAbsTol) << x << "," << y;
    }
  EXPECT_LT(min_c, 0.5);  // the corners are seen at > 60°, where τ(θ) has dropped

  // Reflection, looking down at the pane from the other side (the mirror directions point up into the sky):
  // a black opaque wall just behind the pane hides what lies behind; what is left is R(θ) × L_sky(r).
  GlazedMesh walled = g;
  gltest::TestMesh wall;
  wall.bands = 1;
  const Vec3 a = centre - 0.5 * n - 10.0 * u - 10.0 * v;
  for (const Vec3& p : {a, a + 20.0 * u, a + 20.0 * u + 20.0 * v, a + 20.0 * v}) wall.add_vertex(p, n, 0.0f);
  wall.indices = {0, 1, 2, 0, 2, 3};
  wall.set_clamped_cosine_transfer();
  walled.add_opaque(wall);
  Camera down;
  down.position = 6.0 * n;
  down.target = {0.0, 0.0, 0.0};
  down.vertical_fov_rad = dl::deg_to_rad(60.0);
  settings.pane_reflection = true;
  const render::ImageF reflected = render_luminance(ctx, walled, light, settings, down, w, h);
  probe.set_scene(walled.buffers());
  int sky_reflections = 0;
  for (int y = 0; y < h; y += 4)
    for (int x = 0; x < w; x += 4) {
      const Vec3 d = probe.pixel_direction(down, x, y);
      const double c = std::abs(glm::dot(d, n));
      const Vec3 r = d - 2.0 * glm::dot(d, n) * n;
      if (r.z > 0.0) ++sky_reflections;
      const double l_sky = render::gl::sky_shader_luminance_cd_m2(light.sky, r);
      const double expected = kClear.reflectance(c) * l_sky;
      EXPECT_NEAR(reflected.at(x, y), expected, kTableAbsTol * l_sky + kSkyRelTol * expected) << x << "," << y;
    }
  EXPECT_GT(sky_reflections, 40);
  EXPECT_NEAR(kClear.reflectance(1.0), 0.0787, 1e-3);  // the ~8 % of a clear pane
}

struct SunPaneCase {
  const char* name;
  bool vertical;
  int panes;
  dl::Glazing glazing;
};

void PrintTo(const SunPaneCase& c, std::ostream* os) { *os << c.name; }

class SunThroughPanes : public ::testing::TestWithParam<SunPaneCase> {};

// (d) Sun at 40° from the south (s = (0, −cos h, sin h)) on a floor of ρ = 0.5; only the direct sun term.
// A horizontal pane over x, y ∈ [−1.5, 1.5] at z = 1 (and a second at z = 1.4) throws its "shadow" on the
// floor 1.19 m (1.67 m) to the north; a vertical pane at y = −1, x ∈ [−1.5, 1.5], z ∈ [0, 2] throws it on
// y ∈ [−1, 1.38]. A camera under or north of the panes (its view not through them) sees that floor:
// L = τ(|n·s|)^k × L without the panes.
TEST_P(SunThroughPanes, DirectSunIsTauOfTheSunAngleOfTheFloorWithoutPanes) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const SunPaneCase c = GetParam();
  const double h_rad = dl::deg_to_rad(40.0);
  const Vec3 s{0.0, -std::cos(h_rad), std::sin(h_rad)};
  GlazedMesh g = sunlit_floor(1);
  Vec3 pane_normal;
  Camera cam;
  if (c.vertical) {
    for (int k = 0; k < c.panes; ++k) g.add_pane({-1.5, -1.0 - 0.3 * k, 0.0}, {3.0, 0.0, 0.0}, {0.0, 0.0, 2.0}, c.glazing);
    pane_normal = {0.0, 1.0, 0.0};
    cam.position = {0.0, 0.3, 0.8};
    cam.target = {0.0, 0.3, 0.0};
  } else {
    for (int k = 0; k < c.panes; ++k) g.add_pane({-1.5, -1.5, 1.0 + 0.4 * k}, {3.0, 0.0, 0.0}, {0.0, 3.0, 0.0}, c.glazing);
    pane_normal = {0.0, 0.0, 1.0};
    cam.position = {0.0, 1.4, 0.8};
    cam.target = {0.0, 1.4, 0.0};
  }
  cam.up = {0.0, 1.0, 0.0};
  cam.vertical_fov_rad = dl::deg_to_rad(30.0);
  Lighting light = sky_lighting(1, 80000.0);
  light.sun_direction = s;
  RenderSettings settings;
  settings.sky_term = false;
  const int w = 24, h = 24;
  const render::ImageF glazed = render_luminance(ctx, g, light, settings, cam, w, h);
  const render::ImageF open = render_luminance(ctx, g.without_panes(), light, settings, cam, w, h);
  const double tau = std::pow(c.glazing.transmittance(std::abs(glm::dot(pane_normal, s))), c.panes);
  const double expected_open = 0.5 / dl::kPi * 80000.0 * std::sin(h_rad);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      ASSERT_NEAR(open.at(x, y), expected_open, kFloatRelTol * expected_open) << x << "," << y;
      ASSERT_NEAR(glazed.at(x, y) / open.at(x, y), tau, kTableAbsTol) << c.name << " " << x << "," << y;
    }
}

INSTANTIATE_TEST_SUITE_P(Panes, SunThroughPanes,
                         ::testing::Values(SunPaneCase{"horizontal_neutral_half", false, 1, kNeutralHalf},
                                           SunPaneCase{"vertical_neutral_half", true, 1, kNeutralHalf},
                                           SunPaneCase{"vertical_fresnel", true, 1, kClear},
                                           SunPaneCase{"two_horizontal_neutral_half", false, 2, kNeutralHalf}),
                         [](const ::testing::TestParamInfo<SunPaneCase>& p) { return std::string(p.param.name); });

// (e) A horizontal quad (normal +z, ρ = 0.5) under a sky whose SH has a vertical gradient, seen from below:
// not black. Without back arrays it shows the front's sky term; with them, its own. The sun from below
// lights the back side by cos(−n, s) (shadow map: the quad is its own first surface), not the front.
TEST(BackSides, QuadSeenFromBelowIsShadedWithTheFlippedNormal) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const int bands = 2;
  constexpr double kRho = 0.5;
  gltest::TestMesh quad = gltest::make_rectangle(bands, -1.0, 1.0, -1.0, 1.0, 0.0, 2, static_cast<float>(kRho));
  Lighting light;
  light.sky_coefficients = {4000.0 * std::sqrt(4.0 * dl::kPi), 0.0, 3000.0, 0.0};  // brighter above (Y_10 ∝ z)
  light.sun_direction = glm::normalize(Vec3{0.3, 0.2, -0.9});
  light.sun_normal_illuminance_lx = 50000.0;
  auto sky_term = [&](const Vec3& n) {
    std::vector<double> t(static_cast<std::size_t>(bands * bands));
    dl::sh::clamped_cosine_transfer(bands, n, t);
    double sum = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) sum += light.sky_coefficients[i] * t[i];
    return sum;
  };
  const double front_sky = sky_term({0.0, 0.0, 1.0}), back_sky = sky_term({0.0, 0.0, -1.0});
  ASSERT_GT(front_sky, 1.5 * back_sky);
  const double sun_back = light.sun_normal_illuminance_lx / dl::kPi * glm::dot(Vec3{0.0, 0.0, -1.0}, light.sun_direction);
  Camera below, above;
  below.position = {0.0, -0.01, -3.0};
  below.target = {0.0, 0.0, 0.0};
  below.vertical_fov_rad = dl::deg_to_rad(20.0);
  above = below;
  above.position.z = 3.0;
  RenderSettings settings;
  settings.draw_sky = false;
  auto centre = [&](const gltest::TestMesh& m, const Camera& cam, std::span<const float> back_transfer) {
    Renderer renderer(ctx, 17, 17);
    render::gl::SceneBuffers b = m.buffers();
    b.back_transfer = back_transfer;
    renderer.set_scene(b);
    renderer.set_lighting(light);
    renderer.set_settings(settings);
    renderer.render(cam);
    return static_cast<double>(renderer.read_luminance().at(8, 8));
  };
  gltest::TestMesh flipped = quad;  // the back side's transfer: clamped cosine about −z
  for (float& nz : flipped.normals) nz = -nz;
  flipped.set_clamped_cosine_transfer();
  const std::vector<float> back_transfer = flipped.transfer;

  const double expected_back = kRho * (back_sky + sun_back);
  EXPECT_NEAR(centre(quad, below, back_transfer), expected_back, kFloatRelTol * expected_back);
  const double expected_fallback = kRho * (front_sky + sun_back);
  EXPECT_NEAR(centre(quad, below, {}), expected_fallback, kFloatRelTol * expected_fallback);
  // Seen from above: the front, the sun behind it.
  EXPECT_NEAR(centre(quad, above, back_transfer), kRho * front_sky, kFloatRelTol * kRho * front_sky);
  // Clockwise winding with the same normals: the side is the normals', so the same pixels.
  gltest::TestMesh rewound = quad;
  for (std::size_t i = 0; i < rewound.indices.size(); i += 3) std::swap(rewound.indices[i + 1], rewound.indices[i + 2]);
  EXPECT_NEAR(centre(rewound, above, back_transfer), kRho * front_sky, kFloatRelTol * kRho * front_sky);
  EXPECT_NEAR(centre(rewound, below, back_transfer), expected_back, kFloatRelTol * expected_back);
  // Per-vertex visibility of the back side is its own array.
  settings.sun_shadow = SunShadow::PerVertex;
  {
    Renderer renderer(ctx, 17, 17);
    render::gl::SceneBuffers b = quad.buffers();
    const std::vector<float> front_vis(quad.vertices(), 0.0f), back_vis(quad.vertices(), 0.25f);
    b.back_transfer = back_transfer;
    b.sun_visibility = front_vis;
    b.back_sun_visibility = back_vis;
    renderer.set_scene(b);
    renderer.set_lighting(light);
    renderer.set_settings(settings);
    renderer.render(below);
    const double expected = kRho * (back_sky + 0.25 * sun_back);
    EXPECT_NEAR(renderer.read_luminance().at(8, 8), expected, kFloatRelTol * expected);
  }
}

}  // namespace
