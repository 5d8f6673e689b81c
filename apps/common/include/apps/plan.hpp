#pragma once
// A false-colour plan of a sensor grid (the study's plan.png, the annual run's da.png and ase.png): one
// cell per sensor, seen from above (north up, east right), its value printed in the cell, the room's
// outline (a horizontal section of the scene), a metre scale and a north arrow below, a legend with the
// unit on the right. And the annual run's temporal map (day of year × hour of day).

#include <array>
#include <span>
#include <string>
#include <vector>

#include "apps/sensors.hpp"
#include "render/false_colour.hpp"
#include "render/image.hpp"

namespace apps {

/// A line of the plan in world x, y [m] (ENU: x east, y north).
using PlanSegment = std::array<dl::Vec3, 2>;

struct PlanOptions {
  std::string title;              ///< printed above the plan
  render::FalseColourSpec scale;  ///< range, bands, map; its title names the quantity and unit
  int cell_px = 56;               ///< size of one grid cell in pixels, [8, 400]
  int decimals = 1;               ///< digits after the point of the printed values, [0, 4]
  bool print_values = true;       ///< the value in each cell (off for dense grids)
  /// Lines drawn over the cells (plan_outline); parts farther than one cell outside the sensors' extent
  /// are clipped away.
  std::vector<PlanSegment> outline;
};

/// The room outline for a plan: the section of the mesh by the horizontal plane z = cut_height_m [m] (every
/// triangle crossing it gives one segment; triangles in the plane give none). A plan's usual cut is about
/// 0.5 m above the work plane, through the windows (plan_cut_height_m).
std::vector<PlanSegment> plan_outline(const Mesh& mesh, double cut_height_m);
/// The cut height for the sensors' plan: their median height + 0.5 m.
double plan_cut_height_m(std::span<const Sensor> sensors);

/// A legend scale at 1–2–5 steps over [lo, hi]: log with bands at 1, 2, 5 × 10^k when hi/lo > 20 (lo > 0),
/// else linear from 0 (or lo < 0) at a 1–2–5 step with at most 10 bands (render::one_two_five_edges).
render::FalseColourSpec one_two_five_scale(double lo, double hi, render::PhotometricQuantity quantity,
                                           const std::string& title);

/// The cell size of a sensor layout: the smallest positive spacing between distinct x (or y) positions,
/// ignoring differences below 1 mm; 1 m when all sensors share one position.
double plan_cell_size_m(std::span<const Sensor> sensors);

/// Renders the plan. values.size() == sensors.size(); NaN values are drawn in the no-data colour.
/// Throws dl::InvalidArgument for an empty set or mismatched sizes.
render::Image8 render_plan(std::span<const Sensor> sensors, std::span<const double> values, const PlanOptions& options);

/// The length of a scale bar: the largest 1, 2 or 5 × 10^k metres not longer than max_m (> 0).
double scale_bar_length_m(double max_m);

struct TemporalMapOptions {
  std::string title;
  render::FalseColourSpec scale;
  int day_px = 2;   ///< width of one day [px], [1, 8]
  int hour_px = 12; ///< height of one hour [px], [2, 40]
};
/// A temporal map: one cell per (day of year, hour of day) of a year of hourly values — x = day 1…366, y =
/// local hour 0…23 from the top — months marked along the bottom, hours along the left, legend on the right.
/// day_of_year[k] ∈ [1, 366] and hour_of_day[k] ∈ [0, 24) per value; NaN values are drawn in the no-data
/// colour. Throws dl::InvalidArgument for mismatched sizes or out-of-range days and hours.
render::Image8 render_temporal_map(std::span<const double> values, std::span<const int> day_of_year,
                                   std::span<const double> hour_of_day, const TemporalMapOptions& options);

}  // namespace apps
