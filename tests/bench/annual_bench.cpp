// What a year of climate-based daylight costs and how accurate it is (daylight/pipeline/annual.hpp).
// Prints Markdown tables; asserts nothing (CI never times anything).
//
//   1. the side-lit example room, full Chicago TMY3 year: CPU per part (transfer, skies, sky projection,
//      sun, the sun's interreflection, products, metrics) and wall time, median of the runs;
//   2. time versus sensors and hours: the room, and with --office DIR the office of make_office.py
//      (references/scenes; 8,640 sensors) with sensor subsets; hours = January, the first half year, the year;
//   3. the direct sun: exact visibility rays per hour versus a table of visibility over the sun's annual
//      path (declination × hour angle, bilinear), time and error against the rays;
//   4. the sun's interreflection: sky patches (default) versus the per-hour gather (the study's method; with
//      and without its lit samples) versus none — time and the difference of the hourly values;
//   5. with --reference PATHS: hourly illuminance against the brute-force path tracer under the same Perez
//      skies at a stratified sample of hours (overcast, clear, low sun; 18 each), per stratum;
//   6. LM-83 blinds on the corner room (two windows): no blinds, one group of all openings, two aperture
//      groups (each closed state a second transfer) — CPU, closed hours per group, sDA with blinds.
//
// Usage: bench_annual_bench [--quick] [--runs N] [--office DIR] [--reference PATHS] [--sections 1,2,3,4,5,6]
//                           [--bounce-sky-patches MF]   (the interreflected light's sky patches, default 1)

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/study.hpp"
#include "apps/weather.hpp"
#include "daylight/pipeline/annual.hpp"
#include "daylight/direct_sun.hpp"
#include "daylight/sky.hpp"

using namespace dl;

