// What the Perez sky costs in an annual run: for every daylight hour of the Chicago TMY3 file
// (references/weather/), building the hour's dl::Sky (Perez conditions + the adaptive Dv/Lz integral) and
// evaluating its extended relative luminance at the nodes of a SkyProjector quadrature, against the CIE
// type-12 sky at the same suns; plus the guard flags the year raised. Then the annual run's per-hour sky
// work at the default SkyBasisSettings: the adaptive Dv/Lz (annual default tolerance 1e-4 before) +
// SkyBasisProjector::project, against SkyBasisProjector::make_sky (Dv/Lz from the patch quadrature, one
// node evaluation), with make_sky's Dv/Lz error against the adaptive integral at 1e-11. Prints Markdown
// tables; asserts nothing.
//
// Usage: bench_perez_bench [--quick]   (--quick: every 10th hour)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "apps/weather.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/sun.hpp"

using namespace dl;

namespace {
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const apps::WeatherData w = apps::read_epw(std::string(DAYLIGHT_REFERENCES_DIR) + "/weather/chicago_ohare_tmy3.epw");
  const Location where = w.location->location();
  struct Hour {
    SolarPosition pos;
    PerezInput in;
  };
  std::vector<Hour> hours;
  for (std::size_t k = 0; k < w.records.size(); k += quick ? 10 : 1) {
    const auto& r = w.records[k];
    const auto pos = solar_position(Instant::from_jd_ut(r.jd_ut), where);
    if (pos.apparent().altitude_rad > 0.0 && r.diffuse_horizontal_irradiance_W_m2 > 0.0) hours.push_back({pos, r.perez_input()});
  }
  const SkyProjector projector(8);  // 24 × 48 nodes: the size of an annual SH projection
  std::vector<double> values(projector.scratch_size());
  const auto dirs = projector.quadrature().directions();
  std::printf("| sky | hours | build Sky, ms CPU each | evaluate %zu nodes, µs CPU each | per direction, ns |\n",
              dirs.size());
  std::printf("|---|---:|---:|---:|---:|\n");
  int clamped_b = 0, negative = 0, degenerate = 0;
  for (int model = 0; model < 2; ++model) {
    double build_s = 0.0, eval_s = 0.0, sink = 0.0;
    for (const Hour& h : hours) {
      SkySpec spec;
      if (model == 0) {
        spec.model = SkyModelKind::Perez;
        spec.perez = h.in;
      } else {
        spec.cie_type = 12;
      }
      double t0 = cpu_seconds();
      const Sky sky(spec, h.pos.apparent(), h.pos.earth_sun_distance_au, h.pos.angular_radius_rad);
      double t1 = cpu_seconds();
      for (int rep = 0; rep < 10; ++rep) sky.relative_model().extended_relative_luminance(dirs, values);
      double t2 = cpu_seconds();
      build_s += t1 - t0;
      eval_s += (t2 - t1) / 10.0;
      sink += values[values.size() / 2];
      if (model == 0) {
        const PerezDistribution& p = *sky.relative_model().perez_distribution();
        clamped_b += p.gradation_clamped;
        negative += p.negative_clamped;
        degenerate += p.degenerate;
      }
    }
    const double n = static_cast<double>(hours.size());
    std::printf("| %s | %zu | %.3f | %.1f | %.1f |\n", model == 0 ? "perez" : "cie:12", hours.size(), 1e3 * build_s / n,
                1e6 * eval_s / n, 1e9 * eval_s / n / static_cast<double>(dirs.size()));
    if (sink == 12345.678) std::printf("\n");
  }
  std::printf("\nPerez guards over the year: b >= 0 clamped %d, negative factor clamped %d, degenerate %d (of %zu hours)\n",
              clamped_b, negative, degenerate, hours.size());

  // The annual run's sky per hour: old path vs make_sky; Dv/Lz errors against a tight adaptive reference.
  const SkyBasisProjector basis{SkyBasisSettings{}};
  double old_s = 0.0, new_s = 0.0, max_rel = 0.0, sum_rel = 0.0, max_rel_old = 0.0, max_patch_rel = 0.0;
  for (const Hour& h : hours) {
    SkySpec spec;
    spec.model = SkyModelKind::Perez;
    spec.perez = h.in;
    spec.integration_tolerance = 1e-4;
    const double t0 = cpu_seconds();
    const Sky old_sky(spec, h.pos.apparent(), h.pos.earth_sun_distance_au, h.pos.angular_radius_rad);
    const SkyCoefficients old_c = basis.project(old_sky);
    const double t1 = cpu_seconds();
    const auto made = basis.make_sky(spec, h.pos.apparent(), h.pos.earth_sun_distance_au, h.pos.angular_radius_rad);
    const double t2 = cpu_seconds();
    old_s += t1 - t0;
    new_s += t2 - t1;
    spec.integration_tolerance = 1e-11;
    const double ref = diffuse_to_zenith_ratio_sr(relative_sky_model(spec, h.pos.apparent(), h.pos.earth_sun_distance_au), 1e-11);
    const double rel = std::abs(made.sky.diffuse_to_zenith_ratio_sr() / ref - 1.0);
    max_rel = std::max(max_rel, rel);
    sum_rel += rel;
    max_rel_old = std::max(max_rel_old, std::abs(old_sky.diffuse_to_zenith_ratio_sr() / ref - 1.0));
    const auto& a = old_c.direct_patches_cd_m2;
    const auto& b = made.coefficients.direct_patches_cd_m2;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      if (a[k] > 0.0) max_patch_rel = std::max(max_patch_rel, std::abs(b[k] / a[k] - 1.0));
  }
  const double n = static_cast<double>(hours.size());
  std::printf("\n| annual sky per hour (default SkyBasisSettings) | µs CPU each | Dv/Lz vs adaptive 1e-11: max | mean |\n");
  std::printf("|---|---:|---:|---:|\n");
  std::printf("| Sky (adaptive Dv/Lz, tolerance 1e-4) + SkyBasisProjector::project | %.0f | %.2g | |\n", 1e6 * old_s / n,
              max_rel_old);
  std::printf("| SkyBasisProjector::make_sky (patch quadrature Dv/Lz) | %.0f | %.2g | %.2g |\n", 1e6 * new_s / n, max_rel,
              sum_rel / n);
  std::printf("\nPatch means, make_sky vs the old path: max relative difference %.2g (their Lz differ by the Dv/Lz "
              "difference)\n", max_patch_rel);
  return 0;
}
