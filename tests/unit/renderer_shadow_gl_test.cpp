// The renderer's sun shadow map against the geometry of the sun's disc (label gl): a 1 m cube on a 4 m × 4 m
// ground, sun 45° high from the south (angular radius 0.2666°), seen from straight above the far edge of the
// cube's shadow (the one cast by the cube's top north edge, 1 m above the ground).

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "daylight/error.hpp"
#include "gl_test_support.hpp"
#include "render/gl/renderer.hpp"
#include "shadow_scene.hpp"

namespace {

using render::gl::Renderer;
using render::gl::RenderSettings;
using render::gl::SunPenumbra;

// Map of 4096 texels over the scene's 5.8 m bounding sphere: 1.42 mm per texel perpendicular to the sun. The
// geometric penumbra of the top edge, perpendicular to the sun, is 2·(h/sin α)·tan r = 13.2 mm = 9.3 texels
// (10–90 %: 6.4 texels); on the ground it is 1/sin α wider (full 18.6 mm, 10–90 % 12.8 mm).
constexpr int kMapSize = 4096;
// Image: 32 × 256 pixels over 0.3 m of ground along y (1.17 mm per pixel, 11 pixels for the 10–90 % width).
constexpr int kWidth = 32, kHeight = 256;
constexpr double kSpan_m = 0.3, kCameraHeight_m = 3.0;
// The measured 10–90 % width within 30 % of the geometric one (the brief; measured: see the property).
constexpr double kWidthRelativeTolerance = 0.30;
// Far from the edge (≥ 5 cm, > 2.5 penumbra widths): full shadow = sky only, full sun = sky + sun, to the
// float rounding of the shading (≤ 1e-5 relative) and no leak: 0.2 % of the sun's step.
constexpr double kPlateauVisibilityTolerance = 2e-3;
constexpr double kPlateauDistance_m = 0.05;

struct EdgeMeasurement {
  double width_10_90_m = 0.0, edge_50_m = 0.0, shadow_visibility = 0.0, sun_visibility = 0.0;
  double shadow_cd_m2 = 0.0, sun_cd_m2 = 0.0;
  bool found = false;
};

EdgeMeasurement measure(render::gl::HeadlessContext& ctx, const shadowscene::Params& p, const RenderSettings& s) {
  const shadowscene::Mesh mesh = shadowscene::make_mesh(p);
  Renderer renderer(ctx, kWidth, kHeight);
  renderer.set_scene(mesh.buffers());
  renderer.set_lighting(shadowscene::make_lighting(p));
  renderer.set_settings(s);
  const double y_edge = shadowscene::far_edge_y_m(p);
  const render::gl::Camera cam = shadowscene::camera_above(0.0, y_edge, kCameraHeight_m, kSpan_m);
  renderer.render(cam);
  const render::ImageF lum = renderer.read_luminance();
  const shadowscene::EdgeProfile e = shadowscene::edge_profile(renderer, cam, lum, p, 8);
  EdgeMeasurement m;
  const auto y10 = shadowscene::crossing_m(e, 0.1), y50 = shadowscene::crossing_m(e, 0.5),
             y90 = shadowscene::crossing_m(e, 0.9);
  m.found = y10 && y50 && y90;
  if (m.found) {
    m.width_10_90_m = *y90 - *y10;
    m.edge_50_m = *y50;
  }
  for (std::size_t i = 0; i < e.y_m.size(); ++i) {
    if (std::abs(e.y_m[i] - (y_edge - kPlateauDistance_m)) < 0.6e-3) m.shadow_visibility = e.visibility[i];
    if (std::abs(e.y_m[i] - (y_edge + kPlateauDistance_m)) < 0.6e-3) m.sun_visibility = e.visibility[i];
  }
  const int row_shadow = kHeight - 1 - static_cast<int>((0.5 - kPlateauDistance_m / kSpan_m) * kHeight);
  m.shadow_cd_m2 = static_cast<double>(lum.at(kWidth / 2, row_shadow));
  m.sun_cd_m2 = static_cast<double>(lum.at(kWidth / 2, kHeight - 1 - row_shadow));
  return m;
}

TEST(RendererShadow, PhysicalPenumbraOfTheCubeTopEdgeHasTheSunDiscsWidth) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const shadowscene::Params p;
  RenderSettings s;
  s.shadow_map_size = kMapSize;
  s.sun_penumbra = SunPenumbra::Physical;
  const EdgeMeasurement m = measure(ctx, p, s);
  ASSERT_TRUE(m.found) << "no 10/50/90 % crossings across the shadow edge";
  const double expected_width_m = shadowscene::far_edge_width_10_90_m(p);
  const double texel_m = shadowscene::shadow_texel_m(p, kMapSize);
  EXPECT_NEAR(expected_width_m, 0.0128, 0.0002);  // the closed form of the header comment
  EXPECT_NEAR(m.width_10_90_m, expected_width_m, kWidthRelativeTolerance * expected_width_m)
      << "texel " << texel_m << " m; penumbra perpendicular to the sun "
      << expected_width_m * std::sin(p.sun_altitude_rad) / texel_m << " texels (10–90 %)";
  // 50 % point: the geometric edge, shifted toward the cube by the normal offset (δ = 1.5 texels up moves
  // the receiver's shadow edge by δ cot α) and by up to one texel of the map, seen on the ground (1/sin α).
  const double offset_m = static_cast<double>(s.normal_offset_texels) * texel_m / std::tan(p.sun_altitude_rad);
  EXPECT_NEAR(m.edge_50_m, shadowscene::far_edge_y_m(p), offset_m + texel_m / std::sin(p.sun_altitude_rad));
  EXPECT_NEAR(m.shadow_visibility, 0.0, kPlateauVisibilityTolerance);
  EXPECT_NEAR(m.sun_visibility, 1.0, kPlateauVisibilityTolerance);
  const double sky_only = shadowscene::luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 0.0);
  const double sky_sun = shadowscene::luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 1.0);
  EXPECT_NEAR(m.shadow_cd_m2, sky_only, kPlateauVisibilityTolerance * (sky_sun - sky_only));
  EXPECT_NEAR(m.sun_cd_m2, sky_sun, kPlateauVisibilityTolerance * (sky_sun - sky_only));
  RecordProperty("width_10_90_mm", std::to_string(1e3 * m.width_10_90_m));
  RecordProperty("expected_width_10_90_mm", std::to_string(1e3 * expected_width_m));
  RecordProperty("edge_error_mm", std::to_string(1e3 * (m.edge_50_m - shadowscene::far_edge_y_m(p))));
}

