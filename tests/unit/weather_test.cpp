// Weather input (apps/common weather.hpp): the Chicago O'Hare TMY3 EPW in references/weather/ (record
// count, header, spot values, mid-hour instants) and small EPWs written here for the edge cases: a leap
// year (8784 records), polar night at 78° N, missing values, malformed lines (wrong field count,
// non-numeric and out-of-range fields, records out of sequence, bad header); the plain CSV format.

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "apps/weather.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"

using apps::WeatherData;
using apps::WeatherRecord;

namespace {

const std::string kChicago = std::string(DAYLIGHT_REFERENCES_DIR) + "/weather/chicago_ohare_tmy3.epw";

// ---- A synthetic EPW -------------------------------------------------------------------------------
struct Values {
  double dew_point = 5.0, ghi = 0.0, dni = 0.0, dhi = 0.0, egh = 0.0, ebn = 0.0, edh = 0.0, lz = 0.0;
};

std::string header(double lat, double lon, double tz, const std::string& leap, const std::string& period_end) {
  std::ostringstream s;
  s << "LOCATION,Testville,XX,Nowhere,Synthetic,000000," << lat << "," << lon << "," << tz << ",10.0\n"
    << "DESIGN CONDITIONS,0\nTYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\n"
    << "HOLIDAYS/DAYLIGHT SAVINGS," << leap << ",0,0,0\nCOMMENTS 1,synthetic test file\nCOMMENTS 2,\n"
    << "DATA PERIODS,1,1,Data,Sunday, 1/ 1," << period_end << "\n";
  return s.str();
}

std::string record(int year, int month, int day, int hour, const Values& v) {
  std::ostringstream s;
  s << year << "," << month << "," << day << "," << hour << ",0,?9?9?9?9E0?9?9?9?9*9?9?9?9?9?9?9?9?9?9?9*_*9*9*9*9*9,"
    << "10.0," << v.dew_point << ",70,101300,0,0,300," << v.ghi << "," << v.dni << "," << v.dhi << "," << v.egh << ","
    << v.ebn << "," << v.edh << "," << v.lz << ",180,2.0,5,5,20.0,77777,9,999999999,10,0.1,0,88,0.2,0.0,1.0\n";
  return s.str();
}

// A whole year of `year` (8760 or 8784 records), values from `f(month, day, hour)`.
std::string year_file(int year, double lat, double lon, double tz, const std::function<Values(int, int, int)>& f) {
  std::string out = header(lat, lon, tz, dl::is_leap_year(year) ? "Yes" : "No", "12/31");
  for (int m = 1; m <= 12; ++m)
    for (int d = 1; d <= dl::days_in_month(year, m); ++d)
      for (int h = 1; h <= 24; ++h) out += record(year, m, d, h, f(m, d, h));
  return out;
}

WeatherData parse(const std::string& text) {
  std::istringstream in(text);
  return apps::parse_epw(in, "test.epw");
}

// The message of the InvalidArgument `f` throws ("" if none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const dl::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

std::string two_days(const std::function<std::string(int, int, int)>& line_for) {
  std::string out = header(50.0, 8.0, 1.0, "No", " 1/ 2");
  for (int d = 1; d <= 2; ++d)
    for (int h = 1; h <= 24; ++h) out += line_for(1, d, h);
  return out;
}

}  // namespace

