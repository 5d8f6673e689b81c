#include "apps/sky_options.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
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
  app.add_option("--hdr-projection", hdr_projection,
                 "Projection of --sky hdr:FILE.exr: latlong (default; equirectangular as `daylight sky --exr` "
                 "writes it: x = azimuth from north at the left edge, y = altitude +90 top to −90) or fisheye "
                 "(angular/equidistant sky camera looking up, 180° circle in a square image, east left of north)");
  app.add_option("--hdr-north-deg", hdr_north_deg,
                 "Image direction of north for hdr:, degrees [−360, 360], default 0: latlong, the image azimuth "
                 "(360°·x/width) of north; fisheye, the angle of north from the image top, counter-clockwise");
  app.add_option("--hdr-horizontal-illuminance", hdr_horizontal_illuminance_lx,
                 "Scale an hdr: map (sky and separated sun) so that its global horizontal illuminance "
                 "Dv + E_vn·sin h = LX, lx, [0, 2.5e5] (--diffuse-illuminance scales it to a sky-only Dv; "
                 "default: pixel values are cd/m²)");
}

std::string SkyOptions::hdr_file() const { return sky.rfind("hdr:", 0) == 0 ? sky.substr(4) : std::string(); }

dl::SkyMapPtr load_sky_map(const std::string& path, dl::SkyMapProjection projection, double north_rad,
                           bool projection_given) {
  const std::string what = "--sky hdr:" + path;
  if (path.empty()) throw InvalidArgument("--sky hdr: needs a file name (hdr:FILE.exr)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InvalidArgument(what + ": no such file");
  ExrImage img;
  try {
    img = read_exr(path);
  } catch (const std::exception& e) {
    throw InvalidArgument(what + ": not a readable OpenEXR image (" + e.what() + ")");
  }
  if (const auto q = img.attributes.find("daylight.quantity"); q != img.attributes.end() && q->second != "luminance")
    throw InvalidArgument(what + ": daylight.quantity = '" + q->second + "', a sky map must hold luminance (cd/m2)");
  if (const auto p = img.attributes.find("daylight.projection");
      p != img.attributes.end() && p->second.rfind("latitude-longitude", 0) == 0 && projection_given &&
      projection != dl::SkyMapProjection::LatLong)
    throw InvalidArgument(what + ": the file records daylight.projection = latitude-longitude, not --hdr-projection " +
                          dl::to_string(projection));
  // dl::SkyMap keeps ~45 bytes per pixel while it separates the sun: at most 2^24 pixels (~750 MB).
  if (img.width > 8192 || img.height > 8192 ||
      static_cast<std::int64_t>(img.width) * img.height > (std::int64_t{1} << 24))
    throw InvalidArgument(what + ": " + std::to_string(img.width) + " × " + std::to_string(img.height) +
                          " pixels; at most 8192 per side and 16777216 in all (e.g. 5760 × 2880, 4096 × 4096)");
  dl::SkyMapImage m;
  m.width = img.width;
  m.height = img.height;
  m.projection = projection;
  m.north_rad = north_rad;
  m.name = path;
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  m.luminance_cd_m2.resize(n);
  if (img.Y) {
    std::copy(img.Y->data(), img.Y->data() + n, m.luminance_cd_m2.begin());
  } else if (img.rgb) {
    // [ITU-R-BT709, item 3.3] luminance of linear Rec. 709 (= sRGB, IEC 61966-2-1) primaries.
    const render::Rgb* p = img.rgb->data();
    for (std::size_t k = 0; k < n; ++k)
      m.luminance_cd_m2[k] = static_cast<float>(0.2126 * static_cast<double>(p[k].r) +
                                                0.7152 * static_cast<double>(p[k].g) +
                                                0.0722 * static_cast<double>(p[k].b));
  } else {
    throw InvalidArgument(what + ": the EXR has neither a Y channel nor R, G, B channels");
  }
  const auto alt = img.attributes.find("daylight.sun_altitude_deg");
  const auto az = img.attributes.find("daylight.sun_azimuth_deg");
  if (alt != img.attributes.end() && az != img.attributes.end()) {
    try {
      const double a = std::stod(alt->second), z = std::stod(az->second);
      if (std::isfinite(a) && std::isfinite(z) && std::abs(a) <= 90.0)
        m.recorded_sun = dl::HorizontalAngles{dl::deg_to_rad(a), dl::wrap_two_pi(dl::deg_to_rad(z))};
    } catch (const std::exception&) {
      // an unparsable record is no record
    }
  }
  return std::make_shared<const dl::SkyMap>(std::move(m));
}

namespace {

dl::SkySpec hdr_spec(const SkyOptions& o, const std::string& file) {
  const auto refuse = [&](bool given, const char* option) {
    if (given) throw InvalidArgument(std::string(option) + " does not apply to --sky hdr:" + file);
  };
  refuse(!o.zenith_model.empty(), "--zenith-model");
  refuse(o.clear_sky_index.has_value(), "--clear-sky-index");
  refuse(o.turbidity.has_value(), "--turbidity");
  refuse(o.dni_W_m2.has_value(), "--dni");
  refuse(o.dhi_W_m2.has_value(), "--dhi");
  refuse(o.dew_point_c.has_value(), "--dew-point");
  const int level_options = (o.zenith_luminance_cd_m2 ? 1 : 0) + (o.diffuse_illuminance_lx ? 1 : 0) +
                            (o.hdr_horizontal_illuminance_lx ? 1 : 0);
  if (level_options > 1)
    throw InvalidArgument("give only one of --zenith-luminance, --diffuse-illuminance, --hdr-horizontal-illuminance");
  if (o.zenith_luminance_cd_m2) dl::require_in_range("--zenith-luminance", *o.zenith_luminance_cd_m2, 0.0, 1e6, "cd/m2");
  if (o.diffuse_illuminance_lx) dl::require_in_range("--diffuse-illuminance", *o.diffuse_illuminance_lx, 0.0, 2e5, "lx");
  if (o.hdr_horizontal_illuminance_lx)
    dl::require_in_range("--hdr-horizontal-illuminance", *o.hdr_horizontal_illuminance_lx, 0.0, 2.5e5, "lx");
  if (o.sun_illuminance_lx) dl::require_in_range("--sun-illuminance", *o.sun_illuminance_lx, 0.0, 1.5e5, "lx");
  dl::require_in_range("--ground-reflectance", o.ground_reflectance, 0.0, 1.0);
  const double north_deg = o.hdr_north_deg.value_or(0.0);
  dl::require_in_range("--hdr-north-deg", north_deg, -360.0, 360.0, "deg");
  const dl::SkyMapProjection projection =
      o.hdr_projection.empty() ? dl::SkyMapProjection::LatLong
                               : dl::parse_sky_map_projection(o.hdr_projection, "--hdr-projection");

  dl::SkySpec s;
  s.model = dl::SkyModelKind::Tabulated;
  s.cie_type = 0;
  s.map = load_sky_map(file, projection, dl::deg_to_rad(north_deg), !o.hdr_projection.empty());
  s.ground_reflectance = o.ground_reflectance;
  calibrate_hdr(s, o, std::max(0.0, s.map->sun().direction.z));
  return s;
}

}  // namespace

void calibrate_hdr(dl::SkySpec& s, const SkyOptions& o, double sin_sun_altitude) {
  if (s.model != dl::SkyModelKind::Tabulated || !s.map) return;
  const dl::SkyMap& map = *s.map;
  const double E_vn = map.sun().normal_illuminance_lx;
  const double sin_h = std::max(0.0, sin_sun_altitude);
  std::optional<double> k;  // one factor for the whole map
  if (o.zenith_luminance_cd_m2) k = *o.zenith_luminance_cd_m2 / map.zenith_luminance_cd_m2();
  if (o.diffuse_illuminance_lx) k = *o.diffuse_illuminance_lx / map.horizontal_illuminance_lx();
  if (o.hdr_horizontal_illuminance_lx) {
    // Dv and E_vn·sin h both scale with k; a given --sun-illuminance stays and the sky takes the rest.
    const double target = *o.hdr_horizontal_illuminance_lx;
    if (o.sun_illuminance_lx) {
      const double sky_part = target - *o.sun_illuminance_lx * sin_h;
      if (!(sky_part >= 0.0))
        throw InvalidArgument("--hdr-horizontal-illuminance = " + dl::format_value(target) +
                              " lx is less than the sun's horizontal part " +
                              dl::format_value(*o.sun_illuminance_lx * sin_h) + " lx of --sun-illuminance");
      k = sky_part / map.horizontal_illuminance_lx();
    } else {
      k = target / (map.horizontal_illuminance_lx() + E_vn * sin_h);
    }
  }
  s.zenith_model = dl::ZenithLuminanceModel::Automatic;
  s.sun_model = dl::SunIlluminanceModel::LinkeTurbidity;
  if (k) {
    s.zenith_model = dl::ZenithLuminanceModel::User;
    s.zenith_luminance_cd_m2 = *k * map.zenith_luminance_cd_m2();
    if (E_vn > 0.0) {
      s.sun_model = dl::SunIlluminanceModel::User;
      s.sun_normal_illuminance_lx = *k * E_vn;
    }
  }
  if (o.sun_illuminance_lx) {
    s.sun_model = dl::SunIlluminanceModel::User;
    s.sun_normal_illuminance_lx = *o.sun_illuminance_lx;
  }
  s.validate();
}

dl::SkySpec SkyOptions::spec() const {
  if (const std::string file = hdr_file(); !file.empty() || sky == "hdr:") return hdr_spec(*this, file);
  if (!hdr_projection.empty() || hdr_north_deg || hdr_horizontal_illuminance_lx)
    throw InvalidArgument(std::string(!hdr_projection.empty() ? "--hdr-projection"
                                      : hdr_north_deg         ? "--hdr-north-deg"
                                                              : "--hdr-horizontal-illuminance") +
                          " is only for --sky hdr:FILE.exr (sky is " + sky + ")");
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

namespace {
std::string angles_text(const dl::HorizontalAngles& a) {
  return "altitude " + dl::format_value(std::round(dl::rad_to_deg(a.altitude_rad) * 1000.0) / 1000.0) +
         "°, azimuth " + dl::format_value(std::round(dl::rad_to_deg(a.azimuth_rad) * 1000.0) / 1000.0) + "°";
}
double degrees_apart(const dl::HorizontalAngles& a, const dl::HorizontalAngles& b) {
  return dl::rad_to_deg(dl::angle_between_rad(dl::direction_from_horizontal(a), dl::direction_from_horizontal(b)));
}
}  // namespace

void check_hdr_sun(dl::SkySpec& spec, const SkyOptions& sky, const dl::HorizontalAngles& sun, const std::string& what) {
  if (spec.model != dl::SkyModelKind::Tabulated || !spec.map) return;
  spec.sun_direction_from_map = false;
  calibrate_hdr(spec, sky, std::sin(sun.altitude_rad));
  const dl::SkyMapSun& found = spec.map->sun();
  if (!found.found) return;
  const double apart = degrees_apart(found.angles, sun);
  if (apart > kHdrSunWarningDeg)
    std::cerr << "daylight: warning: hdr:" << spec.map->name() << ": the sun found in the map ("
              << angles_text(found.angles) << ") is " << dl::format_value(std::round(apart * 100.0) / 100.0)
              << "° from the sun of " << what << " (" << angles_text(sun) << "); using the latter\n";
}

ResolvedSun resolve_sky_sun(dl::SkySpec& spec, const SkyOptions& sky, const SunOptions& o) {
  if (spec.model != dl::SkyModelKind::Tabulated || !spec.map) return resolve_sun(o);
  if (o.has_angles() || !o.time.empty() || o.has_location()) {
    ResolvedSun r = resolve_sun(o);
    check_hdr_sun(spec, sky, r.angles, "the sun options");
    return r;
  }
  spec.sun_direction_from_map = false;
  const dl::SkyMap& map = *spec.map;
  ResolvedSun r;
  r.angles = {dl::kHalfPi, 0.0};
  if (!map.sun().found) {
    if (spec.sun_model == dl::SunIlluminanceModel::User && spec.sun_normal_illuminance_lx > 0.0)
      throw InvalidArgument("--sun-illuminance with hdr:" + map.name() +
                            ", which has no sun region, needs the sun's direction: --sun-altitude/--sun-azimuth "
                            "or --lat/--lon/--time");
    return r;
  }
  r.angles = map.sun().angles;
  if (const auto& rec = map.recorded_sun()) {
    const double apart = degrees_apart(*rec, map.sun().angles);
    if (apart <= kHdrSunWarningDeg) r.angles = *rec;  // the exact sun; the centroid is quantised to pixels
    else
      std::cerr << "daylight: warning: hdr:" << map.name() << ": the sun found in the map ("
                << angles_text(map.sun().angles) << ") is " << dl::format_value(std::round(apart * 100.0) / 100.0)
                << "° from the sun the file records (" << angles_text(*rec) << "); using the found sun\n";
  }
  calibrate_hdr(spec, sky, std::sin(r.angles.altitude_rad));
  return r;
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
