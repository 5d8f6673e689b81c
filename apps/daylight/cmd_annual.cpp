// `daylight annual` — climate-based daylight over a year of weather: Perez skies per hour, hourly
// illuminance at the sensors, DA / cDA / UDI / direct-sun hours per sensor, sDA / ASE / EN 17037 / LEED for
// the area, plans and a temporal map. The computation is dl::run_annual (daylight/pipeline/annual.hpp);
// this file reads the inputs and writes the outputs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/annual_io.hpp"
#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "apps/image_io.hpp"
#include "apps/plan.hpp"
#include "apps/progress.hpp"
#include "apps/sensor_options.hpp"
#include "apps/sky_options.hpp"
#include "apps/study.hpp"
#include "apps/materials.hpp"
#include "apps/simulation_options.hpp"
#include "apps/weather.hpp"
#include "daylight/error.hpp"
#include "daylight/pipeline/annual.hpp"
#include "daylight/version.hpp"

#ifndef DAYLIGHT_EXAMPLE_DIR
#define DAYLIGHT_EXAMPLE_DIR "references/scenes"
#endif

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct Options {
  bool example = false;
  apps::SceneFrameOptions frame;
  apps::SensorOptions sensors;
  std::string weather;
  apps::SunOptions sun;
  double ground_reflectance = 0.2;
  std::string occupancy = "08:00-18:00";
  apps::SimulationOptions simulation;
  dl::AnnualSettings annual;
  std::string sun_bounce = "patches";
  std::optional<double> blinds_transmittance;
  std::vector<std::string> aperture_groups;  // each: glass material names, comma-separated
  std::string out;
  bool quiet = false;
};

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string lx_name(double v) { return fmt(v, v == std::floor(v) ? 0 : 1); }

