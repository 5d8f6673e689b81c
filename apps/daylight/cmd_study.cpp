// `daylight study` — the main job: illuminance and daylight factor on a sensor grid, sun exposure, a
// false-colour plan, EN 17037's daylight-factor method. See apps/common/include/apps/study.hpp.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "apps/image_io.hpp"
#include "apps/plan.hpp"
#include "apps/progress.hpp"
#include "apps/materials.hpp"
#include "apps/sensor_options.hpp"
#include "apps/simulation_options.hpp"
#include "apps/sky_options.hpp"
#include "apps/study.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/study_metrics.hpp"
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
  std::vector<std::string> times;
  std::string from, to, step = "1h";
  apps::SkyOptions sky;
  apps::SunOptions sun;
  apps::SimulationOptions simulation;
  std::vector<double> df_thresholds_pct{1.0, 2.0, 5.0};
  std::vector<double> lux_thresholds{100.0, 300.0, 500.0, 750.0};
  std::optional<double> median_diffuse_lx;
  std::optional<double> df_target_pct, df_minimum_target_pct;
  int reference_paths = 0;
  int reference_bounces = 8;
  std::string out;
  bool quiet = false;
};

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

ordered_json stats_json(const dl::DistributionStats& s, const char* unit) {
  return {{"unit", unit},       {"mean", s.mean},     {"min", s.min},
          {"max", s.max},       {"median", s.median}, {"uniformity_min_over_mean", s.uniformity}};
}

void apply_example_defaults(Options& o) {
  const fs::path dir = DAYLIGHT_EXAMPLE_DIR;
  if (o.frame.scene.empty()) o.frame.scene = (dir / "sidelit_room.obj").string();
  if (o.sensors.sources() == 0) o.sensors.csv = (dir / "sidelit_room_sensors.csv").string();
  if (o.sun.latitude.empty() && o.sun.longitude.empty()) {
    o.sun.latitude = "51.4779";  // Royal Observatory Greenwich
    o.sun.longitude = "-0.0015";
  }
  if (o.times.empty() && o.from.empty()) {
    o.from = "2026-03-20T08:00:00Z";  // the March equinox
    o.to = "2026-03-20T16:00:00Z";
  }
  if (!o.median_diffuse_lx && !o.df_target_pct) o.median_diffuse_lx = 15000.0;
  if (o.out.empty()) o.out = "out/example";
}

