// What SH sky accuracy costs (issue 3 §6): for each sky model and sun altitude, the relative error of
// horizontal and vertical (facing towards and away from the sun) sky illuminance computed from n-band SH
// (n = 2…16, without and with Hanning/Lanczos windowing, horizon-clipped cosine transfer) against the
// direct adaptive quadrature of Sky; then the time of a full sky update per frame (evaluate the sky at
// the quadrature nodes + project) and of building a Sky. Prints Markdown tables; asserts nothing.
//
// Usage: bench_sky_bench [--quick]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_map.hpp"

using namespace dl;

namespace {

struct ModelCase {
  SkyModelKind kind;
  int type;
};

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double dot_n(const std::vector<double>& L, const std::vector<double>& T, int bands) {
  double s = 0.0;
  for (int i = 0; i < bands * bands; ++i) s += L[static_cast<std::size_t>(i)] * T[static_cast<std::size_t>(i)];
  return kPi * s;
}

// The cost of an HDR map as a sky (sky_map.hpp): a 1024 × 512 latitude-longitude map of the CIE 12 sky with
// its sun in one pixel (as `daylight sky --exr` writes it) → SkyMap (validation, sun separation, Dv
// integral), a Sky of it, one SH projection (SkyProjector at 5 bands, its default 24 × 48 nodes), one
// vertical illuminance (the map's quadrature).
void hdr_map_table(bool quick) {
  SkySpec cie;
  cie.cie_type = 12;
  const Sky truth(cie, {deg_to_rad(35.0), deg_to_rad(160.0)});
  SkyMapImage img;
  img.width = 1024;
  img.height = 512;
  img.luminance_cd_m2.resize(1024u * 512u);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 1024; ++x)
      img.luminance_cd_m2[static_cast<std::size_t>(y) * 1024u + static_cast<std::size_t>(x)] = static_cast<float>(
          truth.luminance_cd_m2(direction_from_horizontal(kHalfPi - kPi * (y + 0.5) / 512, kTwoPi * (x + 0.5) / 1024)));
  {
    const int y = static_cast<int>((kHalfPi - truth.sun().altitude_rad) / kPi * 512);
    const int x = static_cast<int>(truth.sun().azimuth_rad / kTwoPi * 1024);
    const double omega = kTwoPi / 1024 * (std::sin(kHalfPi - kPi * y / 512) - std::sin(kHalfPi - kPi * (y + 1) / 512));
    img.luminance_cd_m2[static_cast<std::size_t>(y) * 1024u + static_cast<std::size_t>(x)] +=
        static_cast<float>(truth.sun_normal_illuminance_lx() / omega);
  }
  const int reps = quick ? 2 : 5;
  double w0 = wall_seconds(), c0 = cpu_seconds();
  SkyMapPtr map;
  for (int r = 0; r < reps; ++r) map = std::make_shared<const SkyMap>(img);
  const double build_wall = (wall_seconds() - w0) * 1e3 / reps, build_cpu = (cpu_seconds() - c0) * 1e3 / reps;
  SkySpec spec;
  spec.model = SkyModelKind::Tabulated;
  spec.map = map;
  w0 = wall_seconds();
  c0 = cpu_seconds();
  const Sky sky(spec, truth.sun());
  const double sky_wall = (wall_seconds() - w0) * 1e3, sky_cpu = (cpu_seconds() - c0) * 1e3;
  const SkyProjector projector(5);
  std::vector<double> c(25), scratch(projector.scratch_size());
  const int frames = quick ? 200 : 2000;
  w0 = wall_seconds();
  c0 = cpu_seconds();
  for (int f = 0; f < frames; ++f) projector.project(sky, c, scratch);
  const double sh_wall = (wall_seconds() - w0) * 1e6 / frames, sh_cpu = (cpu_seconds() - c0) * 1e6 / frames;
  w0 = wall_seconds();
  c0 = cpu_seconds();
  const double Ev = sky.vertical_illuminance(truth.sun().azimuth_rad).sky_lx;
  const double ev_wall = (wall_seconds() - w0) * 1e3, ev_cpu = (cpu_seconds() - c0) * 1e3;
  const double Ev_ref = truth.vertical_illuminance(truth.sun().azimuth_rad).sky_lx;
  std::printf("\n## HDR map as a sky (1024 x 512 latitude-longitude, CIE 12, sun 35/160 deg)\n\n"
              "| step | wall | CPU | note |\n|---|---|---|---|\n");
  std::printf("| SkyMap (validate, separate the sun, Dv) | %.1f ms | %.1f ms | sun %d px, E_vn %.6g vs %.6g lx |\n",
              build_wall, build_cpu, map->sun().pixels, map->sun().normal_illuminance_lx, truth.sun_normal_illuminance_lx());
  std::printf("| Sky of the map | %.3f ms | %.3f ms | Dv %.6g vs %.6g lx |\n", sky_wall, sky_cpu,
              sky.horizontal_sky_illuminance_lx(), truth.horizontal_sky_illuminance_lx());
  std::printf("| SH projection, 5 bands (%zu nodes) | %.1f us | %.1f us | |\n", projector.scratch_size(), sh_wall, sh_cpu);
  std::printf("| vertical illuminance (map quadrature) | %.1f ms | %.1f ms | %.6g vs %.6g lx (%+.1e) |\n", ev_wall,
              ev_cpu, Ev, Ev_ref, Ev / Ev_ref - 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  std::vector<ModelCase> models;
  for (int t = 1; t <= 15; ++t) models.push_back({SkyModelKind::CieGeneral, t});
  for (auto k : {SkyModelKind::CieOvercast, SkyModelKind::CieClear, SkyModelKind::CieClearTurbid,
                 SkyModelKind::Intermediate, SkyModelKind::PartlyOvercast, SkyModelKind::Uniform})
    models.push_back({k, 0});
  const int kMaxBands = 16;
  const int band_list[] = {2, 3, 4, 5, 6, 8, 10, 12, 16};
  const double altitudes[] = {5.0, 15.0, 30.0, 60.0};
  const double sun_azimuth = kPi;  // south: vertical "towards" faces south, "away" north

  std::vector<double> T_h(256), T_s(256), T_n(256);
  horizon_clipped_cosine_transfer(kMaxBands, {0.0, 0.0, 1.0}, T_h);
  horizon_clipped_cosine_transfer(kMaxBands, direction_from_horizontal(0.0, kPi), T_s);
  horizon_clipped_cosine_transfer(kMaxBands, direction_from_horizontal(0.0, 0.0), T_n);
  // A fine quadrature so that the table shows truncation, not aliasing.
  const SkyProjector fine(kMaxBands, quick ? 48 : 96, quick ? 96 : 192);

  const char* window_names[] = {"none", "hanning", "lanczos"};
  const sh::Window windows[] = {sh::Window::None, sh::Window::Hanning, sh::Window::Lanczos};
  std::printf("## Relative error of SH sky illuminance vs direct quadrature\n\n");
  std::printf("Sky luminance projected with %d x %d Gauss-Legendre x uniform nodes; E = pi * sum L_i T_i with the\n"
              "horizon-clipped cosine transfer; reference: Sky's adaptive integral (~1e-14). Sun azimuth 180 deg;\n"
              "Eh horizontal, Ev+ vertical facing the sun, Ev- facing away. Entries: (E_SH - E_ref) / E_ref.\n\n",
              fine.quadrature().n_theta(), fine.quadrature().n_phi());
  // Worst |error| per (window, quantity, n) over all models and altitudes.
  double worst[3][3][9] = {};
  for (int w = 0; w < 3; ++w) {
    if (quick && w == 2) break;
    std::printf("### window: %s\n\n| model | h deg | qty |", window_names[w]);
    for (int n : band_list) std::printf(" n=%d |", n);
    std::printf("\n|---|---|---|");
    for (std::size_t i = 0; i < std::size(band_list); ++i) std::printf("---|");
    std::printf("\n");
    for (const auto& m : models)
      for (double alt : altitudes) {
        SkySpec spec;
        spec.model = m.kind;
        spec.cie_type = m.type == 0 ? 12 : m.type;
        spec.zenith_model = ZenithLuminanceModel::User;
        spec.zenith_luminance_cd_m2 = 1.0;
        const Sky sky(spec, {deg_to_rad(alt), sun_azimuth});
        const double ref[3] = {sky.horizontal_sky_illuminance_lx(), sky.vertical_illuminance(kPi).sky_lx,
                               sky.vertical_illuminance(0.0).sky_lx};
        std::vector<double> c(256);
        fine.project(sky, c);
        const std::vector<double>* T[3] = {&T_h, &T_s, &T_n};
        const char* qty[3] = {"Eh", "Ev+", "Ev-"};
        for (int q = 0; q < 3; ++q) {
          std::printf("| %s | %.0f | %s |", sky.model_name().c_str(), alt, qty[q]);
          for (std::size_t bi = 0; bi < std::size(band_list); ++bi) {
            const int n = band_list[bi];
            std::vector<double> cn(c.begin(), c.begin() + n * n);
            if (windows[w] != sh::Window::None) sh::apply_window(cn, n, windows[w]);
            cn.resize(256, 0.0);
            const double e = (dot_n(cn, *T[q], n) - ref[q]) / ref[q];
            worst[w][q][bi] = std::max(worst[w][q][bi], std::abs(e));
            std::printf(" %+.1e |", e);
          }
          std::printf("\n");
        }
      }
    std::printf("\n");
  }
  std::printf("### Worst |relative error| over all %zu models and altitudes {5, 15, 30, 60} deg\n\n| window | qty |",
              models.size());
  for (int n : band_list) std::printf(" n=%d |", n);
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < std::size(band_list); ++i) std::printf("---|");
  std::printf("\n");
  for (int w = 0; w < 3; ++w) {
    if (quick && w == 2) break;
    const char* qty[3] = {"Eh", "Ev+", "Ev-"};
    for (int q = 0; q < 3; ++q) {
      std::printf("| %s | %s |", window_names[w], qty[q]);
      for (std::size_t bi = 0; bi < std::size(band_list); ++bi) std::printf(" %.1e |", worst[w][q][bi]);
      std::printf("\n");
    }
  }