TEST(WeatherEpw, ChicagoTmy3HeaderRecordsAndSpotValues) {
  const WeatherData w = apps::read_epw(kChicago);
  EXPECT_EQ(w.format, "epw");
  ASSERT_TRUE(w.location.has_value());
  EXPECT_EQ(w.location->city, "Chicago Ohare Intl Ap");
  EXPECT_EQ(w.location->state, "IL");
  EXPECT_EQ(w.location->country, "USA");
  EXPECT_EQ(w.location->source, "TMY3");
  EXPECT_EQ(w.location->wmo, "725300");
  EXPECT_DOUBLE_EQ(w.location->latitude_deg, 41.98);
  EXPECT_DOUBLE_EQ(w.location->longitude_deg, -87.92);
  EXPECT_DOUBLE_EQ(w.location->time_zone_h, -6.0);
  EXPECT_DOUBLE_EQ(w.location->elevation_m, 201.0);
  EXPECT_EQ(w.utc_offset_min, -360);
  EXPECT_FALSE(w.leap_year_observed);
  EXPECT_FALSE(w.has_february_29);
  ASSERT_EQ(w.records.size(), 8760u);
  EXPECT_TRUE(w.missing.empty()) << w.warnings().front();
  // Line 9: the first record, 1986-01-01 hour 1 → 00:30 local standard time.
  const WeatherRecord& first = w.records.front();
  EXPECT_EQ(first.line, 9u);
  EXPECT_EQ(first.time_iso8601, "1986-01-01T00:30:00-06:00");
  EXPECT_EQ(first.epw_hour, 1);
  EXPECT_DOUBLE_EQ(first.dew_point_c, -16.1);
  EXPECT_NEAR(first.jd_ut, dl::julian_day(1986, 1, 1.0) + 6.5 / 24.0, 1e-9);  // 00:30 at UTC−6 = 06:30 UT
  // Line 20: 1986-01-01 hour 12: Td −9.4, GHI 364, DNI 521, DHI 144, 38026 / 50467 / 16854 lx, 2863 cd/m².
  const WeatherRecord& noon = w.records[11];
  EXPECT_EQ(noon.line, 20u);
  EXPECT_EQ(noon.time_iso8601, "1986-01-01T11:30:00-06:00");
  EXPECT_DOUBLE_EQ(noon.dew_point_c, -9.4);
  EXPECT_DOUBLE_EQ(*noon.global_horizontal_irradiance_W_m2, 364.0);
  EXPECT_DOUBLE_EQ(noon.direct_normal_irradiance_W_m2, 521.0);
  EXPECT_DOUBLE_EQ(noon.diffuse_horizontal_irradiance_W_m2, 144.0);
  EXPECT_DOUBLE_EQ(*noon.global_horizontal_illuminance_lx, 38026.0);
  EXPECT_DOUBLE_EQ(*noon.direct_normal_illuminance_lx, 50467.0);
  EXPECT_DOUBLE_EQ(*noon.diffuse_horizontal_illuminance_lx, 16854.0);
  EXPECT_DOUBLE_EQ(*noon.zenith_luminance_cd_m2, 2863.0);
  EXPECT_EQ(noon.day_of_year, 1);
  // Line 4125: 1979-06-21 hour 13 (TMY: June comes from 1979), day 172; a zenith luminance above 9999 is data.
  const WeatherRecord& june = w.records[4116];
  EXPECT_EQ(june.line, 4125u);
  EXPECT_EQ(june.time_iso8601, "1979-06-21T12:30:00-06:00");
  EXPECT_EQ(june.day_of_year, 172);
  EXPECT_DOUBLE_EQ(june.direct_normal_irradiance_W_m2, 734.0);
  EXPECT_DOUBLE_EQ(june.diffuse_horizontal_irradiance_W_m2, 205.0);
  EXPECT_DOUBLE_EQ(*june.zenith_luminance_cd_m2, 13770.0);
  const dl::PerezInput in = june.perez_input();
  EXPECT_EQ(in.day_of_year, 172);
  EXPECT_DOUBLE_EQ(in.dew_point_c, 13.3);
  // The last record: 12/31 hour 24 → 23:30.
  EXPECT_EQ(w.records.back().time_iso8601, "1981-12-31T23:30:00-06:00");
  EXPECT_EQ(w.records.back().line, 8768u);
}

