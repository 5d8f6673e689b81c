// `daylight accuracy` — what accuracy costs in time: runs the sweeps of the benchmarks against their
// references and writes one report, accuracy.md, with PNG plots (each with its Pareto front):
//   1. sun algorithms vs an independent ephemeris (ERFA, references/sun_erfa_positions.csv);
//   2. SH bands per sky type: unobstructed horizontal and vertical illuminance from n-band SH against the
//      direct adaptive quadrature of the same sky, with and without windowing, and the projection time;
//   3. the study pipeline on the example room (rays, bounce rays, bounces) against the converged
//      brute-force reference (references/sidelit_room_overcast_df_reference.csv), error vs total CPU time;
//   4. CIE 171:2006 tests 5.9, 5.11, 5.13, 5.14 (16 skies) against an independent quadrature: SH at 3, 5, 8
//      and 16 bands and the sky patches at three settings, with CPU time (apps/cie171.hpp);
//   5. the side-lit room under cie:12, cie:7 and intermediate with the sun at three positions against the
//      brute-force tracer (references/accuracy/sidelit_room_*_reference.csv).
// Times are CPU times (std::clock of this process) of repeated runs, median of several repeats.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "apps/command.hpp"
#include "apps/cie171.hpp"
#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "apps/image_io.hpp"
#include "apps/plot.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/study.hpp"
#include "daylight/error.hpp"
#include "daylight/math.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"
#include "daylight/transfer_data.hpp"
#include "daylight/pipeline/study.hpp"
#include "daylight/version.hpp"

#ifndef DAYLIGHT_EXAMPLE_DIR
#define DAYLIGHT_EXAMPLE_DIR "references/scenes"
#endif

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string out = "out/accuracy";
  bool quick = false;
  std::string reference;
  int threads = 0;
};

volatile double g_sink = 0.0;

double cpu_now_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// printf-style formatting of one double; every caller passes a literal (checked by eye, not by -Wformat).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string fmt(double v, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
#pragma GCC diagnostic pop

const render::Rgb8 kColours[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {148, 103, 189},
                                 {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}};

// ---- 1. Sun algorithms ---------------------------------------------------------------------------------

