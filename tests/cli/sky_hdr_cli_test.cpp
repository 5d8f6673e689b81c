// `--sky hdr:FILE.exr` (apps::SkyOptions, dl::SkyMap): the acceptance round trip — `daylight sky
// --exr` writes a latitude-longitude map of an analytic sky, read back as hdr: it gives the same
// illuminances (sky and sun separately) and the same `daylight study` results; a north-rotated fisheye
// written here (RGB channels: the Rec. 709 luminance path); calibration; bad files (one line, exit 2).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/csv.hpp"
#include "apps/image_io.hpp"
#include "daylight/sky.hpp"

#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {

constexpr double kRelTol = 0.005;       // the acceptance bound (0.5 %)
constexpr double kSunDirectionTolDeg = 0.5;
constexpr double kSunNormalRelTol = 0.02;

nlohmann::json sky_json(const std::string& args) {
  const auto r = run_daylight("sky " + args + " --illuminance --format json");
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  if (r.status != 0) return nlohmann::json::object();
  return nlohmann::json::parse(r.out);
}

// A minimal uncompressed scanline OpenEXR with one FLOAT channel "A" (no Y, no R,G,B), written byte by
// byte [OpenEXR file layout: magic 20000630, version 2, attributes, line offset table, scanline blocks].
void write_alpha_only_exr(const fs::path& path, int w, int h) {
  std::string b;
  auto i32 = [&](std::int32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  auto f32 = [&](float v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  auto attr = [&](const std::string& name, const std::string& type, std::int32_t size) {
    b += name;
    b += '\0';
    b += type;
    b += '\0';
    i32(size);
  };
  i32(20000630);
  i32(2);
  attr("channels", "chlist", 18 + 1);  // "A\0" + type + pLinear/reserved + sampling = 18, then the list's \0
  b += "A";
  b += '\0';
  i32(2);  // FLOAT
  b.append(4, '\0');
  i32(1);
  i32(1);
  b += '\0';
  attr("compression", "compression", 1);
  b += '\0';
  for (const char* window : {"dataWindow", "displayWindow"}) {
    attr(window, "box2i", 16);
    i32(0);
    i32(0);
    i32(w - 1);
    i32(h - 1);
  }
  attr("lineOrder", "lineOrder", 1);
  b += '\0';
  attr("pixelAspectRatio", "float", 4);
  f32(1.0f);
  attr("screenWindowCenter", "v2f", 8);
  f32(0.0f);
  f32(0.0f);
  attr("screenWindowWidth", "float", 4);
  f32(1.0f);
  b += '\0';
  const std::size_t table = b.size(), block = 8 + 4 * static_cast<std::size_t>(w);
  for (int y = 0; y < h; ++y) {
    const std::uint64_t offset = table + 8 * static_cast<std::size_t>(h) + block * static_cast<std::size_t>(y);
    b.append(reinterpret_cast<const char*>(&offset), 8);
  }
  for (int y = 0; y < h; ++y) {
    i32(y);
    i32(4 * w);
    for (int x = 0; x < w; ++x) f32(1.0f);
  }
  std::ofstream(path, std::ios::binary) << b;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Every illuminance key of `sky --illuminance`: the sky and sun parts separately.
void expect_same_illuminances(const nlohmann::json& a, const nlohmann::json& b, const std::string& what) {
  const char* keys[] = {"diffuse_horizontal_illuminance_lx", "direct_horizontal_illuminance_lx",
                        "global_horizontal_illuminance_lx", "ground_luminance_cd_m2"};
  for (const char* k : keys) EXPECT_LT(rel(a[k].get<double>(), b[k].get<double>()), kRelTol) << what << " " << k;
  double worst = rel(a["diffuse_horizontal_illuminance_lx"].get<double>(), b["diffuse_horizontal_illuminance_lx"].get<double>());
  for (const char* f : {"north", "east", "south", "west"}) {
    for (const char* part : {"sky_illuminance_lx", "sky_ground_illuminance_lx", "sun_illuminance_lx", "illuminance_lx"}) {
      const std::string k = std::string("vertical_") + f + "_" + part;
      const double x = a[k].get<double>(), y = b[k].get<double>();
      if (y == 0.0) {
        EXPECT_EQ(x, 0.0) << what << " " << k;
      } else {
        EXPECT_LT(rel(x, y), kRelTol) << what << " " << k << ": " << x << " vs " << y;
        worst = std::max(worst, rel(x, y));
      }
    }
  }
  std::printf("%s: worst illuminance error %.5f %%\n", what.c_str(), 100.0 * worst);
}

}  // namespace

TEST(SkyHdrCli, LatLongRoundTripOfTheSkyExrMap) {
  const auto dir = cli_test::scratch("sky_hdr_roundtrip");
  const std::string sun = " --sun-altitude 35 --sun-azimuth 160";
  for (const std::string model : {"cie:12", "cie-overcast"}) {
    const fs::path exr = dir / (model == "cie:12" ? "cie12.exr" : "overcast.exr");
    const auto truth = sky_json("--sky " + model + sun + " --exr '" + exr.string() + "' --exr-width 1024");
    // Without sun options: the sun found in the map, its direction the one the file records.
    const auto back = sky_json("--sky 'hdr:" + exr.string() + "'");
    ASSERT_TRUE(back.contains("hdr_sun_found")) << back.dump();
    EXPECT_EQ(back["has_sun"].get<bool>(), truth["has_sun"].get<bool>()) << model;
    EXPECT_EQ(back["hdr_sun_found"].get<bool>(), truth["has_sun"].get<bool>()) << model;
    expect_same_illuminances(back, truth, model + " via sky --exr 1024");
    EXPECT_LT(rel(back["zenith_luminance_cd_m2"].get<double>(), truth["zenith_luminance_cd_m2"].get<double>()), kRelTol);
    if (truth["has_sun"].get<bool>()) {
      // sky --exr paints the sun (E_vn / pixel solid angle in the pixel of its centre): found within the pixel.
      const dl::Vec3 found = dl::direction_from_horizontal(dl::deg_to_rad(back["hdr_sun_found_altitude_deg"].get<double>()),
                                                           dl::deg_to_rad(back["hdr_sun_found_azimuth_deg"].get<double>()));
      const dl::Vec3 exact = dl::direction_from_horizontal(dl::deg_to_rad(35.0), dl::deg_to_rad(160.0));
      const double apart = dl::rad_to_deg(dl::angle_between_rad(found, exact));
      std::printf("%s: found sun %.4f deg from the true one, E_vn error %.5f %%\n", model.c_str(), apart,
                  100.0 * rel(back["hdr_sun_map_normal_illuminance_lx"].get<double>(), truth["sun_normal_illuminance_lx"].get<double>()));
      EXPECT_LT(apart, kSunDirectionTolDeg);
      EXPECT_LT(rel(back["sun_normal_illuminance_lx"].get<double>(), truth["sun_normal_illuminance_lx"].get<double>()),
                kSunNormalRelTol);
      EXPECT_NEAR(back["sun_altitude_deg"].get<double>(), 35.0, 1e-6);  // the recorded sun
      EXPECT_EQ(back["hdr_sun_region_pixels"].get<int>(), 1);
      // With the sun options: their direction; a far one warns on stderr.
      const auto far = run_daylight("sky --sky 'hdr:" + exr.string() + "' --sun-altitude 50 --sun-azimuth 160 --format json");
      ASSERT_EQ(far.status, 0) << far.err;
      EXPECT_NE(far.err.find("warning"), std::string::npos) << far.err;
      EXPECT_NEAR(nlohmann::json::parse(far.out)["sun_altitude_deg"].get<double>(), 50.0, 1e-9);
    } else {
      EXPECT_EQ(back["sun_normal_illuminance_lx"].get<double>(), 0.0);
    }
  }
}

TEST(SkyHdrCli, CalibrationScalesTheWholeMap) {
  const auto dir = cli_test::scratch("sky_hdr_calibration");
  const fs::path exr = dir / "c.exr";
  const auto truth = sky_json("--sky cie:12 --sun-altitude 40 --sun-azimuth 200 --exr '" + exr.string() + "' --exr-width 512");
  const auto global = sky_json("--sky 'hdr:" + exr.string() + "' --hdr-horizontal-illuminance 50000");
  EXPECT_NEAR(global["global_horizontal_illuminance_lx"].get<double>(), 50000.0, 1e-6 * 50000.0);
  const double k = 50000.0 / truth["global_horizontal_illuminance_lx"].get<double>();
  EXPECT_LT(rel(global["sun_normal_illuminance_lx"].get<double>(), k * truth["sun_normal_illuminance_lx"].get<double>()), kRelTol);
  const auto diffuse = sky_json("--sky 'hdr:" + exr.string() + "' --diffuse-illuminance 12000");
  EXPECT_NEAR(diffuse["diffuse_horizontal_illuminance_lx"].get<double>(), 12000.0, 1e-6 * 12000.0);
  const double kd = 12000.0 / truth["diffuse_horizontal_illuminance_lx"].get<double>();
  EXPECT_LT(rel(diffuse["sun_normal_illuminance_lx"].get<double>(), kd * truth["sun_normal_illuminance_lx"].get<double>()), kRelTol);
  const auto sun = sky_json("--sky 'hdr:" + exr.string() + "' --sun-illuminance 60000");
  EXPECT_DOUBLE_EQ(sun["sun_normal_illuminance_lx"].get<double>(), 60000.0);
}

// A fisheye of a sky camera (looking up, north 35° counter-clockwise from the image top, east to the left of
// north), written here as linear RGB (R = G = B = L: the Rec. 709 weights sum to 1) from the analytic sky,
// with the sun in its pixel; read back with --hdr-projection fisheye --hdr-north-deg 35.
TEST(SkyHdrCli, SyntheticRotatedFisheye) {
  const auto dir = cli_test::scratch("sky_hdr_fisheye");
  const fs::path exr = dir / "fisheye.exr";
  dl::SkySpec spec;
  spec.cie_type = 12;
  const dl::Sky truth_sky(spec, {dl::deg_to_rad(50.0), dl::deg_to_rad(230.0)});
  const int n = 640;
  const double R = 0.5 * n, north = dl::deg_to_rad(35.0);
  render::ImageRgbF img(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double dx = (x + 0.5 - R) / R, dy = (y + 0.5 - R) / R, rho = std::hypot(dx, dy);
      float L = 0.0f;
      if (rho <= 1.0) {
        const double theta = dl::kHalfPi * rho, A = std::atan2(-dx, -dy) - north;
        L = static_cast<float>(truth_sky.luminance_cd_m2(
            {std::sin(theta) * std::sin(A), std::sin(theta) * std::cos(A), std::cos(theta)}));
      }
      img.at(x, y) = {L, L, L};
    }
  {
    const double rho = (dl::kHalfPi - truth_sky.sun().altitude_rad) / dl::kHalfPi, psi = truth_sky.sun().azimuth_rad + north;
    const int x = static_cast<int>(R - rho * std::sin(psi) * R), y = static_cast<int>(R - rho * std::cos(psi) * R);
    double omega = 0.0;  // the pixel's solid angle, 64 × 64 midpoints of dω/dA = (π/2) sin(πρ/2)/ρ / R²
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j) {
        const double r = std::hypot(x + (i + 0.5) / 64 - R, y + (j + 0.5) / 64 - R) / R;
        omega += dl::kHalfPi * std::sin(dl::kHalfPi * r) / r / (R * R) / 4096.0;
      }
    const float add = static_cast<float>(truth_sky.sun_normal_illuminance_lx() / omega);
    img.at(x, y).r += add;
    img.at(x, y).g += add;
    img.at(x, y).b += add;
  }
  apps::write_exr(exr, nullptr, &img);
  const auto truth = sky_json("--sky cie:12 --sun-altitude 50 --sun-azimuth 230");
  const auto back = sky_json("--sky 'hdr:" + exr.string() + "' --hdr-projection fisheye --hdr-north-deg 35");
  ASSERT_TRUE(back.contains("hdr_sun_found"));
  ASSERT_TRUE(back["hdr_sun_found"].get<bool>());
  const dl::Vec3 found = dl::direction_from_horizontal(dl::deg_to_rad(back["sun_altitude_deg"].get<double>()),
                                                       dl::deg_to_rad(back["sun_azimuth_deg"].get<double>()));
  const double apart = dl::rad_to_deg(dl::angle_between_rad(found, truth_sky.sun_direction()));
  std::printf("fisheye %d north 35: found sun %.4f deg from the true one\n", n, apart);
  EXPECT_LT(apart, kSunDirectionTolDeg);
  // The sun's direct parts depend on the found direction (within a pixel): compare sky parts at 0.5 %,
  // totals at 0.5 % too (the sun's cos factor moves by < 0.3 % for a 0.15° error at these angles).
  expect_same_illuminances(back, truth, "cie:12 fisheye 640 north 35");
  // The same file read with the wrong north: the vertical illuminances see it.
  const auto wrong = sky_json("--sky 'hdr:" + exr.string() + "' --hdr-projection fisheye --hdr-north-deg 125");
  EXPECT_GT(rel(wrong["vertical_west_illuminance_lx"].get<double>(), truth["vertical_west_illuminance_lx"].get<double>()), 0.1);
}

// The acceptance test on the example room: the same `daylight study` illuminances within 0.5 %.
TEST(SkyHdrCli, StudyOnTheExampleRoomMatchesTheAnalyticSky) {
  const auto dir = cli_test::scratch("sky_hdr_study");
  const fs::path exr = dir / "sky.exr";
  const std::string when = " --lat 51.4779 --lon -0.0015 --time 2026-03-20T12:00:00Z";
  auto r = run_daylight("sky --sky cie:12" + when + " --exr '" + exr.string() + "' --exr-width 1024 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string study = "study --example --quiet --time 2026-03-20T12:00:00Z ";
  r = run_daylight(study + "--sky cie:12 --out '" + (dir / "analytic").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_daylight(study + "--sky 'hdr:" + exr.string() + "' --out '" + (dir / "hdr").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    std::string first;
    std::getline(in, first);
    return apps::parse_csv(in, p.string());
  };
  const auto a = read(dir / "analytic" / "sensors.csv"), b = read(dir / "hdr" / "sensors.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 0u);
  double worst = 0.0;
  for (const char* col : {"total_lx", "sky_lx", "sun_direct_lx"}) {
    const auto ca = a.require_column(col, "analytic"), cb = b.require_column(col, "hdr");
    double scale = 0.0;  // a sensor's sun part is 0 in shadow: relative to the largest value of the column
    for (const auto& row : a.rows) scale = std::max(scale, apps::parse_double(row[ca], col));
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      const double x = apps::parse_double(b.rows[i][cb], col), y = apps::parse_double(a.rows[i][ca], col);
      const double e = std::abs(x - y) / std::max(std::abs(y), 0.05 * scale);
      worst = std::max(worst, e);
      EXPECT_LT(e, kRelTol) << col << " row " << i << ": " << x << " vs " << y;
    }
  }
  std::printf("study example room, cie:12 via sky --exr 1024: worst sensor error %.5f %%\n", 100.0 * worst);
}

TEST(SkyHdrCli, BadFilesFailWithOneLineNamingTheFile) {
  const auto dir = cli_test::scratch("sky_hdr_bad");
  const fs::path text = dir / "not_an_exr.exr";
  std::ofstream(text) << "this is not an OpenEXR file\n";
  auto write_Y = [&](const std::string& name, int w, int h, float fill, int bad_x = -1, float bad = 0.0f) {
    render::ImageF img(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) img.at(x, y) = fill;
    if (bad_x >= 0) img.at(bad_x, 1) = bad;
    const fs::path p = dir / name;
    apps::write_exr(p, &img, nullptr);
    return p.string();
  };
  const std::string nan_map = write_Y("nan.exr", 64, 32, 100.0f, 5, std::nanf(""));
  const std::string negative = write_Y("negative.exr", 64, 32, 100.0f, 7, -3.0f);
  const std::string black = write_Y("black.exr", 64, 32, 0.0f);
  const std::string ok = write_Y("ok.exr", 64, 32, 100.0f);
  write_alpha_only_exr(dir / "alpha.exr", 16, 8);
  render::ImageF illum(64, 32);
  apps::write_exr(dir / "illuminance.exr", &illum, nullptr, {{"daylight.quantity", "illuminance"}});
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"--sky 'hdr:" + (dir / "missing.exr").string() + "'", "missing.exr: no such file"},
      {"--sky 'hdr:" + text.string() + "'", "not a readable OpenEXR image"},
      {"--sky 'hdr:" + (dir / "alpha.exr").string() + "'", "neither a Y channel nor R, G, B channels"},
      {"--sky 'hdr:" + nan_map + "'", "pixel (5, 1) luminance = nan"},
      {"--sky 'hdr:" + negative + "'", "pixel (7, 1) luminance = -3"},
      {"--sky 'hdr:" + black + "'", "black"},
      {"--sky 'hdr:" + ok + "' --hdr-projection fisheye", "must be square"},
      {"--sky 'hdr:" + ok + "' --hdr-projection cubemap", "--hdr-projection = 'cubemap'"},
      {"--sky 'hdr:" + ok + "' --hdr-north-deg 400", "--hdr-north-deg = 400"},
      {"--sky 'hdr:" + ok + "' --zenith-model karayel", "--zenith-model does not apply"},
      {"--sky 'hdr:" + ok + "' --diffuse-illuminance 1000 --hdr-horizontal-illuminance 2000", "give only one of"},
      {"--sky 'hdr:" + ok + "' --hdr-horizontal-illuminance -5", "--hdr-horizontal-illuminance = -5"},
      {"--sky 'hdr:" + ok + "' --sun-illuminance 50000", "needs the sun's direction"},
      {"--sky 'hdr:" + (dir / "illuminance.exr").string() + "'", "daylight.quantity = 'illuminance'"},
      {"--sky cie:12 --sun-altitude 30 --sun-azimuth 180 --hdr-north-deg 10", "only for --sky hdr:"},
      {"--sky hdr:", "needs a file name"},
  };
  for (const auto& c : cases) {
    const auto r = run_daylight("sky " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}
