// The annual climate-based daylight pipeline (annual.hpp).

#include "daylight/pipeline/annual.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <optional>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_patches.hpp"
#include "daylight/transfer_data.hpp"

namespace dl {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the calling thread [s] (the per-part split of AnnualTimings).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double process_cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void add_to(std::atomic<double>& sum, double x) {
  double expected = sum.load();
  while (!sum.compare_exchange_weak(expected, expected + x)) {
  }
}

int worker_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned h = std::thread::hardware_concurrency();
  return h == 0 ? 1 : static_cast<int>(h);
}

// One hour of a block: its sky in the transfer's basis, with the sun's interreflected share folded in, and
// its direct sun per point.
struct HourSlot {
  std::size_t hour = 0;
  SkyCoefficients sky;
  std::vector<double> sh_interreflected;  // SH of the interreflected product (sky + sun's projection)
  std::vector<float> direct_sun_lx;       // per point; empty without a sun
  std::vector<double> sun_interreflected_lx;  // per point (Gather only)
  // Blinds with aperture groups, hours where some group closes: the direct sun through each group's panes
  // (groups × points) and, per black-pane variant (Gather only), its sun interreflection.
  std::vector<float> through_group_lx;
  std::vector<std::vector<double>> variant_sun_interreflected_lx;
  double sky_s = 0.0, projection_s = 0.0, sun_s = 0.0, bounce_s = 0.0;
};

// Σ_k c_k L[p_k][b] over one point's sparse patch row into acc[0…B) (L patch-major, B hours per patch).
inline void accumulate_patch_row(const PatchField& f, std::size_t i, const double* L, std::size_t B, double* acc) {
  const std::size_t k0 = f.offsets[i], k1 = f.offsets[i + 1];
  for (std::size_t k = k0; k < k1; ++k) {
    const double c = f.value[k];
    const double* row = L + static_cast<std::size_t>(f.patch[k]) * B;
    for (std::size_t b = 0; b < B; ++b) acc[b] += c * row[b];
  }
}

// Σ_j T_j L[j][b] over one point's dense SH row.
inline void accumulate_sh_row(const TransferField& f, std::size_t i, const double* L, std::size_t B, double* acc) {
  const auto t = f.sky_row(i);
  for (std::size_t j = 0; j < t.size(); ++j) {
    const double c = t[j];
    const double* row = L + j * B;
    for (std::size_t b = 0; b < B; ++b) acc[b] += c * row[b];
  }
}

// One mask per glazing of `g`: bit k set when the glazing belongs to aperture group k. InvalidArgument for
// a glazing index out of range or in two groups.
std::vector<std::uint64_t> aperture_group_bits(const std::vector<ApertureGroup>& groups, const SceneGeometry& g) {
  std::vector<std::uint64_t> bits(g.glazings.size(), 0);
  for (std::size_t k = 0; k < groups.size(); ++k)
    for (std::int32_t j : groups[k].glazings) {
      if (j < 0 || static_cast<std::size_t>(j) >= bits.size())
        throw InvalidArgument("--aperture-group '" + groups[k].name + "': glazing " + std::to_string(j) +
                              " out of range [0, " + std::to_string(bits.size()) + ")");
      if (bits[static_cast<std::size_t>(j)] != 0)
        throw InvalidArgument("--aperture-group '" + groups[k].name + "': glazing " + std::to_string(j) +
                              " is already in another aperture group");
      bits[static_cast<std::size_t>(j)] = std::uint64_t{1} << k;
    }
  return bits;
}

// The scene with the panes of the glazings in `bit`'s group made black (E_g⁰ of annual.hpp): the same
// panes, now neutral filters of τ = 0, so that the bounce mesh, the vertex supports and the sky-patch
// quadrature's pane-count categories stay those of the scene as given and only the light through the group
// changes (an opaque black triangle instead would join the bounce mesh and shift the wall vertices'
// supports at the window's edges).
SceneGeometry with_group_black(const SceneGeometry& g, std::span<const std::uint64_t> group_bits, std::uint64_t bit) {
  SceneGeometry out = g;
  for (std::size_t j = 0; j < out.glazings.size(); ++j)
    if (group_bits[j] & bit) out.glazings[j] = {GlazingModel::Neutral, 0.0, out.glazings[j].refractive_index};
  return out;
}

}  // namespace

std::string to_string(SunBounceMethod m) {
  switch (m) {
    case SunBounceMethod::Patches: return "patches";
    case SunBounceMethod::Gather: return "gather";
    case SunBounceMethod::None: return "none";
  }
  return "patches";
}

SunBounceMethod parse_sun_bounce_method(std::string_view text) {
  if (text == "patches") return SunBounceMethod::Patches;
  if (text == "gather") return SunBounceMethod::Gather;
  if (text == "none") return SunBounceMethod::None;
  throw InvalidArgument("--sun-bounce " + std::string(text) + " is not one of: patches, gather, none");
}