void sun_section(std::ostream& md, const fs::path& out, bool quick) {
  const auto table = apps::read_csv_file(std::string(DAYLIGHT_EXAMPLE_DIR) + "/../sun_erfa_positions.csv");
  const auto c_jd = table.require_column("jd_ut", "sun_erfa_positions.csv");
  const auto c_dt = table.require_column("delta_t_s", "");
  const auto c_lat = table.require_column("lat_deg", "");
  const auto c_lon = table.require_column("lon_deg", "");
  const auto c_el = table.require_column("elev_m", "");
  const auto c_e = table.require_column("elevation_deg", "");
  const auto c_a = table.require_column("azimuth_deg", "");
  struct Row { dl::Instant t; dl::Location loc; dl::Vec3 ref; };
  std::vector<Row> rows;
  for (const auto& r : table.rows) {
    Row x;
    x.t = dl::Instant::from_jd_ut(apps::parse_double(r[c_jd], "jd"), apps::parse_double(r[c_dt], "dt"));
    x.loc = dl::Location::from_degrees(apps::parse_double(r[c_lat], "lat"), apps::parse_double(r[c_lon], "lon"),
                                       apps::parse_double(r[c_el], "elev"));
    x.ref = dl::direction_from_horizontal(dl::deg_to_rad(apps::parse_double(r[c_e], "e")),
                                          dl::deg_to_rad(apps::parse_double(r[c_a], "a")));
    rows.push_back(x);
  }
  const dl::Atmosphere no_refraction{0.0, 15.0};
  struct Case { const char* name; dl::SunAlgorithm alg; bool in_range_only; };
  const Case cases[] = {{"SPA, 1950-2100", dl::SunAlgorithm::Spa, false},
                        {"fast (PSA), inside its range", dl::SunAlgorithm::Fast, true},
                        {"fast with fall-back, 1950-2100", dl::SunAlgorithm::Fast, false}};
  md << "## 1. Sun position algorithms\n\nAgainst ERFA 2.0 (IAU 2006/2000A) topocentric positions without "
        "refraction at " << rows.size() << " random instants 1950-2100 (references/sun_erfa_positions.csv). "
        "Error = angle between the two sun directions. CPU time per evaluation, median of " << (quick ? 2 : 5) << " repeats.\n\n"
        "| algorithm | points | max error [deg] | RMS error [deg] | CPU time per evaluation [us] |\n|---|---|---|---|---|\n";
  apps::PlotSpec plot;
  plot.title = "Sun position: error vs time";
  plot.x_label = "CPU time per evaluation [us]";
  plot.y_label = "max angular error [deg]";
  int colour = 0;
  const int repeats = quick ? 2 : 5;
  for (const auto& c : cases) {
    std::vector<const Row*> use;
    for (const auto& r : rows)
      if (!c.in_range_only || dl::fast_algorithm_in_range(r.t.jd_ut)) use.push_back(&r);
    double max_err = 0.0, sum2 = 0.0;
    for (const Row* r : use) {
      const auto p = dl::solar_position(r->t, r->loc, no_refraction, c.alg);
      const double e = dl::rad_to_deg(dl::angle_between_rad(p.direction(), r->ref));
      max_err = std::max(max_err, e);
      sum2 += e * e;
    }
    std::vector<double> times;
    for (int k = 0; k < repeats; ++k) {
      const double t0 = cpu_now_s();
      double sink = 0.0;
      for (int pass = 0; pass < (quick ? 1 : 5); ++pass)
        for (const Row* r : use) sink += dl::solar_position(r->t, r->loc, no_refraction, c.alg).zenith_rad;
      times.push_back((cpu_now_s() - t0) / (static_cast<double>(use.size()) * (quick ? 1 : 5)) * 1e6);
      g_sink = sink;  // the loop's result is used: the compiler cannot drop it
    }
    const double us = median(times);
    md << "| " << c.name << " | " << use.size() << " | " << fmt(max_err, "%.5f") << " | "
       << fmt(std::sqrt(sum2 / static_cast<double>(use.size())), "%.5f") << " | " << fmt(us, "%.2f") << " |\n";
    plot.series.push_back({c.name, {{us, max_err}}, kColours[colour++ % 8], false});
  }
  apps::write_png(out / "sun_algorithms.png", apps::render_plot(plot));
  md << "\n![sun algorithms](sun_algorithms.png)\n\n";
}

// ---- 2. SH bands per sky type ----------------------------------------------------------------------------

