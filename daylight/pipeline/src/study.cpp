// The daylight study pipeline (study.hpp).

#include "daylight/pipeline/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <optional>

#include "daylight/error.hpp"
#include "daylight/transfer_data.hpp"

namespace dl {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void StudySettings::validate() const {
  require_in_range("--bands", bands, 1, 16);
  require_in_range("--rays", rays, 16, 1 << 20);
  require_in_range("--bounce-rays", bounce_rays, 16, 1 << 20);
  if (sensor_bounce_rays != 0) require_in_range("--gather-rays", sensor_bounce_rays, 16, 1 << 20);
  require_in_range("--bounces", bounces, 0, 16);
  require_in_range("--max-edge", max_edge_m, 1e-3, 100.0, "m");
  require_in_range("--max-edge-angle", rad_to_deg(max_edge_angle_rad), 0.0, 45.0, "°");
  require_in_range("--side-importance", side_importance, 0.0, 1.0);
  require_in_range("--sun-disc-samples", sun_disc_samples, 1, 256);
  require_in_range("--sun-bounce-rays", sun_bounce_rays, 16, 65536);
  require_in_range("--sun-bounce-lit-samples", sun_bounce_lit_samples, 0, 65536);
  require_in_range("--threads", threads, 0, 1024);
  require_in_range("--sky-patches", sky_patches, 1, SkyPatches::kMaxSubdivision);
  require_in_range("--sky-patch-depth", sky_patch_depth, 1, 10);
  require_in_range("--sky-patch-rays", sky_patch_rays, 16, 1 << 20);
  require_in_range("--bounce-sky-patches", bounce_sky_patches, 0, SkyPatches::kMaxSubdivision);
  require_in_range("--sh-error-target", sh_error_target, 0.0, 1.0);
}

SensorTransferSettings StudySettings::transfer_settings(bool patches) const {
  SensorTransferSettings ts;
  ts.bands = bands;
  ts.direct_rays = patches ? sky_patch_rays : rays;
  ts.bounce_rays = bounce_rays;
  ts.sensor_bounce_rays = sensor_bounce_rays;
  ts.bounces = bounces;
  ts.max_edge_m = max_edge_m;
  ts.max_edge_angle_rad = max_edge_angle_rad;
  ts.vertex_ray_falloff = far_vertex_ray_falloff;
  ts.side_importance = side_importance;
  ts.seed = seed;
  ts.threads = threads;
  ts.sky_patches = patches ? sky_patches : 0;
  ts.sky_patch_depth = sky_patch_depth;
  ts.bounce_sky_patches = patches ? bounce_sky_patches : 0;
  return ts;
}

SkyBasisSettings StudySettings::basis_settings() const {
  SkyBasisSettings b;
  b.bands = bands;
  b.direct_patches = sky_patches;
  b.interreflected_patches = bounce_sky_patches;
  b.mode = sky_basis;
  b.sh_error_target = sh_error_target;
  return b;
}

std::vector<double> time_weights_h(const std::vector<double>& jd_ut, double step_h) {
  const std::size_t n = jd_ut.size();
  std::vector<double> w(n, 0.0);
  if (n < 2) return w;
  for (std::size_t i = 0; i < n; ++i) {
    if (step_h > 0.0) {
      w[i] = (i == 0 || i + 1 == n) ? 0.5 * step_h : step_h;
    } else {
      const double before = i > 0 ? (jd_ut[i] - jd_ut[i - 1]) * 24.0 : 0.0;
      const double after = i + 1 < n ? (jd_ut[i + 1] - jd_ut[i]) * 24.0 : 0.0;
      w[i] = 0.5 * (std::abs(before) + std::abs(after));
    }
  }
  return w;
}

ReferenceSky reference_sky(const Sky& sky) {
  auto copy = std::make_shared<const Sky>(sky);
  ReferenceSky rs;
  rs.sky_luminance_cd_m2 = [copy](const Vec3& d) { return copy->luminance_cd_m2(d); };
  rs.ground_luminance_cd_m2 = sky.ground_luminance_cd_m2();
  rs.has_sun = sky.has_sun();
  rs.sun_direction = sky.sun_direction();
  rs.sun_E_vn_lx = sky.sun_normal_illuminance_lx();
  rs.sun_angular_radius_rad = sky.sun_angular_radius_rad();
  return rs;
}

StudyResult run_study(const StudyInput& in, const std::function<bool(double)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  in.settings.validate();
  if (in.points.empty()) throw InvalidArgument("the study has no sensors");
  if (in.instants.empty() && in.sun_angles.empty())
    throw InvalidArgument("the study has no times (give --time or --from/--to/--step)");
  if (!in.instants.empty() && !in.sun_angles.empty())
    throw InvalidArgument("the study has both instants and fixed sun positions: give one");
  auto report = [&](double f) { return progress ? progress(std::clamp(f, 0.0, 1.0)) : true; };

  StudyResult r;
  const std::size_t n = in.points.size();
  const std::span<const SamplePoint> points(in.points);

  // Suns and skies first: all input is validated before any ray is traced.
  std::vector<double> jds;
  for (const auto& t : in.instants) {
    StudyTime st;
    st.instant = t;
    st.solar_position = solar_position(t, in.location, in.atmosphere, in.sun_algorithm);
    jds.push_back(t.jd_ut);
    r.times.push_back(std::move(st));
  }
  for (const HorizontalAngles& a : in.sun_angles) {
    require_in_range("sun altitude", a.altitude_rad, -kHalfPi, kHalfPi, "rad");
    require_in_range("sun azimuth", a.azimuth_rad, 0.0, kTwoPi, "rad");
    StudyTime st;
    st.solar_position.apparent_elevation_rad = st.solar_position.elevation_rad = a.altitude_rad;
    st.solar_position.zenith_rad = kHalfPi - a.altitude_rad;
    st.solar_position.azimuth_rad = wrap_two_pi(a.azimuth_rad);
    st.solar_position.angular_radius_rad = Sky::kSunRadiusFromDistance;
    jds.push_back(0.0);
    r.times.push_back(std::move(st));
  }
  const auto weights = in.sun_angles.empty() ? time_weights_h(jds, in.step_h) : std::vector<double>(jds.size(), 0.0);
  for (std::size_t k = 0; k < r.times.size(); ++k) r.times[k].weight_h = weights[k];

  // Long series: Dv/Lz tabulated once (SkySeries, < 1e-6 relative) instead of integrated per time.
  constexpr std::size_t kSeriesBreakEven = 181;  // the table's node count at its default 0.5° step
  std::optional<SkySeries> series;
  if (r.times.size() > kSeriesBreakEven) series.emplace(in.sky);
  auto sky_at = [&](const StudyTime& st) {
    const SolarPosition& p = st.solar_position;
    return series ? series->at(p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad)
                  : Sky(in.sky, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad);
  };
  // Simulate only what the sky calls for: the sky-patch transfer only when some time's sky is not
  // represented within the target by SH (a band-limited sky never needs it).
  const SkyBasisProjector basis(in.settings.basis_settings());
  bool need_patches = in.settings.sky_basis == SkyBasisMode::Patches;
  if (in.settings.sky_basis == SkyBasisMode::Automatic)
    for (const auto& st : r.times)
      if (!basis.sh_meets_target(sky_at(st))) {
        need_patches = true;
        break;
      }
  r.patch_transfer = need_patches;
  r.scene_triangles = in.geometry.triangles.size();

  // Transfer: direct light with `rays` per sensor, the bounces on the refined mesh (two passes, see
  // compute_sensor_transfer); the refined scene serves the sun as well.
  auto t0 = std::chrono::steady_clock::now();
  std::clock_t c0 = std::clock();
  SensorTransferSettings ts = in.settings.transfer_settings(need_patches);
  // The sun's interreflection (below) reuses the bounce pass's gathers when some time has a sun.
  const bool sky_has_sun_model = sky_spec_has_sun(in.sky);
  ts.keep_gather_hits = sky_has_sun_model && in.settings.bounces > 0 &&
                      std::any_of(r.times.begin(), r.times.end(), [&](const StudyTime& st) { return sky_at(st).has_sun(); });
  auto transfer = compute_sensor_transfer(in.geometry, points, ts, [&](double f) { return report(0.9 * f); });
  const RayScene& scene = *transfer.scene;
  r.bounce_triangles = scene.geometry().triangles.size();
  r.transfer_summary = transfer.summary();
  r.transfer_direct_stats = transfer.direct_stats;
  r.transfer_bounce_stats = transfer.bounce_stats;
  r.timings.transfer_wall_s = seconds_since(t0);
  r.timings.transfer_cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  // The sun: geometric visibility whenever it is above the horizon (sun-exposure hours), its light only
  // for sky models with a sun.
  t0 = std::chrono::steady_clock::now();
  c0 = std::clock();
  std::unique_ptr<SunBounceGather> gather;
  SunSettings sun_settings;
  sun_settings.disc_samples = in.settings.sun_disc_samples;
  sun_settings.lit_area_samples = in.settings.sun_bounce_lit_samples;
  sun_settings.threads = in.settings.threads;
  std::vector<double> sun_ir(n, 0.0);
  double evaluate_s = 0.0;
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    auto& st = r.times[k];
    const Sky sky = sky_at(st);
    st.zenith_luminance_cd_m2 = sky.zenith_luminance_cd_m2();
    st.diffuse_horizontal_lx = sky.horizontal_sky_illuminance_lx();
    st.sun_normal_lx = sky.sun_normal_illuminance_lx();
    st.ground_luminance_cd_m2 = sky.ground_luminance_cd_m2();
    const Vec3 s = sky.sun_direction();
    st.sun_visibility.assign(n, 0.0);
    if (s.z > 0.0) sun_visibility(scene, points, s, sky.sun_angular_radius_rad(), sun_settings, st.sun_visibility);
    std::fill(sun_ir.begin(), sun_ir.end(), 0.0);
    if (sky.has_sun() && in.settings.bounces > 0 && scene.any_reflectance()) {
      if (!gather) {
        gather = std::make_unique<SunBounceGather>(scene, points, in.settings.sun_bounce_rays, in.settings.seed + 7,
                                                   in.settings.threads, in.settings.bounces, in.settings.bounce_rays,
                                                   SunBounceGather::kPointHitMemoryLimitBytes, std::move(transfer.gathers));
      }
      gather->evaluate(s, sky.sun_normal_illuminance_lx(), sky.sun_angular_radius_rad(), sun_settings, sun_ir);
    }
    const auto te = std::chrono::steady_clock::now();
    const SkyCoefficients coefficients = basis.project(sky);
    st.basis = coefficients.basis;
    st.sh_error_bound_lx = coefficients.sh_error_bound_lx;
    st.patch_error_bound_lx = coefficients.patch_error_bound_lx;
    st.parts.resize(n);
    const bool df = !sky_has_sun_model && st.diffuse_horizontal_lx > 0.0;
    if (df) st.daylight_factor_pct.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double cos_i = glm::dot(in.points[i].normal, s);
      const double direct_sun =
          sky.has_sun() ? direct_sun_illuminance_lx(st.sun_visibility[i], sky.sun_normal_illuminance_lx(), cos_i) : 0.0;
      st.parts[i] = illuminance_parts(transfer.sky, i, coefficients, direct_sun, sun_ir[i]);
      if (df) st.daylight_factor_pct[i] = 100.0 * st.parts[i].total_lx() / st.diffuse_horizontal_lx;
    }
    evaluate_s += seconds_since(te);
    report(0.9 + 0.1 * static_cast<double>(k + 1) / static_cast<double>(r.times.size()));
  }
  r.timings.sun_wall_s = seconds_since(t0) - evaluate_s;
  r.timings.sun_cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // with the evaluation
  r.timings.evaluate_wall_s = evaluate_s;

  r.sun_hours.assign(n, 0.0);
  for (const auto& st : r.times)
    for (std::size_t i = 0; i < n; ++i) r.sun_hours[i] += st.sun_visibility[i] * st.weight_h;
  const bool any_df =
      std::any_of(r.times.begin(), r.times.end(), [](const StudyTime& st) { return !st.daylight_factor_pct.empty(); });
  if (any_df) {
    std::vector<double> mean(n, 0.0);
    std::size_t count = 0;
    for (const auto& st : r.times) {
      if (st.daylight_factor_pct.empty()) continue;
      for (std::size_t i = 0; i < n; ++i) mean[i] += st.daylight_factor_pct[i];
      ++count;
    }
    for (double& m : mean) m /= static_cast<double>(count);
    r.mean_daylight_factor_pct = std::move(mean);
  }
  r.timings.total_wall_s = seconds_since(t_start);
  r.timings.total_cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  if (in.reference_paths > 0) {
    // The yardstick: the same geometry (unrefined: the tracer needs no vertices), the Sky function itself.
    require_in_range("--reference-paths", in.reference_paths, 1, 100000000);
    require_in_range("--reference-bounces", in.reference_bounces, 0, 1000);
    t0 = std::chrono::steady_clock::now();
    const RayScene ref_scene(in.geometry);
    for (auto& st : r.times) {
      const SolarPosition& p = st.solar_position;
      const Sky sky(in.sky, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad);
      const ReferenceSky rs = reference_sky(sky);
      ReferenceSettings set;
      set.paths = in.reference_paths;
      set.bounces = in.reference_bounces;
      set.threads = in.settings.threads;
      const auto ref = reference_illuminance(ref_scene, points, rs, set);
      st.reference_total_lx.resize(n);
      for (std::size_t i = 0; i < n; ++i) st.reference_total_lx[i] = ref.parts[i].total_lx();
      st.reference_standard_error_lx = ref.standard_error_lx;
    }
    r.timings.reference_wall_s = seconds_since(t0);
  }
  return r;
}

}  // namespace dl
