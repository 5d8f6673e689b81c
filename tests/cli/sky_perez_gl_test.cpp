// `--sky perez` in the GL programs (render and animate use the shared sky options): the Perez sky's
// picture is written with its model name and finite, non-negative luminance. Skipped without OpenGL.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "apps/csv.hpp"
#include "apps/image_io.hpp"
#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {
const std::string kScene = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/cube_on_ground.obj";
}

TEST(SkyPerezGl, RenderAndAnimateAcceptThePerezSky) {
  const auto dir = cli_test::scratch("perez_gl");
  const fs::path exr = dir / "r.exr";
  const auto r = run_daylight("render " + kScene + " --up z --sun-altitude 40 --sun-azimuth 200 --sky perez --dni 700 "
                              "--dhi 100 --rays 16 --max-edge 2 --width 64 --height 48 --quiet --exr " + exr.string());
  if (r.status != 0 && r.err.find("EGL") != std::string::npos) GTEST_SKIP() << "no usable OpenGL context: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const apps::ExrImage img = apps::read_exr(exr);
  ASSERT_TRUE(img.Y.has_value());
  EXPECT_EQ(img.attributes.at("daylight.sky_model"), "perez");
  double max_Y = 0.0;
  for (std::size_t i = 0; i < img.Y->size(); ++i) {
    ASSERT_TRUE(std::isfinite(img.Y->data()[i]) && img.Y->data()[i] >= 0.0f);
    max_Y = std::max(max_Y, static_cast<double>(img.Y->data()[i]));
  }
  EXPECT_GT(max_Y, 1000.0);  // a sunlit white cube under 700 W/m² DNI
  const auto a = run_daylight("animate '" + kScene + "' --up z --lat 48.1 --lon 11.6 --date 2026-06-21 --utc-offset +02:00 "
                              "--frames 2 --width 64 --height 48 --rays 16 --bounces 0 --sun-bounce-rays 0 --no-video "
                              "--quiet --sky perez --dni 500 --dhi 150 --out '" + (dir / "anim").string() + "'");
  ASSERT_EQ(a.status, 0) << a.err;
  std::ifstream in(dir / "anim" / "frames.csv");
  std::string provenance;
  std::getline(in, provenance);
  const auto t = apps::parse_csv(in, "frames.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][t.require_column("sky", "frames.csv")], "perez");
  // Bad Perez input fails before any GL work, with one line.
  const auto bad = run_daylight("render " + kScene + " --up z --sun-altitude 40 --sun-azimuth 200 --sky perez --dni 700 "
                                "--exr " + (dir / "bad.exr").string());
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--dhi"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.exr"));
}
