#include "apps/sky_options.hpp"

#include <cmath>
#include <sstream>

#include "apps/csv.hpp"
#include "daylight/error.hpp"

namespace apps {

using dl::InvalidArgument;

void SkyOptions::add_to(CLI::App& app, const std::string& default_sky) {
  sky = default_sky;
  app.add_option("--sky", sky,
                 "Sky model: cie:N (N = 1…15, CIE S 011/ISO 15469 general skies), cie-overcast (Moon & "
                 "Spencer), cie-clear, cie-clear-turbid (Kittler), intermediate (Matsuura), partly-overcast, "
                 "uniform, perez (Perez 1993 all-weather sky from --dni/--dhi/--dew-point)")
      ->capture_default_str();
  app.add_option("--zenith-model", zenith_model,
                 "Zenith luminance model: igawa (needs --clear-sky-index), krochmann (overcast), karayel "
                 "(clear, --turbidity); default: krochmann for skies without a sun, karayel with one (as gensky)");
  app.add_option("--zenith-luminance", zenith_luminance_cd_m2, "Zenith luminance Lz, cd/m², [0, 1e6]");
  app.add_option("--clear-sky-index", clear_sky_index, "Igawa clear-sky index Kc, [0, 1.2] (0 overcast, ~1 clear)");
  app.add_option("--turbidity", turbidity, "Linke turbidity T for Karayel's Lz and the sun's extinction, [1, 10]; default 2.45");
  app.add_option("--diffuse-illuminance", diffuse_illuminance_lx,
                 "Diffuse horizontal illuminance Dv, lx, [0, 2e5]: sets Lz = Dv / (Dv/Lz) of the model");
  app.add_option("--sun-illuminance", sun_illuminance_lx,
                 "Direct normal illuminance of the sun E_vn, lx, [0, 1.5e5] (default: Linke-turbidity model)");
  app.add_option("--ground-reflectance", ground_reflectance, "Ground reflectance ρ_g, [0, 1]")->capture_default_str();
  app.add_option("--dni", dni_W_m2,
                 "Direct normal irradiance I_b for --sky perez, W/m², [0, 1500]; the sun's E_vn = Perez 1990 "
                 "direct efficacy × I_b (unless --sun-illuminance)");
  app.add_option("--dhi", dhi_W_m2,
                 "Diffuse horizontal irradiance I_d for --sky perez, W/m², [0, 1500]; Dv = Perez 1990 diffuse "
                 "efficacy × I_d (unless --diffuse-illuminance or --zenith-luminance). Δ uses the Earth–sun "
                 "distance of --time (1 AU with --sun-altitude)");
  app.add_option("--dew-point", dew_point_c,
                 "Dew point T_d for --sky perez (precipitable water W = exp(0.07 T_d − 0.075) cm), °C, [−90, 40]; "
                 "default 11 (Radiance gendaymtx, W ≈ 2 cm)");
}

dl::SkySpec SkyOptions::spec() const {
  dl::SkySpec s;
  dl::parse_sky_model_name(sky, s.model, s.cie_type);
  int level_options = (zenith_luminance_cd_m2 ? 1 : 0) + (diffuse_illuminance_lx ? 1 : 0) + (zenith_model.empty() ? 0 : 1);
  if (level_options > 1)
    throw InvalidArgument("give only one of --zenith-luminance, --diffuse-illuminance, --zenith-model");
  if (zenith_luminance_cd_m2) {
    s.zenith_model = dl::ZenithLuminanceModel::User;
    s.zenith_luminance_cd_m2 = *zenith_luminance_cd_m2;
  } else if (diffuse_illuminance_lx) {
    s.zenith_model = dl::ZenithLuminanceModel::FromDiffuseIlluminance;
    s.diffuse_horizontal_illuminance_lx = *diffuse_illuminance_lx;
  } else if (!zenith_model.empty()) {
    s.zenith_model = dl::parse_zenith_luminance_model(zenith_model);
    if (s.zenith_model == dl::ZenithLuminanceModel::User || s.zenith_model == dl::ZenithLuminanceModel::FromDiffuseIlluminance)
      throw InvalidArgument("--zenith-model " + zenith_model + ": use --zenith-luminance or --diffuse-illuminance instead");
    if (s.zenith_model == dl::ZenithLuminanceModel::Igawa && !clear_sky_index)
      throw InvalidArgument("--zenith-model igawa needs --clear-sky-index K (valid range [0, 1.2])");
  }
  if (clear_sky_index) {
    dl::require_in_range("--clear-sky-index", *clear_sky_index, 0.0, 1.2);
    s.clear_sky_index = *clear_sky_index;
  }
  if (turbidity) {
    dl::require_in_range("--turbidity", *turbidity, 1.0, 10.0);
    s.turbidity = *turbidity;
  }
  if (sun_illuminance_lx) {
    dl::require_in_range("--sun-illuminance", *sun_illuminance_lx, 0.0, 1.5e5, "lx");
    s.sun_model = dl::SunIlluminanceModel::User;
    s.sun_normal_illuminance_lx = *sun_illuminance_lx;
  }
  dl::require_in_range("--ground-reflectance", ground_reflectance, 0.0, 1.0);
  s.ground_reflectance = ground_reflectance;
  if (s.model == dl::SkyModelKind::Perez) {
    if (!dni_W_m2 || !dhi_W_m2)
      throw InvalidArgument("--sky perez needs --dni W/m2 and --dhi W/m2 (each in [0, 1500])");
    dl::require_in_range("--dni", *dni_W_m2, 0.0, dl::kPerezMaxIrradiance_W_m2, "W/m2");
    dl::require_in_range("--dhi", *dhi_W_m2, 0.0, dl::kPerezMaxIrradiance_W_m2, "W/m2");
    s.perez.direct_normal_irradiance_W_m2 = *dni_W_m2;
    s.perez.diffuse_horizontal_irradiance_W_m2 = *dhi_W_m2;
    if (dew_point_c) {
      dl::require_in_range("--dew-point", *dew_point_c, dl::kPerezMinDewPointC, dl::kPerezMaxDewPointC, "degC");
      s.perez.dew_point_c = *dew_point_c;
    }
    s.perez.day_of_year = 0;  // E0 from the Earth–sun distance of the sun the Sky is built with
  } else if (dni_W_m2 || dhi_W_m2 || dew_point_c) {
    throw InvalidArgument(std::string(dni_W_m2 ? "--dni" : dhi_W_m2 ? "--dhi" : "--dew-point") +
                          " is only for --sky perez (sky is " + sky + ")");
  }
  s.validate();
  return s;
}

void SunOptions::add_to(CLI::App& app, bool with_time, bool with_angles) {
  app.add_option("--lat", latitude, "Latitude, degrees north-positive [−90, 90]; decimal or DMS (40°26'47\"N)");
  app.add_option("--lon", longitude, "Longitude, degrees east-positive [−180, 180]; decimal or DMS (105d10'43\"W)");
  app.add_option("--elevation", elevation_m, "Site elevation above sea level, m [−1000, 100000]")->capture_default_str();
  if (with_time)
    app.add_option("--time", time, "Civil time, ISO 8601 with offset (2024-06-21T12:00:00+02:00 or ...Z)");
  app.add_option("--delta-t", delta_t_s, "ΔT = TT − UT, s [−8000, 8000] (default: Espenak–Meeus model)");
  app.add_option("--pressure", pressure_hpa, "Station pressure for refraction, hPa [0, 1200]")->capture_default_str();
  app.add_option("--temperature", temperature_c, "Air temperature for refraction, °C [−100, 100]")->capture_default_str();
  app.add_option("--algorithm", algorithm, "Sun position algorithm: spa (NREL SPA, ±0.0003°) or fast (PSA, ≈0.01°)")
      ->capture_default_str();
  if (with_angles) {
    app.add_option("--sun-altitude", sun_altitude_deg, "Sun altitude instead of place and time, degrees [−90, 90]");
    app.add_option("--sun-azimuth", sun_azimuth_deg, "Sun azimuth clockwise from north, degrees [0, 360]");
  }
}

dl::Location SunOptions::location() const {
  if (latitude.empty() || longitude.empty()) throw InvalidArgument("--lat and --lon are both required");
  dl::require_in_range("--elevation", elevation_m, dl::kMinElevation_m, dl::kMaxElevation_m, "m");
  return dl::Location{dl::parse_latitude_deg(latitude, "--lat"), dl::parse_longitude_deg(longitude, "--lon"),
                      elevation_m};
}

dl::Atmosphere SunOptions::atmosphere() const {
  dl::require_in_range("--pressure", pressure_hpa, 0.0, 1200.0, "hPa");
  dl::require_in_range("--temperature", temperature_c, -100.0, 100.0, "°C");
  return dl::Atmosphere{pressure_hpa, temperature_c};
}

dl::SunAlgorithm SunOptions::sun_algorithm() const { return dl::parse_sun_algorithm(algorithm, "--algorithm"); }

dl::Instant SunOptions::instant(const std::string& text) const {
  if (delta_t_s) dl::require_in_range("--delta-t", *delta_t_s, -8000.0, 8000.0, "s");
  return dl::Instant::from_civil(dl::parse_iso8601(text), delta_t_s);
}

ResolvedSun resolve_sun_at(const SunOptions& o, const dl::Instant& instant, int utc_offset_min) {
  ResolvedSun r;
  const auto pos = dl::solar_position(instant, o.location(), o.atmosphere(), o.sun_algorithm());
  r.angles = pos.apparent();
  r.earth_sun_distance_au = pos.earth_sun_distance_au;
  r.angular_radius_rad = pos.angular_radius_rad;
  r.position = pos;
  r.instant = instant;
  r.utc_offset_min = utc_offset_min;
  return r;
}

RenderMetadata sky_image_metadata(const dl::Sky& sky, const ResolvedSun& sun, const SunOptions& o) {
  RenderMetadata meta;
  meta.sun_altitude_deg = dl::rad_to_deg(sun.angles.altitude_rad);
  meta.sun_azimuth_deg = dl::rad_to_deg(sun.angles.azimuth_rad);
  meta.sky_model = sky.model_name();
  meta.zenith_luminance_cd_m2 = sky.zenith_luminance_cd_m2();
  meta.quantity = "luminance";
  if (sun.position) {
    meta.time_iso8601 = o.time;
    const dl::Location where = o.location();
    meta.latitude_deg = where.latitude_deg;
    meta.longitude_deg = where.longitude_deg;
  }
  return meta;
}

ResolvedSun resolve_sun(const SunOptions& o) {
  if (o.has_angles()) {
    if (!o.sun_altitude_deg || !o.sun_azimuth_deg)
      throw InvalidArgument("--sun-altitude and --sun-azimuth must be given together");
    if (!o.time.empty())
      throw InvalidArgument("give either --sun-altitude/--sun-azimuth or --time (with --lat/--lon), not both");
    dl::require_in_range("--sun-altitude", *o.sun_altitude_deg, -90.0, 90.0, "°");
    dl::require_in_range("--sun-azimuth", *o.sun_azimuth_deg, 0.0, 360.0, "°");
    ResolvedSun r;
    r.angles = {dl::deg_to_rad(*o.sun_altitude_deg), dl::wrap_two_pi(dl::deg_to_rad(*o.sun_azimuth_deg))};
    return r;
  }
  if (o.time.empty() || !o.has_location())
    throw InvalidArgument("the sun needs --lat, --lon and --time, or --sun-altitude and --sun-azimuth");
  const auto civil = dl::parse_iso8601(o.time);
  return resolve_sun_at(o, o.instant(o.time), civil.utc_offset_min);
}

double parse_duration_s(const std::string& text, const std::string& what) {
  std::size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
  const std::string number = text.substr(0, i), unit = text.substr(i);
  double scale = 0.0;
  if (unit == "s") scale = 1.0;
  else if (unit == "min" || unit == "m") scale = 60.0;
  else if (unit == "h") scale = 3600.0;
  else if (unit == "d") scale = 86400.0;
  if (number.empty() || scale == 0.0)
    throw InvalidArgument(what + " = '" + text + "' is not a duration (a number with s, min, h or d: 15min, 1h)");
  const double s = parse_double(number, what) * scale;
  dl::require_in_range(what, s, 1e-3, 366.0 * 86400.0, "s");
  return s;
}

std::vector<std::string> time_series(const std::string& from, const std::string& to, const std::string& step,
                                     std::size_t max_count) {
  const auto a = dl::parse_iso8601(from), b = dl::parse_iso8601(to);
  const double ja = dl::julian_day_ut(a), jb = dl::julian_day_ut(b);
  if (jb < ja) throw InvalidArgument("--to " + to + " is before --from " + from);
  const double step_d = parse_duration_s(step) / dl::kSecondsPerDay;
  const double n = std::floor((jb - ja) / step_d + 1e-6);  // JD differences carry ~1e-10 d of rounding
  if (n + 1 > static_cast<double>(max_count))
    throw InvalidArgument("--from/--to/--step give " + dl::format_value(n + 1) + " times; at most " +
                          std::to_string(max_count) + " are allowed");
  std::vector<std::string> out;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(n); ++k)
    out.push_back(dl::format_iso8601(ja + static_cast<double>(k) * step_d, a.utc_offset_min, 0));
  return out;
}

}  // namespace apps
