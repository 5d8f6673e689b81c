// What the converging sky representation costs and gains (sky_basis.hpp, sky_patches.hpp):
//   1. CIE 171:2006 tests 5.9/5.11/5.13/5.14, 16 skies (apps/cie171.hpp): error against the independent
//      quadrature (mean and worst, relative to max(value, 0.5 %)) and CPU time, for SH at 3/5/8/16 bands and
//      for the sky patches at the default and other settings (patch subdivision, refinement depth,
//      detector rays);
//   2. the cost of one more sky: projecting it (SH + patch means, per subdivision) and evaluating it at
//      10 000 sensors (the side-lit room's transfer rows repeated), per sensor.
// CPU times (std::clock of this process), medians of repeats; the machine may be loaded: read the ratios.
// Prints Markdown tables; asserts nothing. Usage: bench_sky_patches_bench [--quick]

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "apps/cie171.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/study.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/transfer/transfer.hpp"

namespace {

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Setting {
  std::string name;
  apps::StudySettings s;
};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  namespace c171 = apps::cie171;

  // ---- 1. CIE 171 -------------------------------------------------------------------------------------
  const double t_ref = cpu_s();
  const auto reference = c171::reference_table(1e-8);
  std::printf("# Sky representation: accuracy and cost\n\n## 1. CIE 171:2006 5.9, 5.11, 5.13, 5.14 (%zu values, 16 skies)\n\n"
              "Reference: independent Gauss–Kronrod quadrature over the openings (%.1f s CPU). Error relative to "
              "max(value, 0.5 %% SC). Transfer CPU: the eight sensor transfers; evaluate: every sky projected and "
              "evaluated at every point (128 skies × points).\n\n"
              "| setting | mean error [%%] | worst error [%%] | worst at | transfer CPU [s] | evaluate CPU [ms] |\n"
              "|---|---|---|---|---|---|\n",
              reference.size(), cpu_s() - t_ref);
  std::vector<Setting> settings;
  for (int bands : {3, 5, 8, 16}) {
    Setting st{"SH, " + std::to_string(bands) + " bands", {}};
    st.s.bands = bands;
    st.s.sky_basis = dl::SkyBasisMode::SphericalHarmonics;
    settings.push_back(st);
  }
  auto patches = [&](const std::string& name, int mf, int depth, int rays) {
    Setting st{name, {}};
    st.s.sky_basis = dl::SkyBasisMode::Automatic;
    st.s.sky_patches = mf;
    st.s.sky_patch_depth = depth;
    st.s.sky_patch_rays = rays;
    settings.push_back(st);
  };
  const apps::StudySettings defaults;
  patches("patches, default (MF " + std::to_string(defaults.sky_patches) + ", depth " +
              std::to_string(defaults.sky_patch_depth) + ", " + std::to_string(defaults.sky_patch_rays) + " detector rays)",
          defaults.sky_patches, defaults.sky_patch_depth, defaults.sky_patch_rays);
  patches("patches, MF 2", 2, defaults.sky_patch_depth, defaults.sky_patch_rays);
  if (!quick) patches("patches, MF 6", 6, defaults.sky_patch_depth, defaults.sky_patch_rays);
  for (int depth : {2, 3, 5}) patches("patches, depth " + std::to_string(depth), defaults.sky_patches, depth, defaults.sky_patch_rays);
  for (int rays : {256, 8192}) patches("patches, " + std::to_string(rays) + " detector rays", defaults.sky_patches, defaults.sky_patch_depth, rays);
  for (const auto& st : settings) {
    const auto r = c171::run_suite(st.s, reference);
    std::printf("| %s | %.3f | %.2f | %s | %.3f | %.1f |\n", st.name.c_str(), 100.0 * r.mean_relative_error,
                100.0 * r.worst_relative_error, r.worst_at.c_str(), r.transfer_cpu_s, 1e3 * r.evaluate_cpu_s);
    std::fflush(stdout);
  }

  // ---- 2. One more sky --------------------------------------------------------------------------------
  std::printf("\n## 2. The cost of one more sky (side-lit room transfer, CIE type 12, sun 35°)\n\n"
              "Projection: SH coefficients, the SH error bound and the patch means (direct MF, interreflected MF 1). "
              "Evaluation: π(Σ c_p L̄_p + Σ b_q L̄_q + T_g L_g) per sensor, 10 000 sensors (the room's 96 repeated).\n\n"
              "| direct MF | patches | projection CPU [µs] | evaluation CPU per sensor [µs] | 10 000 sensors, one sky [ms] |\n"
              "|---|---|---|---|---|\n");
  const std::string dir = DAYLIGHT_REFERENCES_DIR "/scenes/";
  const apps::Mesh mesh = apps::load_scene(dir + "sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto sensors = apps::read_sensors_csv(dir + "sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  std::vector<dl::SamplePoint> pts;
  for (const auto& s : sensors) pts.push_back({s.position, s.normal});
  dl::SkySpec spec;
  spec.cie_type = 12;
  const dl::Sky sky(spec, {dl::deg_to_rad(35.0), dl::kPi});
  for (int mf : {1, 2, 4, 6}) {
    apps::StudySettings st;
    st.sky_patches = mf;
    st.sky_basis = dl::SkyBasisMode::Patches;
    const auto transfer = dl::compute_sensor_transfer(mesh.geometry(), pts, st.transfer_settings(true));
    const dl::SkyBasisProjector projector(st.basis_settings());
    std::vector<double> proj_t, eval_t;
    const int repeats = quick ? 3 : 9;
    dl::SkyCoefficients c;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = cpu_s();
      constexpr int kSkies = 20;
      for (int k = 0; k < kSkies; ++k) c = projector.project(sky);
      proj_t.push_back((cpu_s() - t0) / kSkies);
    }
    volatile double sink = 0.0;
    constexpr std::size_t kSensors = 10000;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = cpu_s();
      double sum = 0.0;
      for (std::size_t i = 0; i < kSensors; ++i)
        sum += dl::illuminance_parts(transfer.sky, i % pts.size(), c, 0.0, 0.0).total_lx();
      sink = sink + sum;
      eval_t.push_back((cpu_s() - t0) / kSensors);
    }
    const double pt = median(proj_t), et = median(eval_t);
    std::printf("| %d | %d | %.0f | %.3f | %.2f |\n", mf, dl::SkyPatches(mf).count(), 1e6 * pt, 1e6 * et,
                1e3 * (pt + et * kSensors));
  }
  return 0;
}