void sh_section(std::ostream& md, const fs::path& out, bool quick) {
  const char* skies[] = {"cie-overcast", "cie:1", "cie:7", "cie:12", "cie:15", "cie-clear", "intermediate"};
  const double altitudes_deg[] = {15.0, 45.0};
  const std::vector<int> bands_list = quick ? std::vector<int>{2, 3, 5} : std::vector<int>{2, 3, 4, 5, 6, 8, 10, 12, 16};
  md << "## 2. SH bands per sky type\n\nUnobstructed illuminance from n-band SH, E = pi (sum L_i T_i + L_g T_g) "
        "with the exact horizon-clipped transfer, against the direct adaptive quadrature of the same sky "
        "(Sky::illuminance). Planes: horizontal, and vertical facing the sun's azimuth (the hardest case: the "
        "circumsolar peak). Sun azimuth 180 deg. Projection time: one SkyProjector::project per frame (sky at "
        "the quadrature nodes + one matrix-vector product), CPU, median of repeats.\n\n"
        "| sky | sun altitude [deg] | bands | window | horizontal error [%] | vertical error [%] | project [us] |\n"
        "|---|---|---|---|---|---|---|\n";
  apps::PlotSpec plot;
  plot.title = "Sky SH: vertical illuminance error vs projection time (sun 15 deg)";
  plot.x_label = "projection CPU time per frame [us]";
  plot.y_label = "relative error [%]";
  int colour = 0;
  for (const char* sky_name : skies) {
    for (double alt : altitudes_deg) {
      for (auto window : {dl::sh::Window::None, dl::sh::Window::Hanning}) {
        apps::SkyOptions so;
        so.sky = sky_name;
        so.zenith_luminance_cd_m2 = 10000.0;
        const dl::Sky sky(so.spec(), {dl::deg_to_rad(alt), dl::kPi});
        const dl::Vec3 up{0, 0, 1};
        const dl::Vec3 facing = dl::direction_from_horizontal(0.0, dl::kPi);
        const auto Eh = sky.illuminance(up), Ev = sky.illuminance(facing);
        apps::PlotSeries series;
        series.label = std::string(sky_name) + (window == dl::sh::Window::None ? "" : " hanning");
        series.colour = kColours[colour % 8];
        for (int b : bands_list) {
          const dl::SkyProjector projector(b, 0, 0, window);
          std::vector<double> L(static_cast<std::size_t>(b * b)), scratch(projector.scratch_size());
          std::vector<double> times;
          const int reps = quick ? 20 : 200;
          for (int k = 0; k < 5; ++k) {
            const double t0 = cpu_now_s();
            for (int i = 0; i < reps; ++i) projector.project(sky, L, scratch);
            times.push_back((cpu_now_s() - t0) / reps * 1e6);
          }
          auto sh_E = [&](const dl::Vec3& n) {
            std::vector<double> T(static_cast<std::size_t>(b * b));
            double Tg = 0.0;
            dl::unshadowed_transfer(b, n, T, Tg);
            dl::CompensatedSum s;
            for (std::size_t i = 0; i < T.size(); ++i) s += L[i] * T[i];
            return dl::kPi * (s.value() + sky.ground_luminance_cd_m2() * Tg);
          };
          const double eh = 100.0 * std::abs(sh_E(up) - (Eh.sky_lx + Eh.ground_lx)) / (Eh.sky_lx + Eh.ground_lx);
          const double ev = 100.0 * std::abs(sh_E(facing) - (Ev.sky_lx + Ev.ground_lx)) / (Ev.sky_lx + Ev.ground_lx);
          const double us = median(times);
          md << "| " << sky_name << " | " << alt << " | " << b << " | "
             << (window == dl::sh::Window::None ? "none" : "hanning") << " | " << fmt(eh, "%.2e") << " | "
             << fmt(ev, "%.2e") << " | " << fmt(us, "%.2f") << " |\n";
          if (alt == altitudes_deg[0]) series.points.push_back({us, std::max(ev, 1e-12)});
        }
        if (alt == altitudes_deg[0] && (window == dl::sh::Window::None || std::string(sky_name) == "cie:12")) {
          plot.series.push_back(series);
          ++colour;
        }
      }
    }
  }
  apps::write_png(out / "sh_bands.png", apps::render_plot(plot));
  md << "\n![SH bands](sh_bands.png)\n\nThe CIE overcast sky (Moon & Spencer) is a polynomial in cos Z of "
        "degree 1: with the horizon in the transfer, 2 bands integrate it exactly (rounding-level error). "
        "Skies with a sun have a circumsolar peak that no low band count represents; the error falls slowly "
        "with bands, and windowing trades ringing for bias.\n\n";
}

// ---- 3. The study pipeline on the example room -----------------------------------------------------------

struct ReferenceDf {
  std::vector<double> df_pct, se_pct;
  std::string provenance;
};

// A reference CSV: `# ` provenance lines, then a table with the two named columns.
ReferenceDf read_reference(const fs::path& path, const char* value_column = "daylight_factor_pct",
                           const char* error_column = "standard_error_pct") {
  std::ifstream in(path);
  if (!in) throw dl::InvalidArgument("cannot open reference '" + path.string() + "'");
  ReferenceDf r;
  std::string line;
  std::stringstream body;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) r.provenance += line.substr(1) + "\n";
    else body << line << "\n";
  }
  const auto t = apps::parse_csv(body, path.string());
  const auto c = t.require_column(value_column, path.string());
  const auto s = t.require_column(error_column, path.string());
  for (const auto& row : t.rows) {
    r.df_pct.push_back(apps::parse_double(row[c], std::string("reference ") + value_column));
    r.se_pct.push_back(apps::parse_double(row[s], std::string("reference ") + error_column));
  }
  return r;
}

