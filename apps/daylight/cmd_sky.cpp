// `daylight sky`: a sky's absolute luminance and unobstructed illuminances, batch luminance for a CSV
// of directions, its SH projection with the reconstruction error of Dv, and a latitude–longitude EXR map.
// The physics is in daylight/sky.hpp (models: sky_models.hpp; facts: references/sky.md); this file only
// parses options and formats output.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/image_io.hpp"
#include "apps/sky_options.hpp"
#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/time.hpp"
#include "daylight/version.hpp"

namespace {

struct Options {
  apps::SkyOptions sky;
  apps::SunOptions sun;
  std::string format = "text";
  bool illuminance = false;
  std::string directions;
  int sh_bands = 0;
  std::string window = "none";
  std::string exr;
  int exr_width = 512;
};

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v + 0.0);
  return buf;
}

dl::sh::Window parse_window(const std::string& w) {
  if (w == "none") return dl::sh::Window::None;
  if (w == "hanning") return dl::sh::Window::Hanning;
  if (w == "lanczos") return dl::sh::Window::Lanczos;
  throw dl::InvalidArgument("--window = '" + w + "' is not one of none, hanning, lanczos");
}

// An ordered list of (key, value, unit) for text, JSON and CSV alike.
struct Record {
  std::vector<std::pair<std::string, nlohmann::json>> items;
  std::vector<std::string> units;
  void add(const std::string& key, nlohmann::json value, const std::string& unit = "") {
    items.emplace_back(key, std::move(value));
    units.push_back(unit);
  }
};

void print_record(const Record& r, const std::string& format) {
  if (format == "json") {
    nlohmann::ordered_json j;
    for (const auto& [k, v] : r.items) j[k] = v;
    std::cout << j.dump(2) << "\n";
  } else if (format == "csv") {
    std::vector<std::string> header, row;
    for (const auto& [k, v] : r.items) {
      if (v.is_array()) continue;  // coefficients are printed as their own table below in CSV
      header.push_back(k);
      row.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    }
    apps::write_csv_row(std::cout, header);
    apps::write_csv_row(std::cout, row);
  } else {
    std::size_t width = 0;
    for (const auto& [k, v] : r.items) width = std::max(width, k.size());
    for (std::size_t i = 0; i < r.items.size(); ++i) {
      const auto& [k, v] = r.items[i];
      std::string text;
      if (v.is_array()) {
        for (const auto& x : v) text += (text.empty() ? "" : " ") + number(x.get<double>());
      } else if (v.is_number()) {
        text = number(v.get<double>());
      } else {
        text = v.is_string() ? v.get<std::string>() : v.dump();
      }
      std::cout << k << std::string(width + 2 - k.size(), ' ') << text
                << (r.units[i].empty() ? "" : " " + r.units[i]) << "\n";
    }
  }
}

void run_directions(const dl::Sky& sky, const std::string& path, const std::string& format) {
  const apps::CsvTable t = apps::read_csv_file(path);
  const std::size_t zc = t.require_column("zenith_deg", path);
  const std::size_t ac = t.require_column("azimuth_deg", path);
  // Validate every row first, so that a bad row leaves stdout empty.
  std::vector<std::pair<double, double>> za;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string where = path + " row " + std::to_string(i + 2);
    const double Z = apps::parse_double(t.rows[i][zc], where + " zenith_deg");
    const double A = apps::parse_double(t.rows[i][ac], where + " azimuth_deg");
    dl::require_in_range(where + " zenith_deg", Z, 0.0, 180.0, "deg");
    dl::require_in_range(where + " azimuth_deg", A, -360.0, 360.0, "deg");
    za.emplace_back(Z, A);
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  if (format != "json") apps::write_csv_row(std::cout, {"zenith_deg", "azimuth_deg", "relative_luminance", "luminance_cd_m2"});
  for (std::size_t i = 0; i < za.size(); ++i) {
    const auto [Z, A] = za[i];
    const dl::Vec3 d = dl::direction_from_horizontal(dl::deg_to_rad(90.0 - Z), dl::deg_to_rad(A));
    const double rel = sky.relative_luminance(d);
    const double L = sky.luminance_cd_m2(d);
    if (format == "json") {
      out.push_back({{"zenith_deg", Z}, {"azimuth_deg", A}, {"relative_luminance", rel}, {"luminance_cd_m2", L}});
    } else {
      apps::write_csv_row(std::cout, {t.rows[i][zc], t.rows[i][ac], number(rel), number(L)});
    }
  }
  if (format == "json") std::cout << out.dump(2) << "\n";
}