TEST(WeatherEpw, MidHourSunAtChicagoNoon) {
  // The sun of the 1986-01-01 hour-12 record (11:30 LST) is lower than at 12:00 LST and east of south.
  const WeatherData w = apps::read_epw(kChicago);
  const WeatherRecord& r = w.records[11];
  const auto pos = dl::solar_position(dl::Instant::from_jd_ut(r.jd_ut), w.location->location());
  EXPECT_GT(pos.apparent().altitude_rad, dl::deg_to_rad(23.0));
  EXPECT_LT(pos.apparent().altitude_rad, dl::deg_to_rad(25.5));
  EXPECT_LT(pos.apparent().azimuth_rad, dl::kPi);  // before local solar noon (≈ 11:55 LST at 87.92° W)
}

TEST(WeatherEpw, LeapYearHas8784RecordsAndFebruary29) {
  const WeatherData w = parse(year_file(2016, 40.0, -105.0, -7.0, [](int, int, int) { return Values{}; }));
  ASSERT_EQ(w.records.size(), 8784u);
  EXPECT_TRUE(w.leap_year_observed);
  EXPECT_TRUE(w.has_february_29);
  const WeatherRecord& feb29 = w.records[(31 + 28) * 24 + 11];
  EXPECT_EQ(feb29.time_iso8601, "2016-02-29T11:30:00-07:00");
  EXPECT_EQ(feb29.day_of_year, 60);
  EXPECT_EQ(w.records.back().day_of_year, 366);
  EXPECT_EQ(w.records.back().time_iso8601, "2016-12-31T23:30:00-07:00");
  // Feb 29 in a non-leap year is not a date.
  std::string bad = header(40.0, -105.0, -7.0, "No", " 3/ 1");
  for (int m = 1; m <= 3; ++m)
    for (int d = 1; d <= (m == 1 ? 31 : m == 2 ? 29 : 1); ++d)
      for (int h = 1; h <= 24; ++h) bad += record(2017, m, d, h, Values{});
  const std::string e = error_of([&] { parse(bad); });
  EXPECT_NE(e.find("test.epw:"), std::string::npos) << e;
  EXPECT_NE(e.find("field 3 (day) = '29' is not a day of 2017-02"), std::string::npos) << e;
}

TEST(WeatherEpw, PolarNightAt78North) {
  // Longyearbyen-like: 78.2° N, 15.6° E, UTC+1; no light from November to January, some in June.
  const WeatherData w = parse(year_file(2023, 78.2, 15.6, 1.0, [](int m, int, int h) {
    Values v;
    v.dew_point = -15.0;
    if (m >= 4 && m <= 8) { v.dhi = 80.0; v.dni = h >= 6 && h <= 18 ? 150.0 : 0.0; }
    return v;
  }));
  ASSERT_EQ(w.records.size(), 8760u);
  int dark_hours = 0, sun_up_in_december = 0;
  for (const auto& r : w.records) {
    if (r.time.month != 12) continue;
    const auto pos = dl::solar_position(dl::Instant::from_jd_ut(r.jd_ut), w.location->location());
    sun_up_in_december += pos.apparent().altitude_rad > 0.0;
    dl::SkySpec spec;
    spec.model = dl::SkyModelKind::Perez;
    spec.perez = r.perez_input();
    const dl::Sky sky(spec, pos.apparent(), pos.earth_sun_distance_au, pos.angular_radius_rad);
    dark_hours += sky.perez()->dark;
    EXPECT_EQ(sky.horizontal_sky_illuminance_lx(), 0.0);
    EXPECT_FALSE(sky.has_sun());
  }
  EXPECT_EQ(sun_up_in_december, 0);
  EXPECT_EQ(dark_hours, 31 * 24);
  // Midnight sun in June: the hour-1 record (00:30) has the sun up.
  const WeatherRecord& june_night = w.records[(31 + 28 + 31 + 30 + 31 + 20) * 24];
  EXPECT_EQ(june_night.time_iso8601, "2023-06-21T00:30:00+01:00");
  EXPECT_GT(dl::solar_position(dl::Instant::from_jd_ut(june_night.jd_ut), w.location->location()).apparent().altitude_rad,
            0.0);
}

