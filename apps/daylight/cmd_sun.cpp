// `daylight sun`: solar position with rise / noon / set, a day's sun path, and a CSV batch mode.
// The physics is in daylight/sun.hpp (NREL SPA [RedaAndreas2004], PSA fast tier); this file only parses
// options, formats output and handles per-row errors of the batch mode.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/sun_batch.hpp"
#include "daylight/error.hpp"
#include "daylight/location.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"

namespace {

struct SunOptions {
  std::string lat, lon;
  double elevation_m = 0.0;
  std::string time = "now";
  std::string delta_t;  // empty = model
  double pressure_hpa = 1013.25;
  double temperature_c = 15.0;
  std::string algorithm = "spa";
  std::string format = "text";
  double slope_deg = 0.0;
  double surface_azimuth_deg = 180.0;
  std::string input;
  bool path = false;
  double step_min = 60.0;
  bool example = false;
};

// The bundled default of `--example`: the Airy transit circle of the Royal Observatory, Greenwich.
constexpr const char* kExampleName = "Royal Observatory Greenwich";
constexpr const char* kExampleLat = "51d28'40\"N";
constexpr const char* kExampleLon = "0d00'05\"W";
constexpr double kExampleElevation_m = 46.0;

std::string fixed(double v, int decimals) { return apps::fixed_decimals(v, decimals); }
std::optional<double> parse_delta_t(const std::string& text, const std::string& what) {
  return apps::parse_delta_t_s(text, what);
}
using apps::make_atmosphere;

dl::CivilTime parse_time_option(const std::string& text) {
  if (text == "now") {
    const dl::Instant now = dl::Instant::now();
    return dl::civil_from_julian_day(now.jd_ut, 0, 0);
  }
  // A date alone (no clock time) without an offset means that date in UTC; a date-time needs its offset.
  const bool date_only = text.find_first_of("Tt ") == std::string::npos;
  return dl::parse_iso8601(text, date_only ? std::optional<int>(0) : std::nullopt, "--time");
}

std::string optional_time(const std::optional<double>& jd, int offset_min) { return apps::optional_iso8601(jd, offset_min); }

nlohmann::json json_time(const std::optional<double>& jd, int offset_min) {
  return jd ? nlohmann::json(dl::format_iso8601(*jd, offset_min)) : nlohmann::json(nullptr);
}

// ---- single position ---------------------------------------------------------------------------------
int run_single(const SunOptions& o) {
  if (o.lat.empty() || o.lon.empty())
    throw dl::InvalidArgument("--lat and --lon are required (or use --input FILE.csv, or --example)");
  const dl::Location where = dl::Location::from_degrees(dl::parse_latitude_deg(o.lat, "--lat"),
                                                        dl::parse_longitude_deg(o.lon, "--lon"), o.elevation_m);
  dl::require_in_range("--elevation", o.elevation_m, dl::kMinElevation_m, dl::kMaxElevation_m, "m");
  const dl::Atmosphere air = make_atmosphere(o.pressure_hpa, o.temperature_c, "--pressure", "--temperature");
  const dl::SunAlgorithm algorithm = dl::parse_sun_algorithm(o.algorithm, "--algorithm");
  if (o.format != "text" && o.format != "json" && o.format != "csv")
    throw dl::InvalidArgument("--format = '" + o.format + "' is not one of: text, json, csv");
  dl::require_in_range("--slope", o.slope_deg, 0.0, 180.0, "deg");
  dl::require_in_range("--surface-azimuth", o.surface_azimuth_deg, 0.0, 360.0, "deg");
  const dl::CivilTime local = parse_time_option(o.time);
  const auto delta_t = parse_delta_t(o.delta_t, "--delta-t");
  const dl::Instant t = dl::Instant::from_civil(local, delta_t);
  const dl::SolarPosition p = dl::solar_position(t, where, air, algorithm);
  const dl::SunEvents ev = dl::sun_events(dl::local_day_start_jd_ut(local), where, t.delta_t_s);
  const double incidence_deg =
      dl::rad_to_deg(dl::incidence_angle_rad(p, dl::deg_to_rad(o.slope_deg), dl::deg_to_rad(o.surface_azimuth_deg)));
  const int off = local.utc_offset_min;
  if (p.fell_back)
    std::cerr << "daylight: note: --algorithm fast has no coefficients for " << dl::format_iso8601(t.jd_ut)
              << " (its ranges are 1999-2015 and 2020-2050); SPA was used\n";
  const dl::Vec3 d = p.direction();
  using dl::rad_to_deg;

  if (o.format == "json") {
    nlohmann::ordered_json j;
    j["time"] = dl::format_iso8601(local, 3);
    j["utc"] = dl::format_iso8601(t.jd_ut, 0, 3);
    j["jd_ut"] = t.jd_ut;
    j["delta_t_s"] = t.delta_t_s;
    j["lat_deg"] = where.latitude_deg;
    j["lon_deg"] = where.longitude_deg;
    j["elev_m"] = where.elevation_m;
    j["pressure_hpa"] = air.pressure_hpa;
    j["temperature_c"] = air.temperature_c;
    j["algorithm"] = dl::to_string(p.algorithm);
    j["fell_back"] = p.fell_back;
    j["zenith_deg"] = rad_to_deg(p.zenith_rad);
    j["azimuth_deg"] = rad_to_deg(p.azimuth_rad);
    j["elevation_deg"] = rad_to_deg(p.elevation_rad);
    j["apparent_elevation_deg"] = rad_to_deg(p.apparent_elevation_rad);
    j["refraction_deg"] = rad_to_deg(p.refraction_rad);
    j["right_ascension_deg"] = rad_to_deg(p.right_ascension_rad);
    j["declination_deg"] = rad_to_deg(p.declination_rad);
    j["hour_angle_deg"] = rad_to_deg(p.hour_angle_rad);
    j["equation_of_time_min"] = p.equation_of_time_min;
    j["earth_sun_distance_au"] = p.earth_sun_distance_au;
    j["angular_radius_deg"] = rad_to_deg(p.angular_radius_rad);
    j["slope_deg"] = o.slope_deg;
    j["surface_azimuth_deg"] = o.surface_azimuth_deg;
    j["incidence_deg"] = incidence_deg;
    j["direction_enu"] = {d.x, d.y, d.z};
    j["sunrise"] = json_time(ev.sunrise_jd_ut, off);
    j["solar_noon"] = dl::format_iso8601(ev.solar_noon_jd_ut, off);
    j["sunset"] = json_time(ev.sunset_jd_ut, off);
    j["sunrise_utc"] = json_time(ev.sunrise_jd_ut, 0);
    j["solar_noon_utc"] = dl::format_iso8601(ev.solar_noon_jd_ut, 0);
    j["sunset_utc"] = json_time(ev.sunset_jd_ut, 0);
    j["day_status"] = dl::to_string(ev.status);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (o.format == "csv") {
    apps::write_csv_row(std::cout, {"utc", "lat_deg", "lon_deg", "elev_m", "delta_t_s", "pressure_hpa",
                                    "temperature_c", "algorithm", "zenith_deg", "azimuth_deg", "elevation_deg",
                                    "apparent_elevation_deg", "declination_deg", "equation_of_time_min",
                                    "incidence_deg", "sunrise_utc", "solar_noon_utc", "sunset_utc", "day_status"});
    apps::write_csv_row(std::cout, {dl::format_iso8601(t.jd_ut, 0, 3), fixed(where.latitude_deg, 6),
                                    fixed(where.longitude_deg, 6), fixed(where.elevation_m, 2), fixed(t.delta_t_s, 3),
                                    fixed(air.pressure_hpa, 2), fixed(air.temperature_c, 2), dl::to_string(p.algorithm),
                                    fixed(rad_to_deg(p.zenith_rad), 6), fixed(rad_to_deg(p.azimuth_rad), 6),
                                    fixed(rad_to_deg(p.elevation_rad), 6), fixed(rad_to_deg(p.apparent_elevation_rad), 6),
                                    fixed(rad_to_deg(p.declination_rad), 6), fixed(p.equation_of_time_min, 6),
                                    fixed(incidence_deg, 6), optional_time(ev.sunrise_jd_ut, 0),
                                    dl::format_iso8601(ev.solar_noon_jd_ut, 0), optional_time(ev.sunset_jd_ut, 0),
                                    dl::to_string(ev.status)});
    return 0;
  }
  auto line = [](const std::string& k, const std::string& v) {
    std::cout << k << std::string(k.size() < 20 ? 20 - k.size() : 1, ' ') << v << "\n";
  };
  line("time", dl::format_iso8601(local, 3));
  line("time (UT)", dl::format_iso8601(t.jd_ut, 0, 3) + "   JD " + fixed(t.jd_ut, 6) + "   ΔT " +
                        fixed(t.delta_t_s, 2) + " s" + (delta_t ? "" : " (Espenak–Meeus model)"));
  line("location", "latitude " + fixed(where.latitude_deg, 6) + "°, longitude " + fixed(where.longitude_deg, 6) +
                       "° (east-positive), elevation " + fixed(where.elevation_m, 2) + " m");
  line("atmosphere", fixed(air.pressure_hpa, 2) + " hPa, " + fixed(air.temperature_c, 2) + " °C");
  line("algorithm", dl::to_string(p.algorithm) +
                        (p.fell_back ? "  (fast tier outside its range 1999–2015 / 2020–2050: SPA used)" : ""));
  line("zenith", fixed(rad_to_deg(p.zenith_rad), 6) + "°  (topocentric, refracted)");
  line("azimuth", fixed(rad_to_deg(p.azimuth_rad), 6) + "°  (clockwise from north)");
  line("elevation", fixed(rad_to_deg(p.elevation_rad), 6) + "°  (topocentric, without refraction)");
  line("apparent elevation", fixed(rad_to_deg(p.apparent_elevation_rad), 6) + "°  (refraction " +
                                 fixed(rad_to_deg(p.refraction_rad), 6) + "°)");
  line("declination", fixed(rad_to_deg(p.declination_rad), 6) + "°  (geocentric)");
  line("right ascension", fixed(rad_to_deg(p.right_ascension_rad), 6) + "°");
  line("hour angle", fixed(rad_to_deg(p.hour_angle_rad), 6) + "°");
  line("equation of time", fixed(p.equation_of_time_min, 6) + " min");
  line("earth-sun distance", fixed(p.earth_sun_distance_au, 8) + " AU");
  line("angular radius", fixed(rad_to_deg(p.angular_radius_rad), 6) + "°");
  line("incidence", fixed(incidence_deg, 6) + "°  (slope " + fixed(o.slope_deg, 2) + "°, surface azimuth " +
                        fixed(o.surface_azimuth_deg, 2) + "°)");
  line("direction (ENU)", fixed(d.x, 6) + " " + fixed(d.y, 6) + " " + fixed(d.z, 6));
  line("local day", dl::format_iso8601(dl::local_day_start_jd_ut(local), off) + " + 24 h");
  line("sunrise", ev.sunrise_jd_ut ? optional_time(ev.sunrise_jd_ut, off) : "none");
  line("solar noon", dl::format_iso8601(ev.solar_noon_jd_ut, off) + "  (elevation " +
                         fixed(rad_to_deg(ev.noon_elevation_rad), 4) + "°)");
  line("sunset", ev.sunset_jd_ut ? optional_time(ev.sunset_jd_ut, off) : "none");
  line("day status", dl::to_string(ev.status));
  return 0;
}

// ---- sun path of a local day -------------------------------------------------------------------------
int print_path(const dl::Location& where, const dl::CivilTime& local, const std::optional<double>& delta_t,
               const dl::Atmosphere& air, dl::SunAlgorithm algorithm, double step_min, const std::string& format) {
  const double start = dl::local_day_start_jd_ut(local);
  const int off = local.utc_offset_min;
  const int steps = static_cast<int>(std::floor(1440.0 / step_min + 1e-9));
  const dl::SunEvents ev = dl::sun_events(start, where, delta_t);
  nlohmann::ordered_json rows = nlohmann::json::array();
  if (format == "csv")
    apps::write_csv_row(std::cout, {"time", "apparent_elevation_deg", "azimuth_deg", "zenith_deg", "algorithm"});
  else if (format == "text")
    std::cout << "time                         altitude_deg  azimuth_deg\n";
  for (int i = 0; i <= steps; ++i) {
    const double jd = start + i * step_min / 1440.0;
    if (jd > start + 1.0 + 1e-9) break;
    const dl::SolarPosition p = dl::solar_position(dl::Instant::from_jd_ut(jd, delta_t), where, air, algorithm);
    const std::string ts = dl::format_iso8601(jd, off);
    const double alt = dl::rad_to_deg(p.apparent_elevation_rad), az = dl::rad_to_deg(p.azimuth_rad);
    if (format == "csv")
      apps::write_csv_row(std::cout, {ts, fixed(alt, 4), fixed(az, 4), fixed(dl::rad_to_deg(p.zenith_rad), 4),
                                      dl::to_string(p.algorithm)});
    else if (format == "json")
      rows.push_back({{"time", ts}, {"apparent_elevation_deg", alt}, {"azimuth_deg", az}});
    else
      std::printf("%-28s %12.4f %12.4f\n", ts.c_str(), alt, az);
  }
  if (format == "json") {
    nlohmann::ordered_json j;
    j["lat_deg"] = where.latitude_deg;
    j["lon_deg"] = where.longitude_deg;
    j["path"] = rows;
    j["sunrise"] = json_time(ev.sunrise_jd_ut, off);
    j["solar_noon"] = dl::format_iso8601(ev.solar_noon_jd_ut, off);
    j["sunset"] = json_time(ev.sunset_jd_ut, off);
    j["day_status"] = dl::to_string(ev.status);
    std::cout << j.dump(2) << "\n";
  } else if (format == "text") {
    std::cout << "sunrise " << (ev.sunrise_jd_ut ? optional_time(ev.sunrise_jd_ut, off) : "none") << ", solar noon "
              << dl::format_iso8601(ev.solar_noon_jd_ut, off) << " (altitude "
              << fixed(dl::rad_to_deg(ev.noon_elevation_rad), 2) << "°), sunset "
              << (ev.sunset_jd_ut ? optional_time(ev.sunset_jd_ut, off) : "none") << ", " << dl::to_string(ev.status)
              << "\n";
  }
  return 0;
}

int run_path(const SunOptions& o) {
  if (o.lat.empty() || o.lon.empty()) throw dl::InvalidArgument("--path needs --lat and --lon");
  dl::require_in_range("--step", o.step_min, 1.0, 720.0, "min");
  if (o.format != "text" && o.format != "json" && o.format != "csv")
    throw dl::InvalidArgument("--format = '" + o.format + "' is not one of: text, json, csv");
  const dl::Location where = dl::Location::from_degrees(dl::parse_latitude_deg(o.lat, "--lat"),
                                                        dl::parse_longitude_deg(o.lon, "--lon"), o.elevation_m);
  const dl::Atmosphere air = make_atmosphere(o.pressure_hpa, o.temperature_c, "--pressure", "--temperature");
  const dl::SunAlgorithm algorithm = dl::parse_sun_algorithm(o.algorithm, "--algorithm");
  return print_path(where, parse_time_option(o.time), parse_delta_t(o.delta_t, "--delta-t"), air, algorithm,
                    o.step_min, o.format);
}

int run_example(const SunOptions& o) {
  const dl::Location where = dl::Location::parse(kExampleLat, kExampleLon, kExampleElevation_m);
  const dl::Atmosphere air{};
  const dl::SunAlgorithm algorithm = dl::parse_sun_algorithm(o.algorithm, "--algorithm");
  const dl::Instant now = dl::Instant::now();
  const dl::CivilTime local = dl::civil_from_julian_day(now.jd_ut, 0, 0);
  const dl::SolarPosition p = dl::solar_position(now, where, air, algorithm);
  std::cout << "daylight sun --example: " << kExampleName << " (" << kExampleLat << ", " << kExampleLon << ", "
            << kExampleElevation_m << " m), times in UTC, 1013.25 hPa, 15 °C, algorithm "
            << dl::to_string(p.algorithm) << "\n";
  std::cout << "now " << dl::format_iso8601(local) << ": altitude " << fixed(dl::rad_to_deg(p.apparent_elevation_rad), 3)
            << "° (refracted), azimuth " << fixed(dl::rad_to_deg(p.azimuth_rad), 3) << "° from north, zenith "
            << fixed(dl::rad_to_deg(p.zenith_rad), 3) << "°, earth-sun distance " << fixed(p.earth_sun_distance_au, 6)
            << " AU\n\nsun path today, every " << fixed(o.step_min, 0) << " min:\n";
  dl::require_in_range("--step", o.step_min, 1.0, 720.0, "min");
  return print_path(where, local, std::nullopt, air, algorithm, o.step_min, "text");
}

// ---- batch CSV (apps/sun_batch.hpp) -----------------------------------------------------------------
int run_batch(const SunOptions& o) {
  const dl::SunAlgorithm algorithm = dl::parse_sun_algorithm(o.algorithm, "--algorithm");
  std::ifstream in(o.input, std::ios::binary);
  if (!in) throw dl::InvalidArgument("cannot open '" + o.input + "' for reading");
  const apps::SunBatchResult r = apps::run_sun_batch(in, o.input, algorithm, std::cout);
  if (r.failed > 0) {
    std::cerr << "daylight: error: " << r.failed << " of " << r.rows << " rows of " << o.input
              << " failed (see their error column); first: " << r.first_error << "\n";
    return 1;
  }
  return 0;
}

apps::CommandRun setup_sun(CLI::App& app) {
  auto o = std::make_shared<SunOptions>();
  app.footer(
      "Precise algorithm: NREL SPA (Reda & Andreas 2004), ±0.0003°, years -2000..6000. Fast: PSA (Blanco et al.\n"
      "2001/2020), ≈0.01°, only 1999-2015 and 2020-2050 (else SPA is used and a note says so).\n"
      "Sunrise/noon/sunset belong to the LOCAL day of --time (its UTC offset); sun centre at -0.8333°;\n"
      "day_status normal | polar_day | polar_night. Leap second 23:59:60 UTC maps to 00:00:00.\n"
      "Batch (--input): columns utc, lat_deg, lon_deg, optional elev_m, delta_t_s, pressure_hpa,\n"
      "temperature_c, utc_offset (others carried through); rise/noon/set for the day of utc_offset, else of\n"
      "local mean solar time (UTC + lon/15° h). Exit 0 = all rows good, 1 = some rows failed (their error\n"
      "column says why; good rows are all written), 2 = invalid options or file.\n"
      "--example: Royal Observatory Greenwich (51°28'40\"N, 0°00'05\"W, 46 m), now and today's path (UTC).");
  app.add_option("--lat", o->lat,
                 "latitude: decimal degrees or DMS (40°26'47\"N, 40d26'47\"N), north-positive, range [-90, 90]");
  app.add_option("--lon", o->lon,
                 "longitude: decimal degrees or DMS (105d10'43\"W), east-positive, range [-180, 180]");
  app.add_option("--elevation", o->elevation_m, "observer elevation above sea level, m, range [-1000, 100000]")
      ->capture_default_str();
  app.add_option("--time", o->time,
                 "civil time, ISO 8601 with Z or ±hh:mm (2003-10-17T12:30:30-07:00); a date alone = its 00:00 (UTC unless an offset follows); or 'now'")
      ->capture_default_str();
  app.add_option("--delta-t", o->delta_t, "ΔT = TT − UT, s, range [-8000, 8000]; default: Espenak–Meeus model");
  app.add_option("--pressure", o->pressure_hpa, "air pressure for refraction, hPa, range [0, 1200] (0 = none)")
      ->capture_default_str();
  app.add_option("--temperature", o->temperature_c, "air temperature for refraction, °C, range [-100, 100]")
      ->capture_default_str();
  app.add_option("--algorithm", o->algorithm, "spa (precise) | fast (PSA, falls back to SPA outside its years)")
      ->capture_default_str();
  app.add_option("--format", o->format, "output format: text | json | csv")->capture_default_str();
  app.add_option("--slope", o->slope_deg, "tilt of a surface for the incidence angle, deg, range [0, 180]")
      ->capture_default_str();
  app.add_option("--surface-azimuth", o->surface_azimuth_deg,
                 "azimuth of the surface's downhill normal, deg clockwise from north, range [0, 360]")
      ->capture_default_str();
  app.add_option("--input", o->input, "batch mode: CSV file with columns utc, lat_deg, lon_deg, ... (see below)");
  app.add_flag("--path", o->path, "print the sun path of the local day of --time (every --step minutes)");
  app.add_option("--step", o->step_min, "time step of --path and --example, min, range [1, 720]")
      ->capture_default_str();
  app.add_flag("--example", o->example,
               "bundled default: the sun now and today's sun path at the Royal Observatory Greenwich");
  return [o]() -> int {
    if (o->example) return run_example(*o);
    if (!o->input.empty()) return run_batch(*o);
    if (o->path) return run_path(*o);
    return run_single(*o);
  };
}

const apps::CommandRegistration kRegistration{"sun", "Sun position (NREL SPA or fast PSA), rise/noon/set, sun path, CSV batch",
                                              &setup_sun};

}  // namespace
