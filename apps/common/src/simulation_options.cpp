#include "apps/simulation_options.hpp"

#include <sstream>

#include <sys/resource.h>

#include "daylight/error.hpp"
#include "daylight/sky_basis.hpp"

namespace apps {

nlohmann::ordered_json transfer_stats_json(const dl::TransferStats& direct, const dl::TransferStats& bounce) {
  auto one = [](const dl::TransferStats& s) {
    return nlohmann::ordered_json{{"sensors", s.sensor_points},
                                  {"bounce_mesh_vertices", s.vertex_points},
                                  {"vertex_sides", s.vertex_points},
                                  {"vertex_sides_below_importance", s.sides_below_importance},
                                  {"dropped_side_importance", s.dropped_importance},
                                  {"occlusion_rays", s.occlusion_rays},
                                  {"closest_hit_rays", s.closest_hit_rays},
                                  {"sky_patch_rays", s.patch_rays + s.patch_extra_rays},
                                  {"stored_gather_entries", s.gather_entries},
                                  {"gathers_stored", s.gathers_stored},
                                  {"vertex_bounce_passes", s.vertex_bounce_passes},
                                  {"wall_s", s.wall_s}};
  };
  return {{"direct", one(direct)}, {"bounce", one(bounce)}};
}

double peak_memory_mb() {
  struct rusage u {};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

void SimulationOptions::add_to(CLI::App& app) {
  StudySettings& s = settings;
  app.add_option("--bands", s.bands, "SH bands of sky and transfer [1, 16]")->capture_default_str();
  app.add_option("--rays", s.rays, "Rays per sensor for the direct sky and ground light in SH [16, 1048576]")->capture_default_str();
  app.add_option("--bounce-rays", s.bounce_rays, "Rays per bounce-mesh vertex [16, 1048576]")->capture_default_str();
  app.add_option("--gather-rays", s.sensor_bounce_rays,
                 "Rays of each sensor's gather of the interreflected light from the bounce mesh; 0 = --bounce-rays [0 or 16, 1048576]")
      ->capture_default_str();
  app.add_option("--bounces", s.bounces, "Interreflection bounces [0, 16]")->capture_default_str();
  app.add_option("--max-edge", s.max_edge_m, "Bounce mesh refinement: longest triangle edge, m [0.001, 100]")->capture_default_str();
  app.add_option("--max-edge-angle", max_edge_angle_deg,
                 "Bounce mesh away from the sensors: edges up to this angle (seen from the sensors' bounding box) times "
                 "the distance, degrees; 0 = --max-edge everywhere [0, 45]")
      ->capture_default_str();
  app.add_option("--far-vertex-rays", far_vertex_rays,
                 "Bounce-mesh vertices far from the sensors where the mesh is finer than --max-edge-angle: fewer (rays in "
                 "proportion to the vertex's share of the solid angle, at least 8) or all (--bounce-rays each)")
      ->capture_default_str();
  app.add_option("--side-importance", s.side_importance,
                 "Importance budget of the bounce mesh: the least important vertex sides (importance: the mean over the "
                 "sensors of the weight with which a side's irradiance reaches them through the gathers) are left out, as "
                 "black, while their importances sum to at most this; the sensors' mean illuminance then drops by at most "
                 "this × the sides' irradiance (≈ Dv), to first order; 0 = every side a gather meets [0, 1]")
      ->capture_default_str();
  app.add_option("--sun-disc-samples", s.sun_disc_samples, "Visibility rays over the sun's disc [1, 256]")->capture_default_str();
  app.add_option("--sun-bounce-rays", s.sun_bounce_rays, "Gather rays per sensor for the sun's interreflection [16, 65536]")
      ->capture_default_str();
  app.add_option("--sun-bounce-lit-samples", s.sun_bounce_lit_samples,
                 "Points on the sunlit surfaces per gather of the sun's interreflection (each sensor's and each bounce-mesh "
                 "vertex's), combined with its rays by multiple importance sampling; 0 = the rays alone [0, 65536]")
      ->capture_default_str();
  app.add_option("--sky-basis", sky_basis,
                 "Sky representation of the numbers: auto (SH where exact within --sh-error-target, else sky patches), sh, patches")
      ->capture_default_str();
  app.add_option("--sky-patches", s.sky_patches,
                 "Reinhart subdivision MF of the direct light's sky patches (MF 4 = 2305 patches) [1, 32]")->capture_default_str();
  app.add_option("--sky-patch-depth", s.sky_patch_depth,
                 "Refinement levels of the sky-patch quadrature where visibility changes (cells of 1/2^depth of a patch) [1, 10]")
      ->capture_default_str();
  app.add_option("--sky-patch-rays", s.sky_patch_rays,
                 "With sky patches: rays per sensor that detect slivers of sky for the patch quadrature (instead of --rays) [16, 1048576]")
      ->capture_default_str();
  app.add_option("--bounce-sky-patches", s.bounce_sky_patches,
                 "Reinhart MF of the interreflected light's sky patches, dividing --sky-patches; 0 = SH [0, 32]")->capture_default_str();
  app.add_option("--sh-error-target", s.sh_error_target,
                 "auto basis: SH is used where its error bound is at most this fraction of the horizontal sky illuminance [0, 1]")
      ->capture_default_str();
  app.add_option("--threads", s.threads, "Worker threads (0 = all cores); results do not depend on it")->capture_default_str();
  app.add_option("--seed", s.seed, "Random seed of the ray directions")->capture_default_str();
}

StudySettings SimulationOptions::resolve() const {
  StudySettings s = settings;
  s.sky_basis = dl::parse_sky_basis_mode(sky_basis);
  s.max_edge_angle_rad = dl::deg_to_rad(max_edge_angle_deg);
  if (far_vertex_rays != "fewer" && far_vertex_rays != "all")
    throw dl::InvalidArgument("--far-vertex-rays = '" + far_vertex_rays + "' (valid: fewer, all)");
  s.far_vertex_ray_falloff = far_vertex_rays == "fewer";
  s.validate();
  s.basis_settings().validate();
  return s;
}

std::string SimulationOptions::transfer_text(bool patches) const {
  const StudySettings& s = settings;
  std::ostringstream t;
  t.precision(17);
  t << "bands=" << s.bands << " rays=" << (patches ? s.sky_patch_rays : s.rays) << " bounce_rays=" << s.bounce_rays
    << (s.sensor_bounce_rays > 0 ? " gather_rays=" + std::to_string(s.sensor_bounce_rays) : std::string())
    << " bounces=" << s.bounces << " max_edge_m=" << s.max_edge_m << " seed=" << s.seed;
  if (s.side_importance > 0.0) t << " side_importance=" << s.side_importance;
  if (max_edge_angle_deg > 0.0) t << " max_edge_angle_deg=" << max_edge_angle_deg << " far_vertex_rays=" << far_vertex_rays;
  if (patches)
    t << " sky_patches=MF" << s.sky_patches << "/depth" << s.sky_patch_depth << " bounce_sky_patches=MF" << s.bounce_sky_patches;
  else
    t << " sky_patches=none";
  return t.str();
}

nlohmann::ordered_json SimulationOptions::summary_json() const {
  const StudySettings& s = settings;
  return {{"bands", s.bands}, {"rays", s.rays}, {"bounce_rays", s.bounce_rays}, {"gather_rays", s.sensor_bounce_rays},
          {"bounces", s.bounces},
          {"max_edge_m", s.max_edge_m}, {"max_edge_angle_deg", max_edge_angle_deg}, {"far_vertex_rays", far_vertex_rays}, {"side_importance", s.side_importance}, {"sun_disc_samples", s.sun_disc_samples}, {"sun_bounce_rays", s.sun_bounce_rays}, {"sun_bounce_lit_samples", s.sun_bounce_lit_samples},
          {"seed", s.seed}, {"sky_basis", sky_basis}, {"sky_patches_mf", s.sky_patches},
          {"sky_patch_depth", s.sky_patch_depth}, {"sky_patch_rays", s.sky_patch_rays},
          {"bounce_sky_patches_mf", s.bounce_sky_patches}, {"sh_error_target", s.sh_error_target}};
}

}  // namespace apps
