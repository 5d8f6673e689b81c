#pragma once
// The daylight study (the project's main job) for the programs: the library pipeline
// (daylight/pipeline/study.hpp, dl::run_study: transfer → skies → illuminance → sun) fed from the
// programs' types (a loaded Mesh, Sensors, the shared sun options with ISO 8601 times), its results
// returned with the times as given and the resolved suns. `daylight study` and `daylight accuracy` call
// this adapter; a scripting binding would call dl::run_study directly.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/sky_options.hpp"
#include "daylight/illuminance.hpp"
#include "daylight/pipeline/study.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/study_metrics.hpp"
#include "daylight/transfer/transfer.hpp"

namespace apps {

/// The study's settings live in the pipeline library (same fields, defaults and ranges).
using StudySettings = dl::StudySettings;
using StudyTimings = dl::StudyTimings;

/// One evaluated time: the library's (dl::StudyTime) with the time as given and its resolved sun.
struct StudyTime : dl::StudyTime {
  std::string time_iso8601;      ///< as given/generated, with its UTC offset
  ResolvedSun sun;
};

struct StudyResult {
  std::vector<Sensor> sensors;     ///< world frame
  std::vector<StudyTime> times;
  std::vector<double> sun_hours;   ///< per sensor, Σ visibility × weight_h [h]
  std::optional<std::vector<double>> mean_daylight_factor_pct;  ///< per sensor, mean over the times
  std::string transfer_summary;
  dl::TransferStats transfer_direct_stats, transfer_bounce_stats;
  bool patch_transfer = false;     ///< the transfer has sky-patch coefficients (some time needed them)
  std::size_t scene_triangles = 0, bounce_triangles = 0;
  StudyTimings timings;
};

struct StudyInput {
  Mesh mesh;
  std::vector<Sensor> sensors;
  SunOptions sun;
  dl::SkySpec sky;
  std::vector<std::string> times;   ///< ISO 8601
  double step_h = 0.0;              ///< >0 for a regular series (weights = step, ends half)
  StudySettings settings;
  int reference_paths = 0;     ///< > 0: also trace the brute-force reference with this many paths per sensor
  int reference_bounces = 8;   ///< reflections per reference path
};

/// Runs the computation (no files): dl::run_study on the mesh's geometry, the sensors and the instants
/// of the times at the options' place. Progress in [0, 1] on `progress` (may be empty).
StudyResult run_study(const StudyInput& input, const std::function<bool(double)>& progress = {});

/// dl::time_weights_h (the pipeline library).
using dl::time_weights_h;

/// The sample points of sensors (same position and normal).
std::vector<dl::SamplePoint> sample_points(const std::vector<Sensor>& sensors);

}  // namespace apps