int run(Options o) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (o.example) apply_example_defaults(o);
  // ---- Validate everything before any work -----------------------------------------------------------
  if (o.frame.scene.empty()) throw dl::InvalidArgument("the scene file is required: SCENE or --scene FILE (or --example)");
  if (o.out.empty()) throw dl::InvalidArgument("--out DIR is required");
  o.frame.validate();
  o.sensors.validate(o.frame, /*required=*/true);
  const dl::UpAxis up = o.frame.up_axis();
  const double north_rad = o.frame.north_rad();
  dl::SkySpec sky = o.sky.spec();
  (void)o.sun.location();
  (void)o.sun.atmosphere();
  (void)o.sun.sun_algorithm();
  std::vector<std::string> times;
  double step_h = 0.0;
  if (!o.times.empty() && !o.from.empty()) throw dl::InvalidArgument("give --time or --from/--to/--step, not both");
  if (!o.from.empty() || !o.to.empty()) {
    if (o.from.empty() || o.to.empty()) throw dl::InvalidArgument("--from and --to must be given together");
    times = apps::time_series(o.from, o.to, o.step, 10000);
    step_h = apps::parse_duration_s(o.step) / 3600.0;
  } else {
    times = o.times;
  }
  if (times.empty()) throw dl::InvalidArgument("no times: give --time T[,T...] or --from/--to/--step");
  for (const auto& t : times) (void)dl::parse_iso8601(t);
  // An hdr: map is one instant: each time's sun (from --lat/--lon and the time) lights it with the map's
  // E_vn; a warning when the map's own sun is far from the first time's.
  if (sky.model == dl::SkyModelKind::Tabulated)
    apps::check_hdr_sun(sky, o.sky, apps::resolve_sun_at(o.sun, o.sun.instant(times.front()), 0).angles,
                        "--time " + times.front());
  for (double t : o.df_thresholds_pct) dl::require_in_range("--df-thresholds", t, 0.0, 100.0, "%");
  for (double t : o.lux_thresholds) dl::require_in_range("--lux-thresholds", t, 0.0, 2e5, "lx");
  if (o.df_target_pct) dl::require_in_range("--df-target", *o.df_target_pct, 0.0, 100.0, "%");
  if (o.df_minimum_target_pct) dl::require_in_range("--df-minimum-target", *o.df_minimum_target_pct, 0.0, 100.0, "%");
  if (o.df_target_pct.has_value() != o.df_minimum_target_pct.has_value())
    throw dl::InvalidArgument("--df-target and --df-minimum-target must be given together");
  if (o.median_diffuse_lx) dl::require_in_range("--median-diffuse-illuminance", *o.median_diffuse_lx, 1.0, 1e5, "lx");
  const apps::StudySettings settings = o.simulation.resolve();

  // ---- Inputs -------------------------------------------------------------------------------------------
  apps::StudyInput in;
  apps::SceneLoadReport load_report;
  in.mesh = o.frame.load(&load_report);
  ordered_json scene_json = o.frame.summary_json(in.mesh);
  const ordered_json materials_json = apps::materials_listing(in.mesh.materials, in.mesh.material_use());
  in.sensors = o.sensors.resolve(in.mesh, o.frame);
  o.frame.print_summary(in.mesh, load_report, o.quiet);  // after every input is read: bad input gives one line
  in.sun = o.sun;
  in.sky = sky;
  in.times = times;
  in.step_h = step_h;
  in.settings = settings;
  in.reference_paths = o.reference_paths;
  in.reference_bounces = o.reference_bounces;

  // ---- Compute --------------------------------------------------------------------------------------------
  apps::ProgressBar bar("daylight study", o.quiet);
  const auto r = apps::run_study(in, [&](double f) { return bar.update(f); });
  bar.finish();

  // ---- Summaries ------------------------------------------------------------------------------------------
  const std::size_t n = r.sensors.size();
  ordered_json summary;
  summary["program"] = {{"name", "daylight study"}, {"version", dl::version()}, {"command_line", apps::command_line()}};
  scene_json["triangles"] = r.scene_triangles;
  scene_json["bounce_mesh_triangles"] = r.bounce_triangles;
  summary["scene"] = scene_json;
  summary["materials"] = materials_json;
  summary["sensors"] = {{"count", n}, {"source", o.sensors.description()}};
  const auto loc = o.sun.location();
  summary["location"] = {{"latitude_deg", loc.latitude_deg}, {"longitude_deg", loc.longitude_deg}, {"elevation_m", loc.elevation_m}};
  summary["sky"] = {{"model", dl::sky_model_name(sky.model, sky.cie_type)},
                    {"zenith_luminance_model", dl::to_string(sky.zenith_model)},
                    {"ground_reflectance", sky.ground_reflectance},
                    {"turbidity", sky.turbidity}};
  summary["settings"] = o.simulation.summary_json();
  summary["settings"]["sun_algorithm"] = o.sun.algorithm;
  {
    std::size_t patch_times = 0;
    for (const auto& st : r.times) patch_times += st.basis == dl::SkyBasis::Patches ? 1 : 0;
    summary["sky_representation"] = {
        {"basis", patch_times == 0 ? "sh" : patch_times == r.times.size() ? "patches" : "mixed"},
        {"times_in_sh", r.times.size() - patch_times},
        {"times_in_patches", patch_times},
        {"transfer_has_patches", r.patch_transfer},
        {"rule", "SH where its error bound B_SH = ∫|L − L_SH| dω is within sh_error_target × D_v (then exact for "
                 "band-limited skies), else daylight coefficients on Reinhart sky patches (MF sky_patches_mf for the "
                 "direct light, bounce_sky_patches_mf for the interreflected light) × each patch's exact mean luminance"},
        {"error_bounds", "per time: sh_error_bound_lx (B_SH) and patch_error_bound_lx (B_P = ½∫|L − L̄_p| dω) bound the "
                         "sky-discretisation error of any sensor's direct sky illuminance, whatever it sees; the ray noise "
                         "comes on top (references/accuracy/accuracy.md)"}};
  }
  summary["transfer"] = r.transfer_summary;
  summary["transfer_stats"] = apps::transfer_stats_json(r.transfer_direct_stats, r.transfer_bounce_stats);
  ordered_json jt = ordered_json::array();
  for (const auto& st : r.times) {
    std::vector<double> total(n);
    for (std::size_t i = 0; i < n; ++i) total[i] = st.parts[i].total_lx();
    ordered_json t = {{"time", st.time_iso8601},
                      {"sun_altitude_deg", dl::rad_to_deg(st.sun.angles.altitude_rad)},
                      {"sun_azimuth_deg", dl::rad_to_deg(st.sun.angles.azimuth_rad)},
                      {"zenith_luminance_cd_m2", st.zenith_luminance_cd_m2},
                      {"diffuse_horizontal_illuminance_lx", st.diffuse_horizontal_lx},
                      {"sun_normal_illuminance_lx", st.sun_normal_lx},
                      {"ground_luminance_cd_m2", st.ground_luminance_cd_m2},
                      {"weight_h", st.weight_h},
                      {"sky_basis", dl::to_string(st.basis)},
                      {"sh_error_bound_lx", st.sh_error_bound_lx},
                      {"patch_error_bound_lx", st.patch_error_bound_lx},
                      {"illuminance", stats_json(dl::distribution_stats(total), "lx")}};
    ordered_json fr;
    for (double th : o.lux_thresholds) fr[fmt(th, 0) + "_lx"] = dl::fraction_at_least(total, th);
    t["area_fraction_at_least"] = fr;
    if (!st.daylight_factor_pct.empty()) t["daylight_factor"] = stats_json(dl::distribution_stats(st.daylight_factor_pct), "%");
    jt.push_back(t);
  }
  summary["times"] = jt;
  std::optional<dl::DistributionStats> df_stats;
  if (r.mean_daylight_factor_pct) {
    const auto& df = *r.mean_daylight_factor_pct;
    df_stats = dl::distribution_stats(df);
    ordered_json d = stats_json(*df_stats, "%");
    ordered_json fr;
    for (double th : o.df_thresholds_pct) fr[fmt(th, 2) + "_pct"] = dl::fraction_at_least(df, th);
    d["area_fraction_at_least"] = fr;
    d["definition"] = "interior illuminance (sky + ground + interreflected) / unobstructed horizontal sky illuminance × 100, mean over the times";
    summary["daylight_factor"] = d;
    ordered_json en;
    en["method"] = "EN 17037:2018 daylight-factor method (Annex A): DF >= D_T over 50 % and DF >= D_TM over 95 % of the reference plane";
    en["note"] = "the reference plane is the sensor set as given (EN 17037 excludes a 0.5 m band along the walls)";
    if (o.median_diffuse_lx) {
      en["median_external_diffuse_illuminance_lx"] = *o.median_diffuse_lx;
      if (o.example) en["median_external_diffuse_illuminance_source"] = "example value; use the national annex value of the site";
      ordered_json levels = ordered_json::array();
      for (const auto& level : dl::kEn17037Levels) {
        const auto e = dl::evaluate_en17037_df(df, level, *o.median_diffuse_lx);
        levels.push_back({{"level", std::string(level.name)}, {"target_illuminance_lx", level.target_lx},
                          {"minimum_target_illuminance_lx", level.minimum_target_lx},
                          {"target_df_pct", e.target_df_pct}, {"minimum_target_df_pct", e.minimum_target_df_pct},
                          {"fraction_at_target", e.fraction_at_target},
                          {"fraction_at_minimum_target", e.fraction_at_minimum_target},
                          {"pass_target", e.pass_target}, {"pass_minimum_target", e.pass_minimum_target},
                          {"pass", e.pass}});
      }
      en["levels"] = levels;
    }
    if (o.df_target_pct) {
      const double ft = dl::fraction_at_least(df, *o.df_target_pct);
      const double fm = dl::fraction_at_least(df, *o.df_minimum_target_pct);
      en["custom"] = {{"target_df_pct", *o.df_target_pct}, {"minimum_target_df_pct", *o.df_minimum_target_pct},
                      {"fraction_at_target", ft}, {"fraction_at_minimum_target", fm},
                      {"pass", ft >= 0.5 - 1e-12 && fm >= 0.95 - 1e-12}};
    }
    summary["en17037"] = en;
  } else {
    summary["daylight_factor"] = "not computed: the sky model has a sun (daylight factor is defined under overcast skies)";
  }
  const auto sun_stats = dl::distribution_stats(r.sun_hours);
  summary["sun_exposure"] = {{"hours_per_sensor", r.sun_hours}, {"stats", stats_json(sun_stats, "h")},
                             {"definition", "sum over the times of the visible fraction of the sun's disc × the hours each time stands for"}};
  const double cpu_total = r.timings.total_cpu_s;
  std::optional<double> reference_mean_rel_error;
  if (o.reference_paths > 0) {
    // Relative error of each sensor's total against the brute-force reference, over all times.
    std::vector<double> rel;
    double max_rel = 0.0;
    for (const auto& st : r.times)
      for (std::size_t i = 0; i < n; ++i)
        if (st.reference_total_lx[i] > 0.0) {
          rel.push_back(std::abs(st.parts[i].total_lx() - st.reference_total_lx[i]) / st.reference_total_lx[i]);
          max_rel = std::max(max_rel, rel.back());
        }
    double mean = 0.0;
    for (double x : rel) mean += x;
    mean = rel.empty() ? 0.0 : mean / static_cast<double>(rel.size());
    reference_mean_rel_error = mean;
    double se = 0.0;
    std::size_t m = 0;
    for (const auto& st : r.times)
      for (std::size_t i = 0; i < n; ++i)
        if (st.reference_total_lx[i] > 0.0) { se += st.reference_standard_error_lx[i] / st.reference_total_lx[i]; ++m; }
    summary["reference"] = {{"paths", o.reference_paths}, {"bounces", o.reference_bounces},
                            {"mean_relative_error", mean}, {"max_relative_error", max_rel},
                            {"reference_mean_relative_standard_error", m ? se / static_cast<double>(m) : 0.0},
                            {"wall_s", r.timings.reference_wall_s}};
  }
  summary["timings"] = {{"load_wall_s", r.timings.load_wall_s}, {"transfer_wall_s", r.timings.transfer_wall_s},
                        {"sun_wall_s", r.timings.sun_wall_s}, {"evaluate_wall_s", r.timings.evaluate_wall_s},
                        {"study_wall_s", r.timings.total_wall_s}, {"study_cpu_s", cpu_total},
                        {"transfer_cpu_s", r.timings.transfer_cpu_s}, {"sun_and_evaluate_cpu_s", r.timings.sun_cpu_s},
                        {"peak_memory_mb", apps::peak_memory_mb()}};

  // ---- Files (each written atomically; the directory is created) ----------------------------------------
  const fs::path out = o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + out.string() + "': " + ec.message());
  apps::write_file_atomically(out / "sensors.csv", [&](std::ostream& f) {
    f << "# daylight study " << dl::version() << ": " << apps::command_line() << "\n";
    std::vector<std::string> header{"time", "sensor", "x", "y", "z", "nx", "ny", "nz", "sky_lx", "ground_lx",
                                    "sun_direct_lx", "interreflected_lx", "total_lx", "daylight_factor_pct",
                                    "sun_visibility"};
    if (o.reference_paths > 0) {
      header.push_back("reference_total_lx");
      header.push_back("reference_standard_error_lx");
    }
    apps::write_csv_row(f, header);
    for (const auto& st : r.times)
      for (std::size_t i = 0; i < n; ++i) {
        const auto p = dl::scene_from_world(r.sensors[i].position, up, north_rad);
        const auto nn = dl::scene_from_world(r.sensors[i].normal, up, north_rad);
        const auto& e = st.parts[i];
        std::vector<std::string> row{st.time_iso8601, std::to_string(i), fmt(p.x, 4), fmt(p.y, 4), fmt(p.z, 4),
                                     fmt(nn.x, 4), fmt(nn.y, 4), fmt(nn.z, 4), fmt(e.sky_lx, 3), fmt(e.ground_lx, 3),
                                     fmt(e.sun_lx, 3), fmt(e.interreflected_lx, 3), fmt(e.total_lx(), 3),
                                     st.daylight_factor_pct.empty() ? "" : fmt(st.daylight_factor_pct[i], 4),
                                     fmt(st.sun_visibility[i], 4)};
        if (o.reference_paths > 0) {
          row.push_back(fmt(st.reference_total_lx[i], 3));
          row.push_back(fmt(st.reference_standard_error_lx[i], 3));
        }
        apps::write_csv_row(f, row);
      }
  });
  apps::PlanOptions plan;
  std::vector<double> plan_values(n);
  if (r.mean_daylight_factor_pct) {
    plan_values = *r.mean_daylight_factor_pct;
    plan.title = "Daylight factor  " + dl::sky_model_name(sky.model, sky.cie_type);
    plan.scale.title = "DF [%]";
    plan.decimals = 1;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (const auto& st : r.times) sum += st.parts[i].total_lx();
      plan_values[i] = sum / static_cast<double>(r.times.size());
    }
    plan.title = "Mean illuminance  " + dl::sky_model_name(sky.model, sky.cie_type);
    plan.scale.title = "E [lx]";
    plan.decimals = 0;
  }
  {
    // Legend at 1–2–5 steps (log in whole decades when the values span more than a factor 20, as a
    // side-lit room does), the room's outline cut 0.5 m above the work plane, a metre scale.
    const auto [vmin, vmax] = std::minmax_element(plan_values.begin(), plan_values.end());
    const std::string legend_title = plan.scale.title;
    plan.scale = apps::one_two_five_scale(*vmin, *vmax, render::PhotometricQuantity::Illuminance, legend_title);
    plan.outline = apps::plan_outline(in.mesh, apps::plan_cut_height_m(r.sensors));
  }
  apps::write_png(out / "plan.png", apps::render_plan(r.sensors, plan_values, plan));
  const double total_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["timings"]["total_wall_s"] = total_wall;
  // Names and paths come from files in any encoding: bytes that are not UTF-8 become U+FFFD, not an exception.
  apps::write_file_atomically(out / "summary.json", [&](std::ostream& f) {
    f << summary.dump(2, ' ', false, ordered_json::error_handler_t::replace) << "\n";
  });

  // ---- Short report on stdout ---------------------------------------------------------------------------
  std::cout << "daylight study: " << n << " sensors, " << r.times.size() << " time(s), sky "
            << dl::sky_model_name(sky.model, sky.cie_type) << ", " << settings.bands << " bands, " << settings.rays
            << " rays, " << settings.bounces << " bounces (" << settings.bounce_rays << " rays each)\n";
  {
    std::size_t patch_times = 0;
    double worst_bound_pct = 0.0;
    for (const auto& st : r.times) {
      const bool p = st.basis == dl::SkyBasis::Patches;
      patch_times += p ? 1 : 0;
      if (st.diffuse_horizontal_lx > 0.0)
        worst_bound_pct = std::max(worst_bound_pct, 100.0 * (p ? st.patch_error_bound_lx : st.sh_error_bound_lx) /
                                                        st.diffuse_horizontal_lx);
    }
    std::cout << "  sky representation: ";
    if (patch_times == 0) std::cout << "SH (" << settings.bands << " bands) at every time";
    else
      std::cout << "sky patches (Reinhart MF " << settings.sky_patches << ") at " << patch_times << " of " << r.times.size()
                << " times" << (patch_times < r.times.size() ? ", SH at the others" : "");
    std::cout << "; sky error bound up to " << fmt(worst_bound_pct, 3) << " % of D_v\n";
  }
  if (df_stats) {
    std::cout << "  daylight factor: mean " << fmt(df_stats->mean, 2) << " %, median " << fmt(df_stats->median, 2)
              << " %, min " << fmt(df_stats->min, 2) << " %, max " << fmt(df_stats->max, 2) << " %, uniformity "
              << fmt(df_stats->uniformity, 3) << "\n";
    if (summary["en17037"].contains("levels"))
      for (const auto& l : summary["en17037"]["levels"])
        std::cout << "  EN 17037 " << l["level"].get<std::string>() << " (D_T " << fmt(l["target_df_pct"].get<double>(), 2)
                  << " % over 50 %, D_TM " << fmt(l["minimum_target_df_pct"].get<double>(), 2)
                  << " % over 95 %): " << (l["pass"].get<bool>() ? "PASS" : "FAIL") << "\n";
  } else {
    const auto& st = r.times.front();
    std::vector<double> total(n);
    for (std::size_t i = 0; i < n; ++i) total[i] = st.parts[i].total_lx();
    const auto s = dl::distribution_stats(total);
    std::cout << "  illuminance at " << st.time_iso8601 << ": mean " << fmt(s.mean, 0) << " lx, min " << fmt(s.min, 0)
              << " lx, max " << fmt(s.max, 0) << " lx\n";
  }
  std::cout << "  sun exposure: mean " << fmt(sun_stats.mean, 2) << " h, max " << fmt(sun_stats.max, 2) << " h\n";
  if (reference_mean_rel_error)
    std::cout << "  vs brute-force reference (" << o.reference_paths << " paths, " << o.reference_bounces
              << " bounces): mean relative error " << fmt(100.0 * *reference_mean_rel_error, 2) << " %\n";
  std::cout << "  time: " << fmt(cpu_total, 2) << " s CPU, " << fmt(total_wall, 2) << " s wall\n";
  std::cout << "  outputs: " << (out / "sensors.csv").string() << ", " << (out / "summary.json").string() << ", "
            << (out / "plan.png").string() << "\n";
  return 0;
}

