// `daylight render` and `daylight view` (labels cli, gl): EXR of absolute luminance with metadata and a PNG;
// an open ground far from the only obstacle reads the analytic value ρ/π·(Dv + E_vn sin h); bad input exits 2
// naming the option; `view` without a display fails with a clear message, and runs under xvfb-run.
// Without a usable headless GL context the render tests are skipped with the program's reason.

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "apps/image_io.hpp"
#include "daylight/glazing.hpp"
#include "daylight/sky.hpp"

#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;

namespace {

using cli_test::Result;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("render_gl_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Result run(const std::string& command_and_args, const std::string& env_prefix = "") {
  return cli_test::run_daylight(command_and_args, env_prefix);
}

const std::string kScene = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/cube_on_ground.obj";

// The CLI's `--sky cie:12 --zenith-luminance Lz [--sun-illuminance E_vn] --sun-altitude h --sun-azimuth A`.
dl::Sky cie12_sky(double zenith_cd_m2, double altitude_deg, double azimuth_deg, double sun_normal_lx = 0.0) {
  dl::SkySpec spec;
  spec.model = dl::SkyModelKind::CieGeneral;
  spec.cie_type = 12;
  spec.zenith_model = dl::ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = zenith_cd_m2;
  if (sun_normal_lx > 0.0) {
    spec.sun_model = dl::SunIlluminanceModel::User;
    spec.sun_normal_illuminance_lx = sun_normal_lx;
  }
  return dl::Sky(spec, {dl::deg_to_rad(altitude_deg), dl::deg_to_rad(azimuth_deg)});
}

#define SKIP_WITHOUT_GL(r)                                                              \
  if ((r).status != 0 && (r).err.find("EGL") != std::string::npos)                     \
  GTEST_SKIP() << "no usable OpenGL context: " << (r).err

TEST(RenderCli, WritesExrWithMetadataAndPng) {
  const fs::path exr = temp_dir() / "r.exr", png = temp_dir() / "r.png";
  const Result r = run("render " + kScene + " --up z --sun-altitude 40 --sun-azimuth 200 --sky cie:12 --rays 16 "
                       "--max-edge 2 --width 96 --height 64 --quiet --exr " + exr.string() + " --png " + png.string());
  SKIP_WITHOUT_GL(r);
  ASSERT_EQ(r.status, 0) << r.err;
  const apps::ExrImage img = apps::read_exr(exr);
  ASSERT_TRUE(img.Y.has_value());
  ASSERT_TRUE(img.rgb.has_value());
  EXPECT_EQ(img.width, 96);
  EXPECT_EQ(img.height, 64);
  EXPECT_EQ(img.attributes.at("daylight.sky_model").find("cie:12"), 0u) << img.attributes.at("daylight.sky_model");
  EXPECT_NE(img.attributes.at("daylight.command_line").find("--sun-altitude 40"), std::string::npos);
  EXPECT_NEAR(std::stod(img.attributes.at("daylight.sun_altitude_deg")), 40.0, 1e-9);
  EXPECT_EQ(img.attributes.at("daylight.sun_penumbra"), "physical");
  for (std::size_t i = 0; i < img.Y->size(); ++i) ASSERT_TRUE(std::isfinite(img.Y->data()[i]) && img.Y->data()[i] >= 0.0f);
  const render::Image8 p = apps::read_png(png);
  EXPECT_EQ(p.width(), 96);
  EXPECT_NE(r.out.find("sun_altitude_deg 40"), std::string::npos) << r.out;
}

// Looking straight down at open ground 40 m from the 1 m cube: the transfer is the open horizontal plane's
// (the cube subtends < 0.1 % of the hemisphere's cosine weight) and nothing shadows it, so
// L = ρ_g/π · (Dv + E_vn sin h) with ρ_g = 0.2 (cube_on_ground.mtl) and Dv, E_vn from the same Sky.
TEST(RenderCli, OpenGroundReadsAnalyticLuminance) {
  const fs::path exr = temp_dir() / "ground.exr";
  const Result r = run("render " + kScene + " --up z --sun-altitude 35 --sun-azimuth 160 --sky cie:12 "
                       "--zenith-luminance 4000 --sun-illuminance 70000 --rays 64 --bounces 0 --sun-bounce-rays 0 "
                       "--camera-position 40,-30.01,6 --camera-target 40,-30,0 --fov 10 --width 32 --height 32 --quiet "
                       "--exr " + exr.string());
  SKIP_WITHOUT_GL(r);
  ASSERT_EQ(r.status, 0) << r.err;
  const dl::Sky sky = cie12_sky(4000.0, 35.0, 160.0, 70000.0);
  const double expected = 0.2 / dl::kPi * (sky.horizontal_sky_illuminance_lx() + sky.horizontal_sun_illuminance_lx());
  const apps::ExrImage img = apps::read_exr(exr);
  ASSERT_TRUE(img.Y.has_value());
  // 4 bands of SH for a CIE 12 sky on an open plane: the truncation error of Dv is ~1 % (sky accuracy
  // table); the sun term is exact. 2 % of the total bounds both.
  EXPECT_NEAR(img.Y->at(16, 16), expected, 0.02 * expected);
}

// The side-lit room (references/scenes) with a clear pane (MTL: Tf 0.88, d 0, Ni 1.52 → glass, the Fresnel model)
// in its opening, seen from inside through the window's centre (odd image: the centre pixel looks along the
// camera's axis d): L = τ(c)·L_sky(d) + R(c)·L_sky(r), c = |d·n| with the pane's normal n = +y and r the
// mirror direction — the analytic sky, as the renderer draws it (dl::Sky; GPU float ≤ 1e-4).
TEST(RenderCli, GlazedWindowShowsTheSkyAttenuatedByThePane) {
  const fs::path dir = temp_dir() / "glazed";
  fs::create_directories(dir);
  const std::string refs = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/";
  std::ofstream(dir / "room.mtl") << cli_test::slurp(refs + "sidelit_room.mtl")
                                  << "newmtl glazing\nKd 0 0 0\nTf 0.88 0.88 0.88\nd 0\nNi 1.52\n";
  std::string obj = cli_test::slurp(refs + "sidelit_room.obj");
  obj.replace(obj.find("mtllib sidelit_room.mtl"), 23, "mtllib room.mtl");
  std::ofstream(dir / "room.obj") << obj << "o pane\nv 1 0 0.9\nv 3 0 0.9\nv 3 0 2.4\nv 1 0 2.4\nusemtl glazing\nf -4 -3 -2 -1\n";
  const fs::path exr = dir / "window.exr";
  const Result r = run("render " + (dir / "room.obj").string() + " --up z --sun-altitude 40 --sun-azimuth 180 "
                       "--sky cie:12 --zenith-luminance 5000 --rays 16 --bounces 1 --max-edge 1.5 --sun-bounce-rays 0 "
                       "--camera-position 2,4,1.6 --camera-target 2,0,1.9 --fov 20 --width 33 --height 33 --quiet "
                       "--exr " + exr.string());
  SKIP_WITHOUT_GL(r);
  ASSERT_EQ(r.status, 0) << r.err;
  const dl::Sky sky = cie12_sky(5000.0, 40.0, 180.0);
  const dl::Vec3 d = glm::normalize(dl::Vec3{0.0, -4.0, 0.3});
  const dl::Vec3 mirror{d.x, -d.y, d.z};
  const dl::Glazing pane{dl::GlazingModel::Fresnel, 0.88, 1.52};
  const double c = std::abs(d.y);
  const double expected = pane.transmittance(c) * sky.luminance_cd_m2(d) + pane.reflectance(c) * sky.luminance_cd_m2(mirror);
  const apps::ExrImage img = apps::read_exr(exr);
  ASSERT_TRUE(img.Y.has_value());
  EXPECT_NEAR(img.Y->at(16, 16), expected, 1e-3 * expected);
  EXPECT_LT(img.Y->at(16, 16), 0.97 * sky.luminance_cd_m2(d));  // not the open sky
  EXPECT_GE(std::stoi(img.attributes.at("daylight.pane_triangles")), 2);  // the quad, split by --max-edge
  EXPECT_EQ(img.attributes.at("daylight.back_sides"), "traced");
}

// `--reference`: the brute-force tracer per pixel (no GL context needed). The open ground far from the cube
// reads ρ/π·(Dv + E_vn sin h) (4096 cosine-sampled sky paths per pixel: within 4 standard errors, ≤ 3 %);
// the EXR records the tracer's own noise. `--compare` of the PRT render against it reports the error table,
// small on this open ground (SH truncation ~1 %), and writes the L/L_ref map.
TEST(RenderCli, ReferenceImageReadsTheAnalyticOpenGroundAndComparesThePrtRender) {
  const fs::path dir = temp_dir() / "reference";
  fs::create_directories(dir);
  const std::string view = "render " + kScene + " --up z --sun-altitude 35 --sun-azimuth 160 --sky cie:12 "
                           "--zenith-luminance 4000 --sun-illuminance 70000 --camera-position 40,-30.01,6 "
                           "--camera-target 40,-30,0 --fov 10 --width 32 --height 32 --quiet ";
  const fs::path ref = dir / "ref.exr";
  const Result rr = run(view + "--reference --paths 4096 --reference-bounces 0 --exr " + ref.string() + " --png " +
                        (dir / "ref.png").string());
  ASSERT_EQ(rr.status, 0) << rr.err;
  EXPECT_NE(rr.out.find("reference_surface_pixels 1024"), std::string::npos) << rr.out;
  const dl::Sky sky = cie12_sky(4000.0, 35.0, 160.0, 70000.0);
  const double expected = 0.2 / dl::kPi * (sky.horizontal_sky_illuminance_lx() + sky.horizontal_sun_illuminance_lx());
  const apps::ExrImage img = apps::read_exr(ref);
  ASSERT_TRUE(img.Y.has_value());
  const double se = std::stod(img.attributes.at("daylight.reference_mean_relative_se"));
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.01);
  EXPECT_NEAR(img.Y->at(16, 16), expected, std::min(0.03, 4.0 * se) * expected);
  ASSERT_EQ(img.extra.count("Y_se"), 1u);  // the per-pixel standard error, cd/m²
  EXPECT_GT(img.extra.at("Y_se").at(16, 16), 0.0f);
  EXPECT_LT(img.extra.at("Y_se").at(16, 16), 0.01f * img.Y->at(16, 16));
  EXPECT_TRUE(fs::exists(dir / "ref.png"));