TEST(WeatherEpw, MissingValuesAreCountedFlaggedAndReplaced) {
  // Hours 9–11 of Jan 1 have missing DNI (9999), DHI (9999), dew point (99.9), illuminances (999999),
  // zenith luminance (9999); hour 3 an empty dew point; Jan 2 is complete.
  const WeatherData w = parse(two_days([](int m, int d, int h) {
    Values v;
    v.dew_point = 2.0 + h;
    if (d == 1 && h >= 9 && h <= 11) {
      v.dni = 9999; v.dhi = 9999; v.dew_point = 99.9; v.ghi = 9999; v.egh = 999999; v.ebn = 999999; v.edh = 999999;
      v.lz = 9999;
    }
    std::string line = record(2001, m, d, h, v);
    if (d == 1 && h == 3) {  // blank the dew point field (the 8th)
      std::size_t pos = 0;
      for (int k = 0; k < 7; ++k) pos = line.find(',', pos) + 1;
      line.replace(pos, line.find(',', pos) - pos, "");
    }
    return line;
  }));
  ASSERT_EQ(w.records.size(), 48u);
  const WeatherRecord& r9 = w.records[8];
  EXPECT_EQ(r9.direct_normal_irradiance_W_m2, 0.0);
  EXPECT_EQ(r9.diffuse_horizontal_irradiance_W_m2, 0.0);
  EXPECT_DOUBLE_EQ(r9.dew_point_c, 2.0 + 8);  // held from hour 8
  EXPECT_DOUBLE_EQ(w.records[10].dew_point_c, 2.0 + 8);
  EXPECT_DOUBLE_EQ(w.records[2].dew_point_c, 2.0 + 2);  // hour 3 empty → hour 2's
  EXPECT_FALSE(r9.global_horizontal_irradiance_W_m2.has_value());
  EXPECT_FALSE(r9.diffuse_horizontal_illuminance_lx.has_value());
  EXPECT_FALSE(r9.zenith_luminance_cd_m2.has_value());
  EXPECT_EQ(r9.missing, apps::kMissingDewPoint | apps::kMissingGlobalIrradiance | apps::kMissingDirectIrradiance |
                            apps::kMissingDiffuseIrradiance | apps::kMissingGlobalIlluminance |
                            apps::kMissingDirectIlluminance | apps::kMissingDiffuseIlluminance |
                            apps::kMissingZenithLuminance);
  EXPECT_EQ(w.records[11].missing, 0u);
  ASSERT_EQ(w.missing.size(), 8u);
  EXPECT_EQ(w.missing[0].field, "field 8 (dew point temperature)");
  EXPECT_EQ(w.missing[0].count, 4u);
  EXPECT_EQ(w.missing[0].first_line, 9u + 2);
  EXPECT_EQ(w.missing[2].field, "field 15 (direct normal radiation)");
  EXPECT_EQ(w.missing[2].count, 3u);
  EXPECT_EQ(w.missing[2].first_line, 9u + 8);
  const auto warnings = w.warnings();
  ASSERT_EQ(warnings.size(), 8u);
  EXPECT_EQ(warnings[2], "test.epw: 3 missing values of field 15 (direct normal radiation) (first at line 17), "
                         "replaced by 0 W/m2 (no direct light that hour)");
  // A leading gap takes the first valid dew point; a file without any takes 11 °C.
  const WeatherData lead = parse(two_days([](int m, int d, int h) {
    Values v;
    v.dew_point = (d == 1 && h <= 2) ? 99.9 : -3.0;
    return record(2001, m, d, h, v);
  }));
  EXPECT_DOUBLE_EQ(lead.records[0].dew_point_c, -3.0);
  const WeatherData none = parse(two_days([](int m, int d, int h) {
    Values v;
    v.dew_point = 99.9;
    return record(2001, m, d, h, v);
  }));
  EXPECT_DOUBLE_EQ(none.records[5].dew_point_c, dl::kPerezDefaultDewPointC);
}