// --aperture-group lists (glass material names, comma-separated) → groups of the mesh's glazings (a
// glazing per glass material, in material order: apps::Mesh::geometry()).
std::vector<dl::ApertureGroup> aperture_groups(const std::vector<std::string>& lists, const apps::Mesh& mesh,
                                               const std::string& scene, double closed_transmittance) {
  std::vector<std::string> glass;  // glazing index → material name
  for (const auto& m : mesh.materials)
    if (m.kind == apps::MaterialKind::Glass) glass.push_back(m.name);
  std::string known;
  for (const auto& g : glass) {
    if (!known.empty()) known += ", ";
    known += g;
  }
  std::vector<dl::ApertureGroup> groups;
  for (const std::string& list : lists) {
    dl::ApertureGroup g;
    g.closed_transmittance = closed_transmittance;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      const std::string name = list.substr(start, comma - start);
      start = comma + 1;
      const auto it = std::find(glass.begin(), glass.end(), name);
      if (name.empty() || it == glass.end())
        throw dl::InvalidArgument("--aperture-group '" + list + "': " + scene + " has no glass material named '" + name +
                                  "' (glass materials: " + (known.empty() ? "none" : known) + ")");
      for (const auto& other : groups)
        if (std::find(other.glazings.begin(), other.glazings.end(), it - glass.begin()) != other.glazings.end())
          throw dl::InvalidArgument("--aperture-group '" + list + "': glass material '" + name +
                                    "' is already in aperture group '" + other.name + "'");
      g.glazings.push_back(static_cast<std::int32_t>(it - glass.begin()));
      if (!g.name.empty()) g.name += '+';
      g.name += name;
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

void apply_example_defaults(Options& o) {
  const fs::path dir = DAYLIGHT_EXAMPLE_DIR;
  if (o.frame.scene.empty()) o.frame.scene = (dir / "sidelit_room.obj").string();
  if (o.sensors.sources() == 0) o.sensors.csv = (dir / "sidelit_room_sensors.csv").string();
  if (o.weather.empty()) o.weather = (dir.parent_path() / "weather" / "chicago_ohare_tmy3.epw").string();
  if (o.out.empty()) o.out = "out/annual-example";
}

int run(Options o) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (o.example) apply_example_defaults(o);
  // ---- Validate everything before any work -----------------------------------------------------------
  if (o.frame.scene.empty()) throw dl::InvalidArgument("the scene file is required: SCENE or --scene FILE (or --example)");
  if (o.weather.empty()) throw dl::InvalidArgument("--weather FILE (.epw or .csv) is required (or --example)");
  if (o.out.empty()) throw dl::InvalidArgument("--out DIR is required");
  o.frame.validate();
  o.sensors.validate(o.frame, /*required=*/true);
  dl::require_in_range("--ground-reflectance", o.ground_reflectance, 0.0, 1.0);
  const dl::StudySettings settings = o.simulation.resolve();
  o.annual.sun_bounce = dl::parse_sun_bounce_method(o.sun_bounce);
  o.annual.blinds_transmittance = o.blinds_transmittance;
  if (!o.aperture_groups.empty() && !o.blinds_transmittance)
    throw dl::InvalidArgument("--aperture-group needs --blinds-transmittance (the closed blinds' transmittance, [0, 1])");
  o.annual.validate();
  const apps::WeatherData weather = apps::read_weather(o.weather);
  if (weather.records.empty()) throw dl::InvalidArgument(o.weather + ": no weather records");
  dl::Location location;
  std::string location_source;
  if (o.sun.has_location()) {
    location = o.sun.location();
    location_source = "--lat/--lon";
  } else if (weather.location) {
    location = weather.location->location();
    location_source = o.weather + " (LOCATION)";
  } else {
    throw dl::InvalidArgument(o.weather + " has no location: give --lat and --lon");
  }
  const dl::Atmosphere atmosphere = o.sun.atmosphere();
  const dl::SunAlgorithm algorithm = o.sun.sun_algorithm();
  if (o.sun.delta_t_s) dl::require_in_range("--delta-t", *o.sun.delta_t_s, -8000.0, 8000.0, "s");
  const apps::OccupancySchedule schedule = apps::occupancy_schedule(o.occupancy, weather);
  const dl::UpAxis up = o.frame.up_axis();
  const double north_rad = o.frame.north_rad();

  // ---- Inputs -------------------------------------------------------------------------------------------
  apps::SceneLoadReport load_report;
  const apps::Mesh mesh = o.frame.load(&load_report);
  ordered_json scene_json = o.frame.summary_json(mesh);
  const ordered_json materials_json = apps::materials_listing(mesh.materials, mesh.material_use());
  const std::vector<apps::Sensor> sensors = o.sensors.resolve(mesh, o.frame);
  o.frame.print_summary(mesh, load_report, o.quiet);  // after every input is read: bad input gives one line
  if (!o.quiet)
    for (const auto& w : weather.warnings()) std::cerr << "daylight annual: warning: " << w << "\n";
  dl::AnnualInput in;
  in.geometry = mesh.geometry();
  in.points = apps::sample_points(sensors);
  in.location = location;
  in.atmosphere = atmosphere;
  in.sun_algorithm = algorithm;
  in.ground_reflectance = o.ground_reflectance;
  in.settings = settings;
  in.annual = o.annual;
  if (!o.aperture_groups.empty())
    in.annual.aperture_groups = aperture_groups(o.aperture_groups, mesh, o.frame.scene, *o.blinds_transmittance);
  in.annual.keep_blinds_matrix = in.annual.blinds();
  in.hours.resize(weather.records.size());
  for (std::size_t k = 0; k < weather.records.size(); ++k) {
    const auto& rec = weather.records[k];
    in.hours[k].instant = dl::Instant::from_jd_ut(rec.jd_ut, o.sun.delta_t_s);
    in.hours[k].perez = rec.perez_input();
    in.hours[k].occupied = schedule.occupied[k] != 0;
  }

  // ---- Compute --------------------------------------------------------------------------------------------
  apps::ProgressBar bar("daylight annual", o.quiet);
  const dl::AnnualResult r = dl::run_annual(in, [&](double f) { return bar.update(f); });
  bar.finish();
  const std::size_t n = r.points, H = r.hours;
  const auto& pm = r.point_metrics;
  const auto& am = r.area_metrics;
  const std::string da_name = "da_" + lx_name(o.annual.da_threshold_lx) + "lx_pct";

  // ---- summary.json -----------------------------------------------------------------------------------
  ordered_json summary;
  summary["program"] = {{"name", "daylight annual"}, {"version", dl::version()}, {"command_line", apps::command_line()}};
  scene_json["triangles"] = r.scene_triangles;
  scene_json["bounce_mesh_triangles"] = r.bounce_triangles;
  summary["scene"] = scene_json;
  summary["materials"] = materials_json;
  summary["sensors"] = {{"count", n}, {"source", o.sensors.description()}, {"area_weights", "equal"}};
  ordered_json wj = {{"file", o.weather}, {"format", weather.format}, {"records", H},
                     {"daylit_hours", r.daylit_hours}, {"sun_hours", r.sun_hours},
                     {"utc_offset_min", weather.utc_offset_min},
                     {"time_reference", "each record's instant (EPW: the middle of its hour, local standard time)"}};
  ordered_json missing = ordered_json::array();
  for (const auto& m : weather.missing)
    missing.push_back({{"field", m.field}, {"count", m.count}, {"first_line", m.first_line}, {"replacement", m.replacement}});
  wj["missing_values"] = missing;
  summary["weather"] = wj;
  summary["location"] = {{"latitude_deg", location.latitude_deg}, {"longitude_deg", location.longitude_deg},
                         {"elevation_m", location.elevation_m}, {"source", location_source},
                         {"sun_algorithm", o.sun.algorithm}};
  summary["sky"] = {{"model", "perez"},
                    {"definition", "Perez 1993 all-weather distribution scaled to the Perez 1990 diffuse illuminance "
                                   "K_d I_d; sun E_vn = K_b I_b (references/perez.md)"},
                    {"ground_reflectance", o.ground_reflectance},
                    {"normalisation", o.annual.sky_integration_tolerance > 0.0 ? "adaptive Dv/Lz integral"
                                                                                : "sky patch quadrature"},
                    {"integration_tolerance", o.annual.sky_integration_tolerance},
                    {"perez_guarded_hours", r.perez_guarded_hours}};
  summary["schedule"] = {{"occupancy", schedule.description}, {"occupied_hours", am.occupied_hours}};
  summary["settings"] = o.simulation.summary_json();
  summary["settings"]["sun_algorithm"] = o.sun.algorithm;
  summary["settings"]["sun_bounce"] = o.sun_bounce;
  summary["transfer"] = r.transfer_summary;
  summary["transfer_stats"] = apps::transfer_stats_json(r.transfer_direct_stats, r.transfer_bounce_stats);
  {
    std::size_t patch_hours = 0;
    for (const auto& h : r.hour_info) patch_hours += h.daylit && h.basis == dl::SkyBasis::Patches ? 1 : 0;
    summary["sky_representation"] = {{"hours_in_patches", patch_hours}, {"hours_in_sh", r.daylit_hours - patch_hours},
                                     {"transfer_has_patches", r.patch_transfer}};
  }
  ordered_json metrics;
  metrics["definitions"] = {
      {"da", "% of the occupied hours with E >= " + lx_name(o.annual.da_threshold_lx) + " lx (night hours count)"},
      {"cda", "% of the occupied hours, each counting min(1, E/" + lx_name(o.annual.da_threshold_lx) + ")"},
      {"udi", "% of the occupied hours with E < 100 | 100 <= E < 300 | 300 <= E <= 3000 | E > 3000 lx"},
      {"direct_sun_hours", "occupied hours with direct sun alone (no reflections, blinds open) >= " +
                               lx_name(o.annual.ase_threshold_lx) + " lx"},
      {"sources", "references/annual.md section 4; daylight/include/daylight/annual_metrics.hpp"}};
  ordered_json sda = {{"value_pct", am.sda_pct},
                      {"definition", "% of the area with DA" + lx_name(o.annual.da_threshold_lx) + " >= " +
                                         fmt(o.annual.sda_min_da_pct, 0) + " % over the occupied hours (IES LM-83)"},
                      {"blinds", "none (the scene as given)"}};
  metrics["sda_" + lx_name(o.annual.da_threshold_lx) + "_" + fmt(o.annual.sda_min_da_pct, 0)] = sda;
  if (am.sda_blinds_pct) {
    const auto& groups = in.annual.aperture_groups;
    ordered_json blinds = {
        {"value_pct", *am.sda_blinds_pct},
        {"blinds_transmittance", *o.annual.blinds_transmittance},
        {"occupied_hours_closed", am.blinds_closed_hours},
        {"occupied_hours_not_complying", am.blinds_noncompliant_hours},
        {"rule", "in each occupied hour, aperture groups close, the one whose own direct sun puts the most points at "
                 ">= 1000 lx first, while more than 2 % of the points get >= 1000 lx of direct sun (IES LM-83)"}};
    if (groups.empty()) {
      blinds["model"] = "one aperture group (all openings): closed blinds scale all light by the transmittance "
                        "(a neutral filter); give --aperture-group to operate windows by their glass materials";
    } else {
      blinds["model"] = "closed blinds pass the transmittance of the light entering through their group's panes (a "
                        "neutral filter): E_blinds = E - sum over closed groups of (1 - tau)(E - E_black), E_black "
                        "from a transfer with the group's panes black, computed only for groups that close";
      ordered_json list = ordered_json::array();
      for (std::size_t g = 0; g < groups.size(); ++g)
        list.push_back({{"name", groups[g].name},
                        {"glass_materials", groups[g].glazings.size()},
                        {"closed_transmittance", groups[g].closed_transmittance},
                        {"occupied_hours_closed", am.group_closed_hours[g]},
                        {"closed_state_simulated", am.group_simulated[g] != 0}});
      blinds["aperture_groups"] = list;
    }
    metrics["sda_lm83_blinds"] = blinds;
  }
  metrics["ase_" + lx_name(o.annual.ase_threshold_lx) + "_" + fmt(o.annual.ase_hours, 0)] = {
      {"value_pct", am.ase_pct},
      {"definition", "% of the area where the direct sun alone (no interreflection, blinds open) gives >= " +
                         lx_name(o.annual.ase_threshold_lx) + " lx for more than " + fmt(o.annual.ase_hours, 0) +
                         " occupied hours (IES LM-83)"}};
  metrics["leed"] = {
      {"v4_1_points", am.leed_v41_points},
      {"v4_points", am.leed_v4_points},
      {"sda_used_pct", am.sda_blinds_pct.value_or(am.sda_pct)},
      {"sda_used", am.sda_blinds_pct ? "with LM-83 blinds" : "without blinds (LM-83 asks for blinds: give --blinds-transmittance)"},
      {"rule", "v4.1 EQc7 option 1: sDA300/50% >= 40 % -> 1, >= 55 % -> 2, >= 75 % -> 3 points; ASE1000,250 > 10 % needs "
               "a glare justification. v4: >= 55 % -> 2, >= 75 % -> 3, only with ASE <= 10 %"},
      {"ase_over_10_pct", am.ase_pct > 10.0}};
  if (!am.en17037.empty()) {
    ordered_json en;
    en["method"] = "EN 17037:2018 daylight provision, climate-based method: E_T over 50 % and E_TM over 95 % of the "
                   "reference plane for at least 50 % of the daylight hours";
    en["daylight_hours"] = {{"count", o.annual.en17037_hours},
                            {"rule", "the hours with the highest diffuse horizontal illuminance D_v of the hour's "
                                     "Perez sky; ties by the higher sun, then the earlier hour"},
                            {"median_diffuse_illuminance_lx", am.en17037_median_diffuse_lx}};
    en["note"] = "the reference plane is the sensor set as given (EN 17037 excludes a 0.5 m band along the walls)";
    ordered_json levels = ordered_json::array();
    for (const auto& e : am.en17037)
      levels.push_back(
          {{"level", std::string(e.level.name)}, {"target_illuminance_lx", e.level.target_lx},
           {"minimum_target_illuminance_lx", e.level.minimum_target_lx},
           {"per_hour", {{"reading", "each daylight hour meets E_T when >= 50 % of the area has E >= E_T (E_TM: 95 %); "
                                     "the level is met when both hold in >= 50 % of the daylight hours (ClimateStudio)"},
                         {"hours_target_met_pct", e.hours_target_met_pct},
                         {"hours_minimum_target_met_pct", e.hours_minimum_target_met_pct},
                         {"pass", e.per_hour_pass}}},
           {"per_sensor", {{"reading", "DA over the daylight hours per sensor; the level is met when DA_{E_T} >= 50 % "
                                       "on >= 50 % and DA_{E_TM} >= 50 % on >= 95 % of the area (honeybee en17037.py)"},
                           {"area_da_target_pct", e.area_da_target_pct},
                           {"area_da_minimum_target_pct", e.area_da_minimum_target_pct},
                           {"pass", e.per_sensor_pass}}}});
    en["levels"] = levels;
    metrics["en17037"] = en;
  } else {
    metrics["en17037"] = "not computed: the weather has fewer than " + std::to_string(o.annual.en17037_hours) + " hours";
  }
  auto stats = [](const std::vector<double>& v) {
    const auto s = dl::distribution_stats(v);
    return ordered_json{{"mean", s.mean}, {"min", s.min}, {"max", s.max}, {"median", s.median}};
  };
  metrics["per_sensor_stats"] = {{da_name, stats(pm.da_pct)}, {"mean_occupied_lx", stats(pm.mean_lx)}};
  summary["metrics"] = metrics;
  const auto& t = r.timings;
  const double share = t.total_cpu_s > 0 ? 100.0 * t.projection_cpu_s / t.total_cpu_s : 0.0;
  summary["timings"] = {{"transfer_wall_s", t.transfer_wall_s}, {"transfer_cpu_s", t.transfer_cpu_s},
                        {"sky_cpu_s", t.sky_cpu_s}, {"sky_projection_cpu_s", t.projection_cpu_s},
                        {"sky_projection_share_pct", share}, {"sun_cpu_s", t.sun_cpu_s},
                        {"sun_bounce_cpu_s", t.sun_bounce_cpu_s}, {"products_cpu_s", t.product_cpu_s},
                        {"metrics_cpu_s", t.metrics_cpu_s}, {"blinds_cpu_s", t.blinds_cpu_s},
                        {"hourly_wall_s", t.hourly_wall_s},
                        {"annual_wall_s", t.total_wall_s}, {"annual_cpu_s", t.total_cpu_s},
                        {"peak_memory_mb", apps::peak_memory_mb()},
                        {"sun_rays", r.sun_rays}};

  // ---- Files (each written atomically; the directory is created) ----------------------------------------
  const fs::path out = o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + out.string() + "': " + ec.message());
  ordered_json mh;
  mh["units"] = "lx";
  mh["quantity"] = "illuminance at the sensors: sky + ground + sun + interreflected, the scene as given (no blinds)";
  mh["rows"] = {{"what", "weather records in the file's order (hours.csv: row, time, occupied, ...)"},
                {"count", H},
                {"first_time", weather.records.front().time_iso8601},
                {"last_time", weather.records.back().time_iso8601},
                {"time_reference", "each record's instant (EPW: mid-hour, local standard time); dark hours are 0"}};
  mh["columns"] = {{"what", "sensors in sensors.csv order"}, {"count", n}};
  mh["program"] = std::string("daylight annual ") + dl::version();
  mh["command_line"] = apps::command_line();
  apps::write_hourly_matrix(out / "illuminance.bin", r.illuminance_lx, H, n, mh);
  if (!r.illuminance_blinds_lx.empty()) {
    ordered_json bh = mh;
    bh["quantity"] = "illuminance at the sensors with the LM-83 blinds as operated (hours.csv blinds_closed_groups)";
    apps::write_hourly_matrix(out / "illuminance_blinds.bin", r.illuminance_blinds_lx, H, n, bh);
  }
  // Closed groups of an hour: names joined by ';' (the single group without --aperture-group: "openings").
  auto closed_names = [&](std::uint64_t mask) {
    std::string names;
    for (std::size_t g = 0; g < 64 && mask != 0; ++g, mask >>= 1) {
      if (!(mask & 1u)) continue;
      if (!names.empty()) names += ';';
      names += in.annual.aperture_groups.empty() ? std::string("openings") : in.annual.aperture_groups[g].name;
    }
    return names;
  };
  apps::write_file_atomically(out / "hours.csv", [&](std::ostream& f) {
    f << "# daylight annual " << dl::version() << ": " << apps::command_line() << "\n";
    apps::write_csv_row(f, {"row", "time", "occupied", "en17037_daylight_hour", "sun_altitude_deg", "sun_azimuth_deg",
                            "dni_w_m2", "dhi_w_m2", "diffuse_horizontal_lx", "sun_normal_lx", "clearness_bin",
                            "median_lx", "blinds_closed", "blinds_closed_groups"});
    for (std::size_t h = 0; h < H; ++h) {
      const auto& hi = r.hour_info[h];
      const auto& rec = weather.records[h];
      apps::write_csv_row(
          f, {std::to_string(h), rec.time_iso8601, in.hours[h].occupied ? "1" : "0",
              am.en17037_daylight_mask.empty() ? "" : (am.en17037_daylight_mask[h] ? "1" : "0"),
              hi.daylit ? fmt(dl::rad_to_deg(hi.sun_altitude_rad), 3) : "", hi.daylit ? fmt(dl::rad_to_deg(hi.sun_azimuth_rad), 3) : "",
              fmt(rec.direct_normal_irradiance_W_m2, 1), fmt(rec.diffuse_horizontal_irradiance_W_m2, 1),
              fmt(hi.diffuse_horizontal_lx, 1), fmt(hi.sun_normal_lx, 1), std::to_string(hi.clearness_bin),
              fmt(static_cast<double>(hi.median_lx), 1), hi.blinds_closed ? "1" : "0", closed_names(hi.blinds_closed_groups)});
    }
  });
  apps::write_file_atomically(out / "sensors.csv", [&](std::ostream& f) {
    f << "# daylight annual " << dl::version() << ": " << apps::command_line() << "\n";
    const std::string d = lx_name(o.annual.da_threshold_lx);
    std::vector<std::string> header{"sensor", "x", "y", "z", "nx", "ny", "nz", "da_" + d + "lx_pct", "cda_" + d + "lx_pct",
                                    "udi_below_100lx_pct", "udi_100_300lx_pct", "udi_300_3000lx_pct", "udi_above_3000lx_pct",
                                    "direct_sun_hours_" + lx_name(o.annual.ase_threshold_lx) + "lx", "mean_occupied_lx"};
    if (!pm.da_blinds_pct.empty()) header.push_back("da_" + d + "lx_blinds_pct");
    apps::write_csv_row(f, header);
    for (std::size_t i = 0; i < n; ++i) {
      const auto p = dl::scene_from_world(sensors[i].position, up, north_rad);
      const auto nn = dl::scene_from_world(sensors[i].normal, up, north_rad);
      std::vector<std::string> row{std::to_string(i), fmt(p.x, 4), fmt(p.y, 4), fmt(p.z, 4), fmt(nn.x, 4), fmt(nn.y, 4),
                                   fmt(nn.z, 4), fmt(pm.da_pct[i], 2), fmt(pm.cda_pct[i], 2),
                                   fmt(pm.udi[i].fell_short, 2), fmt(pm.udi[i].supplementary, 2),
                                   fmt(pm.udi[i].autonomous, 2), fmt(pm.udi[i].exceeded, 2),
                                   std::to_string(pm.direct_sun_hours[i]), fmt(pm.mean_lx[i], 1)};
      if (!pm.da_blinds_pct.empty()) row.push_back(fmt(pm.da_blinds_pct[i], 2));
      apps::write_csv_row(f, row);
    }
  });
  // Pictures: DA and ASE hours plans (outline, metre scale, 1–2–5 legends), the temporal map.
  const auto outline = apps::plan_outline(mesh, apps::plan_cut_height_m(sensors));
  const double cell_m = apps::plan_cell_size_m(sensors);
  double ext = 0.0;
  {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& s : sensors) {
      x0 = std::min(x0, s.position.x); x1 = std::max(x1, s.position.x);
      y0 = std::min(y0, s.position.y); y1 = std::max(y1, s.position.y);
    }
    ext = std::max(x1 - x0, y1 - y0) / cell_m + 1.0;
  }
  const int cell_px = std::clamp(static_cast<int>(900.0 / std::max(ext, 1.0)), 8, 56);
  {
    apps::PlanOptions plan;
    plan.title = "Daylight autonomy DA" + lx_name(o.annual.da_threshold_lx) + "  " +
                 (weather.location ? weather.location->city : o.weather);
    plan.scale = apps::one_two_five_scale(0.0, 100.0, render::PhotometricQuantity::Illuminance, "DA [%]");
    plan.decimals = 0;
    plan.cell_px = cell_px;
    plan.print_values = cell_px >= 40;
    plan.outline = outline;
    apps::write_png(out / "da.png", apps::render_plan(sensors, pm.da_pct, plan));
  }
  {
    std::vector<double> hours(n);
    for (std::size_t i = 0; i < n; ++i) hours[i] = static_cast<double>(pm.direct_sun_hours[i]);
    apps::PlanOptions plan;
    plan.title = "Direct sun >= " + lx_name(o.annual.ase_threshold_lx) + " lx, occupied hours (ASE " +
                 fmt(am.ase_pct, 1) + " %)";
    const double hmax = std::max(*std::max_element(hours.begin(), hours.end()), 2.0 * o.annual.ase_hours);
    plan.scale = apps::one_two_five_scale(0.0, hmax, render::PhotometricQuantity::Illuminance, "hours");
    plan.decimals = 0;
    plan.cell_px = cell_px;
    plan.print_values = cell_px >= 40;
    plan.outline = outline;
    apps::write_png(out / "ase.png", apps::render_plan(sensors, hours, plan));
  }
  {
    std::vector<double> med(H), hod(H);
    std::vector<int> doy(H);
    for (std::size_t h = 0; h < H; ++h) {
      const auto& rec = weather.records[h];
      med[h] = r.hour_info[h].daylit ? static_cast<double>(r.hour_info[h].median_lx) : std::nan("");
      // Columns by calendar date in a common year (TMY files take each month from another year, so the
      // records' own day numbers can jump at month ends); Feb 29 shares Feb 28's column.
      static constexpr int kDaysBefore[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
      doy[h] = rec.time.month == 2 && rec.time.day == 29 ? 59 : kDaysBefore[rec.time.month - 1] + rec.time.day;
      hod[h] = rec.time.hour + rec.time.minute / 60.0 + rec.time.second / 3600.0;
    }
    apps::TemporalMapOptions tm;
    tm.title = "Median illuminance of the sensors  " + (weather.location ? weather.location->city : o.weather);
    tm.scale = apps::one_two_five_scale(10.0, 100000.0, render::PhotometricQuantity::Illuminance, "E [lx]");
    apps::write_png(out / "temporal.png", apps::render_temporal_map(med, doy, hod, tm));
  }
  const double total_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["timings"]["total_wall_s"] = total_wall;
  apps::write_file_atomically(out / "summary.json", [&](std::ostream& f) { f << summary.dump(2) << "\n"; });

  // ---- Short report on stdout ---------------------------------------------------------------------------
  std::cout << "daylight annual: " << n << " sensors, " << H << " hours (" << r.daylit_hours << " daylit, "
            << am.occupied_hours << " occupied), Perez skies from " << o.weather << "\n";
  std::cout << "  sDA" << lx_name(o.annual.da_threshold_lx) << "/" << fmt(o.annual.sda_min_da_pct, 0) << "%: "
            << fmt(am.sda_pct, 1) << " %";
  if (am.sda_blinds_pct) std::cout << " (with LM-83 blinds " << fmt(*am.sda_blinds_pct, 1) << " %)";
  std::cout << "\n  ASE" << lx_name(o.annual.ase_threshold_lx) << "," << fmt(o.annual.ase_hours, 0) << ": "
            << fmt(am.ase_pct, 1) << " %\n";
  std::cout << "  LEED v4.1 daylight points: " << am.leed_v41_points << (am.sda_blinds_pct ? "" : " (sDA without blinds)")
            << "\n";
  for (const auto& e : am.en17037)
    std::cout << "  EN 17037 " << e.level.name << " (" << e.level.target_lx << " lx / " << e.level.minimum_target_lx
              << " lx): per hour " << (e.per_hour_pass ? "PASS" : "FAIL") << ", per sensor "
              << (e.per_sensor_pass ? "PASS" : "FAIL") << "\n";
  std::cout << "  time: " << fmt(t.total_cpu_s, 2) << " s CPU (transfer " << fmt(t.transfer_cpu_s, 2) << " s, skies "
            << fmt(t.sky_cpu_s, 2) << " s, sky projection " << fmt(t.projection_cpu_s, 2) << " s, sun "
            << fmt(t.sun_cpu_s + t.sun_bounce_cpu_s, 2) << " s, products " << fmt(t.product_cpu_s, 2) << " s), "
            << fmt(total_wall, 2) << " s wall\n";
  std::cout << "  outputs: " << (out / "summary.json").string() << ", sensors.csv, hours.csv, illuminance.bin, "
            << (r.illuminance_blinds_lx.empty() ? "" : "illuminance_blinds.bin, ") << "da.png, ase.png, temporal.png\n";
  return 0;
}