  const Result r = run(view + "--rays 64 --bounces 0 --sun-bounce-rays 0 --exr " + (dir / "prt.exr").string() +
                       " --compare " + ref.string() + " --compare-png " + (dir / "error.png").string());
  SKIP_WITHOUT_GL(r);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto at = r.out.find("| all | 1024 | ");
  ASSERT_NE(at, std::string::npos) << r.out;
  // | all | pixels | bias | mean abs | RMS | RMS less ref. noise | ref. SE | max ratio | above 1.5 |
  std::istringstream row(r.out.substr(at + 14));
  double bias = 0.0, mean_abs = 0.0;
  char bar = 0;
  row >> bias >> bar >> mean_abs;
  EXPECT_LT(std::abs(bias), 3.0) << r.out;
  EXPECT_LT(mean_abs, 3.0) << r.out;
  EXPECT_NE(r.out.find("| ground |"), std::string::npos) << r.out;  // per material
  EXPECT_EQ(r.out.find("n/a"), std::string::npos) << r.out;          // the noise correction from Y_se
  EXPECT_TRUE(fs::exists(dir / "error.png"));
  render::ImageF bad_se = img.extra.at("Y_se");  // a reference whose noise channel is not finite
  bad_se.at(3, 4) = std::numeric_limits<float>::quiet_NaN();
  apps::write_exr(dir / "bad_se.exr", &*img.Y, nullptr, img.attributes, {{"Y_se", &bad_se}});
  const Result nan_se = run(view + "--exr " + (dir / "z.exr").string() + " --compare " + (dir / "bad_se.exr").string());
  EXPECT_EQ(nan_se.status, 2) << nan_se.err;
  EXPECT_NE(nan_se.err.find("Y_se at pixel 3,4"), std::string::npos) << nan_se.err;
  const Result bad = run(view + "--exr " + (dir / "x.exr").string() + " --compare " + (dir / "missing.exr").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("missing.exr"), std::string::npos) << bad.err;
  const Result size = run("render " + kScene + " --up z --sun-altitude 35 --sun-azimuth 160 --camera-position 40,-30.01,6 "
                          "--camera-target 40,-30,0 --width 48 --height 32 --quiet --rays 16 --bounces 0 --exr " +
                          (dir / "y.exr").string() + " --compare " + ref.string());
  EXPECT_EQ(size.status, 2);
  EXPECT_NE(size.err.find("32 x 32"), std::string::npos) << size.err;
}

