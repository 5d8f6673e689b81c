#pragma once
// The simulation options every program that computes a sensor transfer shares (`daylight study`,
// `daylight transfer`): the same option means the same thing with the same default everywhere. The values
// live in apps::StudySettings (study.hpp), whose defaults are the measured recommendations.

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/study.hpp"

namespace apps {

/// What the two passes of a sensor transfer traced (summary.json "transfer_stats", every program):
/// {"direct": {...}, "bounce": {...}} with sensors, vertices, rays by kind, stored gather entries, wall time.
nlohmann::ordered_json transfer_stats_json(const dl::TransferStats& direct, const dl::TransferStats& bounce);

/// The process's peak resident memory so far [MB] (getrusage ru_maxrss; 0 where unavailable).
double peak_memory_mb();

struct SimulationOptions {
  StudySettings settings;
  std::string sky_basis = "auto";  ///< auto | sh | patches (dl::parse_sky_basis_mode)
  double max_edge_angle_deg = 10.0;
  std::string far_vertex_rays = "fewer";  ///< --far-vertex-rays fewer|all (StudySettings::far_vertex_ray_falloff)  ///< --max-edge-angle (StudySettings::max_edge_angle_rad, in degrees)

  /// --bands, --rays, --bounce-rays, --bounces, --max-edge, --max-edge-angle, --sun-disc-samples, --sun-bounce-rays, --sun-bounce-lit-samples,
  /// --sky-basis, --sky-patches, --sky-patch-depth, --sky-patch-rays, --bounce-sky-patches,
  /// --sh-error-target, --threads, --seed.
  void add_to(CLI::App& app);
  /// The settings with the parsed sky basis, validated (dl::InvalidArgument naming option and range).
  StudySettings resolve() const;
  /// One line of every setting that changes a transfer (cache keys, file headers).
  std::string transfer_text(bool patches) const;
  /// The settings as summary.json records them (same keys in every program).
  nlohmann::ordered_json summary_json() const;
};

}  // namespace apps