apps::CommandRun setup_annual(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_flag("--example", o->example,
               "Run the bundled example: the side-lit room (references/scenes) with the Chicago TMY3 year "
               "(references/weather); outputs in out/annual-example");
  o->frame.add_to(app);
  o->sensors.add_to(app);
  app.add_option("--weather", o->weather,
                 "Weather file: EnergyPlus .epw (location from its header) or .csv (time, dni_w_m2, dhi_w_m2[, "
                 "dew_point_c]; needs --lat/--lon)");
  o->sun.add_to(app, /*with_time=*/false, /*with_angles=*/false);
  app.add_option("--ground-reflectance", o->ground_reflectance, "Ground reflectance ρ_g, [0, 1]")->capture_default_str();
  app.add_option("--occupancy", o->occupancy,
                 "Occupied hours: HH:MM-HH:MM local standard time every day, or a CSV with a column `occupied` (0/1), "
                 "one row per weather record")
      ->capture_default_str();
  o->simulation.add_to(app);
  app.add_option("--sun-bounce", o->sun_bounce,
                 "The sun's interreflected light: patches (the sun in the interreflected sky patches, free per hour), "
                 "gather (per-hour gather, slow), none")
      ->capture_default_str();
  app.add_option("--sky-tolerance", o->annual.sky_integration_tolerance,
                 "Each hour's sky normalisation Dv/Lz: 0 = the sky patches' own quadrature (within 1e-6 of the "
                 "adaptive integral), else the relative tolerance of the adaptive integral [1e-14, 0.01]")
      ->capture_default_str();
  app.add_option("--da-threshold", o->annual.da_threshold_lx, "DA, cDA and sDA illuminance threshold, lx (0, 1e5]")
      ->capture_default_str();
  app.add_option("--sda-fraction", o->annual.sda_min_da_pct, "sDA: DA needed over the area, % [0, 100]")->capture_default_str();
  app.add_option("--ase-threshold", o->annual.ase_threshold_lx, "ASE: direct-sun illuminance, lx (0, 1e5]")
      ->capture_default_str();
  app.add_option("--ase-hours", o->annual.ase_hours, "ASE: more than this many occupied hours [0, 8784]")->capture_default_str();
  app.add_option("--blinds-transmittance", o->blinds_transmittance,
                 "LM-83 blinds: close by the hourly 2 % rule and pass this fraction of the light [0, 1] (a neutral "
                 "filter; without --aperture-group all openings are one group); sDA is then also given with blinds, "
                 "and illuminance_blinds.bin written");
  app.add_option("--aperture-group", o->aperture_groups,
                 "LM-83 window group: glass material names of the scene, comma-separated, whose blinds open and close "
                 "together (repeat for more groups, at most 64); needs --blinds-transmittance. The closed state of a "
                 "group is simulated only if some occupied hour closes it");
  app.add_option("--out", o->out, "Output directory (created): summary.json, sensors.csv, hours.csv, illuminance.bin, "
                                  "da.png, ase.png, temporal.png");
  app.add_flag("--quiet", o->quiet, "No progress bar or warnings on stderr");
  return [o] { return run(*o); };
}

const apps::CommandRegistration kRegistration{
    "annual", "Annual climate-based daylight from a weather file: Perez skies, hourly illuminance, sDA, ASE, DA, UDI, EN 17037",
    &setup_annual};

}  // namespace
