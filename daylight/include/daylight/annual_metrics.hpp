#pragma once
// Climate-based daylight metrics from hourly illuminance (DESIGN.md §1: numbers a building standard
// accepts). Pure functions over an hours × sensors matrix [lx] and a mask of the hours that count; the
// definitions, their sources and the boundary conventions are those of references/annual.md §4
// (/work/shared/references/annual.md in the research notes):
//
//   DA_X      % of the counted hours with E ≥ X                       [Reinhart & Walkenhorst 2001; honeybee
//                                                                      metrics.py da_array2d: sum(E >= X)/occ]
//   cDA_X     % of the counted hours, each counting min(1, E/X)        [honeybee cda_array2d]
//   UDI       % of the counted hours in E < 100 | 100 ≤ E < 300 | 300 ≤ E ≤ 3000 | E > 3000 lx
//             (fell short | supplementary | autonomous | exceeded)    [Nabil & Mardaljevic 2005, upper
//                                                                      limit raised to 3000; honeybee udi_array2d]
//   sDA_X/Y   % of the area whose DA_X ≥ Y % over the analysis hours   [IES LM-83-12; honeybee sda_array2d]
//   ASE_X,Y   % of the area where the direct sun alone (no reflections, blinds open) gives E ≥ X lx for
//             more than Y of the analysis hours                        [IES LM-83-12 as quoted by LightStanza:
//                                                                      "1,000 lux or more", "more than 250 hours"]
//   LEED      v4 EQc7 option 1: sDA300/50% ≥ 55 % → 2 points, ≥ 75 % → 3, only with ASE1000,250 ≤ 10 %;
//             v4.1: sDA ≥ 40 % → 1, ≥ 55 % → 2, ≥ 75 % → 3 (ASE > 10 % needs a glare justification, it
//             no longer disqualifies)                                 [LEEDuser credit language, annual.md §4]
//   EN 17037  climate-based method (method 2): over the daylight hours (the 4380 hours of the year with the
//             highest diffuse horizontal illuminance), a level is met when E_T is reached over 50 % and
//             E_TM over 95 % of the reference plane for at least 50 % of those hours [EN 17037:2018 daylight provision, method 2, as given by
//             ClimateStudio docs; honeybee en17037.py]. Two readings exist and both are given, labelled:
//             per hour (each hour tests the area fractions, then the hours are counted; ClimateStudio) and
//             per sensor (DA over the daylight hours per sensor, then the area with DA ≥ 50 %; honeybee).
//
// Counting conventions: the denominator of DA, cDA and UDI is the number of counted hours, night hours
// included (honeybee-radiance#575 fixed tools that divided by sun-up hours only). Thresholds are compared
// as stated above; `ThresholdRule` lets a caller pin the other convention where tools differ (honeybee's ASE
// uses E > 1000 and hours ≥ 250). Areas: optional per-sensor weights (empty = equal, right for a regular
// grid); the LM-83 blinds rule counts points, as LM-83 says ("more than 2 % of analysis points").
//
// Units: illuminance lx, hours h (counts), results in % unless the name says otherwise.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "daylight/study_metrics.hpp"

