// compute_sensor_transfer: the two-pass sensor transfer of a daylight study.

#include "daylight/error.hpp"
#include "daylight/transfer/transfer.hpp"

namespace dl {

std::string SensorTransfer::summary() const {
  std::string s = "direct: " + direct_stats.summary();
  if (bounce_stats.sensor_points > 0) s += "; bounces: " + bounce_stats.summary();
  return s;
}

SensorTransfer compute_sensor_transfer(const SceneGeometry& geometry, std::span<const SamplePoint> sensors,
                                       const SensorTransferSettings& s, const ProgressCallback& progress) {
  require_in_range("bounce rays", s.bounce_rays, 1, 1 << 20);
  require_in_range("bounces", s.bounces, 0, 64);
  require_in_range("refinement max edge [m]", s.max_edge_m, 1e-6, 1e9, "m");
  require_in_range("sky patch subdivision (Reinhart MF)", s.sky_patches, 0, SkyPatches::kMaxSubdivision);
  require_in_range("bounce sky patch subdivision (Reinhart MF)", s.bounce_sky_patches, 0, SkyPatches::kMaxSubdivision);
  SensorTransfer out;
  bool reflects = false;
  for (double rho : geometry.triangle_reflectance) reflects = reflects || rho > 0.0;
  const bool bounce_pass = s.bounces > 0 && reflects;
  out.scene = std::make_unique<RayScene>(bounce_pass || s.vertex_output ? refine_geometry(geometry, s.max_edge_m) : geometry);
  TransferSettings ts;
  ts.bands = s.bands;
  ts.rays = s.direct_rays;
  ts.bounces = 0;
  ts.seed = s.seed;
  ts.threads = s.threads;
  ts.point_index_offset = s.point_index_offset;
  ts.sky_patches = s.sky_patches;
  ts.sky_patch_depth = s.sky_patch_depth;
  const double share = bounce_pass ? 0.3 : 1.0;
  auto scaled = [&](double lo, double w) {
    return ProgressCallback([&progress, lo, w](double f) { return progress ? progress(lo + w * f) : true; });
  };
  ts.direct_output = false;  // pass 1 is direct only: its `sensors` is the direct part
  TransferResult direct = compute_transfer(*out.scene, sensors, ts, scaled(0.0, share));
  out.direct_stats = direct.stats;
  out.sky.direct = std::move(direct.sensors);
  out.sky.direct_patches = std::move(direct.sensors_direct_patches);
  out.sensors = out.sky.direct;
  if (bounce_pass || s.vertex_output) {
    ts.rays = s.bounce_rays;
    ts.bounces = s.bounces;
    ts.seed = s.seed + 1;
    ts.vertex_output = s.vertex_output;
    ts.sky_patches = 0;
    // The interreflected patches are groups of the direct ones (their means are sums of the direct means).
    if (s.bounce_sky_patches > 0) {
      const int fine = s.sky_patches > 0 ? s.sky_patches : s.bounce_sky_patches;
      if (fine % s.bounce_sky_patches != 0)
        throw InvalidArgument("bounce sky patches MF = " + std::to_string(s.bounce_sky_patches) +
                              " must divide the sky patches MF = " + std::to_string(fine));
      ts.bounce_sky_patches = fine;
      ts.bounce_sky_patch_group = fine / s.bounce_sky_patches;
    }
    ts.direct_output = false;
    TransferResult b = compute_transfer(*out.scene, sensors, ts, scaled(share, 1.0 - share));
    out.bounce_stats = b.stats;
    if (bounce_pass) {
      out.sky.interreflected = std::move(b.sensors_interreflected);
      out.sky.interreflected_patches = std::move(b.sensors_interreflected_patches);
      for (std::size_t k = 0; k < out.sensors.sky.size(); ++k) out.sensors.sky[k] += out.sky.interreflected.sky[k];
      for (std::size_t k = 0; k < out.sensors.ground.size(); ++k) out.sensors.ground[k] += out.sky.interreflected.ground[k];
    }
    out.vertices = std::move(b.vertices);
  }
  return out;
}

}  // namespace dl