apps::CommandRun setup_study(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_flag("--example", o->example,
               "Run the bundled example: the side-lit room (references/scenes), Greenwich, 2026-03-20 08:00–16:00 UTC hourly, CIE overcast sky; outputs in out/example");
  o->frame.add_to(app);
  o->sensors.add_to(app);
  app.add_option("--time", o->times, "Time(s), ISO 8601 with offset; comma-separated list allowed")->delimiter(',');
  app.add_option("--from", o->from, "First time of a series, ISO 8601");
  app.add_option("--to", o->to, "Last time of a series, ISO 8601");
  app.add_option("--step", o->step, "Step of the series: 15min, 1h, 1d, ...")->capture_default_str();
  o->sun.add_to(app, /*with_time=*/false, /*with_angles=*/false);
  o->sky.add_to(app, "cie-overcast");
  o->simulation.add_to(app);
  app.add_option("--df-thresholds", o->df_thresholds_pct, "Daylight factors (%) whose area fractions are reported")->delimiter(',')->capture_default_str();
  app.add_option("--lux-thresholds", o->lux_thresholds, "Illuminances (lx) whose area fractions are reported")->delimiter(',')->capture_default_str();
  app.add_option("--median-diffuse-illuminance", o->median_diffuse_lx,
                 "EN 17037: the site's median external diffuse illuminance E_v,d,med, lx [1, 1e5] (national annex)");
  app.add_option("--df-target", o->df_target_pct, "EN 17037 custom target D_T, % (with --df-minimum-target)");
  app.add_option("--df-minimum-target", o->df_minimum_target_pct, "EN 17037 custom minimum target D_TM, %");
  app.add_option("--reference-paths", o->reference_paths,
                 "Also trace the brute-force reference (no SH) with N paths per sensor and report the error [1, 1e8]");
  app.add_option("--reference-bounces", o->reference_bounces, "Reflections per reference path [0, 1000]")->capture_default_str();
  app.add_option("--out", o->out, "Output directory (created): sensors.csv, summary.json, plan.png");
  app.add_flag("--quiet", o->quiet, "No progress bar or warnings on stderr");
  return [o] { return run(*o); };
}

const apps::CommandRegistration kRegistration{
    "study", "Daylight study: illuminance, daylight factor, sun exposure and EN 17037 on a sensor grid", &setup_study};

}  // namespace