void study_section(std::ostream& md, const fs::path& out, const Options& o) {
  const fs::path dir = DAYLIGHT_EXAMPLE_DIR;
  const fs::path ref_path = o.reference.empty() ? dir / "sidelit_room_overcast_df_reference.csv" : fs::path(o.reference);
  const auto ref = read_reference(ref_path);
  apps::StudyInput in;
  in.mesh = apps::load_scene(dir / "sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  in.sensors = apps::read_sensors_csv(dir / "sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  if (in.sensors.size() != ref.df_pct.size())
    throw dl::InvalidArgument("reference has " + std::to_string(ref.df_pct.size()) + " sensors, the example " +
                              std::to_string(in.sensors.size()));
  in.sun.latitude = "51.4779";
  in.sun.longitude = "-0.0015";
  apps::SkyOptions so;
  so.sky = "cie-overcast";
  in.sky = so.spec();
  in.times = {"2026-03-20T12:00:00Z"};
  double se_mean = 0.0;
  for (std::size_t i = 0; i < ref.se_pct.size(); ++i) se_mean += ref.se_pct[i] / ref.df_pct[i];
  se_mean /= static_cast<double>(ref.se_pct.size());

  struct Config { int rays, bounce_rays, bounces; double edge; };
  std::vector<Config> configs;
  if (o.quick) {
    configs = {{512, 128, 2, 1.0}, {8192, 256, 8, 0.5}};
  } else {
    for (int rays : {512, 2048, 8192, 32768})
      for (int bounces : {0, 2, 4, 8}) configs.push_back({rays, 256, bounces, 0.5});
    for (int br : {64, 128, 512}) configs.push_back({8192, br, 8, 0.5});
    for (double e : {0.25, 1.0}) configs.push_back({8192, 256, 8, e});
  }
  md << "## 3. The study pipeline on the example room\n\nSide-lit room (references/scenes.md), 96 sensors, CIE "
        "overcast sky, 3 bands. Daylight factor of the whole pipeline (scene load, Embree transfer: direct pass "
        "with `rays` per sensor + bounce pass with `bounce rays` per vertex of the mesh refined to `max edge`, "
        "sky projection, evaluation) against the brute-force path tracer (`" << ref_path.filename().string()
     << "`; mean relative standard error of the reference " << fmt(100 * se_mean, "%.2f")
     << " %, which bounds the smallest error this table can show). CPU time of the whole study, median of "
     << (o.quick ? 1 : 3) << " runs.\n\n"
        "| rays | bounce rays | bounces | max edge [m] | mean relative DF error [%] | max [%] | error of mean DF [%] | CPU [s] |\n"
        "|---|---|---|---|---|---|---|---|\n";
  apps::PlotSpec plot;
  plot.title = "Study: daylight-factor error vs CPU time (side-lit room)";
  plot.x_label = "total CPU time [s]";
  plot.y_label = "mean relative DF error [%]";
  std::map<int, apps::PlotSeries> by_rays;
  for (const auto& c : configs) {
    in.settings = {};
    in.settings.rays = c.rays;
    in.settings.bounce_rays = c.bounce_rays;
    in.settings.bounces = c.bounces;
    in.settings.max_edge_m = c.edge;
    in.settings.threads = o.threads;
    std::vector<double> cpu;
    apps::StudyResult r;
    for (int k = 0; k < (o.quick ? 1 : 3); ++k) {
      r = apps::run_study(in);
      cpu.push_back(r.timings.total_cpu_s);
    }
    const auto& df = r.times.front().daylight_factor_pct;
    double sum = 0.0, mx = 0.0, mean_df = 0.0, mean_ref = 0.0;
    for (std::size_t i = 0; i < df.size(); ++i) {
      const double e = std::abs(df[i] - ref.df_pct[i]) / ref.df_pct[i];
      sum += e;
      mx = std::max(mx, e);
      mean_df += df[i];
      mean_ref += ref.df_pct[i];
    }
    const double mean_err = 100.0 * sum / static_cast<double>(df.size());
    md << "| " << c.rays << " | " << c.bounce_rays << " | " << c.bounces << " | " << c.edge << " | "
       << fmt(mean_err, "%.2f") << " | " << fmt(100 * mx, "%.1f") << " | "
       << fmt(100.0 * (mean_df - mean_ref) / mean_ref, "%+.2f") << " | " << fmt(median(cpu), "%.3f") << " |\n";
    auto& s = by_rays[c.rays];
    if (s.label.empty()) {
      s.label = std::to_string(c.rays) + " rays";
      s.colour = kColours[by_rays.size() % 8];
      s.line = false;
    }
    s.points.push_back({median(cpu), mean_err});
  }
  for (auto& [k, s] : by_rays) plot.series.push_back(s);
  apps::write_png(out / "study_pipeline.png", apps::render_plot(plot));
  md << "\n![study pipeline](study_pipeline.png)\n\nReference provenance:\n\n```\n" << ref.provenance << "```\n\n";
}

// ---- 4. CIE 171:2006 daylight cases --------------------------------------------------------------------

struct SuiteSetting {
  std::string label;
  apps::StudySettings settings;
};

std::vector<SuiteSetting> suite_settings(bool quick, int threads) {
  auto with = [&](dl::SkyBasisMode mode, int bands, int mf, int depth) {
    apps::StudySettings s;  // the defaults of `daylight study` and `daylight transfer`
    s.sky_basis = mode;
    s.bands = bands;
    s.sky_patches = mf;
    s.sky_patch_depth = depth;
    s.threads = threads;
    return s;
  };
  using M = dl::SkyBasisMode;
  if (quick) return {{"SH 3 bands", with(M::SphericalHarmonics, 3, 4, 4)}, {"default (auto)", with(M::Automatic, 3, 4, 4)}};
  return {{"SH 3 bands", with(M::SphericalHarmonics, 3, 4, 4)},   {"SH 5 bands", with(M::SphericalHarmonics, 5, 4, 4)},
          {"SH 8 bands", with(M::SphericalHarmonics, 8, 4, 4)},   {"SH 16 bands", with(M::SphericalHarmonics, 16, 4, 4)},
          {"default (auto: MF 4, depth 4)", with(M::Automatic, 3, 4, 4)},
          {"patches MF 2, depth 4", with(M::Patches, 3, 2, 4)}, {"patches MF 4, depth 5", with(M::Patches, 3, 4, 5)}};
}

void cie171_section(std::ostream& md, const Options& o) {
  namespace c171 = apps::cie171;
  const double tolerance = o.quick ? 1e-6 : 1e-8;
  const double t0 = cpu_now_s();
  const auto reference = c171::reference_table(tolerance);
  const double t_ref = cpu_now_s() - t0;
  const auto settings = suite_settings(o.quick, o.threads);
  std::vector<c171::SuiteResult> results;
  for (const auto& s : settings) results.push_back(c171::run_suite(s.settings, reference));
  md << "## 4. CIE 171:2006 daylight test cases\n\nTests 5.9 (roof opening 1 × 1 and 4 × 4 m), 5.11 (facade "
        "opening 2 × 1 and 4 × 3 m), 5.13 (2 × 1 m window under a 0.5 / 1 / 2 m overhang) and 5.14 (facing a "
        "6 m distant wall), and the glazed 5.10 (the roof openings with a Tregenza–Sharples pane) and 5.12 (the "
        "facade openings glazed), 16 skies (CIE general skies 1–15 and the traditional overcast sky), points A–N and "
        "G′–N′: SC + ERC in % of D_v against an independent Gauss–Kronrod quadrature over the opening "
        "(apps/cie171.hpp, relative tolerance " << fmt(tolerance, "%.0e") << ", " << reference.size()
     << " values in " << fmt(t_ref, "%.1f") << " s CPU; cross-checked with closed forms and published values in "
        "tests/validation/cie171_test.cpp). Relative error against max(reference, "
     << fmt(c171::kRelativeFloor_pct, "%.1f") << " % SC). CPU: the twelve transfers, and every sky projected "
        "and evaluated.\n\n| setting | mean [%] | worst [%] | worst at | transfer CPU [s] | skies CPU [ms] |\n"
        "|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < settings.size(); ++k) {
    const auto& r = results[k];
    md << "| " << settings[k].label << " | " << fmt(100 * r.mean_relative_error, "%.2f") << " | "
       << fmt(100 * r.worst_relative_error, "%.2f") << " | " << r.worst_at << " | " << fmt(r.transfer_cpu_s, "%.2f")
       << " | " << fmt(1e3 * r.evaluate_cpu_s, "%.1f") << " |\n";
  }
  md << "\nPer test and sky, mean / worst relative error [%]:\n\n| test | sky |";
  for (const auto& s : settings) md << " " << s.label << " |";
  md << "\n|---|---|";
  for (std::size_t k = 0; k < settings.size(); ++k) md << "---|";
  md << "\n";
  for (std::size_t j = 0; j < results.front().per_case_sky.size(); ++j) {
    const auto& first = results.front().per_case_sky[j];
    md << "| " << first.case_id << " | " << first.sky << " |";
    for (const auto& r : results)
      md << " " << fmt(100 * r.per_case_sky[j].mean_relative_error, "%.2f") << " / "
         << fmt(100 * r.per_case_sky[j].worst_relative_error, "%.2f") << " |";
    md << "\n";
  }
  md << "\n";
}

