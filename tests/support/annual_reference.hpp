#pragma once
// The annual run against the brute-force path tracer under the same Perez skies (shared by
// tests/validation/annual_reference_test.cpp and annual_reference_slow_test.cpp): the Chicago TMY3 year in
// the side-lit room, the hours picked by dl::stratified_validation_hours (overcast, clear, low sun), every
// `stride`-th sensor, the reference with `paths` paths × 8 reflections per sensor. Returns the relative
// errors d = (E − E_ref)/E_ref, the reference's relative standard errors, and the room means per hour.

#include <cmath>
#include <string>
#include <vector>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/weather.hpp"
#include "daylight/pipeline/annual.hpp"

namespace annual_reference {

struct Comparison {
  std::size_t hours = 0, values = 0;
  double bias = 0.0;               ///< mean of d
  double bias_standard_error = 0.0;
  double noise_corrected_rms = 0.0;  ///< √(mean d² − mean SE²)
  double mean_abs = 0.0;           ///< mean |d| (reference noise included)
  double reference_mean_se = 0.0;  ///< mean SE/E_ref
  double room_mean_abs = 0.0;      ///< mean over hours of |Σ E − Σ E_ref| / Σ E_ref
};

inline Comparison compare(std::size_t per_stratum, std::size_t stride, int paths) {
  const std::string refs = DAYLIGHT_REFERENCES_DIR;
  const auto w = apps::read_epw(refs + "/weather/chicago_ohare_tmy3.epw");
  dl::AnnualInput in;
  in.geometry = apps::load_scene(refs + "/scenes/sidelit_room.obj", dl::UpAxis::PosZ, 0.0).geometry();
  const auto sensors = apps::read_sensors_csv(refs + "/scenes/sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  for (std::size_t i = 0; i < sensors.size(); i += stride) in.points.push_back({sensors[i].position, sensors[i].normal});
  in.location = w.location->location();
  // The hours to compare: classified from the weather alone (sun position, Perez clearness bin), then
  // picked by dl::stratified_validation_hours.
  std::vector<dl::AnnualHour> year(w.records.size());
  std::vector<dl::AnnualHourInfo> info(year.size());
  for (std::size_t k = 0; k < year.size(); ++k) {
    year[k].instant = dl::Instant::from_jd_ut(w.records[k].jd_ut);
    year[k].perez = w.records[k].perez_input();
    const auto& p = year[k].perez;
    if (p.direct_normal_irradiance_W_m2 + p.diffuse_horizontal_irradiance_W_m2 <= dl::kPerezDarkIrradiance_W_m2) continue;
    const auto pos = dl::solar_position(year[k].instant, in.location);
    const auto pc = dl::perez_conditions(p, pos.apparent_elevation_rad, dl::perez_eccentricity_factor(p, pos.earth_sun_distance_au));
    info[k].daylit = true;
    info[k].sun_altitude_rad = pos.apparent_elevation_rad;
    info[k].sun_normal_lx = pos.apparent_elevation_rad > 0.0 ? pc.direct_normal_illuminance_lx : 0.0;
    info[k].clearness_bin = pc.bin;
  }
  const auto picks = dl::stratified_validation_hours(info, per_stratum);
  in.hours.clear();
  for (std::size_t h : picks) in.hours.push_back(year[h]);
  const auto r = dl::run_annual(in);
  const dl::RayScene scene(in.geometry);
  dl::ReferenceSettings rs;
  rs.paths = paths;
  rs.bounces = 8;
  Comparison c;
  double sq = 0.0, se2 = 0.0;
  for (std::size_t h = 0; h < in.hours.size(); ++h) {
    const auto ref = dl::reference_illuminance(scene, in.points, dl::reference_sky(dl::annual_hour_sky(in, h)), rs);
    double sum = 0.0, sum_ref = 0.0;
    for (std::size_t i = 0; i < in.points.size(); ++i) {
      const double e = r.matrix().at(h, i), e_ref = ref.parts[i].total_lx();
      sum += e;
      sum_ref += e_ref;
      if (!(e_ref > 0.0)) continue;
      const double d = (e - e_ref) / e_ref, se = ref.standard_error_lx[i] / e_ref;
      c.bias += d;
      c.mean_abs += std::abs(d);
      sq += d * d;
      se2 += se * se;
      c.reference_mean_se += se;
      ++c.values;
    }
    c.room_mean_abs += std::abs(sum - sum_ref) / sum_ref;
    ++c.hours;
  }
  const double n = static_cast<double>(c.values);
  c.bias /= n;
  c.mean_abs /= n;
  c.reference_mean_se /= n;
  c.bias_standard_error = std::sqrt(se2 / n / n);
  c.noise_corrected_rms = std::sqrt(std::max(0.0, sq / n - se2 / n));
  c.room_mean_abs /= static_cast<double>(c.hours);
  return c;
}

}  // namespace annual_reference
