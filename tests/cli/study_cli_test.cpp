// `daylight study` end to end: the README's main job (--example), an unobstructed analytic case
// (DF = 100 % and E = Dv under the CIE overcast sky), the outputs' form, and bad input (message, exit
// status, no output files).

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/csv.hpp"
#include "apps/image_io.hpp"
#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {

const std::string kScenes = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes";
constexpr double kDfTol_pct = 1e-6;      // open sensors get the exact unshadowed transfer (no noise)
constexpr double kIlluminanceRelTol = 1e-6;

apps::CsvTable read_sensors_output(const fs::path& p) {
  std::ifstream in(p);
  std::string first;
  std::getline(in, first);  // the "# daylight study ..." provenance line
  EXPECT_EQ(first.rfind("# daylight study", 0), 0u) << first;
  return apps::parse_csv(in, p.string());
}

// A scene whose only triangle lies far below the sensors: nothing above any sensor's horizon.
fs::path open_scene(const fs::path& dir) {
  const fs::path obj = dir / "open.obj";
  std::ofstream(obj) << "v -1 -1 -50\nv 1 -1 -50\nv 0 1 -50\nf 1 2 3\n";
  return obj;
}

}  // namespace

TEST(StudyCli, ReadmeMainJobRunsTheBundledExample) {
  const auto out = cli_test::scratch("study_example");
  const auto r = run_daylight("study --example --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("daylight factor: mean"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("EN 17037 minimum"), std::string::npos) << r.out;
  for (const char* f : {"sensors.csv", "summary.json", "plan.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;

  const auto summary = nlohmann::json::parse(cli_test::slurp(out / "summary.json"));
  EXPECT_EQ(summary["sensors"]["count"], 96);
  EXPECT_EQ(summary["times"].size(), 9u);  // 08:00 … 16:00 hourly
  const double mean_df = summary["daylight_factor"]["mean"];
  // A 2 m × 1.5 m unglazed opening in a 4 × 6 m room: the mean DF lies between 1 % and 15 %.
  EXPECT_GT(mean_df, 1.0);
  EXPECT_LT(mean_df, 15.0);
  EXPECT_LE(summary["daylight_factor"]["min"].get<double>(), summary["daylight_factor"]["median"].get<double>());
  EXPECT_EQ(summary["en17037"]["levels"].size(), 3u);
  EXPECT_TRUE(summary["timings"].contains("study_cpu_s"));
  // The bounce pass reports the vertex sides it computed and those it left out below the side importance.
  const auto& bounce = summary["transfer_stats"]["bounce"];
  EXPECT_GT(bounce["vertex_sides"].get<std::size_t>(), 0u);
  EXPECT_TRUE(bounce.contains("vertex_sides_below_importance"));
  EXPECT_LE(bounce["dropped_side_importance"].get<double>(), summary["settings"]["side_importance"].get<double>());

  const auto csv = read_sensors_output(out / "sensors.csv");
  EXPECT_EQ(csv.rows.size(), 96u * 9u);
  const auto df = csv.require_column("daylight_factor_pct", "sensors.csv");
  const auto total = csv.require_column("total_lx", "sensors.csv");
  for (const auto& row : csv.rows) {
    EXPECT_GT(apps::parse_double(row[df], "df"), 0.0);
    EXPECT_GT(apps::parse_double(row[total], "total"), 0.0);
  }
  const auto plan = apps::read_png(out / "plan.png");
  EXPECT_GT(plan.width(), 400);  // 8 cells of 56 px plus the legend
  EXPECT_GT(plan.height(), 600);
}

TEST(StudyCli, UnobstructedSensorsGetDaylightFactor100AndTheSkyIlluminance) {
  const auto dir = cli_test::scratch("study_open");
  const auto obj = open_scene(dir);
  const auto r = run_daylight("study --quiet '" + obj.string() + "' --grid-rect 0,0,2,2 --grid-height 0 "
                              "--grid-spacing 1 --lat 48.1 --lon 11.6 --time 2026-06-21T12:00:00+02:00 "
                              "--sky cie-overcast --zenith-luminance 10000 --out '" + dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto csv = read_sensors_output(dir / "sensors.csv");
  ASSERT_EQ(csv.rows.size(), 4u);
  // CIE overcast: Dv = (7π/9)·Lz [Moon & Spencer 1942]; the ground is below every sensor's horizon.
  const double Dv = 7.0 * M_PI / 9.0 * 10000.0;
  for (const auto& row : csv.rows) {
    EXPECT_NEAR(apps::parse_double(row[csv.require_column("daylight_factor_pct", "")], "df"), 100.0, kDfTol_pct);
    EXPECT_NEAR(apps::parse_double(row[csv.require_column("total_lx", "")], "E"), Dv, kIlluminanceRelTol * Dv + 1e-3);
    EXPECT_NEAR(apps::parse_double(row[csv.require_column("ground_lx", "")], "Eg"), 0.0, 1e-3);
  }
  const auto summary = nlohmann::json::parse(cli_test::slurp(dir / "summary.json"));
  EXPECT_NEAR(summary["daylight_factor"]["uniformity_min_over_mean"].get<double>(), 1.0, 1e-9);
  for (const auto& l : summary["en17037"].value("levels", nlohmann::json::array())) EXPECT_TRUE(l["pass"].get<bool>());
}

TEST(StudyCli, SunnySkyGivesSunExposureAndNoDaylightFactor) {
  const auto dir = cli_test::scratch("study_sun");
  const auto obj = open_scene(dir);
  const auto r = run_daylight("study --quiet '" + obj.string() + "' --grid-rect 0,0,1,1 --grid-height 0 "
                              "--grid-spacing 1 --lat 48.1 --lon 11.6 --from 2026-06-21T10:00:00+02:00 "
                              "--to 2026-06-21T14:00:00+02:00 --step 1h --sky cie:12 --out '" + dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(cli_test::slurp(dir / "summary.json"));
  EXPECT_TRUE(summary["daylight_factor"].is_string());  // not defined under a sunny sky
  // Trapezoidal weights 0.5, 1, 1, 1, 0.5 h with the sun visible all the time: 4 h.
  EXPECT_NEAR(summary["sun_exposure"]["hours_per_sensor"][0].get<double>(), 4.0, 1e-9);
  const auto csv = read_sensors_output(dir / "sensors.csv");
  const auto sun = csv.require_column("sun_direct_lx", "");
  for (const auto& row : csv.rows) EXPECT_GT(apps::parse_double(row[sun], "sun"), 10000.0);
}

TEST(StudyCli, BadInputFailsWithOneLineAndWritesNothing) {
  const auto dir = cli_test::scratch("study_bad");
  const std::string base = "study --quiet '" + kScenes + "/sidelit_room.obj' --sensors '" + kScenes +
                           "/sidelit_room_sensors.csv' --out '" + (dir / "out").string() + "' ";
  struct Case { std::string args, needle; } cases[] = {
      {"--lat 91 --lon 0 --time 2026-03-20T12:00:00Z", "91"},
      {"--lat 51 --lon 0 --time 2026-13-20T12:00:00Z", "2026-13-20"},
      {"--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --sky cie:16", "cie:16"},
      {"--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --bands 0", "--bands"},
      {"--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --side-importance 2", "--side-importance"},
      {"--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --sun-bounce-lit-samples -1", "--sun-bounce-lit-samples"},
      {"--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --sun-bounce-lit-samples 70000", "65536"},
      {"--lat 51 --lon 0", "time"},
  };
  for (const auto& c : cases) {
    const auto r = run_daylight(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
  const auto missing = run_daylight("study --quiet --scene '" + (dir / "nope.obj").string() + "' --grid-rect 0,0,1,1 "
                                    "--lat 51 --lon 0 --time 2026-03-20T12:00:00Z --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_NE(missing.err.find("nope.obj"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

namespace {

// The example room with every other wall quad's winding reversed (OBJ without normals: the normals follow
// the winding, so those walls face out of the room), as exported models often are.
fs::path flipped_room(const fs::path& dir) {
  std::ifstream in(kScenes + "/sidelit_room.obj");
  std::ofstream out(dir / "flipped.obj");
  std::string line;
  int faces = 0;
  while (std::getline(in, line)) {
    if (line.rfind("mtllib", 0) == 0) line = "mtllib " + kScenes + "/sidelit_room.mtl";
    if (line.rfind("f ", 0) == 0 && faces++ % 2 == 0) {
      std::istringstream s(line.substr(2));
      std::vector<std::string> idx;
      for (std::string t; s >> t;) idx.push_back(t);
      line = "f";
      for (auto it = idx.rbegin(); it != idx.rend(); ++it) line += " " + *it;
    }
    out << line << "\n";
  }
  return dir / "flipped.obj";
}

std::vector<double> study_df(const fs::path& obj, const fs::path& out, const std::string& extra) {
  const auto r = run_daylight("study --quiet '" + obj.string() + "' --up z --sensors '" + kScenes +
                              "/sidelit_room_sensors.csv' --lat 51.4769 --lon 0 --time 2026-03-20T12:00:00Z " + extra +
                              " --out '" + out.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  const auto csv = read_sensors_output(out / "sensors.csv");
  std::vector<double> df;
  for (const auto& row : csv.rows) df.push_back(apps::parse_double(row[csv.require_column("daylight_factor_pct", "")], "df"));
  return df;
}

}  // namespace

TEST(StudyCli, InconsistentNormalsGiveTheSameDaylightFactorByDefault) {
  // Two-sided surfaces (the default, --sides two): half the walls, ceiling or floor of the room flipped give
  // the DF of the consistent room within the Monte-Carlo noise of the bounce (the flipped surfaces' back
  // sides have their own rays; measured: mean |ΔDF|/DF 0.30 %, mean DF −0.01 %). One-sided (--sides one)
  // the flipped surfaces reflect nothing and the mean DF drops by 11.5 % — the test can fail.
  const auto dir = cli_test::scratch("study_flipped");
  const fs::path flipped = flipped_room(dir);
  const auto ref = study_df(kScenes + "/sidelit_room.obj", dir / "consistent", "");
  const auto two = study_df(flipped, dir / "two", "");
  const auto one = study_df(flipped, dir / "one", "--sides one");
  ASSERT_EQ(ref.size(), 96u);
  ASSERT_EQ(two.size(), ref.size());
  ASSERT_EQ(one.size(), ref.size());
  double mean_abs = 0.0, sum_ref = 0.0, sum_two = 0.0, sum_one = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    mean_abs += std::abs(two[i] - ref[i]) / ref[i] / static_cast<double>(ref.size());
    sum_ref += ref[i];
    sum_two += two[i];
    sum_one += one[i];
  }
  std::printf("flipped room, two-sided: mean |ΔDF|/DF %.2f %%, mean DF %+.2f %%; one-sided: mean DF %+.1f %%\n",
              100.0 * mean_abs, 100.0 * (sum_two / sum_ref - 1.0), 100.0 * (sum_one / sum_ref - 1.0));
  EXPECT_LT(mean_abs, 0.015);
  EXPECT_NEAR(sum_two / sum_ref, 1.0, 0.005);
  EXPECT_LT(sum_one / sum_ref, 0.95);
}