void AnnualSettings::validate() const {
  if (sky_integration_tolerance != 0.0) require_in_range("--sky-tolerance", sky_integration_tolerance, 1e-14, 1e-2);
  require_in_range("--da-threshold", da_threshold_lx, 1e-6, 1e5, "lx");
  require_in_range("--sda-fraction", sda_min_da_pct, 0.0, 100.0, "%");
  require_in_range("--ase-threshold", ase_threshold_lx, 1e-6, 1e5, "lx");
  require_in_range("--ase-hours", ase_hours, 0.0, 8784.0, "h");
  udi.validate();
  require_in_range("EN 17037 daylight hours", static_cast<double>(en17037_hours), 1.0, 8784.0, "h");
  if (blinds_transmittance) require_in_range("--blinds-transmittance", *blinds_transmittance, 0.0, 1.0);
  if (aperture_groups.size() > 64)
    throw InvalidArgument("--aperture-group: " + std::to_string(aperture_groups.size()) + " aperture groups; at most 64");
  for (const ApertureGroup& g : aperture_groups) {
    if (g.glazings.empty()) throw InvalidArgument("--aperture-group '" + g.name + "': no glazing in the group");
    require_in_range("--blinds-transmittance (aperture group '" + g.name + "')", g.closed_transmittance, 0.0, 1.0);
  }
  blinds_rule.validate();
}

bool occupied_by_clock(const Instant& instant, int utc_offset_min, double from_h, double to_h) {
  const double local_d = instant.jd_ut + 0.5 + static_cast<double>(utc_offset_min) / 1440.0;  // days from local midnight
  const double hour = 24.0 * (local_d - std::floor(local_d));
  return hour >= from_h && hour < to_h;
}

void add_sun_to_patches(const SkyPatches& patches, const Vec3& s, double E_vn_lx, std::span<double> L) {
  if (L.size() != static_cast<std::size_t>(patches.count()))
    throw InvalidArgument("sun into sky patches: " + std::to_string(L.size()) + " luminances for " +
                          std::to_string(patches.count()) + " patches");
  if (!(E_vn_lx > 0.0)) return;
  // The 4 nearest patch centres (largest cos θ) [gendaymtx.c AddDirect, NSUNPATCH = 4].
  constexpr int kNearest = 4;
  std::array<std::pair<double, int>, kNearest> best;
  best.fill({-2.0, -1});
  for (int k = 0; k < patches.count(); ++k) {
    const double c = glm::dot(patches.centre(k), s);
    if (c <= best[kNearest - 1].first) continue;
    int j = kNearest - 1;
    while (j > 0 && best[j - 1].first < c) {
      best[j] = best[j - 1];
      --j;
    }
    best[j] = {c, k};
  }
  double wsum = 0.0;
  std::array<double, kNearest> w{};
  for (int j = 0; j < kNearest; ++j) {
    if (best[j].second < 0) continue;
    w[j] = 1.0 / (1.002 - best[j].first);
    wsum += w[j];
  }
  for (int j = 0; j < kNearest; ++j) {
    if (best[j].second < 0) continue;
    const int k = best[j].second;
    L[static_cast<std::size_t>(k)] += E_vn_lx * (w[j] / wsum) / patches.patch(k).solid_angle_sr;
  }
}

Sky annual_hour_sky(const AnnualInput& in, std::size_t hour) {
  if (hour >= in.hours.size()) throw InvalidArgument("annual hour " + std::to_string(hour) + " out of range");
  const SolarPosition p = solar_position(in.hours[hour].instant, in.location, in.atmosphere, in.sun_algorithm);
  SkySpec spec;
  spec.model = SkyModelKind::Perez;
  spec.ground_reflectance = in.ground_reflectance;
  // The adaptive integral here (no projector at hand): with the default quadrature normalisation of the
  // run (tolerance 0) at the Sky default tolerance, within 1e-6 of the run's Dv/Lz (sky_basis.hpp).
  if (in.annual.sky_integration_tolerance > 0.0) spec.integration_tolerance = in.annual.sky_integration_tolerance;
  spec.perez = in.hours[hour].perez;
  return Sky(spec, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad);
}


