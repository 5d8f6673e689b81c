// `--sky perez` with --dni/--dhi/--dew-point (apps/common sky options): `daylight sky` prints the Perez
// conditions and illuminances; a study on an unobstructed grid gets E = the Perez diffuse illuminance;
// bad values give one line naming the option and its range, exit 2.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/csv.hpp"
#include "daylight/conventions.hpp"
#include "daylight/perez.hpp"
#include "daylight/sky.hpp"
#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using cli_test::run_daylight;

namespace {
constexpr double kPrinted = 1e-9;  // %.10g printing, relative
}

TEST(SkyPerezCli, SkyPrintsThePerezIlluminances) {
  const auto r = run_daylight("sky --sky perez --sun-altitude 40 --sun-azimuth 180 --dni 600 --dhi 120 --illuminance "
                              "--format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sky_model"].get<std::string>(), "perez");
  // The library's own numbers for the same hour (day 0: E0 from 1 AU, the distance of a sun given as angles).
  dl::PerezInput in;
  in.direct_normal_irradiance_W_m2 = 600.0;
  in.diffuse_horizontal_irradiance_W_m2 = 120.0;
  const dl::PerezConditions c = dl::perez_conditions(in, dl::deg_to_rad(40.0), 1.0);
  EXPECT_EQ(j["perez_clearness_bin"].get<int>(), c.bin);
  EXPECT_NEAR(j["perez_clearness"].get<double>(), c.clearness, kPrinted * c.clearness);
  EXPECT_NEAR(j["perez_brightness"].get<double>(), c.brightness, kPrinted * c.brightness);
  EXPECT_NEAR(j["perez_dew_point_c"].get<double>(), dl::kPerezDefaultDewPointC, 0.0);
  const double Edh = c.diffuse_horizontal_illuminance_lx, Ebn = c.direct_normal_illuminance_lx;
  EXPECT_NEAR(j["diffuse_horizontal_illuminance_lx"].get<double>(), Edh, kPrinted * Edh);
  EXPECT_NEAR(j["perez_diffuse_horizontal_illuminance_lx"].get<double>(), Edh, kPrinted * Edh);
  EXPECT_NEAR(j["sun_normal_illuminance_lx"].get<double>(), Ebn, kPrinted * Ebn);
  EXPECT_NEAR(j["direct_horizontal_illuminance_lx"].get<double>(), Ebn * std::sin(dl::deg_to_rad(40.0)), kPrinted * Ebn);
  EXPECT_NEAR(j["global_horizontal_illuminance_lx"].get<double>(), Edh + Ebn * std::sin(dl::deg_to_rad(40.0)),
              kPrinted * (Edh + Ebn));
  EXPECT_TRUE(j["has_sun"].get<bool>());
  EXPECT_EQ(j["perez_distribution_guards"].get<std::string>(), "none");
  EXPECT_EQ(j["perez_coefficients"].size(), 5u);
  // The text form of the brief's command.
  const auto t = run_daylight("sky --sky perez --sun-altitude 40 --sun-azimuth 180 --dni 600 --dhi 120 --illuminance");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("perez_diffuse_horizontal_illuminance_lx"), std::string::npos);
  EXPECT_NE(t.out.find("vertical_south_illuminance_lx"), std::string::npos);
}

