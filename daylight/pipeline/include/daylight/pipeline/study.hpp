#pragma once
// The daylight study (the project's main job) as a library function: a scene, sample points (sensors), a
// place, one or more instants and a sky → per-sensor illuminance split by source, daylight factor under
// skies without a sun, direct-sun visibility and exposure hours. No files: `daylight study`
// (apps/daylight/cmd_study.cpp, through apps::run_study) reads the inputs and writes the outputs.
//
// Pipeline (DESIGN.md §4): transfer of the sensors once (Embree; sky SH + ground term, k bounces; the
// sky-patch coefficients only when some time's sky needs them), then per time: sun position → Sky → sky
// basis projection (sky_basis.hpp) → E = π(Σ LᵢTᵢ + L_g T_g) + sun terms. The sun's direct part is one
// visibility ray per sensor (or several over the disc), its interreflected part a one-bounce gather
// (transfer.hpp); neither is computed when no time has a sun above the horizon, and the bounce passes are
// skipped for zero reflectance (simulate only what the scene calls for).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "daylight/illuminance.hpp"
#include "daylight/location.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"
#include "daylight/transfer/transfer.hpp"

namespace dl {

/// The transfer and sky-basis settings of a study; the annual run uses the same ones (same names, same
/// defaults, same ranges: one vocabulary across programs). validate() names the program options.
struct StudySettings {
  int bands = 3;              ///< SH bands of sky and transfer, [1, 16]
  int rays = 8192;            ///< rays per sensor for the direct sky and ground light, [16, 1 048 576]
  int bounce_rays = 256;      ///< rays per bounce-mesh vertex, [16, 1 048 576]
  /// rays of each sensor's gather of the interreflected light, 0 = bounce_rays, [0, 1 048 576] (the noise of the
  /// interreflected light at a sensor is mostly its own gather's: office floor, 256 → 1024 → 4096 rays: mean error
  /// 3.1 → 1.4 → 1.0 %, references/transfer_accuracy.md)
  int sensor_bounce_rays = 2048;
  int bounces = 8;            ///< interreflection bounces, [0, 16]
  double max_edge_m = 0.5;    ///< bounce mesh: triangles refined to this longest edge [m], (0, 100]
  /// bounce mesh away from the sensors: edges up to this angle × the distance from the sensors' box
  /// [rad], [0, 1]; 0 = uniform refinement (SensorTransferSettings::max_edge_angle_rad)
  double max_edge_angle_rad = 0.17453292519943295;  // 10°
  /// far vertices of a mesh finer than that angle trace fewer rays (dl::VertexRayFalloff); false: all `bounce_rays`
  bool far_vertex_ray_falloff = true;
  /// bounce-mesh vertex sides left out, least important first, while their importances (the mean over the
  /// sensors of the weight with which a side's irradiance reaches them, dl::TransferSettings::side_importance)
  /// sum to at most this, [0, 1]: the sensors' mean illuminance drops by at most this × the left-out sides'
  /// largest irradiance (≈ D_v) to first order. Office floor (references/transfer_accuracy.md): 0 → 1e-5 →
  /// 1e-4: 131,648 → 64,978 → 50,148 sides, 457 → 329 → 307 MB, mean illuminance −0.05 % / −0.34 %
  double side_importance = 1e-5;
  int sun_disc_samples = 1;   ///< visibility rays over the sun's disc (penumbra), [1, 256]
  /// gather rays per sensor for the sun's interreflected part, [16, 65536]; low suns need many (side-lit room,
  /// sun 15°, references/accuracy/accuracy.md §5: 256 rays 1.3–1.6 % mean error, 4096 rays 0.7 %; without
  /// the lit samples 4.8–6.4 % and 0.75–0.98 %)
  int sun_bounce_rays = 4096;
  /// points on the sunlit surfaces per gather (each sensor's and each bounce-mesh vertex side's) whose reflected
  /// sun is combined with the gather's rays by multiple importance sampling (dl::SunSettings::lit_area_samples),
  /// [0, 65536]; 0 = the rays alone
  int sun_bounce_lit_samples = 64;
  int threads = 0;            ///< 0 = all hardware threads
  std::uint64_t seed = 1;
  /// The sky basis of the numbers (dl::SkyBasisMode, sky_basis.hpp): auto = SH where its error bound is
  /// within sh_error_target × D_v (band-limited skies), sky patches otherwise.
  SkyBasisMode sky_basis = SkyBasisMode::Automatic;
  int sky_patches = 4;         ///< Reinhart MF of the direct light's sky patches, [1, 32]
  int sky_patch_depth = 4;     ///< refinement levels of the direct light's sky-patch quadrature, [1, 10]
  /// With sky patches the direct light comes from the patch quadrature and `rays` is not used: this many
  /// rays per sensor only detect slivers of sky the cells might miss, [16, 1 048 576].
  int sky_patch_rays = 2048;
  int bounce_sky_patches = 1;  ///< Reinhart MF of the interreflected light's sky patches, [0, 32]; 0 = SH
  double sh_error_target = 1e-4;  ///< [0, 1], fraction of D_v
  SkyBasisSettings basis_settings() const;
  /// The transfer of these settings, with the sky-patch coefficients when `patches` (the study's choice).
  SensorTransferSettings transfer_settings(bool patches) const;
  void validate() const;  ///< InvalidArgument naming the option (--bands, ...), the value and the range
};

/// The inputs of a study, all in the ENU world frame (metres, radians).
struct StudyInput {
  SceneGeometry geometry;
  std::vector<SamplePoint> points;  ///< sensors (position, unit normal)
  Location location;
  Atmosphere atmosphere;            ///< refraction of the apparent sun
  SunAlgorithm sun_algorithm = SunAlgorithm::Spa;
  SkySpec sky;
  std::vector<Instant> instants;    ///< the times, in order
  /// Instead of instants (then `instants` must be empty): fixed apparent sun positions (validation at
  /// given angles, as `daylight transfer --sun-altitude/--sun-azimuth`): 1 AU, the mean disc, weights 0.
  std::vector<HorizontalAngles> sun_angles;
  double step_h = 0.0;              ///< > 0 for a regular series (weights = step, ends half)
  StudySettings settings;
  int reference_paths = 0;     ///< > 0: also trace the brute-force reference with this many paths per sensor
  int reference_bounces = 8;   ///< reflections per reference path
};

/// One evaluated time.
struct StudyTime {
  Instant instant;
  SolarPosition solar_position;          ///< its apparent angles build the Sky
  double zenith_luminance_cd_m2 = 0.0;
  double diffuse_horizontal_lx = 0.0;    ///< Dv, unobstructed horizontal sky illuminance
  double sun_normal_lx = 0.0;            ///< E_vn (0 without a sun)
  double ground_luminance_cd_m2 = 0.0;
  double weight_h = 0.0;                 ///< hours this sample stands for (sun-exposure hours)
  std::vector<IlluminanceParts> parts;   ///< per sensor [lx]
  std::vector<double> sun_visibility;    ///< per sensor, fraction of the disc seen, [0, 1]
  std::vector<double> daylight_factor_pct;  ///< per sensor; empty unless the sky has no sun
  SkyBasis basis = SkyBasis::SphericalHarmonics;  ///< the sky basis the numbers were computed in
  double sh_error_bound_lx = 0.0;     ///< B_SH of the sky (sky_basis.hpp)
  double patch_error_bound_lx = 0.0;  ///< B_P of the sky's fine patches (0 with SH)
  std::vector<double> reference_total_lx;   ///< brute-force path-traced total per sensor (when asked)
  std::vector<double> reference_standard_error_lx;
};

struct StudyTimings {
  double load_wall_s = 0.0, transfer_wall_s = 0.0, sun_wall_s = 0.0, evaluate_wall_s = 0.0;
  double transfer_cpu_s = 0.0, sun_cpu_s = 0.0;  ///< this process's CPU time: transfer; sun and evaluation
  double total_wall_s = 0.0, total_cpu_s = 0.0;
  double reference_wall_s = 0.0;  ///< the brute-force reference, not included in total_*
};

struct StudyResult {
  std::vector<StudyTime> times;
  std::vector<double> sun_hours;   ///< per sensor, Σ visibility × weight_h [h]
  std::optional<std::vector<double>> mean_daylight_factor_pct;  ///< per sensor, mean over the times
  std::string transfer_summary;
  TransferStats transfer_direct_stats, transfer_bounce_stats;  ///< rays, points, stored gathers of the two passes
  bool patch_transfer = false;     ///< the transfer has sky-patch coefficients (some time needed them)
  std::size_t scene_triangles = 0, bounce_triangles = 0;
  StudyTimings timings;            ///< load_wall_s is the caller's (0 here)
};

/// Runs the study. Progress in [0, 1] on `progress` (may be empty; return false to cancel → Cancelled).
/// Throws InvalidArgument for invalid settings, no points or no instants, before any ray is traced.
StudyResult run_study(const StudyInput& input, const std::function<bool(double)>& progress = {});

/// The brute-force tracer's light of a sky (its luminance function, ground and sun): the yardstick of the
/// study and of the annual run. The ReferenceSky holds its own copy of the sky.
ReferenceSky reference_sky(const Sky& sky);

/// Weights (hours) of sample times: a regular series of step h gets h each (ends h/2, trapezoidal); an
/// irregular list gets half the distance to each neighbour; a single time 0.
std::vector<double> time_weights_h(const std::vector<double>& jd_ut, double step_h);

}  // namespace dl