// ---- 5. The side-lit room with the sun -----------------------------------------------------------------

struct SunnyCase {
  std::string sky;  // --sky spelling
  double altitude_deg, azimuth_deg;
};

void sunny_room_section(std::ostream& md, const Options& o) {
  const fs::path dir = DAYLIGHT_EXAMPLE_DIR;
  const fs::path refs = dir.parent_path() / "accuracy";
  const auto mesh = apps::load_scene(dir / "sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto sensors = apps::read_sensors_csv(dir / "sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  std::vector<SunnyCase> cases;
  for (const char* sky : {"cie:12", "cie:7", "intermediate"})
    for (const auto& [alt, az] : {std::pair{15.0, 120.0}, {35.0, 180.0}, {60.0, 210.0}}) cases.push_back({sky, alt, az});
  if (o.quick) cases = {{"cie:12", 35.0, 180.0}};
  struct Config {
    std::string label;
    apps::StudySettings settings;
  };
  std::vector<Config> configs(o.quick ? 1 : 6);
  configs[0].label = "default";
  if (!o.quick) {
    configs[1].label = "SH 3 bands (the sky in SH)";
    configs[1].settings.sky_basis = dl::SkyBasisMode::SphericalHarmonics;
    configs[2].label = "default, --sun-bounce-rays 256";
    configs[2].settings.sun_bounce_rays = 256;
    configs[3].label = "default, --max-edge 0.35";
    configs[3].settings.max_edge_m = 0.35;
    configs[4].label = "default, --sun-bounce-lit-samples 0 (the cosine gather alone)";
    configs[4].settings.sun_bounce_lit_samples = 0;
    configs[5].label = "default, --sun-bounce-lit-samples 256";
    configs[5].settings.sun_bounce_lit_samples = 256;
  }
  md << "## 5. The side-lit room with the sun\n\nThe example room (96 sensors) under skies with a sun, direct "
        "sun included, against the brute-force path tracer (`daylight transfer --reference`, its files in "
        "references/accuracy/ with their provenance lines). Error of the total illuminance per sensor; bias = "
        "mean signed relative error; CPU of the whole study (transfer, sun, evaluation), one run.\n\n"
        "| sky | sun alt / az [°] | setting | mean abs. rel. error [%] | bias [%] | worst [%] | reference SE [%] | CPU [s] |\n"
        "|---|---|---|---|---|---|---|---|\n";
  // One study of the room against a reference: mean abs. and signed relative error, worst, CPU.
  struct Score {
    double mean = 0.0, bias = 0.0, worst = 0.0, cpu = 0.0;
  };
  auto study = [&](const std::string& sky, double alt, double az, const apps::StudySettings& settings,
                   const std::vector<double>* ref) {
    dl::StudyInput in;
    in.geometry = mesh.geometry();
    in.points = apps::sample_points(sensors);
    apps::SkyOptions so;
    so.sky = sky;
    in.sky = so.spec();
    in.sun_angles = {{dl::deg_to_rad(alt), dl::deg_to_rad(az)}};
    in.settings = settings;
    in.settings.threads = o.threads;
    const double t0 = cpu_now_s();
    const auto r = dl::run_study(in);
    Score sc;
    sc.cpu = cpu_now_s() - t0;
    if (!ref) return sc;
    const auto& parts = r.times.front().parts;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const double d = (parts[i].total_lx() - (*ref)[i]) / (*ref)[i];
      sc.mean += std::abs(d);
      sc.bias += d;
      sc.worst = std::max(sc.worst, std::abs(d));
    }
    sc.mean /= static_cast<double>(parts.size());
    sc.bias /= static_cast<double>(parts.size());
    return sc;
  };
  const int seeds = o.quick ? 2 : 8;
  std::ostringstream spread;  // the default's error over seeds (its expectation, not one draw)
  spread << "The default settings' error is one draw of their random rays. Over seeds 1–" << seeds
         << " (`--seed`) of the same study: the mean abs. rel. error's mean, spread and largest, and the spread of "
            "the bias.\n\n| sky | sun alt / az [°] | mean abs. rel. error: mean over seeds [%] | sd [%] | max [%] | "
            "bias sd [%] |\n|---|---|---|---|---|---|\n";
  std::vector<double> sunny_cpu;
  std::size_t done = 0;
  for (const auto& c : cases) {
    std::string sky_file = c.sky;
    std::replace(sky_file.begin(), sky_file.end(), ':', '-');
    const fs::path ref_path = refs / ("sidelit_room_" + sky_file + "_alt" + fmt(c.altitude_deg, "%.0f") + "_az" +
                                      fmt(c.azimuth_deg, "%.0f") + "_reference.csv");
    if (!fs::exists(ref_path)) {
      md << "| " << c.sky << " | " << fmt(c.altitude_deg, "%.0f") << " / " << fmt(c.azimuth_deg, "%.0f")
         << " | (no reference file " << ref_path.filename().string() << ") | | | | | |\n";
      continue;
    }
    const auto ref = read_reference(ref_path, "total_lx", "standard_error_lx");
    if (ref.df_pct.size() != sensors.size())
      throw dl::InvalidArgument(ref_path.string() + ": " + std::to_string(ref.df_pct.size()) + " rows, the example has " +
                                std::to_string(sensors.size()) + " sensors");
    double se = 0.0;
    for (std::size_t i = 0; i < ref.df_pct.size(); ++i) se += ref.se_pct[i] / ref.df_pct[i];
    se /= static_cast<double>(ref.df_pct.size());
    std::vector<double> mean, bias;  // over seeds; seed 1 is the default row's
    for (const auto& cf : configs) {
      const Score sc = study(c.sky, c.altitude_deg, c.azimuth_deg, cf.settings, &ref.df_pct);
      if (&cf == &configs.front()) {
        sunny_cpu.push_back(sc.cpu);
        mean.push_back(sc.mean);
        bias.push_back(sc.bias);
      }
      md << "| " << c.sky << " | " << fmt(c.altitude_deg, "%.0f") << " / " << fmt(c.azimuth_deg, "%.0f") << " | "
         << cf.label << " | " << fmt(100 * sc.mean, "%.2f") << " | " << fmt(100 * sc.bias, "%+.2f") << " | "
         << fmt(100 * sc.worst, "%.2f") << " | " << fmt(100 * se, "%.2f") << " | " << fmt(sc.cpu, "%.2f") << " |\n";
    }
    for (int seed = 2; seed <= seeds; ++seed) {
      apps::StudySettings st;
      st.seed = static_cast<std::uint64_t>(seed);
      const Score sc = study(c.sky, c.altitude_deg, c.azimuth_deg, st, &ref.df_pct);
      mean.push_back(sc.mean);
      bias.push_back(sc.bias);
    }
    auto average = [](const std::vector<double>& v) {
      double m = 0.0;
      for (double x : v) m += x;
      return m / static_cast<double>(v.size());
    };
    auto sd = [&](const std::vector<double>& v) {
      const double m = average(v);
      double q = 0.0;
      for (double x : v) q += (x - m) * (x - m);
      return std::sqrt(q / static_cast<double>(v.size() - 1));
    };
    spread << "| " << c.sky << " | " << fmt(c.altitude_deg, "%.0f") << " / " << fmt(c.azimuth_deg, "%.0f") << " | "
           << fmt(100 * average(mean), "%.2f") << " | " << fmt(100 * sd(mean), "%.2f") << " | "
           << fmt(100 * *std::max_element(mean.begin(), mean.end()), "%.2f") << " | " << fmt(100 * sd(bias), "%.2f")
           << " |\n";
    ++done;
  }
  if (done == 0) throw std::runtime_error("no reference file of the sunny side-lit room in " + refs.string());
  md << "\n" << spread.str() << "\n";
  // The cost of a sun against the band-limited overcast study of the same room (the SH path, no sun).
  std::vector<double> overcast_cpu;
  for (int k = 0; k < 3; ++k) overcast_cpu.push_back(study("cie-overcast", 35.0, 180.0, {}, nullptr).cpu);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double ov = median(overcast_cpu), sunny = median(sunny_cpu);
  md << "CPU of the default study in this run: the sunny cases above, median " << fmt(sunny, "%.2f")
     << " s; the same study under the CIE overcast sky (SH, no sun), median of 3, " << fmt(ov, "%.2f")
     << " s. (The ratio to another build's overcast study: tests/bench/study_cpu_ab.py, run against that "
        "binary.)\n\n";
}

