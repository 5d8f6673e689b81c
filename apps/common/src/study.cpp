// The programs' adapter of the study pipeline (study.hpp): ISO 8601 times and the shared sun options
// → dl::run_study → the results with the times as given.

#include "apps/study.hpp"

#include <chrono>

#include "daylight/error.hpp"

namespace apps {

std::vector<dl::SamplePoint> sample_points(const std::vector<Sensor>& sensors) {
  std::vector<dl::SamplePoint> points(sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) points[i] = {sensors[i].position, sensors[i].normal};
  return points;
}

StudyResult run_study(const StudyInput& in, const std::function<bool(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  in.settings.validate();
  if (in.sensors.empty()) throw dl::InvalidArgument("the study has no sensors");
  if (in.times.empty()) throw dl::InvalidArgument("the study has no times (give --time or --from/--to/--step)");
  dl::StudyInput li;
  li.location = in.sun.location();
  li.atmosphere = in.sun.atmosphere();
  li.sun_algorithm = in.sun.sun_algorithm();
  std::vector<int> offsets;
  for (const auto& t : in.times) {
    offsets.push_back(dl::parse_iso8601(t).utc_offset_min);
    li.instants.push_back(in.sun.instant(t));
  }
  li.geometry = in.mesh.geometry();
  li.points = sample_points(in.sensors);
  li.sky = in.sky;
  li.step_h = in.step_h;
  li.settings = in.settings;
  li.reference_paths = in.reference_paths;
  li.reference_bounces = in.reference_bounces;
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  dl::StudyResult lr = dl::run_study(li, progress);
  StudyResult r;
  r.sensors = in.sensors;
  r.times.reserve(lr.times.size());
  for (std::size_t k = 0; k < lr.times.size(); ++k) {
    StudyTime st;
    static_cast<dl::StudyTime&>(st) = std::move(lr.times[k]);
    st.time_iso8601 = in.times[k];
    const dl::SolarPosition& p = st.solar_position;
    st.sun.angles = p.apparent();
    st.sun.earth_sun_distance_au = p.earth_sun_distance_au;
    st.sun.angular_radius_rad = p.angular_radius_rad;
    st.sun.position = p;
    st.sun.instant = st.instant;
    st.sun.utc_offset_min = offsets[k];
    r.times.push_back(std::move(st));
  }
  r.sun_hours = std::move(lr.sun_hours);
  r.mean_daylight_factor_pct = std::move(lr.mean_daylight_factor_pct);
  r.transfer_summary = std::move(lr.transfer_summary);
  r.transfer_direct_stats = lr.transfer_direct_stats;
  r.transfer_bounce_stats = lr.transfer_bounce_stats;
  r.patch_transfer = lr.patch_transfer;
  r.scene_triangles = lr.scene_triangles;
  r.bounce_triangles = lr.bounce_triangles;
  r.timings = lr.timings;
  r.timings.load_wall_s = load_s;
  return r;
}

}  // namespace apps