void write_map(const dl::Sky& sky, const Options& o, const apps::ResolvedSun& sun) {
  dl::require_in_range("--exr-width", o.exr_width, 8, 16384);
  const int w = o.exr_width, h = o.exr_width / 2;
  render::ImageF img(w, h);
  // Latitude–longitude: column x → azimuth (clockwise from north, north at the left edge), row y →
  // altitude from +90° (top) to −90° (bottom), pixel centres.
  for (int y = 0; y < h; ++y) {
    const double alt = dl::kHalfPi - dl::kPi * (y + 0.5) / h;
    for (int x = 0; x < w; ++x) {
      const double az = dl::kTwoPi * (x + 0.5) / w;
      img.at(x, y) = static_cast<float>(sky.luminance_cd_m2(dl::direction_from_horizontal(alt, az)));
    }
  }
  // The sun (when there is one): its E_vn deposited in the pixel holding the disc centre, divided by that
  // pixel's solid angle Δφ·(sin h_top − sin h_bottom), so that integrating the map gives the sun's
  // illuminance (the disc, 0.53°, is smaller than a pixel at the usual widths).
  if (sky.has_sun()) {
    const double alt = sun.angles.altitude_rad, az = sun.angles.azimuth_rad;
    const int y = std::min(h - 1, std::max(0, static_cast<int>((dl::kHalfPi - alt) / dl::kPi * h)));
    const int x = std::min(w - 1, std::max(0, static_cast<int>(az / dl::kTwoPi * w)));
    const double top = dl::kHalfPi - dl::kPi * y / h, bottom = dl::kHalfPi - dl::kPi * (y + 1) / h;
    const double omega = dl::kTwoPi / w * (std::sin(top) - std::sin(bottom));
    img.at(x, y) += static_cast<float>(sky.sun_normal_illuminance_lx() / omega);
  }
  apps::RenderMetadata meta = apps::sky_image_metadata(sky, sun, o.sun);
  meta.command_line = apps::command_line();
  auto attributes = meta.to_attributes();
  attributes["daylight.projection"] = "latitude-longitude: x = azimuth clockwise from north (0 at left), y = altitude +90 (top) to -90";
  attributes["daylight.sun_normal_illuminance_lx"] = number(sky.sun_normal_illuminance_lx());
  attributes["daylight.sun_disc"] = "E_vn / pixel solid angle added to the pixel holding the sun centre";
  attributes["daylight.ground_luminance_cd_m2"] = number(sky.ground_luminance_cd_m2());
  apps::write_exr(o.exr, &img, nullptr, attributes);
}

