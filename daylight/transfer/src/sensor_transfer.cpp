// compute_sensor_transfer: the two-pass sensor transfer of a daylight study.

#include <limits>

#include <utility>

#include "daylight/error.hpp"
#include "daylight/transfer/transfer.hpp"

namespace dl {

std::string SensorTransfer::summary() const {
  std::string s = "direct: " + direct_stats.summary();
  if (bounce_stats.sensor_points > 0) s += "; bounces: " + bounce_stats.summary();
  return s;
}

namespace {

// The settings' focus box, or the sensors' bounding box when it is unset (empty, lo > hi, without sensors).
std::pair<Vec3, Vec3> focus_box(std::span<const SamplePoint> sensors, const SensorTransferSettings& s) {
  Vec3 lo = s.focus_lo, hi = s.focus_hi;
  if (lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z) return {lo, hi};
  lo = Vec3(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const SamplePoint& p : sensors) {
    lo = glm::min(lo, p.position);
    hi = glm::max(hi, p.position);
  }
  return {lo, hi};
}

bool reflects(const SceneGeometry& g) {
  for (std::size_t t = 0; t < g.triangle_reflectance.size(); ++t)
    if (g.triangle_reflectance[t] > 0.0 && !g.is_glazing(t)) return true;
  return false;
}

}  // namespace

SceneGeometry sensor_transfer_geometry(const SceneGeometry& geometry, std::span<const SamplePoint> sensors,
                                       const SensorTransferSettings& s) {
  require_in_range("refinement max edge [m]", s.max_edge_m, 1e-6, 1e9, "m");
  require_in_range("refinement max edge angle [rad]", s.max_edge_angle_rad, 0.0, 1.0, "rad");
  if (!((s.bounces > 0 && reflects(geometry)) || s.vertex_output)) return geometry;
  if (!(s.max_edge_angle_rad > 0.0)) return refine_geometry(geometry, s.max_edge_m);
  const auto [lo, hi] = focus_box(sensors, s);
  if (lo.x > hi.x) return refine_geometry(geometry, s.max_edge_m);  // no sensors
  return refine_geometry(geometry, s.max_edge_m, lo, hi, s.max_edge_angle_rad);
}

SensorTransfer compute_sensor_transfer(const SceneGeometry& geometry, std::span<const SamplePoint> sensors,
                                       const SensorTransferSettings& s, const ProgressCallback& progress) {
  require_in_range("bounce rays", s.bounce_rays, 1, 1 << 20);
  require_in_range("bounces", s.bounces, 0, 64);
  require_in_range("refinement max edge [m]", s.max_edge_m, 1e-6, 1e9, "m");
  require_in_range("sky patch subdivision (Reinhart MF)", s.sky_patches, 0, SkyPatches::kMaxSubdivision);
  require_in_range("bounce sky patch subdivision (Reinhart MF)", s.bounce_sky_patches, 0, SkyPatches::kMaxSubdivision);
  SensorTransfer out;
  const bool bounce_pass = s.bounces > 0 && reflects(geometry);
  out.scene = std::make_unique<RayScene>(sensor_transfer_geometry(geometry, sensors, s));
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
    ts.sensor_rays = s.sensor_bounce_rays;
    if (s.max_edge_angle_rad > 0.0 && s.vertex_ray_falloff) {
      ts.vertex_ray_falloff.angle_rad = s.max_edge_angle_rad;
      ts.vertex_ray_falloff.max_edge_m = s.max_edge_m;
      const auto [lo, hi] = focus_box(sensors, s);
      ts.vertex_ray_falloff.focus_lo = lo;
      ts.vertex_ray_falloff.focus_hi = hi;
    }
    ts.bounces = s.bounces;
    ts.side_importance = s.side_importance;
    ts.activation_sensors = s.activation_sensors;
    ts.seed = s.seed + 1;
    ts.vertex_output = s.vertex_output;
    ts.keep_gather_hits = s.keep_gather_hits && bounce_pass;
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
    out.gathers = std::move(b.gathers);
  }
  return out;
}

}  // namespace dl