TEST(SkyPerezCli, DewPointAndTimeEnterTheModel) {
  const auto a = run_daylight("sky --sky perez --sun-altitude 30 --sun-azimuth 180 --dni 500 --dhi 150 --dew-point -5 "
                              "--format json");
  const auto b = run_daylight("sky --sky perez --sun-altitude 30 --sun-azimuth 180 --dni 500 --dhi 150 --dew-point 20 "
                              "--format json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_NEAR(ja["perez_precipitable_water_cm"].get<double>(), std::exp(0.07 * -5.0 - 0.075), 1e-9);
  EXPECT_NE(ja["perez_diffuse_efficacy_lm_w"].get<double>(), jb["perez_diffuse_efficacy_lm_w"].get<double>());
  // Place and time: E0 from the solar position's Earth–sun distance (early January: ≈ 1.034).
  const auto c = run_daylight("sky --sky perez --lat 41.98 --lon -87.92 --time 2024-01-05T12:30:00-06:00 --dni 700 "
                              "--dhi 60 --format json");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto jc = nlohmann::json::parse(c.out);
  EXPECT_NEAR(jc["perez_eccentricity_factor"].get<double>(), 1.034, 0.001);
}

TEST(SkyPerezCli, StudyOnAnOpenGridGetsThePerezIlluminances) {
  const auto dir = cli_test::scratch("study_perez");
  const fs::path obj = dir / "open.obj";
  std::ofstream(obj) << "v -1 -1 -50\nv 1 -1 -50\nv 0 1 -50\nf 1 2 3\n";  // far below every sensor
  const std::string sky = "--lat 41.98 --lon -87.92 --time 2024-06-21T12:30:00-06:00 --sky perez --dni 750 --dhi 110 "
                          "--dew-point 15";
  // 16 bands: the study's sky illuminance comes from the SH-projected sky (study.hpp), whose truncation
  // error for this circumsolar peak is 3.5 % at the default 3 bands.
  const auto r = run_daylight("study --quiet --scene '" + obj.string() + "' --grid-rect 0,0,1,1 --grid-height 0 "
                              "--grid-spacing 1 --bands 16 " + sky + " --out '" + dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = run_daylight("sky " + sky + " --illuminance --format json");
  ASSERT_EQ(s.status, 0) << s.err;
  const auto js = nlohmann::json::parse(s.out);
  const double Dv = js["diffuse_horizontal_illuminance_lx"].get<double>();
  const double Esun = js["direct_horizontal_illuminance_lx"].get<double>();
  EXPECT_NEAR(Dv, js["perez_diffuse_horizontal_illuminance_lx"].get<double>(), kPrinted * Dv);
  // The study's sky for that time is the same Perez sky.
  const auto summary = nlohmann::json::parse(cli_test::slurp(dir / "summary.json"));
  EXPECT_EQ(summary["sky"]["model"].get<std::string>(), "perez");
  EXPECT_NEAR(summary["times"][0]["diffuse_horizontal_illuminance_lx"].get<double>(), Dv, kPrinted * Dv);
  std::ifstream in(dir / "sensors.csv");
  std::string first;
  std::getline(in, first);
  const auto csv = apps::parse_csv(in, "sensors.csv");
  ASSERT_GE(csv.rows.size(), 1u);
  const double E_sky = apps::parse_double(csv.rows[0][csv.require_column("sky_lx", "sensors.csv")], "sky_lx");
  const double E_sun = apps::parse_double(csv.rows[0][csv.require_column("sun_direct_lx", "sensors.csv")], "sun");
  EXPECT_NEAR(E_sky, Dv, 2e-3 * Dv);   // 16-band SH of the sky with the exact horizon-clipped transfer
  EXPECT_NEAR(E_sun, Esun, 1e-6 * Esun + 1e-3);  // exact visibility of an unobstructed sun
}

TEST(SkyPerezCli, BadValuesGiveOneLineAndExit2) {
  struct Case { std::string args, needle; } cases[] = {
      {"--sky perez --sun-altitude 40 --sun-azimuth 180 --dni 600", "--sky perez needs --dni W/m2 and --dhi W/m2"},
      {"--sky perez --sun-altitude 40 --sun-azimuth 180 --dhi 100", "--dni"},
      {"--sky perez --sun-altitude 40 --sun-azimuth 180 --dni 1600 --dhi 100", "--dni = 1600 W/m2 is out of range [0, 1500] W/m2"},
      {"--sky perez --sun-altitude 40 --sun-azimuth 180 --dni 600 --dhi -3", "--dhi = -3 W/m2 is out of range [0, 1500] W/m2"},
      {"--sky perez --sun-altitude 40 --sun-azimuth 180 --dni 600 --dhi 100 --dew-point 99.9",
       "--dew-point = 99.9 degC is out of range [-90, 40] degC"},
      {"--sky cie:12 --sun-altitude 40 --sun-azimuth 180 --dni 600", "--dni is only for --sky perez"},
      {"--sky cie-overcast --sun-altitude 40 --sun-azimuth 180 --dew-point 5", "--dew-point is only for --sky perez"},
  };
  for (const auto& c : cases) {
    const auto r = run_daylight("sky " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  // The help shows the options with unit and range.
  const auto h = run_daylight("sky --help");
  for (const char* s : {"--dni", "--dhi", "--dew-point", "[0, 1500]", "[−90, 40]"}) EXPECT_NE(h.out.find(s), std::string::npos) << s;
}
