// Golden-image regression of the GL PRT renderer (labels regression, gl): a sphere on a ground plane with
// analytic clamped-cosine transfer, 4 bands of a projected CIE type 12 sky, sun shadow map and sky
// background, rendered headless at 64 × 48 and compared with the EXR named by its parameters in
// references/golden/. Regenerate (after an intended change, and say why in the commit) with
//   DAYLIGHT_UPDATE_GOLDEN=1 build/tests/regression_render_golden_gl_test

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../unit/gl_test_support.hpp"
#include "apps/image_io.hpp"
#include "daylight/sh.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_shader.hpp"

namespace {

using dl::Vec3;

// Same driver: bit-identical in practice. Other drivers: float rounding (relative ~1e-6) and rasterisation
// of edge pixels. Criteria: mean relative difference ≤ 1e-4, and at most 2 % of the pixels (silhouette and
// shadow edges) beyond 1 % relative.
constexpr double kMeanRelativeTolerance = 1e-4;
constexpr double kPixelRelativeTolerance = 1e-2;
constexpr double kMaxFractionBeyond = 0.02;

const char* const kGoldenName = "gl_prt_sphere_plane_cie12_Lz5000_sun_alt35_az150_Evn70000_bands4_64x48.exr";

TEST(RenderGolden, SpherePlaneCie12MatchesGoldenImage) {
  GLTEST_REQUIRE_CONTEXT(ctx);
  const int bands = 4;
  gltest::TestMesh mesh = gltest::make_rectangle(bands, -3.0, 3.0, -3.0, 3.0, 0.0, 12, 0.2f);
  mesh.append(gltest::make_sphere(bands, Vec3{0.0, 0.0, 1.0}, 1.0, 16, 32));
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(35.0), dl::deg_to_rad(150.0));
  render::gl::Lighting light;
  light.sky = render::gl::cie_general_sky_params(-1.0, -0.32, 10.0, -3.0, 0.45, 5000.0, sun, 2000.0);
  dl::sh::Quadrature quad(bands, 24, 48);
  light.sky_coefficients.resize(static_cast<std::size_t>(bands * bands));
  quad.project_function(
      [&](const Vec3& d) { return render::gl::sky_shader_luminance_cd_m2(light.sky, {d.x, d.y, std::abs(d.z) + 1e-12}); },
      light.sky_coefficients);
  light.ground_luminance_cd_m2 = 2000.0;
  light.sun_direction = sun;
  light.sun_normal_illuminance_lx = 70000.0;
  render::gl::Renderer renderer(ctx, 64, 48);
  renderer.set_scene(mesh.buffers());
  renderer.set_lighting(light);
  render::gl::Camera cam;
  cam.position = {4.0, -6.0, 3.0};
  cam.target = {0.0, 0.0, 0.8};
  cam.vertical_fov_rad = dl::deg_to_rad(50.0);
  renderer.render(cam);
  const render::ImageF lum = renderer.read_luminance();

  const std::filesystem::path golden = std::filesystem::path(DAYLIGHT_REFERENCES_DIR) / "golden" / kGoldenName;
  if (std::getenv("DAYLIGHT_UPDATE_GOLDEN") != nullptr) {
    std::filesystem::create_directories(golden.parent_path());
    apps::write_exr(golden, &lum, nullptr,
                    {{"daylight.test", "tests/regression/render_golden_gl_test.cpp"}, {"daylight.renderer", ctx.renderer()}});
    GTEST_SKIP() << "golden image written to " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing (DAYLIGHT_UPDATE_GOLDEN=1 creates it)";
  const apps::ExrImage ref = apps::read_exr(golden);
  ASSERT_TRUE(ref.Y.has_value());
  ASSERT_EQ(ref.width, lum.width());
  ASSERT_EQ(ref.height, lum.height());
  double sum_rel = 0.0;
  int beyond = 0;
  for (std::size_t i = 0; i < lum.size(); ++i) {
    const double a = lum.data()[i], b = ref.Y->data()[i];
    const double rel = std::abs(a - b) / std::max(std::abs(b), 1e-3);
    sum_rel += rel;
    beyond += rel > kPixelRelativeTolerance;
  }
  const double n = static_cast<double>(lum.size());
  RecordProperty("mean_relative_difference", std::to_string(sum_rel / n));
  RecordProperty("pixels_beyond_1_percent", std::to_string(beyond));
  EXPECT_LE(sum_rel / n, kMeanRelativeTolerance);
  EXPECT_LE(beyond / n, kMaxFractionBeyond) << beyond << " pixels differ by more than 1 %";
}

}  // namespace
