// `daylight annual` end to end on a short year (the 21st of every month from the Chicago TMY3 file, as a
// CSV weather file, so the test stays light): the outputs' form (the hourly matrix readable from its JSON
// header, the per-sensor CSV, hours.csv, summary.json, the pictures), metrics consistent between files, an
// open-sky case checked against the skies themselves, and bad input (one line, exit status 2, nothing
// written). The full-year README example runs in annual_example_slow_test.cpp.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/annual_io.hpp"
#include "apps/csv.hpp"
#include "apps/image_io.hpp"
#include "apps/weather.hpp"
#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {

const std::string kRefs = DAYLIGHT_REFERENCES_DIR;
const std::string kScenes = kRefs + "/scenes";

apps::CsvTable read_output_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("# daylight annual", 0), 0u) << first;
  return apps::parse_csv(in, p.string());
}

// The 21st of every month of the Chicago file as a CSV weather file (288 records), dated 2026 (a TMY file
// takes each month from another year; the CSV format wants increasing times).
fs::path short_year(const fs::path& dir) {
  const auto w = apps::read_epw(kRefs + "/weather/chicago_ohare_tmy3.epw");
  const fs::path p = dir / "chicago_21st.csv";
  std::ofstream f(p);
  f << "time,dni_w_m2,dhi_w_m2,dew_point_c\n";
  for (const auto& r : w.records)
    if (r.time.day == 21)
      f << "2026" << r.time_iso8601.substr(4) << "," << r.direct_normal_irradiance_W_m2 << "," << r.diffuse_horizontal_irradiance_W_m2 << ","
        << r.dew_point_c << "\n";
  return p;
}

const std::string kChicago = "--lat 41.98 --lon -87.92 --elevation 201 ";
const std::string kLight = "--sky-patch-rays 256 --bounce-rays 64 --bounces 2 --max-edge 1 ";

}  // namespace