// The fixed PCF (3×3 bilinear taps, ~4 texels) is as wide as its kernel, not as the sun: at this map size
// its penumbra is less than half the geometric one — the physical mode is what makes the test above pass.
TEST(RendererShadow, FixedPcfPenumbraIsTheKernelsWidthNotTheSuns) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const shadowscene::Params p;
  RenderSettings s;
  s.shadow_map_size = kMapSize;
  s.sun_penumbra = SunPenumbra::Fixed;
  const EdgeMeasurement m = measure(ctx, p, s);
  ASSERT_TRUE(m.found);
  EXPECT_LT(m.width_10_90_m, 0.5 * shadowscene::far_edge_width_10_90_m(p));
  RecordProperty("width_10_90_mm", std::to_string(1e3 * m.width_10_90_m));
}

// The physical width follows the occluder's height: a 2 m high cube (the sun 45° high as before) casts a
// penumbra twice as wide at its far edge, while the fixed kernel would not change.
TEST(RendererShadow, PhysicalPenumbraGrowsWithTheOccludersHeight) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  shadowscene::Params p;
  p.cube_m = 2.0;
  p.ground_half_m = 4.0;
  RenderSettings s;
  s.shadow_map_size = kMapSize;
  const EdgeMeasurement m = measure(ctx, p, s);
  ASSERT_TRUE(m.found);
  const double expected_width_m = shadowscene::far_edge_width_10_90_m(p);
  EXPECT_NEAR(m.width_10_90_m, expected_width_m, kWidthRelativeTolerance * expected_width_m);
  RecordProperty("width_10_90_mm", std::to_string(1e3 * m.width_10_90_m));
  RecordProperty("expected_width_10_90_mm", std::to_string(1e3 * expected_width_m));
}