namespace dl {

/// A read-only hours × sensors matrix, row-major (row h holds every sensor at hour h) [lx].
struct HourlyValues {
  std::span<const float> values;
  std::size_t hours = 0;
  std::size_t sensors = 0;
  float at(std::size_t hour, std::size_t sensor) const { return values[hour * sensors + sensor]; }
  std::span<const float> row(std::size_t hour) const { return values.subspan(hour * sensors, sensors); }
  /// InvalidArgument unless values.size() == hours × sensors and every value is finite and ≥ 0.
  void validate() const;
};

enum class ThresholdRule {
  AtLeast,  ///< E ≥ X (DA, LM-83's "1,000 lux or more")
  Above,    ///< E > X (honeybee's ASE)
};
bool passes(double value, double threshold, ThresholdRule rule);

/// Number of hours with mask[h] ≠ 0. mask.size() must equal the matrix's hours (InvalidArgument).
std::size_t counted_hours(std::span<const std::uint8_t> mask);

/// DA_X per sensor [%]: 100 · #{h counted : E ≥ X} / #counted (0 when no hour counts).
std::vector<double> daylight_autonomy_pct(const HourlyValues& E, std::span<const std::uint8_t> mask, double threshold_lx);
/// cDA_X per sensor [%]: 100 · Σ_{h counted} min(1, E/X) / #counted. X > 0.
std::vector<double> continuous_daylight_autonomy_pct(const HourlyValues& E, std::span<const std::uint8_t> mask,
                                                     double threshold_lx);

/// The UDI bins [lx]: fell short E < lower, supplementary lower ≤ E < autonomous, autonomous
/// autonomous ≤ E ≤ upper, exceeded E > upper (defaults 100, 300, 3000).
struct UdiBands {
  double lower_lx = 100.0;
  double autonomous_lx = 300.0;
  double upper_lx = 3000.0;
  void validate() const;  ///< 0 ≤ lower ≤ autonomous ≤ upper, finite
};
struct UdiPct {
  double fell_short = 0.0;     ///< E < 100
  double supplementary = 0.0;  ///< 100 ≤ E < 300
  double autonomous = 0.0;     ///< 300 ≤ E ≤ 3000
  double exceeded = 0.0;       ///< E > 3000
  double achieved() const { return supplementary + autonomous; }  ///< "UDI achieved" 100 ≤ E ≤ 3000
};
/// UDI per sensor [% of the counted hours]; the four bins add up to 100 (0 each without counted hours).
std::vector<UdiPct> useful_daylight_illuminance(const HourlyValues& E, std::span<const std::uint8_t> mask,
                                                const UdiBands& bands = {});

/// Hours per sensor with E passing the threshold (counted hours only) — ASE's direct-sun hours.
std::vector<std::size_t> hours_passing(const HourlyValues& E, std::span<const std::uint8_t> mask, double threshold_lx,
                                       ThresholdRule rule = ThresholdRule::AtLeast);

/// sDA: % of the area whose DA ≥ min_da_pct (LM-83: 50 %).
double spatial_daylight_autonomy_pct(std::span<const double> da_pct, double min_da_pct = 50.0,
                                     std::span<const double> weights = {});
/// ASE: % of the area whose direct-sun hours exceed the limit (LM-83: more than 250 h; ThresholdRule::AtLeast
/// gives honeybee's ≥ 250).
double annual_sunlight_exposure_pct(std::span<const std::size_t> hours, double hours_limit = 250.0,
                                    ThresholdRule hours_rule = ThresholdRule::Above,
                                    std::span<const double> weights = {});

/// LEED v4.1 EQc7 option 1 points for sDA300/50% [%]: ≥ 40 → 1, ≥ 55 → 2, ≥ 75 → 3, else 0.
int leed_v41_daylight_points(double sda_pct);
/// LEED v4 EQc7 option 1 points (non-healthcare): sDA ≥ 55 → 2, ≥ 75 → 3, and 0 unless ASE ≤ 10 %.
int leed_v4_daylight_points(double sda_pct, double ase_pct);

/// EN 17037's daylight hours: the `count` hours (4380) with the highest diffuse horizontal illuminance
/// [lx]; ties (e.g. dark hours when fewer than `count` are light) broken by the higher sun altitude, then
/// by the earlier hour (deterministic; annual.md §2.4 suggests this order). Returns a mask over the hours.
/// count ≤ hours (InvalidArgument otherwise; sizes must agree).
std::vector<std::uint8_t> en17037_daylight_hours(std::span<const double> diffuse_horizontal_lx,
                                                 std::span<const double> sun_altitude_rad, std::size_t count = 4380);

/// EN 17037 climate-based evaluation of one level (dl::kEn17037Levels) over the masked (daylight) hours.
struct En17037ClimateResult {
  En17037Level level;
  std::size_t daylight_hours = 0;
  // Per-hour area reading: an hour meets E_T when ≥ 50 % of the area has E ≥ E_T (E_TM: ≥ 95 %).
  std::size_t hours_target_met = 0;          ///< hours with ≥ 50 % of the area at E ≥ E_T
  std::size_t hours_minimum_target_met = 0;  ///< hours with ≥ 95 % of the area at E ≥ E_TM
  double hours_target_met_pct = 0.0;         ///< of the daylight hours (needs ≥ 50 %)
  double hours_minimum_target_met_pct = 0.0;
  bool per_hour_pass = false;
  // Per-sensor reading: DA over the daylight hours per sensor, then the area with DA ≥ 50 %.
  double area_da_target_pct = 0.0;           ///< % of the area with DA_{E_T} ≥ 50 % (needs ≥ 50 %)
  double area_da_minimum_target_pct = 0.0;   ///< % of the area with DA_{E_TM} ≥ 50 % (needs ≥ 95 %)
  bool per_sensor_pass = false;
};
En17037ClimateResult evaluate_en17037_climate(const HourlyValues& E, std::span<const std::uint8_t> daylight_mask,
                                              const En17037Level& level, std::span<const double> weights = {});

// ---- IES LM-83 blinds (sDA with dynamic shading) ---------------------------------------------------------

/// The hourly rule [IES LM-83-12 as quoted by LightStanza; honeybee leed_schedule.py
/// shd_trans_schedule_descending]: "Blinds shall close whenever more than 2 % of analysis points receive
/// direct sun" (direct sun: E_sun ≥ 1000 lx, no reflections); "blinds for window groups can close in any
/// combination, until the criterion value for each hour is achieved". Order (honeybee): the group whose
/// own direct sun puts the most points at ≥ 1000 lx closes first, then the next, until at most 2 % of the
/// points remain above or every group is closed; a closed group's direct sun is scaled by its closed
/// transmittance. Ties: the lower group index first.
struct BlindsRule {
  double direct_threshold_lx = 1000.0;  ///< E_sun ≥ this is "direct sun" at a point
  double max_fraction = 0.02;           ///< blinds close when more than this fraction of points get it
  void validate() const;
};
struct BlindsDecision {
  std::uint64_t closed_groups = 0;  ///< bit g set: group g closed this hour
  bool complies = true;             ///< at most max_fraction of the points above, after closing
  double fraction_above_open = 0.0; ///< with every group open
  double fraction_above = 0.0;      ///< with the decision applied
};
/// One hour's decision. direct_by_group[g] holds the direct sun through group g at every point [lx]
/// (same size for every group), closed_transmittance[g] ∈ [0, 1] the fraction of it a closed group
/// passes. At most 64 groups.
BlindsDecision lm83_blinds_decision(std::span<const std::span<const float>> direct_by_group,
                                    std::span<const double> closed_transmittance, const BlindsRule& rule = {});

}  // namespace dl