int run(const Options& o) {
  if (o.format != "text" && o.format != "json" && o.format != "csv")
    throw dl::InvalidArgument("--format = '" + o.format + "' is not one of text, json, csv");
  const dl::sh::Window window = parse_window(o.window);
  dl::SkySpec spec = o.sky.spec();
  const apps::ResolvedSun sun = apps::resolve_sky_sun(spec, o.sky, o.sun);
  const dl::Sky sky(spec, sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad);

  if (!o.directions.empty()) {
    run_directions(sky, o.directions, o.format);
    if (!o.exr.empty()) write_map(sky, o, sun);
    return 0;
  }

  Record r;
  r.add("sky_model", sky.model_name());
  if (sun.position) {
    r.add("time", o.sun.time);
    r.add("latitude_deg", o.sun.location().latitude_deg, "deg");
    r.add("longitude_deg", o.sun.location().longitude_deg, "deg");
  }
  r.add("sun_altitude_deg", dl::rad_to_deg(sun.angles.altitude_rad), "deg");
  r.add("sun_azimuth_deg", dl::rad_to_deg(sun.angles.azimuth_rad), "deg");
  r.add("has_sun", sky.has_sun());
  r.add("zenith_luminance_cd_m2", sky.zenith_luminance_cd_m2(), "cd/m2");
  r.add("diffuse_horizontal_illuminance_lx", sky.horizontal_sky_illuminance_lx(), "lx");
  r.add("dv_over_lz_sr", sky.diffuse_to_zenith_ratio_sr(), "sr");
  r.add("sun_normal_illuminance_lx", sky.sun_normal_illuminance_lx(), "lx");
  if (const dl::SkyMap* map = sky.relative_model().map()) {
    // The HDR map (daylight/sky_map.hpp): projection, size and the separated sun.
    const dl::SkyMapSun& ms = map->sun();
    r.add("hdr_projection", dl::to_string(map->projection()));
    r.add("hdr_width_px", map->width());
    r.add("hdr_height_px", map->height());
    r.add("hdr_north_deg", dl::rad_to_deg(map->north_rad()), "deg");
    r.add("hdr_map_zenith_luminance_cd_m2", map->zenith_luminance_cd_m2(), "cd/m2");
    r.add("hdr_map_diffuse_horizontal_illuminance_lx", map->horizontal_illuminance_lx(), "lx");
    r.add("hdr_sun_quantile_cd_m2", ms.quantile_cd_m2, "cd/m2");
    r.add("hdr_sun_threshold_cd_m2", ms.threshold_cd_m2, "cd/m2");
    r.add("hdr_sun_found", ms.found);
    if (ms.found) {
      r.add("hdr_sun_found_altitude_deg", dl::rad_to_deg(ms.angles.altitude_rad), "deg");
      r.add("hdr_sun_found_azimuth_deg", dl::rad_to_deg(ms.angles.azimuth_rad), "deg");
      r.add("hdr_sun_map_normal_illuminance_lx", ms.normal_illuminance_lx, "lx");
      r.add("hdr_sun_region_pixels", ms.pixels);
      r.add("hdr_sun_region_solid_angle_sr", ms.solid_angle_sr, "sr");
    }
  }
  if (const dl::PerezConditions* pc = sky.perez()) {
    // The Perez conditions (daylight/perez.hpp): inputs, ε, Δ, bin, W, the 1990 efficacies and illuminances.
    r.add("perez_direct_normal_irradiance_w_m2", pc->input.direct_normal_irradiance_W_m2, "W/m2");
    r.add("perez_diffuse_horizontal_irradiance_w_m2", pc->input.diffuse_horizontal_irradiance_W_m2, "W/m2");
    r.add("perez_dew_point_c", pc->input.dew_point_c, "degC");
    r.add("perez_eccentricity_factor", pc->eccentricity_factor);
    r.add("perez_air_mass", pc->air_mass);
    r.add("perez_clearness", pc->clearness);
    r.add("perez_brightness", pc->brightness);
    r.add("perez_clearness_bin", pc->bin);
    r.add("perez_precipitable_water_cm", pc->precipitable_water_cm, "cm");
    r.add("perez_diffuse_efficacy_lm_w", pc->diffuse_efficacy_lm_W, "lm/W");
    r.add("perez_direct_efficacy_lm_w", pc->direct_efficacy_lm_W, "lm/W");
    r.add("perez_global_efficacy_lm_w", pc->global_efficacy_lm_W, "lm/W");
    r.add("perez_diffuse_horizontal_illuminance_lx", pc->diffuse_horizontal_illuminance_lx, "lx");
    r.add("perez_direct_normal_illuminance_lx", pc->direct_normal_illuminance_lx, "lx");
    r.add("perez_global_horizontal_illuminance_lx", pc->global_horizontal_illuminance_lx, "lx");
    const dl::PerezDistribution& pd = *sky.relative_model().perez_distribution();
    r.add("perez_coefficients", nlohmann::json::array({pd.a, pd.b, pd.c, pd.d, pd.e}));
    r.add("perez_distribution_guards", std::string(pd.degenerate ? "degenerate (uniform sky)"
                                                   : !pd.clamped() ? "none"
                                                   : pd.gradation_clamped && pd.negative_clamped ? "b clamped to 0; negative factor clamped"
                                                   : pd.gradation_clamped ? "b clamped to 0" : "negative factor clamped"));
  }
  r.add("ground_reflectance", sky.ground_reflectance());
  r.add("ground_luminance_cd_m2", sky.ground_luminance_cd_m2(), "cd/m2");
  if (o.illuminance) {
    r.add("direct_horizontal_illuminance_lx", sky.horizontal_sun_illuminance_lx(), "lx");
    r.add("global_horizontal_illuminance_lx", sky.horizontal_illuminance().total_lx(), "lx");
    const std::pair<const char*, double> facings[] = {{"north", 0.0}, {"east", 90.0}, {"south", 180.0}, {"west", 270.0}};
    for (const auto& [name, az] : facings) {
      const dl::IlluminanceParts p = sky.vertical_illuminance(dl::deg_to_rad(az));
      const std::string k = std::string("vertical_") + name + "_";
      r.add(k + "sky_illuminance_lx", p.sky_lx, "lx");
      r.add(k + "sky_ground_illuminance_lx", p.sky_lx + p.ground_lx, "lx");
      r.add(k + "sun_illuminance_lx", p.sun_lx, "lx");
      r.add(k + "illuminance_lx", p.total_lx(), "lx");
    }
  }
  std::vector<double> coefficients;
  if (o.sh_bands > 0) {
    dl::require_in_range("--sh-bands", o.sh_bands, 1, 32);
    const dl::SkyProjector projector(o.sh_bands, 0, 0, window);
    coefficients.resize(static_cast<std::size_t>(o.sh_bands * o.sh_bands));
    projector.project(sky, coefficients);
    std::vector<double> T(coefficients.size());
    dl::horizon_clipped_cosine_transfer(o.sh_bands, {0.0, 0.0, 1.0}, T);
    double E = 0.0;
    for (std::size_t i = 0; i < T.size(); ++i) E += dl::kPi * coefficients[i] * T[i];
    const double Dv = sky.horizontal_sky_illuminance_lx();
    r.add("sh_bands", o.sh_bands);
    r.add("sh_window", o.window);
    r.add("sh_quadrature_nodes", projector.quadrature().size());
    r.add("sh_diffuse_horizontal_illuminance_lx", E, "lx");
    r.add("sh_dv_relative_error", Dv > 0.0 ? (E - Dv) / Dv : 0.0);
    r.add("sh_coefficients_cd_m2", coefficients, "cd/m2");
  }
  r.add("daylight_version", std::string(dl::version()));
  print_record(r, o.format);
  if (o.format == "csv" && !coefficients.empty()) {
    std::cout << "\n";
    apps::write_csv_row(std::cout, {"index", "l", "m", "coefficient_cd_m2"});
    for (int l = 0; l < o.sh_bands; ++l)
      for (int m = -l; m <= l; ++m) {
        const int i = dl::sh::index(l, m);
        apps::write_csv_row(std::cout, {std::to_string(i), std::to_string(l), std::to_string(m),
                                        number(coefficients[static_cast<std::size_t>(i)])});
      }
  }
  if (!o.exr.empty()) write_map(sky, o, sun);
  return 0;
}