TEST(WeatherEpw, MalformedInputNamesFileLineFieldAndValue) {
  const auto with_line = [](int bad_hour, const std::function<std::string(std::string)>& edit) {
    return two_days([=](int m, int d, int h) {
      const std::string line = record(2001, m, d, h, Values{});
      return d == 1 && h == bad_hour ? edit(line) : line;
    });
  };
  const auto field_replaced = [](int field, const std::string& value) {
    return [=](std::string line) {
      std::size_t pos = 0;
      for (int k = 1; k < field; ++k) pos = line.find(',', pos) + 1;
      line.replace(pos, line.find(',', pos) - pos, value);
      return line;
    };
  };
  struct Case { std::string text, needle; } cases[] = {
      // Wrong field count (line 9 + 4 = 13).
      {with_line(5, [](std::string l) { return l.substr(0, l.rfind(',')) + "\n"; }),
       "test.epw:13: 34 fields, an EPW data record has 35"},
      {with_line(5, [](std::string l) { return l.substr(0, l.size() - 1) + ",7\n"; }), "test.epw:13: 36 fields"},
      // Non-numeric fields.
      {with_line(6, field_replaced(15, "abc")), "test.epw:14: field 15 (direct normal radiation) = 'abc' is not a number"},
      {with_line(6, field_replaced(8, "1.2.3")), "test.epw:14: field 8 (dew point temperature) = '1.2.3' is not a number"},
      {with_line(7, field_replaced(4, "x")), "test.epw:15: field 4 (hour) = 'x' is not an integer"},
      // Out of range.
      {with_line(2, field_replaced(16, "-5")), "test.epw:10: field 16 (diffuse horizontal radiation) = '-5' is out of "
                                               "range [0, 1500] Wh/m2 (9999 = missing)"},
      {with_line(2, field_replaced(8, "55")), "field 8 (dew point temperature) = '55' is out of range [-90, 40] degC"},
      {with_line(2, field_replaced(4, "25")), "test.epw:10: field 4 (hour) = '25' is out of range [1, 24]"},
      {with_line(2, field_replaced(2, "13")), "field 2 (month) = '13' is out of range [1, 12]"},
      // Out of sequence: hour 3 twice.
      {with_line(4, field_replaced(4, "3")), "test.epw:12: record for 1/1 hour 3 is out of sequence (expected the hour "
                                             "after 1/1 hour 3)"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of([&] { parse(c.text); });
    EXPECT_NE(e.find(c.needle), std::string::npos) << "got: " << e << "\nwanted: " << c.needle;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // Header problems.
  std::string text = two_days([](int m, int d, int h) { return record(2001, m, d, h, Values{}); });
  const std::string no_location = "XLOCATION" + text.substr(8);
  EXPECT_NE(error_of([&] { parse(no_location); }).find("test.epw:1: EPW header line 1 must start with 'LOCATION,'"),
            std::string::npos);
  std::string bad_lat = text;
  bad_lat.replace(bad_lat.find(",50,"), 4, ",95,");
  EXPECT_NE(error_of([&] { parse(bad_lat); }).find("test.epw:1: LOCATION latitude = '95' is out of range [-90, 90] deg"),
            std::string::npos)
      << error_of([&] { parse(bad_lat); });
  std::string subhourly = text;
  subhourly.replace(subhourly.find("DATA PERIODS,1,1,"), 17, "DATA PERIODS,1,4,");
  EXPECT_NE(error_of([&] { parse(subhourly); }).find("test.epw:8: DATA PERIODS records per hour = '4' is not supported"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse(text.substr(0, text.find("COMMENTS 2"))); }).find("ends inside the 8-line EPW header"),
            std::string::npos);
  // Truncated data: the period says 1/2 but the records stop on 1/1.
  const std::string truncated = text.substr(0, text.find("\n2001,1,2,1,") + 1);
  EXPECT_NE(error_of([&] { parse(truncated); }).find("the records end at 1/1 hour 24, DATA PERIODS says they end at 1/2"),
            std::string::npos)
      << error_of([&] { parse(truncated); });
  EXPECT_NE(error_of([] { apps::read_epw("/nonexistent/x.epw"); }).find("cannot open weather file '/nonexistent/x.epw'"),
            std::string::npos);
  // CRLF line endings and trailing blank lines are fine.
  std::string crlf;
  for (char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  EXPECT_EQ(parse(crlf + "\r\n\r\n").records.size(), 48u);
}

TEST(WeatherCsv, PlainFormat) {
  std::istringstream in(
      "# comment line\n"
      "time,dni_w_m2,dhi_w_m2,dew_point_c,other\n"
      "2024-06-21T11:30:00+02:00,600,120,10.5,x\n"
      "2024-06-21T12:30:00+02:00,650,110,,y\n"
      "\n"
      "2024-06-21T13:30:00Z,0,80,12,z\n");
  const WeatherData w = apps::parse_weather_csv(in, "w.csv");
  EXPECT_EQ(w.format, "csv");
  EXPECT_FALSE(w.location.has_value());
  EXPECT_EQ(w.utc_offset_min, 120);
  ASSERT_EQ(w.records.size(), 3u);
  EXPECT_EQ(w.records[0].line, 3u);
  EXPECT_EQ(w.records[0].time_iso8601, "2024-06-21T11:30:00+02:00");
  EXPECT_EQ(w.records[0].day_of_year, 173);
  EXPECT_DOUBLE_EQ(w.records[0].direct_normal_irradiance_W_m2, 600.0);
  EXPECT_DOUBLE_EQ(w.records[1].dew_point_c, 10.5);  // empty → held
  EXPECT_EQ(w.records[1].missing, apps::kMissingDewPoint);
  EXPECT_EQ(w.records[2].time_iso8601, "2024-06-21T13:30:00Z");
  EXPECT_EQ(w.records[2].epw_hour, 0);
  EXPECT_NEAR(w.records[2].jd_ut - w.records[0].jd_ut, 4.0 / 24.0, 1e-9);
  ASSERT_EQ(w.missing.size(), 1u);
  EXPECT_EQ(w.missing[0].field, "column 'dew_point_c'");
  EXPECT_EQ(w.missing[0].first_line, 4u);
  // No dew point column: 11 °C everywhere, reported.
  std::istringstream nodew("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00+01:00,100,50\n");
  const WeatherData w2 = apps::parse_weather_csv(nodew, "n.csv");
  EXPECT_DOUBLE_EQ(w2.records[0].dew_point_c, dl::kPerezDefaultDewPointC);
  ASSERT_EQ(w2.warnings().size(), 1u);
  EXPECT_NE(w2.warnings()[0].find("column 'dew_point_c' (absent)"), std::string::npos);

  const auto csv_error = [](const std::string& text) {
    return error_of([&] {
      std::istringstream s(text);
      apps::parse_weather_csv(s, "bad.csv");
    });
  };
  EXPECT_NE(csv_error("time,dni_w_m2\n").find("bad.csv:1: missing required column 'dhi_w_m2'"), std::string::npos);
  EXPECT_NE(csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00,1,1\n").find("bad.csv:2: column 'time'"),
            std::string::npos)
      << csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00,1,1\n");
  EXPECT_NE(csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00Z,abc,1\n")
                .find("bad.csv:2: column 'dni_w_m2' = 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00Z,1,2000\n")
                .find("bad.csv:2: column 'dhi_w_m2' = '2000' is out of range [0, 1500] W/m2"),
            std::string::npos);
  EXPECT_NE(csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00Z,1,2\n2024-01-01T11:00:00Z,1,2\n")
                .find("bad.csv:3: column 'time' = '2024-01-01T11:00:00Z' is not after the previous row's time"),
            std::string::npos);
  EXPECT_NE(csv_error("time,dni_w_m2,dhi_w_m2\n2024-01-01T12:00:00Z,1\n").find("bad.csv:2: 2 fields, the header has 3"),
            std::string::npos);
  EXPECT_NE(error_of([] { apps::read_weather("x.txt"); }).find("must end in .epw or .csv"), std::string::npos);
}