// The default PRT render of the side-lit room's interior under cie:12 with the sun (the view, small)
// against the per-pixel reference: the sun's per-pixel rays (--shadow rays, the default) leave no wall-
// junction pixel above 1.5 × the reference — the shadow map's offset lit a strip of floor at the foot of the
// wall the sun grazes, and the corner vertices' leaks lit the ceiling; references/render_accuracy.md has the
// full-size table. Reference: 2048 paths per pixel (~5 % SE per pixel, so 1.5 × is ~10 σ away; at 512
// paths, 11 % SE, a junction pixel of 198 reached 1.52 × by noise). Measured: max 1.32 ×; --shadow map: 11.9 ×.
TEST(RenderCli, DefaultRenderOfTheRoomHasNoBrightWallJunctions) {
  const fs::path dir = temp_dir() / "room_reference";
  fs::create_directories(dir);
  const std::string view = "render " + std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/sidelit_room.obj --up z "
                           "--camera-position 2,5.8,1.6 --camera-target 2,0,1.2 --fov 70 --width 64 --height 36 "
                           "--lat 51.48 --lon 0 --time 2026-03-20T12:00:00Z --sky cie:12 --quiet ";
  const fs::path ref = dir / "ref.exr";
  const Result rr = run(view + "--reference --paths 2048 --reference-bounces 8 --exr " + ref.string());
  ASSERT_EQ(rr.status, 0) << rr.err;
  const Result r = run(view + "--exr " + (dir / "prt.exr").string() + " --compare " + ref.string());
  SKIP_WITHOUT_GL(r);
  ASSERT_EQ(r.status, 0) << r.err;
  // | surface | pixels | bias | mean abs. | RMS | RMS less ref. noise | ref. SE | max L/L_ref | > 1.5 x ref |
  auto row = [&](const std::string& name) {
    const auto at = r.out.find("| " + name + " | ");
    EXPECT_NE(at, std::string::npos) << r.out;
    std::vector<std::string> cells;
    std::string line = r.out.substr(at, r.out.find('\n', at) - at), cell;
    std::istringstream in(line);
    while (std::getline(in, cell, '|')) cells.push_back(cell);
    return cells;  // cells[0] empty, [1] name, [2] pixels, [3] bias, …, [8] max ratio, [9] above 1.5
  };
  const auto all = row("all"), junctions = row("junctions");
  ASSERT_GE(junctions.size(), 10u) << r.out;
  EXPECT_GT(std::stoi(junctions[2]), 50) << r.out;
  EXPECT_EQ(std::stoi(junctions[9]), 0) << r.out;
  EXPECT_LT(std::abs(std::stod(all[3])), 5.0) << r.out;  // bias, %
  EXPECT_LT(std::stod(all[4]), 10.0) << r.out;            // mean abs., % (measured 5.6, with the reference's noise)
}