int run(const Options& o) {
  // Bad input fails before any output is written.
  if (!o.reference.empty()) (void)read_reference(o.reference);
  dl::require_in_range("--threads", o.threads, 0, 1024);
  const fs::path out = o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + out.string() + "': " + ec.message());
  std::ostringstream md;
  md << "# What accuracy costs in time\n\nWritten by `" << apps::command_line() << "` (daylight " << dl::version()
     << "). Machine-dependent: CPU times of this run on this machine; ratios within one run are the meaningful "
        "figures.\n\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::cerr << "daylight accuracy: sun algorithms...\n";
  sun_section(md, out, o.quick);
  std::cerr << "daylight accuracy: SH bands per sky...\n";
  sh_section(md, out, o.quick);
  std::cerr << "daylight accuracy: study pipeline...\n";
  study_section(md, out, o);
  std::cerr << "daylight accuracy: CIE 171 test cases...\n";
  cie171_section(md, o);
  std::cerr << "daylight accuracy: the side-lit room with the sun...\n";
  sunny_room_section(md, o);
  md << "Report written in " << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), "%.1f")
     << " s wall.\n";
  apps::write_file_atomically(out / "accuracy.md", [&](std::ostream& f) { f << md.str(); });
  std::cout << "daylight accuracy: wrote " << (out / "accuracy.md").string() << " and 3 plots\n";
  return 0;
}

apps::CommandRun setup_accuracy(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("--out", o->out, "Output directory: accuracy.md and the PNG plots")->capture_default_str();
  app.add_flag("--quick", o->quick, "Small sweeps (for tests): a few points per table");
  app.add_option("--reference", o->reference,
                 "Reference daylight factors of the example room (CSV with daylight_factor_pct, standard_error_pct)");
  app.add_option("--threads", o->threads, "Worker threads of the study runs (0 = all)")->capture_default_str();
  return [o] { return run(*o); };
}

const apps::CommandRegistration kRegistration{
    "accuracy", "Accuracy report: error vs time of sun algorithms, SH bands per sky, the study pipeline, CIE 171 cases, the sunny room",
    &setup_accuracy};

}  // namespace