namespace {

const std::string kRefs = DAYLIGHT_REFERENCES_DIR;
int g_bounce_sky_patches = StudySettings{}.bounce_sky_patches;  // --bounce-sky-patches

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Scene {
  std::string name;
  SceneGeometry geometry;
  std::vector<SamplePoint> points;
};

Scene load(const std::string& name, const std::string& obj, const std::string& csv, std::size_t stride = 1) {
  Scene s;
  s.name = name;
  s.geometry = apps::load_scene(obj, UpAxis::PosZ, 0.0).geometry();
  const auto sensors = apps::read_sensors_csv(csv, UpAxis::PosZ, 0.0);
  for (std::size_t i = 0; i < sensors.size(); i += stride) s.points.push_back({sensors[i].position, sensors[i].normal});
  return s;
}

AnnualInput year_input(const apps::WeatherData& w, const Scene& s, std::size_t hours = 0) {
  AnnualInput in;
  in.geometry = s.geometry;
  in.points = s.points;
  in.location = w.location->location();
  in.settings.bounce_sky_patches = g_bounce_sky_patches;
  const std::size_t H = hours == 0 ? w.records.size() : std::min(hours, w.records.size());
  in.hours.resize(H);
  for (std::size_t k = 0; k < H; ++k) {
    const auto& r = w.records[k];
    in.hours[k].instant = Instant::from_jd_ut(r.jd_ut);
    in.hours[k].perez = r.perez_input();
    in.hours[k].occupied = occupied_by_clock(in.hours[k].instant, r.time.utc_offset_min);
  }
  return in;
}

void section_room_year(const apps::WeatherData& w, const Scene& room, int runs) {
  std::printf("\n## 1. Side-lit room, full year (Chicago TMY3), default settings\n\n");
  std::printf("%zu sensors, %zu hours. CPU seconds per part (summed over threads), median of %d run(s).\n\n",
              room.points.size(), w.records.size(), runs);
  std::printf("| part | CPU [s] | share [%%] | per daylit hour [µs] |\n|---|---:|---:|---:|\n");
  std::vector<AnnualTimings> ts;
  std::vector<double> walls, cpus;
  AnnualResult r;
  for (int k = 0; k < runs; ++k) {
    const double w0 = wall_s(), c0 = cpu_s();
    r = run_annual(year_input(w, room));
    walls.push_back(wall_s() - w0);
    cpus.push_back(cpu_s() - c0);
    ts.push_back(r.timings);
  }
  auto med = [&](double AnnualTimings::*f) {
    std::vector<double> v;
    for (const auto& t : ts) v.push_back(t.*f);
    return median(v);
  };
  const double total = median(cpus);
  const double dh = static_cast<double>(r.daylit_hours);
  const std::pair<const char*, double AnnualTimings::*> parts[] = {
      {"transfer (Embree, once)", &AnnualTimings::transfer_cpu_s}, {"skies (adaptive Dv/Lz only; 0 by default)", &AnnualTimings::sky_cpu_s},
      {"skies + projection (SkyBasisProjector::make_sky)", &AnnualTimings::projection_cpu_s},
      {"sun (positions + visibility rays)", &AnnualTimings::sun_cpu_s},
      {"sun interreflection", &AnnualTimings::sun_bounce_cpu_s},
      {"products (dot products per sensor and hour)", &AnnualTimings::product_cpu_s},
      {"metrics", &AnnualTimings::metrics_cpu_s}};
  for (const auto& [name, f] : parts)
    std::printf("| %s | %.3f | %.1f | %.1f |\n", name, med(f), 100.0 * med(f) / total, 1e6 * med(f) / dh);
  std::printf("| **total (process CPU)** | **%.3f** | 100 | |\n", total);
  std::printf("\nWall %.3f s; %zu daylit hours, %zu with a sun; sDA %.1f %%, ASE %.1f %%; target: <= 2 s CPU in total.\n",
              median(walls), r.daylit_hours, r.sun_hours, r.area_metrics.sda_pct, r.area_metrics.ase_pct);
}

void section_scaling(const apps::WeatherData& w, const std::vector<Scene>& scenes, int runs) {
  std::printf("\n## 2. Time versus sensors and hours\n\n");
  std::printf("Hourly CPU = everything after the transfer (skies, projection, sun, products, metrics). Median of %d "
              "run(s).\n\n", runs);
  std::printf("| scene | sensors | hours | daylit | transfer CPU [s] | hourly CPU [s] | of it: projection | sun | products "
              "| products per sensor-hour [ns] | wall [s] |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Scene& s : scenes)
    for (std::size_t hours : {std::size_t{744}, std::size_t{4380}, std::size_t{8760}}) {
      std::vector<double> tr, hr, pr, su, po, wa;
      AnnualResult r;
      for (int k = 0; k < runs; ++k) {
        const double w0 = wall_s(), c0 = cpu_s();
        r = run_annual(year_input(w, s, hours));
        const double c = cpu_s() - c0;
        tr.push_back(r.timings.transfer_cpu_s);
        hr.push_back(c - r.timings.transfer_cpu_s);
        pr.push_back(r.timings.projection_cpu_s);
        su.push_back(r.timings.sun_cpu_s + r.timings.sun_bounce_cpu_s);
        po.push_back(r.timings.product_cpu_s);
        wa.push_back(wall_s() - w0);
      }
      std::printf("| %s | %zu | %zu | %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.2f |\n", s.name.c_str(),
                  s.points.size(), hours, r.daylit_hours, median(tr), median(hr), median(pr), median(su), median(po),
                  1e9 * median(po) / (static_cast<double>(r.daylit_hours) * static_cast<double>(s.points.size())),
                  median(wa));
    }
}

void section_blinds(const apps::WeatherData& w, int runs) {
  std::printf("\n## 6. LM-83 blinds: one group of all openings versus aperture groups (corner room)\n\n");
  const Scene corner = load("corner room", kRefs + "/scenes/corner_room_two_windows.obj", kRefs + "/scenes/sidelit_room_sensors.csv");
  std::printf("%zu sensors, full year, closed blinds pass 20 %% (a neutral filter), default LM-83 rule. CPU median of "
              "%d run(s); blinds CPU = decisions (sun split by group) + the closed states' transfers.\n\n",
              corner.points.size(), runs);
  std::printf("| blinds | total CPU [s] | of it: blinds [s] | occupied hours closed (per group) | sDA300/50 [%%] | "
              "with blinds [%%] |\n|---|---:|---:|---|---:|---:|\n");
  for (int mode = 0; mode < 3; ++mode) {
    std::vector<double> cpu, bl;
    AnnualResult r;
    for (int k = 0; k < runs; ++k) {
      AnnualInput in = year_input(w, corner);
      if (mode == 1) in.annual.blinds_transmittance = 0.2;
      if (mode == 2) in.annual.aperture_groups = {{"glass_south", {0}, 0.2}, {"glass_east", {1}, 0.2}};
      const double c0 = cpu_s();
      r = run_annual(in);
      cpu.push_back(cpu_s() - c0);
      bl.push_back(r.timings.blinds_cpu_s);
    }
    std::string closed = std::to_string(r.area_metrics.blinds_closed_hours);
    if (mode == 2)
      closed += " (south " + std::to_string(r.area_metrics.group_closed_hours[0]) + ", east " +
                std::to_string(r.area_metrics.group_closed_hours[1]) + ")";
    std::printf("| %s | %.2f | %.2f | %s | %.1f | %s |\n",
                mode == 0 ? "none" : mode == 1 ? "one group (all openings)" : "two aperture groups", median(cpu),
                median(bl), mode == 0 ? "—" : closed.c_str(), r.area_metrics.sda_pct,
                r.area_metrics.sda_blinds_pct ? std::to_string(*r.area_metrics.sda_blinds_pct).substr(0, 5).c_str() : "—");
  }
}

// Direction of the sun at declination δ and hour angle H (geocentric, no refraction) for latitude φ.
Vec3 sun_from_dec_ha(double dec, double ha, double lat) {
  return {-std::cos(dec) * std::sin(ha), std::sin(dec) * std::cos(lat) - std::cos(dec) * std::cos(ha) * std::sin(lat),
          std::sin(dec) * std::sin(lat) + std::cos(dec) * std::cos(ha) * std::cos(lat)};
}

void section_sun_table(const apps::WeatherData& w, const Scene& room) {
  std::printf("\n## 3. Direct sun: exact rays per hour versus a visibility table over the sun's annual path\n\n");
  const AnnualInput in = year_input(w, room);
  const RayScene scene(room.geometry);
  const double lat = deg_to_rad(in.location.latitude_deg);
  struct SunHour {
    SolarPosition p;
    Sky sky;
  };
  std::vector<SunHour> hours;
  for (std::size_t h = 0; h < in.hours.size(); ++h) {
    const auto& pi = in.hours[h].perez;
    if (pi.direct_normal_irradiance_W_m2 <= 0.0 || !in.hours[h].occupied) continue;
    const SolarPosition p = solar_position(in.hours[h].instant, in.location);
    if (p.apparent_elevation_rad <= 0.0) continue;
    Sky sky = annual_hour_sky(in, h);
    if (sky.has_sun()) hours.push_back({p, std::move(sky)});
  }
  const std::size_t n = room.points.size();
  SunSettings ss;
  ss.threads = 1;
  // Exact: one ray per sensor and hour.
  std::vector<std::vector<double>> exact(hours.size(), std::vector<double>(n));
  double c0 = cpu_s();
  for (std::size_t k = 0; k < hours.size(); ++k) {
    std::vector<double> v(n);
    sun_visibility(scene, room.points, hours[k].sky.sun_direction(), hours[k].sky.sun_angular_radius_rad(), ss, v);
    for (std::size_t i = 0; i < n; ++i)
      exact[k][i] = direct_sun_illuminance_lx(v[i], hours[k].sky.sun_normal_illuminance_lx(),
                                              glm::dot(room.points[i].normal, hours[k].sky.sun_direction()));
  }
  const double exact_s = cpu_s() - c0;
  auto ase_hours = [&](const std::vector<std::vector<double>>& e) {
    std::vector<int> c(n, 0);
    for (const auto& row : e)
      for (std::size_t i = 0; i < n; ++i) c[i] += row[i] >= 1000.0 ? 1 : 0;
    return c;
  };
  const auto ase_exact = ase_hours(exact);
  double mean_exact = 0.0;
  for (const auto& row : exact)
    for (double x : row) mean_exact += x;
  mean_exact /= static_cast<double>(hours.size() * n);
  std::printf("%zu occupied sunny hours × %zu sensors; exact rays: %.3f s CPU (%zu rays).\n\n", hours.size(), n, exact_s,
              hours.size() * n);
  std::printf("| method | visibility evaluations | CPU [s] | mean abs. error / mean E_sun [%%] | max abs. error [lx] | "
              "sensors whose direct-sun hours (≥ 1000 lx) differ | max difference [h] |\n|---|---:|---:|---:|---:|---:|---:|\n");
  std::printf("| rays, 1 per sensor and hour | %zu | %.3f | 0 | 0 | 0 | 0 |\n", hours.size() * n, exact_s);
  for (double step_deg : {4.0, 2.0, 1.0, 0.5}) {
    const double step = deg_to_rad(step_deg);
    const double dec0 = deg_to_rad(-23.5);
    std::map<std::pair<int, int>, std::vector<double>> table;  // (dec index, ha index) → visibility per sensor
    c0 = cpu_s();
    auto node = [&](int a, int b) -> const std::vector<double>& {
      auto it = table.find({a, b});
      if (it != table.end()) return it->second;
      std::vector<double> v(n, 0.0);
      Vec3 s = glm::normalize(sun_from_dec_ha(dec0 + a * step, -kPi + b * step, lat));
      // The apparent sun, as the pipeline's: refraction of the standard atmosphere [RedaAndreas2004, eq. 42].
      const double e0 = rad_to_deg(std::asin(std::clamp(s.z, -1.0, 1.0)));
      if (e0 > -0.83) {
        const double de = 1.02 / (60.0 * std::tan(deg_to_rad(e0 + 10.3 / (e0 + 5.11))));
        const double e = deg_to_rad(e0 + de), h = std::hypot(s.x, s.y);
        if (h > 0.0) s = {s.x / h * std::cos(e), s.y / h * std::cos(e), std::sin(e)};
      }
      if (s.z > 0.0) sun_visibility(scene, room.points, s, sun_angular_radius_rad(1.0), ss, v);
      return table.emplace(std::make_pair(a, b), std::move(v)).first->second;
    };
    std::vector<std::vector<double>> approx(hours.size(), std::vector<double>(n));
    for (std::size_t k = 0; k < hours.size(); ++k) {
      const double dec = hours[k].p.topocentric_declination_rad;
      const double ha = hours[k].p.topocentric_hour_angle_rad;
      const double fa = (dec - dec0) / step, fb = (ha + kPi) / step;
      const int a = static_cast<int>(std::floor(fa)), b = static_cast<int>(std::floor(fb));
      const double u = fa - a, t = fb - b;
      const auto& v00 = node(a, b);
      const auto& v10 = node(a + 1, b);
      const auto& v01 = node(a, b + 1);
      const auto& v11 = node(a + 1, b + 1);
      for (std::size_t i = 0; i < n; ++i) {
        const double vis = (1 - u) * (1 - t) * v00[i] + u * (1 - t) * v10[i] + (1 - u) * t * v01[i] + u * t * v11[i];
        approx[k][i] = direct_sun_illuminance_lx(vis, hours[k].sky.sun_normal_illuminance_lx(),
                                                 glm::dot(room.points[i].normal, hours[k].sky.sun_direction()));
      }
    }
    const double s_table = cpu_s() - c0;
    double err = 0.0, max_err = 0.0;
    for (std::size_t k = 0; k < hours.size(); ++k)
      for (std::size_t i = 0; i < n; ++i) {
        const double e = std::abs(approx[k][i] - exact[k][i]);
        err += e;
        max_err = std::max(max_err, e);
      }
    err /= static_cast<double>(hours.size() * n);
    const auto ase_t = ase_hours(approx);
    int differ = 0, max_diff = 0;
    for (std::size_t i = 0; i < n; ++i) {
      differ += ase_t[i] != ase_exact[i] ? 1 : 0;
      max_diff = std::max(max_diff, std::abs(ase_t[i] - ase_exact[i]));
    }
    std::printf("| table, %.1f° (declination × hour angle), bilinear | %zu | %.3f | %.2f | %.0f | %d | %d |\n", step_deg,
                table.size() * n, s_table, 100.0 * err / mean_exact, max_err, differ, max_diff);
  }
  std::printf("\nA table only needs fewer visibility evaluations than the hours at steps ≥ ~2°, where its error at "
              "the shadow edges is already several per cent; the rays are exact and cheap.\n");
}

void section_sun_bounce(const apps::WeatherData& w, const Scene& room) {
  std::printf("\n## 4. The sun's interreflected light: sky patches vs per-hour gather vs none (room, full year)\n\n");
  const AnnualInput base = year_input(w, room);
  struct Method {
    std::string label;
    SunBounceMethod method;
    int lit_samples;  // the gather's lit samples (StudySettings::sun_bounce_lit_samples)
  };
  const int lit = StudySettings{}.sun_bounce_lit_samples;
  const std::vector<Method> methods = {{"patches", SunBounceMethod::Patches, lit},
                                       {"gather", SunBounceMethod::Gather, lit},
                                       {"gather, its rays alone (lit samples 0)", SunBounceMethod::Gather, 0},
                                       {"none", SunBounceMethod::None, lit}};
  std::vector<AnnualResult> res;
  std::vector<double> cpu;
  for (const Method& m : methods) {
    AnnualInput in = base;
    in.annual.sun_bounce = m.method;
    in.settings.sun_bounce_lit_samples = m.lit_samples;
    const double c0 = cpu_s();
    res.push_back(run_annual(in));
    cpu.push_back(cpu_s() - c0);
  }
  const auto& g = res[1];
  const auto& none = res[3];
  std::printf("| method | total CPU [s] | sun interreflection CPU [s] | mean E_sun,ir [lx] | mean abs. diff. of E "
              "vs gather [%% of mean E] | sDA [%%] | ASE [%%] |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t j = 0; j < methods.size(); ++j) {
    const auto& r = res[j];
    double d = 0.0, e = 0.0, ir = 0.0;
    std::size_t cnt = 0;
    for (std::size_t h = 0; h < r.hours; ++h) {
      if (!base.hours[h].occupied || r.hour_info[h].sun_normal_lx <= 0.0) continue;
      for (std::size_t i = 0; i < r.points; ++i) {
        const std::size_t k = h * r.points + i;
        const double x = r.illuminance_lx[k], xg = g.illuminance_lx[k], x0 = none.illuminance_lx[k];
        d += std::abs(x - xg);
        e += xg;
        ir += x - x0;
        ++cnt;
      }
    }
    std::printf("| %s | %.2f | %.3f | %.1f | %.2f | %.1f | %.1f |\n", methods[j].label.c_str(), cpu[j],
                r.timings.sun_bounce_cpu_s, ir / static_cast<double>(cnt), 100.0 * d / e, r.area_metrics.sda_pct,
                r.area_metrics.ase_pct);
  }
  std::printf("\n(occupied hours with a sun; the gather is the study's method with %d rays per sensor and %d lit "
              "samples per gather.)\n",
              StudySettings{}.sun_bounce_rays, lit);
}

void section_reference(const apps::WeatherData& w, const Scene& room, int paths) {
  std::printf("\n## 5. Against the brute-force path tracer under the same Perez skies\n\n");
  AnnualInput in = year_input(w, room);
  const AnnualResult r = run_annual(in);
  in.annual.sun_bounce = SunBounceMethod::Gather;
  const AnnualResult rg = run_annual(in);
  const auto picks = stratified_validation_hours(r.hour_info, 18);
  const RayScene scene(room.geometry);
  ReferenceSettings rs;
  rs.paths = paths;
  rs.bounces = 8;
  struct Acc {
    double abs = 0.0, sgn = 0.0, sq = 0.0, se2 = 0.0, abs_g = 0.0, se = 0.0, hour_abs = 0.0, hour_sgn = 0.0;
    std::size_t n = 0, hours = 0;
  };
  std::map<std::string, Acc> acc;
  const double c0 = cpu_s(), w0 = wall_s();
  for (std::size_t h : picks) {
    const auto& hi = r.hour_info[h];
    const std::string stratum = hi.sun_altitude_rad < deg_to_rad(15.0) ? "low sun" : hi.clearness_bin == 1 ? "overcast" : "clear";
    const Sky sky = annual_hour_sky(in, h);
    const auto ref = reference_illuminance(scene, room.points, reference_sky(sky), rs);
    double sum = 0.0, sum_ref = 0.0;
    for (std::size_t i = 0; i < room.points.size(); ++i) {
      sum += static_cast<double>(r.matrix().at(h, i));
      sum_ref += ref.parts[i].total_lx();
    }
    for (const std::string& key : {stratum, std::string("all")}) {
      Acc& a = acc[key];
      ++a.hours;
      a.hour_abs += std::abs(sum - sum_ref) / sum_ref;
      a.hour_sgn += (sum - sum_ref) / sum_ref;
      for (std::size_t i = 0; i < room.points.size(); ++i) {
        const double e_ref = ref.parts[i].total_lx();
        if (!(e_ref > 0.0)) continue;
        const double e = r.matrix().at(h, i), eg = rg.matrix().at(h, i);
        const double d = (e - e_ref) / e_ref, se = ref.standard_error_lx[i] / e_ref;
        a.abs += std::abs(d);
        a.sgn += d;
        a.sq += d * d;
        a.se2 += se * se;
        a.abs_g += std::abs(eg - e_ref) / e_ref;
        a.se += se;
        ++a.n;
      }
    }
  }
  std::printf("%zu hours × %zu sensors, reference %d paths × 8 reflections per sensor (%.0f s CPU, %.0f s wall). "
              "Relative errors (E − E_ref)/E_ref. The reference's own noise enters the absolute errors; the bias and "
              "the noise-corrected RMS, √(mean d² − mean SE²), do not.\n\n",
              picks.size(), room.points.size(), paths, cpu_s() - c0, wall_s() - w0);
  std::printf("| stratum | hours | bias (mean signed) [%%] | ± SE of the bias [%%] | noise-corrected RMS [%%] | mean abs. "
              "[%%] | same, sun interreflection by gather [%%] | reference mean rel. SE [%%] | room-mean per hour: mean "
              "abs. [%%] | signed [%%] |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const char* k : {"overcast", "clear", "low sun", "all"}) {
    const Acc& a = acc[k];
    if (a.n == 0) continue;
    const double m = static_cast<double>(a.n), hh = static_cast<double>(a.hours);
    const double rms = std::sqrt(std::max(0.0, a.sq / m - a.se2 / m));
    std::printf("| %s | %zu | %+.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %+.2f |\n", k, a.hours, 100 * a.sgn / m,
                100 * std::sqrt(a.se2 / m) / std::sqrt(m), 100 * rms, 100 * a.abs / m, 100 * a.abs_g / m, 100 * a.se / m,
                100 * a.hour_abs / hh, 100 * a.hour_sgn / hh);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int runs = 3, paths = 0;
  std::string office;
  std::set<int> sections{1, 2, 3, 4, 5, 6};
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--quick") quick = true;
    else if (a == "--runs" && k + 1 < argc) runs = std::stoi(argv[++k]);
    else if (a == "--office" && k + 1 < argc) office = argv[++k];
    else if (a == "--reference" && k + 1 < argc) paths = std::stoi(argv[++k]);
    else if (a == "--bounce-sky-patches" && k + 1 < argc) g_bounce_sky_patches = std::stoi(argv[++k]);
    else if (a == "--sections" && k + 1 < argc) {
      sections.clear();
      std::string s = argv[++k];
      for (char c : s)
        if (c >= '1' && c <= '9') sections.insert(c - '0');
    } else {
      std::fprintf(stderr, "usage: bench_annual_bench [--quick] [--runs N] [--office DIR] [--reference PATHS] "
                           "[--sections 1,2,..] [--bounce-sky-patches MF]\n");
      return 2;
    }
  }
  if (quick) runs = 1;
  const apps::WeatherData w = apps::read_epw(kRefs + "/weather/chicago_ohare_tmy3.epw");
  const Scene room = load("side-lit room", kRefs + "/scenes/sidelit_room.obj", kRefs + "/scenes/sidelit_room_sensors.csv");
  std::printf("# Annual benchmark (bench_annual_bench)\n\nMachine: 2 shared vCPUs (timings swing; CPU time is the "
              "figure to compare).\n");
  if (sections.count(1)) section_room_year(w, room, runs);
  if (sections.count(2)) {
    std::vector<Scene> scenes{room};
    if (!office.empty())
      for (std::size_t stride : {8, 2, 1})
        scenes.push_back(load("office", office + "/office.obj", office + "/office_sensors.csv", stride));
    section_scaling(w, scenes, quick ? 1 : std::min(runs, 2));
  }
  if (sections.count(3)) section_sun_table(w, room);
  if (sections.count(4)) section_sun_bounce(w, room);
  if (sections.count(5) && paths > 0) section_reference(w, room, paths);
  if (sections.count(6)) section_blinds(w, runs);
  return 0;
}