  // ---- time per frame ----
  std::printf("\n## Time of a full sky update (evaluate at the nodes + project), one core\n\n"
              "CIE type 12, sun moving 0.1 deg per frame; median of 5 runs of many frames. 3 channels = 3 projections\n"
              "of the same samples (the sky is monochrome luminance; an RGB sky costs 3 evaluations + 3 products).\n\n"
              "| bands | nodes (theta x phi) | eval + project wall us | CPU us | project only wall us | x3 channels wall us |\n"
              "|---|---|---|---|---|---|\n");
  SkySpec spec;
  for (int bands : {3, 4, 5, 8, 16}) {
    for (int nt : {0, bands, 2 * bands}) {
      if (nt != 0 && nt < bands) continue;
      const SkyProjector p(bands, nt, nt == 0 ? 0 : 2 * nt);
      std::vector<double> scratch(p.scratch_size()), c(static_cast<std::size_t>(bands * bands));
      const Sky sky(spec, {deg_to_rad(30.0), 3.0});
      const int frames = quick ? 200 : 2000;
      std::vector<double> wall_runs, cpu_runs, proj_runs;
      for (int run = 0; run < 5; ++run) {
        double w0 = wall_seconds(), c0 = cpu_seconds();
        for (int f = 0; f < frames; ++f) p.project(sky, c, scratch);
        wall_runs.push_back((wall_seconds() - w0) / frames * 1e6);
        cpu_runs.push_back((cpu_seconds() - c0) / frames * 1e6);
        w0 = wall_seconds();
        for (int f = 0; f < frames; ++f) p.quadrature().project(scratch, c);
        proj_runs.push_back((wall_seconds() - w0) / frames * 1e6);
      }
      std::sort(wall_runs.begin(), wall_runs.end());
      std::sort(cpu_runs.begin(), cpu_runs.end());
      std::sort(proj_runs.begin(), proj_runs.end());
      const double three = wall_runs[2] + 2.0 * proj_runs[2];
      std::printf("| %d | %d (%d x %d)%s | %.1f | %.1f | %.1f | %.1f |\n", bands, p.quadrature().size(),
                  p.quadrature().n_theta(), p.quadrature().n_phi(), nt == 0 ? " default" : "", wall_runs[2], cpu_runs[2],
                  proj_runs[2], three);
    }
  }
  // ---- quadrature size knob ----
  std::printf("\n## Quadrature size (aliasing) at 5 bands: Eh relative error vs nodes, sun azimuth 180 deg\n\n"
              "| model | h deg | 5x10 | 8x16 | 12x24 | 16x32 | 24x48 (default) | 48x96 | 96x192 |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& m : {ModelCase{SkyModelKind::CieGeneral, 1}, ModelCase{SkyModelKind::CieGeneral, 12},
                        ModelCase{SkyModelKind::CieGeneral, 15}, ModelCase{SkyModelKind::Intermediate, 0}})
    for (double alt : {5.0, 30.0}) {
      SkySpec s;
      s.model = m.kind;
      s.cie_type = m.type == 0 ? 12 : m.type;
      const Sky sky(s, {deg_to_rad(alt), sun_azimuth});
      std::printf("| %s | %.0f |", sky.model_name().c_str(), alt);
      for (int nt : {5, 8, 12, 16, 24, 48, 96}) {
        const SkyProjector p(5, nt, 2 * nt);
        std::vector<double> c(256, 0.0);
        p.project(sky, c);
        std::printf(" %+.1e |", (dot_n(c, T_h, 5) - sky.horizontal_sky_illuminance_lx()) / sky.horizontal_sky_illuminance_lx());
      }
      std::printf("\n");
    }
  std::printf("\n## Time to build a Sky (adaptive Dv/Lz integral)\n\n"
              "Default tolerance 1e-7 vs a 1e-12 reference; CPU time is the honest figure on a shared machine.\n\n"
              "| model | h deg | wall ms | CPU ms | Dv/Lz | rel diff vs 1e-12 |\n|---|---|---|---|---|---|\n");
  for (const auto& m : models)
    for (double alt : {0.5, 5.0, 30.0, 60.0}) {
      if (quick && m.kind == SkyModelKind::CieGeneral && m.type % 4 != 0) continue;
      SkySpec s;
      s.model = m.kind;
      s.cie_type = m.type == 0 ? 12 : m.type;
      const int reps = quick ? 2 : 5;
      double w0 = wall_seconds(), c0 = cpu_seconds();
      double value = 0.0;
      for (int r = 0; r < reps; ++r) value = Sky(s, {deg_to_rad(alt), 1.0}).diffuse_to_zenith_ratio_sr();
      const double wall = (wall_seconds() - w0) * 1e3 / reps, cpu = (cpu_seconds() - c0) * 1e3 / reps;
      s.integration_tolerance = 1e-12;
      const double ref = Sky(s, {deg_to_rad(alt), 1.0}).diffuse_to_zenith_ratio_sr();
      std::printf("| %s | %.1f | %.2f | %.2f | %.12f | %.1e |\n", sky_model_name(m.kind, m.type).c_str(), alt, wall, cpu,
                  value, value / ref - 1.0);
    }
  hdr_map_table(quick);
  return 0;
}