TEST(RenderCli, BadInputExitsTwoNamingTheOption) {
  Result r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --width 5 --exr /tmp/x.exr");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--width"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--exr"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --shadow maybe --png /tmp/x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--shadow"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --penumbra soft --png /tmp/x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--penumbra"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --compare-png /tmp/e.png --png /tmp/x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--compare-png"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --reference --paths 0 --png /tmp/x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--paths"), std::string::npos) << r.err;
  r = run("render " + kScene + " --sun-altitude 40 --sun-azimuth 200 --camera-position 1,2 --camera-target 0,0,0 --png /tmp/x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--camera-position"), std::string::npos) << r.err;
}

TEST(ViewCli, WithoutADisplayFailsWithAClearMessage) {
  const Result r = run("view " + kScene + " --up z --sun-altitude 40 --sun-azimuth 200", "env -u DISPLAY -u WAYLAND_DISPLAY ");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
}

TEST(ViewCli, RunsFramesUnderXvfb) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path png = temp_dir() / "view.png";
  const Result r = run("view " + kScene + " --up z --lat 48.14 --lon 11.58 --time 2024-06-21T09:00:00+02:00 "
                       "--rays 16 --max-edge 4 --frames 3 --time-step 2h --width 160 --height 90 --screenshot " + png.string(),
                       "xvfb-run -a ");
  if (r.status != 0 && (r.err.find("GLFW") != std::string::npos || r.err.find("xvfb") != std::string::npos))
    GTEST_SKIP() << "no usable X server / GL window under xvfb-run: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("frame 3 2024-06-21T13:00:00+02:00"), std::string::npos) << r.out;
  EXPECT_EQ(apps::read_png(png).width(), 160);
}

}  // namespace