apps::CommandRun setup_sky(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.footer(
      "Units: luminance cd/m², illuminance lx, angles degrees (azimuth clockwise from north). The sun comes "
      "from --lat/--lon/--time or from --sun-altitude/--sun-azimuth. Machine-readable keys are named after "
      "the quantity and unit (zenith_luminance_cd_m2, diffuse_horizontal_illuminance_lx, dv_over_lz_sr).");
  o->sky.add_to(app, "cie-overcast");
  o->sun.add_to(app, true, true);
  app.add_option("--format", o->format, "Output format: text, json or csv")->capture_default_str();
  app.add_flag("--illuminance", o->illuminance,
               "Also print vertical illuminance facing N/E/S/W (sky only, with ground, sun) and the direct-sun "
               "horizontal illuminance, lx");
  app.add_option("--directions", o->directions,
                 "CSV with columns zenith_deg [0, 180] and azimuth_deg (clockwise from north, [−360, 360]); "
                 "prints them with relative_luminance (L/Lz) and luminance_cd_m2 (ground below the horizon)");
  app.add_option("--sh-bands", o->sh_bands,
                 "Project the sky into N SH bands, N in [1, 32] (N² coefficients, cd/m²); prints them and the "
                 "relative error of Dv reconstructed with the horizon-clipped cosine transfer");
  app.add_option("--window", o->window, "SH window: none, hanning or lanczos (with --sh-bands)")->capture_default_str();
  app.add_option("--exr", o->exr,
                 "Write a latitude–longitude luminance map (cd/m², float Y; ground below the horizon; the sun's "
                 "E_vn in the pixel of its centre) with metadata (model, sun angles, time, location) to FILE.exr");
  app.add_option("--exr-width", o->exr_width, "Width of the --exr map in pixels [8, 16384] (height = width/2)")
      ->capture_default_str();
  return [o] { return run(*o); };
}

const apps::CommandRegistration kRegistration{"sky", "CIE and other sky models: luminance, illuminance, SH projection",
                                              &setup_sky};

}  // namespace
