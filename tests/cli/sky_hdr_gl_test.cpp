// `daylight render --sky hdr:FILE.exr`: the map `daylight sky --exr` writes of a CIE 12 sky lights the
// cube-on-ground scene like the analytic sky. Background off (--no-sky: the renderer draws an hdr: sky's
// background as the uniform sky of equal Dv, render/gl/sky_shader.hpp), so the image is the lit scene.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "apps/image_io.hpp"

#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/cube_on_ground.obj";

// Tolerance of the mean scene luminance. The sun term and the map's illuminances agree to < 0.01 %
// (sky_hdr_cli_test); what differs is the SH lighting: the map's extension below the horizon is its mirror
// image (with the circumsolar peak mirrored), the analytic sky's the mirrored gradation with the true χ,
// and at the render's few SH bands the horizon-clipped transfer sees a little of the lower half; the
// 512 × 256 map itself (0.7° pixels) adds < 0.01 %. Measured: +0.065 % of the mean (llvmpipe, 64 × 48);
// 1 % leaves room for other SH settings while a wrong level, sun or north would exceed it.
constexpr double kMeanRelTol = 0.01;

double mean_luminance(const fs::path& exr) {
  const apps::ExrImage img = apps::read_exr(exr);
  EXPECT_TRUE(img.Y.has_value());
  if (!img.Y) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < img.Y->size(); ++i) s += static_cast<double>(img.Y->data()[i]);
  return s / static_cast<double>(img.Y->size());
}

}  // namespace

TEST(SkyHdrRender, MapLightsTheSceneLikeTheAnalyticSky) {
  const auto dir = cli_test::scratch("sky_hdr_render");
  const fs::path map = dir / "sky.exr", a = dir / "analytic.exr", b = dir / "hdr.exr";
  const std::string sun = " --sun-altitude 35 --sun-azimuth 160";
  auto r = cli_test::run_daylight("sky --sky cie:12" + sun + " --exr '" + map.string() + "' --exr-width 512");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string render = "render " + kScene + " --up z --rays 16 --max-edge 2 --width 64 --height 48 --no-sky --quiet";
  r = cli_test::run_daylight(render + " --sky cie:12" + sun + " --exr '" + a.string() + "'");
  if (r.status != 0 && r.err.find("EGL") != std::string::npos) GTEST_SKIP() << "no usable OpenGL context: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  r = cli_test::run_daylight(render + " --sky 'hdr:" + map.string() + "' --exr '" + b.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const apps::ExrImage img = apps::read_exr(b);
  EXPECT_EQ(img.attributes.at("daylight.sky_model").rfind("hdr:", 0), 0u) << img.attributes.at("daylight.sky_model");
  EXPECT_NEAR(std::stod(img.attributes.at("daylight.sun_altitude_deg")), 35.0, 1e-6);  // the recorded sun
  const double La = mean_luminance(a), Lb = mean_luminance(b);
  ASSERT_GT(La, 0.0);
  std::printf("render cube_on_ground 64x48: mean luminance analytic %.4f, hdr %.4f cd/m2, error %.4f %%\n", La, Lb,
              100.0 * (Lb - La) / La);
  EXPECT_NEAR(Lb, La, kMeanRelTol * La);
}

// animate and view take the same --sky hdr: (an hdr: map is one instant: each frame's sun lights the map).
TEST(SkyHdrRender, AnimateAndViewRunWithAMap) {
  const auto dir = cli_test::scratch("sky_hdr_animate");
  const fs::path map = dir / "sky.exr";
  auto r = cli_test::run_daylight("sky --sky cie:12 --lat 48.1 --lon 11.6 --time 2026-06-21T12:00:00+02:00 --exr '" +
                                  map.string() + "' --exr-width 256");
  ASSERT_EQ(r.status, 0) << r.err;
  r = cli_test::run_daylight("animate " + kScene + " --up z --lat 48.1 --lon 11.6 --from 2026-06-21T12:00:00+02:00 "
                             "--to 2026-06-21T13:00:00+02:00 --step 1h --sky 'hdr:" + map.string() +
                             "' --width 48 --height 32 --rays 16 --max-edge 4 --quiet --out '" + (dir / "anim").string() + "'");
  if (r.status != 0 && r.err.find("EGL") != std::string::npos) GTEST_SKIP() << "no usable OpenGL context: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;  // the first frame's sun is the map's
  EXPECT_TRUE(fs::exists(dir / "anim" / "frame_0002.png"));
  const std::string frames = cli_test::slurp(dir / "anim" / "frames.csv");
  EXPECT_NE(frames.find("hdr:"), std::string::npos) << frames;
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  r = cli_test::run_daylight("view " + kScene + " --up z --sky 'hdr:" + map.string() +
                                 "' --rays 16 --max-edge 4 --frames 2 --width 160 --height 90",
                             "xvfb-run -a ");
  if (r.status != 0 && (r.err.find("GLFW") != std::string::npos || r.err.find("xvfb") != std::string::npos))
    GTEST_SKIP() << "no usable X server / GL window under xvfb-run: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("frame 2"), std::string::npos) << r.out;
}
