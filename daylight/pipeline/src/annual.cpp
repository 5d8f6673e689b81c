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
  const auto transfer = compute_sensor_transfer(in.geometry, points, in.settings.transfer_settings(need_patches),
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
                                               in.settings.threads, in.settings.bounces, in.settings.bounce_rays);
  SunSettings sun_settings;
  sun_settings.disc_samples = in.settings.sun_disc_samples;
  sun_settings.threads = 1;  // hours run in parallel

  // ---- The hours, in blocks ------------------------------------------------------------------------------
  r.illuminance_lx.assign(H * n, 0.0f);
  const bool blinds = in.annual.blinds_transmittance.has_value();
  const double tau = blinds ? *in.annual.blinds_transmittance : 1.0;
  std::vector<std::size_t> direct_hours(n, 0), blinds_da_hours(n, 0);
  std::vector<std::uint8_t> all_occupied(H);
  for (std::size_t h = 0; h < H; ++h) all_occupied[h] = in.hours[h].occupied ? 1 : 0;
  const auto t_hourly = std::chrono::steady_clock::now();
  tbb::task_arena arena(threads);
  std::vector<HourSlot> slots(kHourBlock);
  std::vector<double> block_out;  // hours × points of the block, before the sun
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
            sun_visibility(scene, points, s, sky.sun_angular_radius_rad(), sun_settings, vis);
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
    std::atomic<double> product_s{0.0};
    block_out.assign(B * n, 0.0);
    for (int pass = 0; pass < 2; ++pass) {
      const SkyBasis want = pass == 0 ? SkyBasis::Patches : SkyBasis::SphericalHarmonics;
      std::vector<std::size_t> cols;
      for (std::size_t b = 0; b < B; ++b)
        if (slots[b].sky.basis == want) cols.push_back(b);
      if (cols.empty()) continue;
      const std::size_t C = cols.size();
      const bool patch_ir = want == SkyBasis::Patches && ir_patches &&
                            std::all_of(cols.begin(), cols.end(), [&](std::size_t b) {
                              return !slots[b].sky.interreflected_patches_cd_m2.empty();
                            });
      Lg.assign(C, 0.0);
      for (std::size_t c = 0; c < C; ++c) Lg[c] = slots[cols[c]].sky.ground_luminance_cd_m2;
      if (want == SkyBasis::Patches) {
        if (!T.has_patches()) throw std::logic_error("annual: a sky in patches without the patch transfer");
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
      if (bounce && !patch_ir) {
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
            if (want == SkyBasis::Patches) accumulate_patch_row(T.direct_patches, i, Ld.data(), C, acc.data());
            else accumulate_sh_row(T.direct, i, Lsh.data(), C, acc.data());
            double Tg = T.direct.ground[i];
            if (bounce) {
              if (patch_ir) accumulate_patch_row(T.interreflected_patches, i, Li.data(), C, acc.data());
              else accumulate_sh_row(T.interreflected, i, Lshi.data(), C, acc.data());
              Tg += T.interreflected.ground[i];
            }
            for (std::size_t c = 0; c < C; ++c) block_out[cols[c] * n + i] = kPi * (acc[c] + Tg * Lg[c]);
          }
          double expected = product_s.load();
          const double add = thread_cpu_s() - pc0;
          while (!product_s.compare_exchange_weak(expected, expected + add)) {
          }
        });
      });
    }
    // Assembly: total = sky + ground + interreflected (+ sun); ASE's direct-sun hours; the blinds.
    const double ca0 = thread_cpu_s();
    std::vector<float> blinds_row(blinds ? n : 0);
    for (std::size_t b = 0; b < B; ++b) {
      const HourSlot& slot = slots[b];
      float* row = r.illuminance_lx.data() + slot.hour * n;
      const double* out = block_out.data() + b * n;
      for (std::size_t i = 0; i < n; ++i) {
        double e = out[i];
        if (!slot.direct_sun_lx.empty()) e += static_cast<double>(slot.direct_sun_lx[i]);
        if (!slot.sun_interreflected_lx.empty()) e += slot.sun_interreflected_lx[i];
        row[i] = static_cast<float>(std::max(e, 0.0));
      }
      if (slot.direct_sun_lx.empty()) {
        if (blinds && in.hours[slot.hour].occupied)
          for (std::size_t i = 0; i < n; ++i) blinds_da_hours[i] += static_cast<double>(row[i]) >= in.annual.da_threshold_lx ? 1 : 0;
        continue;
      }
      ++r.sun_hours;
      const bool occupied = in.hours[slot.hour].occupied;
      if (occupied)
        for (std::size_t i = 0; i < n; ++i)
          direct_hours[i] += static_cast<double>(slot.direct_sun_lx[i]) >= in.annual.ase_threshold_lx ? 1 : 0;
      if (blinds) {
        // One aperture group (the scene's openings), closed blinds a neutral filter of transmittance τ.
        const std::array<std::span<const float>, 1> groups{std::span<const float>(slot.direct_sun_lx)};
        const std::array<double, 1> taus{tau};
        const BlindsDecision d = lm83_blinds_decision(groups, taus, in.annual.blinds_rule);
        AnnualHourInfo& info = r.hour_info[slot.hour];
        info.blinds_closed = d.closed_groups != 0;
        info.blinds_comply = d.complies;
        if (occupied) {
          r.area_metrics.blinds_closed_hours += info.blinds_closed ? 1 : 0;
          r.area_metrics.blinds_noncompliant_hours += d.complies ? 0 : 1;
          const double f = info.blinds_closed ? tau : 1.0;
          for (std::size_t i = 0; i < n; ++i)
            blinds_da_hours[i] += f * static_cast<double>(row[i]) >= in.annual.da_threshold_lx ? 1 : 0;
        }
      }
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
