#include "apps/sun_batch.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "apps/csv.hpp"
#include "daylight/error.hpp"
#include "daylight/location.hpp"
#include "daylight/time.hpp"

namespace apps {

std::string fixed_decimals(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v + 0.0);
  return buf;
}

std::optional<double> parse_delta_t_s(const std::string& text, const std::string& what) {
  if (text.empty()) return std::nullopt;
  const double v = parse_double(text, what);
  dl::require_in_range(what, v, -8000.0, 8000.0, "s");
  return v;
}

dl::Atmosphere make_atmosphere(double pressure_hpa, double temperature_c, const std::string& p_name,
                               const std::string& t_name) {
  dl::require_in_range(p_name, pressure_hpa, 0.0, 1200.0, "hPa");
  dl::require_in_range(t_name, temperature_c, -100.0, 100.0, "°C");
  return dl::Atmosphere{pressure_hpa, temperature_c};
}

std::string optional_iso8601(const std::optional<double>& jd, int offset_min) {
  return jd ? dl::format_iso8601(*jd, offset_min) : std::string{};
}

SunBatchResult run_sun_batch(std::istream& in, const std::string& source, dl::SunAlgorithm algorithm, std::ostream& out_csv) {
  const CsvTable table = parse_csv(in, source);
  const std::size_t c_utc = table.require_column("utc", source);
  const std::size_t c_lat = table.require_column("lat_deg", source);
  const std::size_t c_lon = table.require_column("lon_deg", source);
  const auto c_elev = table.column("elev_m");
  const auto c_dt = table.column("delta_t_s");
  const auto c_p = table.column("pressure_hpa");
  const auto c_t = table.column("temperature_c");
  const auto c_off = table.column("utc_offset");

  std::vector<std::string> header = table.header;
  const std::vector<std::string> added{"zenith_deg", "azimuth_deg", "elevation_deg", "apparent_elevation_deg",
                                       "declination_deg", "equation_of_time_min", "sunrise_utc", "solar_noon_utc",
                                       "sunset_utc", "day_status", "error"};
  header.insert(header.end(), added.begin(), added.end());
  write_csv_row(out_csv, header);

  // Rows of a time series share the day and place: remember the last day's events.
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  struct EventKey {
    double day_start = kNone, lat = kNone, lon = kNone, dt = kNone;
  } last_key;
  dl::SunEvents last_events;

  std::size_t bad = 0;
  std::string first_error;
  std::vector<std::string> out;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    out = row;
    try {
      auto cell = [&](const std::optional<std::size_t>& c) -> std::string {
        return c && !row[*c].empty() ? row[*c] : std::string{};
      };
      const dl::CivilTime t_utc = dl::parse_iso8601(row[c_utc], 0, "utc");
      const double lat = dl::parse_latitude_deg(row[c_lat], "lat_deg");
      const double lon = dl::parse_longitude_deg(row[c_lon], "lon_deg");
      const std::string e = cell(c_elev);
      const double elev = e.empty() ? 0.0 : parse_double(e, "elev_m");
      const dl::Location where = dl::Location::from_degrees(lat, lon, elev);
      const std::string dts = cell(c_dt);
      const auto dt = parse_delta_t_s(dts, "delta_t_s");
      const std::string ps = cell(c_p), ts = cell(c_t);
      const dl::Atmosphere air =
          make_atmosphere(ps.empty() ? 1013.25 : parse_double(ps, "pressure_hpa"),
                          ts.empty() ? 15.0 : parse_double(ts, "temperature_c"), "pressure_hpa", "temperature_c");
      const dl::Instant t = dl::Instant::from_civil(t_utc, dt);
      const dl::SolarPosition p = dl::solar_position(t, where, air, algorithm);
      const std::string offs = cell(c_off);
      double day_start;
      if (!offs.empty()) {
        const int off = dl::parse_utc_offset_min(offs, "utc_offset");
        day_start = dl::local_day_start_jd_ut(dl::civil_from_julian_day(t.jd_ut, off, 0));
      } else {
        day_start = dl::mean_solar_day_start_jd_ut(t.jd_ut, lon);
      }
      if (!(day_start == last_key.day_start && lat == last_key.lat && lon == last_key.lon && t.delta_t_s == last_key.dt)) {
        last_events = dl::sun_events(day_start, where, t.delta_t_s);
        last_key = {day_start, lat, lon, t.delta_t_s};
      }
      const dl::SunEvents& ev = last_events;
      using dl::rad_to_deg;
      out.insert(out.end(), {fixed_decimals(rad_to_deg(p.zenith_rad), 6), fixed_decimals(rad_to_deg(p.azimuth_rad), 6),
                             fixed_decimals(rad_to_deg(p.elevation_rad), 6), fixed_decimals(rad_to_deg(p.apparent_elevation_rad), 6),
                             fixed_decimals(rad_to_deg(p.declination_rad), 6), fixed_decimals(p.equation_of_time_min, 6),
                             optional_iso8601(ev.sunrise_jd_ut, 0), dl::format_iso8601(ev.solar_noon_jd_ut, 0),
                             optional_iso8601(ev.sunset_jd_ut, 0), dl::to_string(ev.status), ""});
    } catch (const dl::InvalidArgument& e) {  // bad input; anything else is a bug and stops the batch
      out = row;
      out.resize(row.size() + added.size() - 1);
      out.push_back(e.what());
      if (bad++ == 0)
        first_error = "row " + std::to_string(r + 1) + " (" + source + ":" + std::to_string(table.row_lines[r]) + "): " + e.what();
    }
    write_csv_row(out_csv, out);
  }
  return {table.rows.size(), bad, first_error};
}

}  // namespace apps