std::vector<std::size_t> stratified_validation_hours(std::span<const AnnualHourInfo> hours, std::size_t per_stratum) {
  constexpr double kLowSun_rad = 15.0 * kPi / 180.0;
  std::vector<std::size_t> overcast, clear, low;
  for (std::size_t h = 0; h < hours.size(); ++h) {
    const AnnualHourInfo& x = hours[h];
    if (!x.daylit || !(x.sun_altitude_rad > 0.0)) continue;
    if (x.sun_altitude_rad < kLowSun_rad) {
      if (x.sun_normal_lx > 0.0) low.push_back(h);
    } else if (x.clearness_bin == 1) {
      overcast.push_back(h);
    } else if (x.clearness_bin >= 6 && x.sun_normal_lx > 0.0) {
      clear.push_back(h);
    }
  }
  std::vector<std::size_t> out;
  for (const auto* s : {&overcast, &clear, &low}) {
    const std::size_t m = s->size(), k_max = std::min(per_stratum, m);
    for (std::size_t k = 0; k < k_max; ++k)
      out.push_back((*s)[static_cast<std::size_t>((static_cast<double>(k) + 0.5) * static_cast<double>(m) /
                                                  static_cast<double>(k_max))]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

AnnualResult run_annual(const AnnualInput& in, const std::function<bool(double)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_s();
  in.settings.validate();
  in.annual.validate();
  require_in_range("--ground-reflectance", in.ground_reflectance, 0.0, 1.0);
  if (in.points.empty()) throw InvalidArgument("the annual run has no sensors");
  if (in.hours.empty()) throw InvalidArgument("the annual run has no weather hours");
  if (!in.point_weights.empty() && in.point_weights.size() != in.points.size())
    throw InvalidArgument("sensor weights: " + std::to_string(in.point_weights.size()) + " weights for " +
                          std::to_string(in.points.size()) + " sensors");
  for (std::size_t h = 0; h < in.hours.size(); ++h) {
    try {
      in.hours[h].perez.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("weather hour " + std::to_string(h) + ": " + e.what());
    }
  }
  // Aperture groups: one mask per glazing (the refined scene keeps the glazings' indices).
  const std::vector<std::uint64_t> group_bits = aperture_group_bits(in.annual.aperture_groups, in.geometry);
  auto report = [&](double f) {
    if (progress && !progress(std::clamp(f, 0.0, 1.0))) throw Cancelled();
  };

  const std::size_t n = in.points.size();
  const std::size_t H = in.hours.size();
  const std::span<const SamplePoint> points(in.points);
  AnnualResult r;
  r.hours = H;
  r.points = n;
  r.hour_info.resize(H);
  r.scene_triangles = in.geometry.triangles.size();
  const int threads = worker_threads(in.settings.threads);

  // ---- Suns (every hour with light; the dark hours cost nothing) -----------------------------------------
  std::vector<SolarPosition> suns(H);
  std::vector<std::size_t> daylit;
  {
    const double c0 = thread_cpu_s();
    for (std::size_t h = 0; h < H; ++h) {
      const PerezInput& p = in.hours[h].perez;
      if (p.direct_normal_irradiance_W_m2 + p.diffuse_horizontal_irradiance_W_m2 <= kPerezDarkIrradiance_W_m2) continue;
      suns[h] = solar_position(in.hours[h].instant, in.location, in.atmosphere, in.sun_algorithm);
      r.hour_info[h].daylit = true;
      r.hour_info[h].sun_altitude_rad = suns[h].apparent_elevation_rad;
      r.hour_info[h].sun_azimuth_rad = suns[h].azimuth_rad;
      daylit.push_back(h);
    }
    r.timings.sun_cpu_s += thread_cpu_s() - c0;
  }
  r.daylit_hours = daylit.size();

  // ---- Transfer (once) ------------------------------------------------------------------------------
  // Simulate only what the skies call for: Perez skies are never band-limited, so anything but a forced SH
  // basis takes the sky-patch transfer.
  const bool need_patches = in.settings.sky_basis != SkyBasisMode::SphericalHarmonics && !daylit.empty();
  r.patch_transfer = need_patches;
  auto t0 = std::chrono::steady_clock::now();
  double c0 = process_cpu_s();
  // The Gather sun bounce reuses the bounce pass's gathers (SunBounceGather, TracedGathers).
  const bool keep_hits = in.annual.sun_bounce == SunBounceMethod::Gather && in.settings.bounces > 0;
  SensorTransferSettings transfer_settings = in.settings.transfer_settings(need_patches);
  transfer_settings.keep_gather_hits = keep_hits;
  auto transfer = compute_sensor_transfer(in.geometry, points, transfer_settings,
                                          [&](double f) { report(0.4 * f); return true; });
  r.timings.transfer_wall_s = seconds_since(t0);
  r.timings.transfer_cpu_s = process_cpu_s() - c0;
  r.transfer_summary = transfer.summary();
  r.transfer_direct_stats = transfer.direct_stats;
  r.transfer_bounce_stats = transfer.bounce_stats;
  const RayScene& scene = *transfer.scene;
  r.bounce_triangles = scene.geometry().triangles.size();
  const SensorSkyTransfer& T = transfer.sky;
  const bool bounce = !T.interreflected.sky.empty();
  const bool ir_patches = bounce && !T.interreflected_patches.empty();
  std::optional<SkyPatches> ir_patch_layout;
  if (ir_patches) ir_patch_layout.emplace(T.interreflected_patches.subdivision, T.interreflected_patches.group);

  const SkyBasisProjector basis(in.settings.basis_settings());
  const int bands = in.settings.bands;
  const std::size_t K = static_cast<std::size_t>(bands * bands);
  SkySpec spec;
  spec.model = SkyModelKind::Perez;
  spec.ground_reflectance = in.ground_reflectance;
  const bool adaptive_sky = in.annual.sky_integration_tolerance > 0.0;
  if (adaptive_sky) spec.integration_tolerance = in.annual.sky_integration_tolerance;
  const SunBounceMethod sun_bounce =
      bounce && scene.any_reflectance() ? in.annual.sun_bounce : SunBounceMethod::None;
  std::unique_ptr<SunBounceGather> gather;
  if (sun_bounce == SunBounceMethod::Gather)
    gather = std::make_unique<SunBounceGather>(scene, points, in.settings.sun_bounce_rays, in.settings.seed + 7,
                                               in.settings.threads, in.settings.bounces, in.settings.bounce_rays,
                                               SunBounceGather::kPointHitMemoryLimitBytes, std::move(transfer.gathers));
  SunSettings sun_settings;
  sun_settings.disc_samples = in.settings.sun_disc_samples;
  sun_settings.lit_area_samples = in.settings.sun_bounce_lit_samples;
  sun_settings.threads = 1;  // hours run in parallel
  tbb::task_arena arena(threads);
  const auto t_hourly = std::chrono::steady_clock::now();

  // ---- LM-83 blinds: each occupied hour's decision from its direct sun per group (annual.hpp), then the
  // black-pane transfers of the groups that close in some hour ---------------------------------------------
  const bool blinds = in.annual.blinds();
  const bool by_group = !in.annual.aperture_groups.empty();
  const std::size_t G = by_group ? in.annual.aperture_groups.size() : (blinds ? 1 : 0);
  std::vector<double> group_tau(G);
  for (std::size_t g = 0; g < G; ++g)
    group_tau[g] = by_group ? in.annual.aperture_groups[g].closed_transmittance : *in.annual.blinds_transmittance;
  std::vector<std::uint64_t> closed(H, 0);  // per hour: the groups closed
  if (blinds) {
    std::atomic<double> decide_s{0.0};
    std::vector<std::size_t> occupied_daylit;
    for (std::size_t h : daylit)
      if (in.hours[h].occupied) occupied_daylit.push_back(h);
    std::vector<BlindsDecision> decision(H);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, occupied_daylit.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
        const double c = thread_cpu_s();
        std::vector<double> vis(n), through(by_group ? G * n : 0);
        std::vector<float> direct(G * n);
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const std::size_t h = occupied_daylit[k];
          const SolarPosition& p = suns[h];
          SkySpec hs = spec;
          hs.perez = in.hours[h].perez;
          // Only the sun is used: the same E_vn and direction as the hour's sky below, any Dv/Lz.
          const Sky sky(hs, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad, 1.0);
          if (!sky.has_sun()) continue;
          const Vec3 sd = sky.sun_direction();
          if (by_group) sun_visibility_by_group(scene, points, sd, sky.sun_angular_radius_rad(), sun_settings, group_bits, vis, through);
          else sun_visibility(scene, points, sd, sky.sun_angular_radius_rad(), sun_settings, vis);
          const std::vector<double>& v = by_group ? through : vis;
          for (std::size_t g = 0; g < G; ++g)
            for (std::size_t i = 0; i < n; ++i)
              direct[g * n + i] = static_cast<float>(direct_sun_illuminance_lx(
                  v[g * n + i], sky.sun_normal_illuminance_lx(), glm::dot(in.points[i].normal, sd)));
          std::vector<std::span<const float>> spans;
          for (std::size_t g = 0; g < G; ++g) spans.emplace_back(direct.data() + g * n, n);
          decision[h] = lm83_blinds_decision(spans, group_tau, in.annual.blinds_rule);
        }
        add_to(decide_s, thread_cpu_s() - c);
      });
    });
    r.timings.blinds_cpu_s += decide_s.load();
    r.area_metrics.group_closed_hours.assign(G, 0);
    r.area_metrics.group_simulated.assign(G, 0);
    for (std::size_t h : occupied_daylit) {
      const BlindsDecision& d = decision[h];
      AnnualHourInfo& info = r.hour_info[h];
      closed[h] = d.closed_groups;
      info.blinds_closed_groups = d.closed_groups;
      info.blinds_closed = d.closed_groups != 0;
      info.blinds_comply = d.complies;
      r.area_metrics.blinds_closed_hours += info.blinds_closed ? 1 : 0;
      r.area_metrics.blinds_noncompliant_hours += d.complies ? 0 : 1;
      for (std::size_t g = 0; g < G; ++g) r.area_metrics.group_closed_hours[g] += (d.closed_groups >> g) & 1u;
    }
  }
  // The black-pane variants E_g⁰ (aperture groups only; without groups E_g⁰ = 0).
  struct BlackVariant {
    std::size_t group = 0;
    SensorSkyTransfer sky;
    std::unique_ptr<RayScene> scene;            // kept for the Gather sun bounce
    std::unique_ptr<SunBounceGather> gather;
  };
  std::vector<BlackVariant> variants;
  std::vector<int> variant_of_group(G, -1);
  if (by_group) {
    std::uint64_t ever = 0;
    for (std::uint64_t m : closed) ever |= m;
    const double c = process_cpu_s();
    for (std::size_t g = 0; g < G; ++g) {
      if (!((ever >> g) & 1u)) continue;
      const SceneGeometry black = with_group_black(in.geometry, group_bits, std::uint64_t{1} << g);
      SensorTransfer t = compute_sensor_transfer(black, points, transfer_settings,
                                                 [&](double) { report(0.4); return true; });
      if (t.sky.interreflected_patches.subdivision != T.interreflected_patches.subdivision ||
          t.sky.interreflected_patches.group != T.interreflected_patches.group ||
          t.sky.direct_patches.subdivision != T.direct_patches.subdivision)
        throw std::logic_error("annual: a black-pane transfer with another sky-patch layout");
      BlackVariant v;
      v.group = g;
      v.sky = std::move(t.sky);
      if (sun_bounce == SunBounceMethod::Gather) {
        v.scene = std::move(t.scene);
        v.gather = std::make_unique<SunBounceGather>(*v.scene, points, in.settings.sun_bounce_rays, in.settings.seed + 7,
                                                     in.settings.threads, in.settings.bounces, in.settings.bounce_rays,
                                                     SunBounceGather::kPointHitMemoryLimitBytes, std::move(t.gathers));
      }
      variant_of_group[g] = static_cast<int>(variants.size());
      variants.push_back(std::move(v));
      r.area_metrics.group_simulated[g] = 1;
    }
    r.timings.blinds_cpu_s += process_cpu_s() - c;
  }

  // ---- The hours, in blocks ------------------------------------------------------------------------------
  r.illuminance_lx.assign(H * n, 0.0f);
  if (blinds && in.annual.keep_blinds_matrix) r.illuminance_blinds_lx.assign(H * n, 0.0f);
  std::vector<std::size_t> direct_hours(n, 0), blinds_da_hours(n, 0);
  std::vector<std::uint8_t> all_occupied(H);
  for (std::size_t h = 0; h < H; ++h) all_occupied[h] = in.hours[h].occupied ? 1 : 0;
  std::vector<HourSlot> slots(kHourBlock);
  std::vector<double> block_out;  // hours × points of the block, before the sun
  std::vector<std::vector<double>> variant_out(variants.size());  // the same per black-pane variant
  std::vector<double> Ld, Li, Lsh, Lshi, Lg;
  std::atomic<std::uint64_t> sun_rays{0};
  for (std::size_t b0 = 0; b0 < daylit.size(); b0 += kHourBlock) {
    const std::size_t B = std::min(kHourBlock, daylit.size() - b0);
    // Skies, projections and suns of the block's hours, one task per hour.
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, B, 1), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
          HourSlot& slot = slots[b];
          slot = HourSlot{};
          slot.hour = daylit[b0 + b];
          const SolarPosition& p = suns[slot.hour];
          double c = thread_cpu_s();
          SkySpec hs = spec;
          hs.perez = in.hours[slot.hour].perez;
          // Default: the sky normalised by the projector's own patch quadrature, built and projected in one
          // pass (all of it counted as projection); else the adaptive Dv/Lz integral, then the projection.
          std::optional<Sky> adaptive;
          if (adaptive_sky) adaptive.emplace(hs, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad);
          double c1 = thread_cpu_s();
          slot.sky_s = c1 - c;
          std::optional<SkyBasisProjector::SkyAndCoefficients> made;
          if (adaptive) {
            slot.sky = basis.project(*adaptive);
          } else {
            made.emplace(basis.make_sky(hs, p.apparent(), p.earth_sun_distance_au, p.angular_radius_rad));
            slot.sky = std::move(made->coefficients);
          }
          const Sky& sky = adaptive ? *adaptive : made->sky;
          c = thread_cpu_s();
          slot.projection_s = c - c1;
          AnnualHourInfo& info = r.hour_info[slot.hour];
          info.diffuse_horizontal_lx = sky.horizontal_sky_illuminance_lx();
          info.sun_normal_lx = sky.sun_normal_illuminance_lx();
          info.basis = slot.sky.basis;
          if (const PerezConditions* pc = sky.perez()) {
            info.clearness_bin = pc->bin;
            const PerezDistribution& d = pc->distribution;
            info.perez_guarded = d.gradation_clamped || d.negative_clamped || d.degenerate;
          }
          slot.sh_interreflected = slot.sky.sh_cd_m2;
          if (sky.has_sun()) {
            const Vec3 s = sky.sun_direction();
            std::vector<double> vis(n, 0.0);
            const bool split = by_group && closed[slot.hour] != 0;
            if (split) {
              std::vector<double> through(G * n);
              sun_visibility_by_group(scene, points, s, sky.sun_angular_radius_rad(), sun_settings, group_bits, vis, through);
              slot.through_group_lx.resize(G * n);
              for (std::size_t g = 0; g < G; ++g)
                for (std::size_t i = 0; i < n; ++i)
                  slot.through_group_lx[g * n + i] = static_cast<float>(direct_sun_illuminance_lx(
                      through[g * n + i], sky.sun_normal_illuminance_lx(), glm::dot(in.points[i].normal, s)));
            } else {
              sun_visibility(scene, points, s, sky.sun_angular_radius_rad(), sun_settings, vis);
            }
            sun_rays += static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(sun_settings.disc_samples);
            slot.direct_sun_lx.resize(n);
            for (std::size_t i = 0; i < n; ++i)
              slot.direct_sun_lx[i] = static_cast<float>(
                  direct_sun_illuminance_lx(vis[i], sky.sun_normal_illuminance_lx(), glm::dot(in.points[i].normal, s)));
            c1 = thread_cpu_s();
            slot.sun_s = c1 - c;
            if (sun_bounce == SunBounceMethod::Patches) {
              const bool in_patches = slot.sky.basis == SkyBasis::Patches && ir_patches &&
                                      !slot.sky.interreflected_patches_cd_m2.empty();
              if (in_patches) {
                add_sun_to_patches(*ir_patch_layout, s, sky.sun_normal_illuminance_lx(),
                                   slot.sky.interreflected_patches_cd_m2);
              } else {
                std::vector<double> Y(K);
                sh::evaluate_basis(bands, s, Y);
                for (std::size_t j = 0; j < K; ++j) slot.sh_interreflected[j] += sky.sun_normal_illuminance_lx() * Y[j];
              }
            } else if (sun_bounce == SunBounceMethod::Gather) {
              slot.sun_interreflected_lx.assign(n, 0.0);
              gather->evaluate(s, sky.sun_normal_illuminance_lx(), sky.sun_angular_radius_rad(), sun_settings,
                               slot.sun_interreflected_lx);
              if (split) {
                slot.variant_sun_interreflected_lx.resize(variants.size());
                for (std::size_t v = 0; v < variants.size(); ++v) {
                  if (!((closed[slot.hour] >> variants[v].group) & 1u)) continue;
                  slot.variant_sun_interreflected_lx[v].assign(n, 0.0);
                  variants[v].gather->evaluate(s, sky.sun_normal_illuminance_lx(), sky.sun_angular_radius_rad(),
                                               sun_settings, slot.variant_sun_interreflected_lx[v]);
                }
              }
            }
            slot.bounce_s = thread_cpu_s() - c1;
          }
        }
      });
    });
    for (std::size_t b = 0; b < B; ++b) {
      r.timings.sky_cpu_s += slots[b].sky_s;
      r.timings.projection_cpu_s += slots[b].projection_s;
      r.timings.sun_cpu_s += slots[b].sun_s;
      r.timings.sun_bounce_cpu_s += slots[b].bounce_s;
    }

    // The product: per point, the block's hours as contiguous columns (patch hours and SH hours apart).
    // Tv: the scene's transfer or a black-pane variant's; need_bit ≠ 0: only the hours where that group is
    // closed (the other columns of `out` stay 0).
    std::atomic<double> product_s{0.0};
    auto product = [&](const SensorSkyTransfer& Tv, std::uint64_t need_bit, std::vector<double>& out) {
      const bool tv_bounce = !Tv.interreflected.sky.empty();
      const bool tv_ir_patches = tv_bounce && !Tv.interreflected_patches.empty();
      out.assign(B * n, 0.0);
      for (int pass = 0; pass < 2; ++pass) {
        const SkyBasis want = pass == 0 ? SkyBasis::Patches : SkyBasis::SphericalHarmonics;
        std::vector<std::size_t> cols;
        for (std::size_t b = 0; b < B; ++b)
          if (slots[b].sky.basis == want && (need_bit == 0 || (closed[slots[b].hour] & need_bit))) cols.push_back(b);
        if (cols.empty()) continue;
        const std::size_t C = cols.size();
        const bool patch_ir = want == SkyBasis::Patches && tv_ir_patches &&
                              std::all_of(cols.begin(), cols.end(), [&](std::size_t b) {
                                return !slots[b].sky.interreflected_patches_cd_m2.empty();
                              });
        Lg.assign(C, 0.0);
        for (std::size_t c = 0; c < C; ++c) Lg[c] = slots[cols[c]].sky.ground_luminance_cd_m2;
        if (want == SkyBasis::Patches) {
          if (!Tv.has_patches()) throw std::logic_error("annual: a sky in patches without the patch transfer");
          const std::size_t P = slots[cols[0]].sky.direct_patches_cd_m2.size();
          Ld.assign(P * C, 0.0);
          for (std::size_t c = 0; c < C; ++c)
            for (std::size_t p = 0; p < P; ++p) Ld[p * C + c] = slots[cols[c]].sky.direct_patches_cd_m2[p];
          if (patch_ir) {
            const std::size_t Q = slots[cols[0]].sky.interreflected_patches_cd_m2.size();
            Li.assign(Q * C, 0.0);
            for (std::size_t c = 0; c < C; ++c)
              for (std::size_t q = 0; q < Q; ++q) Li[q * C + c] = slots[cols[c]].sky.interreflected_patches_cd_m2[q];
          }
        } else {
          Lsh.assign(K * C, 0.0);
          for (std::size_t c = 0; c < C; ++c)
            for (std::size_t j = 0; j < K; ++j) Lsh[j * C + c] = slots[cols[c]].sky.sh_cd_m2[j];
        }
        if (tv_bounce && !patch_ir) {
          Lshi.assign(K * C, 0.0);
          for (std::size_t c = 0; c < C; ++c)
            for (std::size_t j = 0; j < K; ++j) Lshi[j * C + c] = slots[cols[c]].sh_interreflected[j];
        }
        arena.execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& range) {
            const double pc0 = thread_cpu_s();
            std::vector<double> acc(C);
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
              std::fill(acc.begin(), acc.end(), 0.0);
              if (want == SkyBasis::Patches) accumulate_patch_row(Tv.direct_patches, i, Ld.data(), C, acc.data());
              else accumulate_sh_row(Tv.direct, i, Lsh.data(), C, acc.data());
              double Tg = Tv.direct.ground[i];
              if (tv_bounce) {
                if (patch_ir) accumulate_patch_row(Tv.interreflected_patches, i, Li.data(), C, acc.data());
                else accumulate_sh_row(Tv.interreflected, i, Lshi.data(), C, acc.data());
                Tg += Tv.interreflected.ground[i];
              }
              for (std::size_t c = 0; c < C; ++c) out[cols[c] * n + i] = kPi * (acc[c] + Tg * Lg[c]);
            }
            add_to(product_s, thread_cpu_s() - pc0);
          });
        });
      }
    };
    product(T, 0, block_out);
    for (std::size_t v = 0; v < variants.size(); ++v)
      product(variants[v].sky, std::uint64_t{1} << variants[v].group, variant_out[v]);
    // Assembly: total = sky + ground + interreflected (+ sun); ASE's direct-sun hours; the blinds.
    const double ca0 = thread_cpu_s();
    for (std::size_t b = 0; b < B; ++b) {
      const HourSlot& slot = slots[b];
      float* row = r.illuminance_lx.data() + slot.hour * n;
      const double* out = block_out.data() + b * n;
      const bool occupied = in.hours[slot.hour].occupied;
      const std::uint64_t shut = closed[slot.hour];
      float* blinds_row = r.illuminance_blinds_lx.empty() ? nullptr : r.illuminance_blinds_lx.data() + slot.hour * n;
      for (std::size_t i = 0; i < n; ++i) {
        double e = out[i];
        if (!slot.direct_sun_lx.empty()) e += static_cast<double>(slot.direct_sun_lx[i]);
        if (!slot.sun_interreflected_lx.empty()) e += slot.sun_interreflected_lx[i];
        row[i] = static_cast<float>(std::max(e, 0.0));
        if (!blinds) continue;
        // E_blinds = E − Σ_{g closed} (1 − τ_g)(E − E_g⁰) (annual.hpp); E_g⁰ = 0 without groups.
        double eb = e;
        if (shut != 0 && !by_group) eb = group_tau[0] * e;
        for (std::size_t v = 0; shut != 0 && v < variants.size(); ++v) {
          const std::size_t g = variants[v].group;
          if (!((shut >> g) & 1u)) continue;
          double e0 = variant_out[v][b * n + i];
          if (!slot.direct_sun_lx.empty())
            e0 += static_cast<double>(slot.direct_sun_lx[i]) - static_cast<double>(slot.through_group_lx[g * n + i]);
          if (!slot.variant_sun_interreflected_lx.empty()) e0 += slot.variant_sun_interreflected_lx[v][i];
          eb -= (1.0 - group_tau[g]) * (e - e0);
        }
        eb = std::max(eb, 0.0);
        if (blinds_row) blinds_row[i] = static_cast<float>(eb);
        if (occupied) blinds_da_hours[i] += eb >= in.annual.da_threshold_lx ? 1 : 0;
      }
      if (slot.direct_sun_lx.empty()) continue;
      ++r.sun_hours;
      if (occupied)
        for (std::size_t i = 0; i < n; ++i)
          direct_hours[i] += static_cast<double>(slot.direct_sun_lx[i]) >= in.annual.ase_threshold_lx ? 1 : 0;
    }
    r.timings.product_cpu_s += product_s.load() + (thread_cpu_s() - ca0);
    report(0.4 + 0.55 * static_cast<double>(b0 + B) / static_cast<double>(daylit.size()));
  }
  r.sun_rays = sun_rays.load();
  for (const auto& info : r.hour_info) r.perez_guarded_hours += info.perez_guarded ? 1 : 0;

  // ---- Metrics ------------------------------------------------------------------------------------------
  c0 = thread_cpu_s();
  const HourlyValues E = r.matrix();
  const std::span<const double> w(in.point_weights);
  AnnualPointMetrics& pm = r.point_metrics;
  AnnualAreaMetrics& am = r.area_metrics;
  am.occupied_hours = counted_hours(all_occupied);
  pm.da_pct = daylight_autonomy_pct(E, all_occupied, in.annual.da_threshold_lx);
  pm.cda_pct = continuous_daylight_autonomy_pct(E, all_occupied, in.annual.da_threshold_lx);
  pm.udi = useful_daylight_illuminance(E, all_occupied, in.annual.udi);
  pm.direct_sun_hours = direct_hours;
  pm.mean_lx.assign(n, 0.0);
  for (std::size_t h = 0; h < H; ++h) {
    if (!all_occupied[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < n; ++i) pm.mean_lx[i] += static_cast<double>(row[i]);
  }
  if (am.occupied_hours > 0)
    for (double& m : pm.mean_lx) m /= static_cast<double>(am.occupied_hours);
  am.sda_pct = spatial_daylight_autonomy_pct(pm.da_pct, in.annual.sda_min_da_pct, w);
  if (blinds) {
    pm.da_blinds_pct.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      pm.da_blinds_pct[i] = am.occupied_hours == 0 ? 0.0
                                                   : 100.0 * static_cast<double>(blinds_da_hours[i]) /
                                                         static_cast<double>(am.occupied_hours);
    am.sda_blinds_pct = spatial_daylight_autonomy_pct(pm.da_blinds_pct, in.annual.sda_min_da_pct, w);
  }
  am.ase_pct = annual_sunlight_exposure_pct(direct_hours, in.annual.ase_hours, ThresholdRule::Above, w);
  const double sda_for_leed = am.sda_blinds_pct.value_or(am.sda_pct);
  am.leed_v41_points = leed_v41_daylight_points(sda_for_leed);
  am.leed_v4_points = leed_v4_daylight_points(sda_for_leed, am.ase_pct);
  if (H >= in.annual.en17037_hours) {
    std::vector<double> dv(H), alt(H);
    for (std::size_t h = 0; h < H; ++h) {
      dv[h] = r.hour_info[h].diffuse_horizontal_lx;
      alt[h] = r.hour_info[h].sun_altitude_rad;
    }
    am.en17037_daylight_mask = en17037_daylight_hours(dv, alt, in.annual.en17037_hours);
    std::vector<double> sel;
    for (std::size_t h = 0; h < H; ++h)
      if (am.en17037_daylight_mask[h]) sel.push_back(dv[h]);
    am.en17037_median_diffuse_lx = value_exceeded_over_fraction(sel, 0.5);
    for (const auto& level : kEn17037Levels)
      am.en17037.push_back(evaluate_en17037_climate(E, am.en17037_daylight_mask, level, w));
  }
  std::vector<float> tmp(n);
  for (std::size_t h = 0; h < H; ++h) {
    if (!r.hour_info[h].daylit) continue;
    const auto row = E.row(h);
    std::copy(row.begin(), row.end(), tmp.begin());
    const auto mid = tmp.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(tmp.begin(), mid, tmp.end());
    float med = *mid;
    if (n % 2 == 0) med = 0.5f * (med + *std::max_element(tmp.begin(), mid));
    r.hour_info[h].median_lx = med;
  }
  r.timings.metrics_cpu_s = thread_cpu_s() - c0;
  r.timings.hourly_wall_s = seconds_since(t_hourly);
  r.timings.total_wall_s = seconds_since(t_start);
  r.timings.total_cpu_s = process_cpu_s() - cpu_start;
  report(1.0);
  return r;
}

}  // namespace dl
