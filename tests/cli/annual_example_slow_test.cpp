// The README's annual example, a full year: `daylight annual` on the bundled side-lit room with the Chicago
// TMY3 file (references/weather). Slow (a few thousand Perez skies projected); its CPU time is a
// benchmark's business (tests/bench/annual_bench.cpp), not this test's.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/annual_io.hpp"
#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;

TEST(AnnualExample, ReadmeAnnualExampleRunsAFullYear) {
  const auto out = cli_test::scratch("annual_example");
  const std::string refs = DAYLIGHT_REFERENCES_DIR;
  const auto r = cli_test::run_daylight("annual --quiet --scene '" + refs + "/scenes/sidelit_room.obj' --sensors '" + refs +
                                        "/scenes/sidelit_room_sensors.csv' --weather '" + refs +
                                        "/weather/chicago_ohare_tmy3.epw' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("EN 17037 minimum"), std::string::npos) << r.out;
  const auto s = nlohmann::json::parse(cli_test::slurp(out / "summary.json"));
  EXPECT_EQ(s["weather"]["records"], 8760);
  EXPECT_EQ(s["schedule"]["occupied_hours"], 3650);  // IES LM-83: 10 h × 365
  const auto& m = s["metrics"];
  EXPECT_EQ(m["en17037"]["daylight_hours"]["count"], 4380);
  EXPECT_EQ(m["en17037"]["levels"].size(), 3u);
  // EN 17037's median diffuse illuminance of the Chicago file: 15 900 lx from the file's own column
  // (references/annual.md §2.4); ours from the Perez diffuse efficacy, which differs by a few % there
  // (references/perez_validation.md).
  EXPECT_NEAR(m["en17037"]["daylight_hours"]["median_diffuse_illuminance_lx"].get<double>(), 15900.0, 0.1 * 15900.0);
  const double sda = m["sda_300_50"]["value_pct"], ase = m["ase_1000_250"]["value_pct"];
  EXPECT_GE(sda, 0.0);
  EXPECT_LE(sda, 100.0);
  EXPECT_GT(ase, 0.0);  // a south opening in Chicago: the sun reaches the front of the room
  const auto mat = apps::read_hourly_matrix(out / "illuminance.bin");
  EXPECT_EQ(mat.rows, 8760u);
  EXPECT_EQ(mat.columns, 96u);
  for (const char* f : {"da.png", "ase.png", "temporal.png", "sensors.csv", "hours.csv"}) EXPECT_TRUE(fs::exists(out / f)) << f;
}