// Singular end: the sun 0.5° above the horizon (the map looks along the ground, whose slope against the
// sun's view is clamped; penumbrae up to the maximum radius). Every ground and cube pixel stays finite and
// between its full-shadow and full-sun luminance (float rounding: 1e-4 of the sun step).
TEST(RendererShadow, SunAtTheHorizonGivesFiniteVisibilityInRange) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  shadowscene::Params p;
  p.sun_altitude_rad = dl::deg_to_rad(0.5);
  p.sun_azimuth_rad = dl::deg_to_rad(200.0);
  const shadowscene::Mesh mesh = shadowscene::make_mesh(p);
  Renderer renderer(ctx, 96, 64);
  renderer.set_scene(mesh.buffers());
  renderer.set_lighting(shadowscene::make_lighting(p));
  RenderSettings s;
  s.draw_sky = false;
  renderer.set_settings(s);
  render::gl::Camera cam;
  cam.position = {0.0, 3.5, 2.5};  // from the north-west, over the long shadow
  cam.target = {0.0, 0.0, 0.3};
  renderer.render(cam);
  const render::ImageF lum = renderer.read_luminance();
  const double lo = static_cast<double>(std::min(p.ground_reflectance, p.cube_reflectance)) * p.sky_luminance_cd_m2;
  const double hi = static_cast<double>(std::max(p.ground_reflectance, p.cube_reflectance)) *
                    (p.sky_luminance_cd_m2 + p.sun_normal_illuminance_lx / dl::kPi);
  const double tol = 1e-4 * p.sun_normal_illuminance_lx / dl::kPi;
  int covered = 0;
  for (int y = 0; y < lum.height(); ++y)
    for (int x = 0; x < lum.width(); ++x) {
      const double v = static_cast<double>(lum.at(x, y));
      ASSERT_TRUE(std::isfinite(v)) << x << "," << y;
      if (v == 0.0) continue;  // background (sky drawing off)
      ++covered;
      ASSERT_GE(v, lo - tol) << x << "," << y;
      ASSERT_LE(v, hi + tol) << x << "," << y;
    }
  EXPECT_GT(covered, 1000);
}

// SunShadow::Screen (`daylight render --shadow rays`): the caller's per-pixel visibility, row 0 at the top as
// read_luminance's, scales each pixel's sun term. Open ground seen from above, well beside the cube's
// shadow: the top half of the image gets V = 0.25, the bottom half V = 1 (float rounding: 1e-4 of the step).
TEST(RendererShadow, ScreenVisibilityScalesEachPixelsSunRowZeroAtTheTop) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const shadowscene::Params p;
  const shadowscene::Mesh mesh = shadowscene::make_mesh(p);
  constexpr int w = 16, h = 32;
  Renderer renderer(ctx, w, h);
  renderer.set_scene(mesh.buffers());
  renderer.set_lighting(shadowscene::make_lighting(p));
  RenderSettings s;
  s.sun_shadow = render::gl::SunShadow::Screen;
  renderer.set_settings(s);
  const render::gl::Camera cam = shadowscene::camera_above(1.5, -1.5, kCameraHeight_m, kSpan_m);
  EXPECT_THROW(renderer.render(cam), dl::InvalidArgument);  // no visibility given yet
  render::ImageF vis(w, h, 1.0f);
  for (int y = 0; y < h / 2; ++y)
    for (int x = 0; x < w; ++x) vis.at(x, y) = 0.25f;
  renderer.set_screen_sun_visibility(vis);
  renderer.render(cam);
  const render::ImageF lum = renderer.read_luminance();
  const double sky_only = shadowscene::luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 0.0);
  const double sky_sun = shadowscene::luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 1.0);
  const double step = sky_sun - sky_only;
  EXPECT_NEAR(static_cast<double>(lum.at(w / 2, 2)), sky_only + 0.25 * step, 1e-4 * step);
  EXPECT_NEAR(static_cast<double>(lum.at(w / 2, h - 3)), sky_sun, 1e-4 * step);
  EXPECT_THROW(renderer.set_screen_sun_visibility(render::ImageF(w + 1, h, 1.0f)), dl::InvalidArgument);
  EXPECT_THROW(renderer.set_screen_sun_visibility(render::ImageF(w, h, 1.5f)), dl::InvalidArgument);
}

TEST(RendererShadow, PenumbraSettingsOutOfRangeThrow) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  Renderer renderer(ctx, 8, 8);
  RenderSettings s;
  s.penumbra_max_radius_texels = 0;
  EXPECT_THROW(renderer.set_settings(s), dl::InvalidArgument);
  s.penumbra_max_radius_texels = 65;
  EXPECT_THROW(renderer.set_settings(s), dl::InvalidArgument);
}

}  // namespace
