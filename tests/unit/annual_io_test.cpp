// The annual run's files (apps/annual_io.hpp): the hourly matrix round-trips through its JSON header line
// (aligned, little-endian float32), and the occupancy schedule reads a clock range or a CSV, naming the
// file, line and value of bad input.

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "apps/annual_io.hpp"
#include "apps/file_io.hpp"
#include "apps/weather.hpp"
#include "daylight/error.hpp"

namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const auto d = fs::path(DAYLIGHT_BINARY_DIR) / "tests" / "scratch" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

apps::WeatherData two_days() {
  std::stringstream csv;
  csv << "time,dni_w_m2,dhi_w_m2\n";
  for (int d = 1; d <= 2; ++d)
    for (int h = 0; h < 24; ++h) {
      char t[64];
      std::snprintf(t, sizeof t, "2026-01-%02dT%02d:30:00-06:00", d, h);
      csv << t << ",0,0\n";
    }
  return apps::parse_weather_csv(csv, "two_days.csv");
}
}  // namespace

TEST(AnnualIo, HourlyMatrixRoundTripsWithItsHeader) {
  const auto dir = scratch("annual_io_matrix");
  const std::vector<float> v{0.0f, 1.5f, 300.25f, 1e5f, 7.0f, 8.0f};
  nlohmann::ordered_json h;
  h["units"] = "lx";
  apps::write_hourly_matrix(dir / "m.bin", v, 3, 2, h);
  const auto m = apps::read_hourly_matrix(dir / "m.bin");
  EXPECT_EQ(m.rows, 3u);
  EXPECT_EQ(m.columns, 2u);
  EXPECT_EQ(m.values, v);
  EXPECT_EQ(m.header["units"], "lx");
  EXPECT_EQ(m.header["shape"], nlohmann::json::array({3, 2}));
  const std::size_t off = m.header["header_bytes"];
  EXPECT_EQ(off % 64, 0u);
  // The raw bytes after the header are the float32 values in order (little-endian on this machine).
  const std::string raw = apps::read_file(dir / "m.bin");
  ASSERT_EQ(raw.size(), off + v.size() * sizeof(float));
  EXPECT_EQ(raw[off - 1], '\n');
  float x = 0.0f;
  std::memcpy(&x, raw.data() + off + 2 * sizeof(float), sizeof x);
  EXPECT_EQ(x, 300.25f);
  EXPECT_THROW(apps::write_hourly_matrix(dir / "bad.bin", v, 4, 2, {}), dl::InvalidArgument);
  EXPECT_FALSE(fs::exists(dir / "bad.bin"));
}

TEST(AnnualIo, OccupancyFromAClockRangeOrACsv) {
  const auto w = two_days();
  const auto s = apps::occupancy_schedule("08:00-18:00", w);
  std::size_t n = 0;
  for (auto o : s.occupied) n += o;
  EXPECT_EQ(n, 20u);  // 08:30 … 17:30 on two days
  EXPECT_EQ(s.occupied[8], 1);
  EXPECT_EQ(s.occupied[7], 0);
  EXPECT_EQ(s.occupied[18], 0);
  EXPECT_EQ(apps::occupancy_schedule("00:00-24:00", w).occupied, std::vector<std::uint8_t>(48, 1));
  for (const char* bad : {"8-18", "08:00-07:00", "25:00-26:00", "08:00"})
    EXPECT_THROW(apps::occupancy_schedule(bad, w), dl::InvalidArgument) << bad;

  const auto dir = scratch("annual_io_schedule");
  {
    std::ofstream f(dir / "s.csv");
    f << "hour,occupied\n";
    for (int k = 0; k < 48; ++k) f << k << "," << (k % 2) << "\n";
  }
  const auto c = apps::occupancy_schedule((dir / "s.csv").string(), w);
  EXPECT_EQ(c.occupied[1], 1);
  EXPECT_EQ(c.occupied[2], 0);
  {
    std::ofstream f(dir / "bad.csv");
    f << "occupied\n1\n2\n";
  }
  try {
    apps::occupancy_schedule((dir / "bad.csv").string(), w);
    FAIL();
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("2 schedule rows for 48"), std::string::npos) << e.what();
  }
}