TEST(AnnualCli, ShortYearWritesEveryOutputConsistently) {
  const auto dir = cli_test::scratch("annual_short");
  const auto weather = short_year(dir);
  const auto out = dir / "out";
  const auto r = run_daylight("annual --quiet --scene '" + kScenes + "/sidelit_room.obj' --sensors '" + kScenes +
                              "/sidelit_room_sensors.csv' --weather '" + weather.string() + "' " + kChicago + kLight +
                              "--blinds-transmittance 0.05 --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sDA300/50%"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ASE1000,250"), std::string::npos) << r.out;
  for (const char* f : {"summary.json", "sensors.csv", "hours.csv", "illuminance.bin", "da.png", "ase.png", "temporal.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  // The matrix: header names shape, units and rows; data = rows × sensors float32.
  const auto m = apps::read_hourly_matrix(out / "illuminance.bin");
  EXPECT_EQ(m.rows, 288u);
  EXPECT_EQ(m.columns, 96u);
  EXPECT_EQ(m.header["units"], "lx");
  EXPECT_EQ(m.header["dtype"], "<f4");
  EXPECT_EQ(m.header["header_bytes"].get<std::size_t>() % 64, 0u);
  EXPECT_EQ(m.header["rows"]["count"], 288);

  // hours.csv: one row per record; the matrix's night rows are 0, its daylit rows positive somewhere.
  const auto hours = read_output_csv(out / "hours.csv");
  ASSERT_EQ(hours.rows.size(), 288u);
  const auto dhi = hours.require_column("dhi_w_m2", "hours.csv");
  const auto occ = hours.require_column("occupied", "hours.csv");
  std::size_t occupied = 0;
  for (std::size_t h = 0; h < 288; ++h) {
    occupied += hours.rows[h][occ] == "1" ? 1 : 0;
    const double max_e = *std::max_element(m.values.begin() + static_cast<std::ptrdiff_t>(h * 96),
                                           m.values.begin() + static_cast<std::ptrdiff_t>((h + 1) * 96));
    const bool dark = apps::parse_double(hours.rows[h][dhi], "dhi") == 0.0 &&
                      apps::parse_double(hours.rows[h][hours.require_column("dni_w_m2", "")], "dni") == 0.0;
    if (dark) {
      EXPECT_EQ(max_e, 0.0f) << h;
    }
  }
  EXPECT_EQ(occupied, 12u * 10u);  // 08:00–18:00 on 12 days

  // DA recomputed from the matrix equals sensors.csv; sDA in summary.json equals the share with DA ≥ 50 %.
  const auto sensors = read_output_csv(out / "sensors.csv");
  ASSERT_EQ(sensors.rows.size(), 96u);
  const auto da = sensors.require_column("da_300lx_pct", "sensors.csv");
  std::size_t at_50 = 0;
  for (std::size_t i = 0; i < 96; ++i) {
    std::size_t k = 0;
    for (std::size_t h = 0; h < 288; ++h)
      if (hours.rows[h][occ] == "1" && m.values[h * 96 + i] >= 300.0f) ++k;
    EXPECT_NEAR(apps::parse_double(sensors.rows[i][da], "da"), 100.0 * static_cast<double>(k) / 120.0, 0.006) << i;
    at_50 += 100.0 * static_cast<double>(k) / 120.0 >= 50.0 ? 1 : 0;
  }
  const auto summary = nlohmann::json::parse(cli_test::slurp(out / "summary.json"));
  const auto& metrics = summary["metrics"];
  EXPECT_NEAR(metrics["sda_300_50"]["value_pct"].get<double>(), 100.0 * static_cast<double>(at_50) / 96.0, 1e-9);
  EXPECT_TRUE(metrics["sda_lm83_blinds"].contains("value_pct"));
  EXPECT_LE(metrics["sda_lm83_blinds"]["value_pct"].get<double>(), metrics["sda_300_50"]["value_pct"].get<double>());
  EXPECT_TRUE(metrics["en17037"].is_string());  // 288 hours < 4380 daylight hours
  EXPECT_TRUE(metrics["leed"].contains("v4_1_points"));
  EXPECT_EQ(summary["schedule"]["occupied_hours"], 120);
  EXPECT_TRUE(summary["timings"].contains("sky_projection_cpu_s"));
  // The south-facing room gets winter sun: some sensor has direct-sun hours.
  const auto ds = sensors.require_column("direct_sun_hours_1000lx", "sensors.csv");
  double max_ds = 0.0;
  for (const auto& row : sensors.rows) max_ds = std::max(max_ds, apps::parse_double(row[ds], "ds"));
  EXPECT_GT(max_ds, 0.0);
  const auto plan = apps::read_png(out / "da.png");
  EXPECT_GT(plan.width(), 400);
  const auto tmap = apps::read_png(out / "temporal.png");
  EXPECT_GT(tmap.width(), 732);  // 366 days × 2 px + axes + legend
}

TEST(AnnualCli, OpenSensorsSeeTheUnobstructedSky) {
  // Nothing above the sensors: every hour's illuminance is D_v + E_vn sin h of hours.csv (patch quadrature).
  const auto dir = cli_test::scratch("annual_open");
  const auto weather = short_year(dir);
  const fs::path obj = dir / "open.obj";
  std::ofstream(obj) << "v -1 -1 -50\nv 1 -1 -50\nv 0 1 -50\nf 1 2 3\n";
  const auto out = dir / "out";
  const auto r = run_daylight("annual --quiet --scene '" + obj.string() + "' --grid-rect 0,0,1,1 --grid-height 0 "
                              "--grid-spacing 1 --weather '" + weather.string() + "' " + kChicago + "--out '" +
                              out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = apps::read_hourly_matrix(out / "illuminance.bin");
  const auto hours = read_output_csv(out / "hours.csv");
  ASSERT_EQ(m.columns, 1u);
  const auto dv = hours.require_column("diffuse_horizontal_lx", "");
  const auto evn = hours.require_column("sun_normal_lx", "");
  const auto alt = hours.require_column("sun_altitude_deg", "");
  int checked = 0;
  for (std::size_t h = 0; h < m.rows; ++h) {
    const auto& row = hours.rows[h];
    if (row[alt].empty()) continue;
    const double a = apps::parse_double(row[alt], "alt") * M_PI / 180.0;
    const double e = apps::parse_double(row[dv], "dv") + apps::parse_double(row[evn], "evn") * std::max(0.0, std::sin(a));
    EXPECT_NEAR(m.values[h], e, 2e-3 * e + 0.1) << row[1];
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(AnnualCli, BadInputFailsWithOneLineAndWritesNothing) {
  const auto dir = cli_test::scratch("annual_bad");
  const auto weather = short_year(dir);
  const fs::path bad_schedule = dir / "schedule.csv";
  {
    std::ofstream f(bad_schedule);
    f << "occupied\n";
    for (int k = 0; k < 288; ++k) f << (k == 5 ? "yes" : "1") << "\n";
  }
  const fs::path bad_weather = dir / "bad.csv";
  std::ofstream(bad_weather) << "time,dni_w_m2,dhi_w_m2\n2026-01-01T12:30:00-06:00,2000,100\n";
  const std::string base = "annual --quiet --scene '" + kScenes + "/sidelit_room.obj' --sensors '" + kScenes +
                           "/sidelit_room_sensors.csv' --out '" + (dir / "out").string() + "' ";
  const std::string w = "--weather '" + weather.string() + "' " + kChicago;
  struct Case { std::string args, needle; } cases[] = {
      {w + "--occupancy 8-18", "--occupancy"},
      {w + "--occupancy 18:00-08:00", "--occupancy"},
      {w + "--occupancy '" + bad_schedule.string() + "'", "schedule.csv:7: occupied = 'yes'"},
      {w + "--blinds-transmittance 2", "--blinds-transmittance"},
      {w + "--sun-bounce sometimes", "--sun-bounce"},
      {w + "--da-threshold 0", "--da-threshold"},
      {w + "--bands 0", "--bands"},
      {"--weather '" + weather.string() + "'", "--lat"},
      {"--weather '" + (dir / "nope.epw").string() + "'", "nope.epw"},
      {"--weather '" + bad_weather.string() + "' " + kChicago, "2000"},
      {kChicago, "--weather"},
      {w + "--aperture-group glass_south", "needs --blinds-transmittance"},
  };
  // Aperture groups name glass materials of the scene (the corner room has glass_south and glass_east).
  const std::string corner = "annual --quiet --scene '" + kScenes + "/corner_room_two_windows.obj' --sensors '" + kScenes +
                             "/sidelit_room_sensors.csv' --out '" + (dir / "out").string() + "' " + w +
                             "--blinds-transmittance 0.2 ";
  struct CornerCase { std::string args, needle; } corner_cases[] = {
      {"--aperture-group glass_north", "no glass material named 'glass_north' (glass materials: glass_south, glass_east)"},
      {"--aperture-group wall", "no glass material named 'wall'"},
      {"--aperture-group glass_south,", "no glass material named ''"},
      {"--aperture-group glass_south --aperture-group glass_east,glass_south", "already in aperture group 'glass_south'"},
  };
  for (const auto& c : corner_cases) {
    const auto r = run_daylight(corner + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
  for (const auto& c : cases) {
    const auto r = run_daylight(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
}

// Two aperture groups (IES LM-83 window groups) on the corner room: each is operated by its own direct
// sun; the summary lists them, hours.csv names the closed ones, and illuminance_blinds.bin holds the
// hourly values with the blinds as operated — never above the scene as given, and equal to it in every
// hour with the blinds open.
TEST(AnnualCli, ApertureGroupsAreOperatedApartAndWritten) {
  const auto dir = cli_test::scratch("annual_groups");
  const auto weather = short_year(dir);
  const auto out = dir / "out";
  const auto r = run_daylight("annual --quiet --scene '" + kScenes + "/corner_room_two_windows.obj' --sensors '" +
                              kScenes + "/sidelit_room_sensors.csv' --weather '" + weather.string() + "' " + kChicago +
                              kLight + "--blinds-transmittance 0.2 --aperture-group glass_south "
                              "--aperture-group glass_east --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream sf(out / "summary.json");
  const auto summary = nlohmann::json::parse(sf);
  const auto& blinds = summary["metrics"]["sda_lm83_blinds"];
  ASSERT_TRUE(blinds.contains("aperture_groups")) << blinds.dump(1);
  ASSERT_EQ(blinds["aperture_groups"].size(), 2u);
  EXPECT_EQ(blinds["aperture_groups"][0]["name"], "glass_south");
  EXPECT_EQ(blinds["aperture_groups"][1]["name"], "glass_east");
  std::size_t closed_any = 0;
  for (const auto& g : blinds["aperture_groups"]) {
    EXPECT_GT(g["occupied_hours_closed"].get<std::size_t>(), 0u) << g.dump();  // both facades get sun on the 21sts
    EXPECT_TRUE(g["closed_state_simulated"].get<bool>());
    closed_any = std::max(closed_any, g["occupied_hours_closed"].get<std::size_t>());
  }
  EXPECT_GE(blinds["occupied_hours_closed"].get<std::size_t>(), closed_any);
  const auto open = apps::read_hourly_matrix(out / "illuminance.bin");
  const auto shut = apps::read_hourly_matrix(out / "illuminance_blinds.bin");
  ASSERT_EQ(open.values.size(), shut.values.size());
  const auto hours = read_output_csv(out / "hours.csv");
  const std::size_t n = open.columns;
  const std::size_t closed_col = hours.require_column("blinds_closed_groups", "hours.csv");
  std::size_t south = 0, east = 0, both = 0;
  for (std::size_t h = 0; h < open.rows; ++h) {
    const std::string names = hours.rows[h][closed_col];
    south += names.find("glass_south") != std::string::npos;
    east += names.find("glass_east") != std::string::npos;
    both += names == "glass_south;glass_east";
    double sum_open = 0.0, sum_shut = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const float a = open.values[h * n + i], b = shut.values[h * n + i];
      if (names.empty()) {
        EXPECT_EQ(a, b) << "hour " << h;
      }
      EXPECT_LE(b, a * (1.0f + 1e-5f) + 1e-3f) << "hour " << h << " sensor " << i;
      sum_open += static_cast<double>(a);
      sum_shut += static_cast<double>(b);
    }
    if (!names.empty()) {
      EXPECT_LT(sum_shut, sum_open) << "hour " << h;
    }
  }
  EXPECT_GT(south, 0u);
  EXPECT_GT(east, 0u);
  EXPECT_LT(both, std::max(south, east));  // operated apart: not always together
}
