// Climate-based daylight metrics (annual_metrics.hpp; definitions and sources there).

#include "daylight/annual_metrics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include "daylight/error.hpp"
#include "daylight/math.hpp"

namespace dl {

namespace {

// Percentages computed from counts carry rounding (100·k/n); comparisons against a stated percentage allow
// this much so that e.g. 1825 of 3650 hours is exactly "50 %".
constexpr double kPctRoundoff = 1e-9;
// Area fractions summed from weights (study_metrics.cpp uses the same allowance).
constexpr double kFractionRoundoff = 1e-12;

void check_mask(const HourlyValues& E, std::span<const std::uint8_t> mask) {
  if (mask.size() != E.hours)
    throw InvalidArgument("hour mask has " + std::to_string(mask.size()) + " entries for " + std::to_string(E.hours) +
                          " hours");
}

double pct(std::size_t k, std::size_t n) { return n == 0 ? 0.0 : 100.0 * static_cast<double>(k) / static_cast<double>(n); }

// Area fraction (0…1) of the flagged sensors, equal weights when none are given.
double area_fraction(const std::vector<std::uint8_t>& flag, std::span<const double> weights) {
  std::vector<double> v(flag.begin(), flag.end());
  return fraction_at_least(v, 0.5, weights);
}

}  // namespace

void HourlyValues::validate() const {
  if (values.size() != hours * sensors)
    throw InvalidArgument("hourly values: " + std::to_string(values.size()) + " values for " + std::to_string(hours) +
                          " hours x " + std::to_string(sensors) + " sensors");
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!(values[k] >= 0.0f) || !std::isfinite(values[k]))
      throw InvalidArgument("hourly values: hour " + std::to_string(k / std::max<std::size_t>(sensors, 1)) +
                            ", sensor " + std::to_string(k % std::max<std::size_t>(sensors, 1)) + " = " +
                            format_value(values[k]) + " lx must be finite and >= 0");
}

bool passes(double value, double threshold, ThresholdRule rule) {
  return rule == ThresholdRule::AtLeast ? value >= threshold : value > threshold;
}

std::size_t counted_hours(std::span<const std::uint8_t> mask) {
  return static_cast<std::size_t>(std::count_if(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }));
}

std::vector<double> daylight_autonomy_pct(const HourlyValues& E, std::span<const std::uint8_t> mask, double threshold_lx) {
  check_mask(E, mask);
  require_in_range("daylight autonomy threshold", threshold_lx, 0.0, 1e6, "lx");
  std::vector<std::size_t> count(E.sensors, 0);
  for (std::size_t h = 0; h < E.hours; ++h) {
    if (!mask[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < E.sensors; ++i) count[i] += static_cast<double>(row[i]) >= threshold_lx ? 1 : 0;
  }
  const std::size_t n = counted_hours(mask);
  std::vector<double> out(E.sensors);
  for (std::size_t i = 0; i < E.sensors; ++i) out[i] = pct(count[i], n);
  return out;
}

std::vector<double> continuous_daylight_autonomy_pct(const HourlyValues& E, std::span<const std::uint8_t> mask,
                                                     double threshold_lx) {
  check_mask(E, mask);
  require_in_range("continuous daylight autonomy threshold", threshold_lx, 1e-9, 1e6, "lx");
  std::vector<CompensatedSum> sum(E.sensors);
  for (std::size_t h = 0; h < E.hours; ++h) {
    if (!mask[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < E.sensors; ++i) sum[i] += std::min(1.0, static_cast<double>(row[i]) / threshold_lx);
  }
  const std::size_t n = counted_hours(mask);
  std::vector<double> out(E.sensors, 0.0);
  if (n > 0)
    for (std::size_t i = 0; i < E.sensors; ++i) out[i] = 100.0 * sum[i].value() / static_cast<double>(n);
  return out;
}

void UdiBands::validate() const {
  require_in_range("UDI lower limit", lower_lx, 0.0, 1e6, "lx");
  require_in_range("UDI autonomous limit", autonomous_lx, lower_lx, 1e6, "lx");
  require_in_range("UDI upper limit", upper_lx, autonomous_lx, 1e6, "lx");
}

std::vector<UdiPct> useful_daylight_illuminance(const HourlyValues& E, std::span<const std::uint8_t> mask,
                                                const UdiBands& bands) {
  check_mask(E, mask);
  bands.validate();
  struct Counts { std::size_t short_ = 0, supp = 0, auto_ = 0, exceeded = 0; };
  std::vector<Counts> c(E.sensors);
  for (std::size_t h = 0; h < E.hours; ++h) {
    if (!mask[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < E.sensors; ++i) {
      const double e = row[i];
      if (e < bands.lower_lx) ++c[i].short_;
      else if (e < bands.autonomous_lx) ++c[i].supp;
      else if (e <= bands.upper_lx) ++c[i].auto_;
      else ++c[i].exceeded;
    }
  }
  const std::size_t n = counted_hours(mask);
  std::vector<UdiPct> out(E.sensors);
  for (std::size_t i = 0; i < E.sensors; ++i)
    out[i] = {pct(c[i].short_, n), pct(c[i].supp, n), pct(c[i].auto_, n), pct(c[i].exceeded, n)};
  return out;
}

std::vector<std::size_t> hours_passing(const HourlyValues& E, std::span<const std::uint8_t> mask, double threshold_lx,
                                       ThresholdRule rule) {
  check_mask(E, mask);
  require_in_range("illuminance threshold", threshold_lx, 0.0, 1e6, "lx");
  std::vector<std::size_t> count(E.sensors, 0);
  for (std::size_t h = 0; h < E.hours; ++h) {
    if (!mask[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < E.sensors; ++i) count[i] += passes(row[i], threshold_lx, rule) ? 1 : 0;
  }
  return count;
}

double spatial_daylight_autonomy_pct(std::span<const double> da_pct, double min_da_pct, std::span<const double> weights) {
  require_in_range("sDA minimum DA", min_da_pct, 0.0, 100.0, "%");
  std::vector<std::uint8_t> ok(da_pct.size());
  for (std::size_t i = 0; i < da_pct.size(); ++i) ok[i] = da_pct[i] >= min_da_pct - kPctRoundoff ? 1 : 0;
  return 100.0 * area_fraction(ok, weights);
}

double annual_sunlight_exposure_pct(std::span<const std::size_t> hours, double hours_limit, ThresholdRule hours_rule,
                                    std::span<const double> weights) {
  require_in_range("ASE hours limit", hours_limit, 0.0, 8784.0, "h");
  std::vector<std::uint8_t> over(hours.size());
  for (std::size_t i = 0; i < hours.size(); ++i) over[i] = passes(static_cast<double>(hours[i]), hours_limit, hours_rule) ? 1 : 0;
  return 100.0 * area_fraction(over, weights);
}

int leed_v41_daylight_points(double sda_pct) {
  require_in_range("sDA", sda_pct, 0.0, 100.0, "%");
  if (sda_pct >= 75.0 - kPctRoundoff) return 3;
  if (sda_pct >= 55.0 - kPctRoundoff) return 2;
  if (sda_pct >= 40.0 - kPctRoundoff) return 1;
  return 0;
}

int leed_v4_daylight_points(double sda_pct, double ase_pct) {
  require_in_range("sDA", sda_pct, 0.0, 100.0, "%");
  require_in_range("ASE", ase_pct, 0.0, 100.0, "%");
  if (ase_pct > 10.0 + kPctRoundoff) return 0;
  if (sda_pct >= 75.0 - kPctRoundoff) return 3;
  if (sda_pct >= 55.0 - kPctRoundoff) return 2;
  return 0;
}

std::vector<std::uint8_t> en17037_daylight_hours(std::span<const double> diffuse_lx, std::span<const double> altitude_rad,
                                                 std::size_t count) {
  if (diffuse_lx.size() != altitude_rad.size())
    throw InvalidArgument("EN 17037 daylight hours: " + std::to_string(diffuse_lx.size()) + " illuminances for " +
                          std::to_string(altitude_rad.size()) + " sun altitudes");
  if (count > diffuse_lx.size())
    throw InvalidArgument("EN 17037 needs " + std::to_string(count) + " daylight hours; the weather has " +
                          std::to_string(diffuse_lx.size()) + " hours (a full year is required)");
  for (double v : diffuse_lx) require_finite("diffuse horizontal illuminance", v);
  std::vector<std::size_t> order(diffuse_lx.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (diffuse_lx[a] != diffuse_lx[b]) return diffuse_lx[a] > diffuse_lx[b];
    return altitude_rad[a] > altitude_rad[b];  // stable: then the earlier hour
  });
  std::vector<std::uint8_t> mask(diffuse_lx.size(), 0);
  for (std::size_t k = 0; k < count; ++k) mask[order[k]] = 1;
  return mask;
}

En17037ClimateResult evaluate_en17037_climate(const HourlyValues& E, std::span<const std::uint8_t> daylight_mask,
                                              const En17037Level& level, std::span<const double> weights) {
  check_mask(E, daylight_mask);
  En17037ClimateResult r;
  r.level = level;
  r.daylight_hours = counted_hours(daylight_mask);
  if (E.sensors == 0) throw InvalidArgument("EN 17037: no sensors");
  std::vector<double> row_d(E.sensors);
  for (std::size_t h = 0; h < E.hours; ++h) {
    if (!daylight_mask[h]) continue;
    const auto row = E.row(h);
    for (std::size_t i = 0; i < E.sensors; ++i) row_d[i] = row[i];
    if (fraction_at_least(row_d, level.target_lx, weights) >= 0.5 - kFractionRoundoff) ++r.hours_target_met;
    if (fraction_at_least(row_d, level.minimum_target_lx, weights) >= 0.95 - kFractionRoundoff) ++r.hours_minimum_target_met;
  }
  r.hours_target_met_pct = pct(r.hours_target_met, r.daylight_hours);
  r.hours_minimum_target_met_pct = pct(r.hours_minimum_target_met, r.daylight_hours);
  r.per_hour_pass = r.daylight_hours > 0 && r.hours_target_met_pct >= 50.0 - kPctRoundoff &&
                    r.hours_minimum_target_met_pct >= 50.0 - kPctRoundoff;
  const auto da_t = daylight_autonomy_pct(E, daylight_mask, level.target_lx);
  const auto da_tm = daylight_autonomy_pct(E, daylight_mask, level.minimum_target_lx);
  r.area_da_target_pct = spatial_daylight_autonomy_pct(da_t, 50.0, weights);
  r.area_da_minimum_target_pct = spatial_daylight_autonomy_pct(da_tm, 50.0, weights);
  r.per_sensor_pass = r.daylight_hours > 0 && r.area_da_target_pct >= 50.0 - kPctRoundoff &&
                      r.area_da_minimum_target_pct >= 95.0 - kPctRoundoff;
  return r;
}

void BlindsRule::validate() const {
  require_in_range("blinds direct-sun threshold", direct_threshold_lx, 0.0, 1e6, "lx");
  require_in_range("blinds point fraction", max_fraction, 0.0, 1.0);
}

BlindsDecision lm83_blinds_decision(std::span<const std::span<const float>> direct_by_group,
                                    std::span<const double> closed_transmittance, const BlindsRule& rule) {
  rule.validate();
  const std::size_t groups = direct_by_group.size();
  if (groups > 64) throw InvalidArgument("LM-83 blinds: " + std::to_string(groups) + " aperture groups; at most 64");
  if (closed_transmittance.size() != groups)
    throw InvalidArgument("LM-83 blinds: " + std::to_string(closed_transmittance.size()) + " transmittances for " +
                          std::to_string(groups) + " aperture groups");
  for (double t : closed_transmittance) require_in_range("blinds-closed transmittance", t, 0.0, 1.0);
  BlindsDecision d;
  if (groups == 0) return d;
  const std::size_t n = direct_by_group[0].size();
  for (const auto& g : direct_by_group)
    if (g.size() != n) throw InvalidArgument("LM-83 blinds: aperture groups with different point counts");
  if (n == 0) return d;
  std::vector<double> sum(n, 0.0);
  std::vector<std::size_t> offenders(groups, 0);  // points at ≥ threshold from the group alone, open
  for (std::size_t g = 0; g < groups; ++g)
    for (std::size_t i = 0; i < n; ++i) {
      const double e = direct_by_group[g][i];
      sum[i] += e;
      offenders[g] += e >= rule.direct_threshold_lx ? 1 : 0;
    }
  auto fraction_above = [&] {
    std::size_t k = 0;
    for (double v : sum) k += v >= rule.direct_threshold_lx ? 1 : 0;
    return static_cast<double>(k) / static_cast<double>(n);
  };
  d.fraction_above_open = d.fraction_above = fraction_above();
  std::vector<std::size_t> order(groups);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return offenders[a] > offenders[b]; });
  for (std::size_t g : order) {
    if (!(d.fraction_above > rule.max_fraction)) break;
    d.closed_groups |= std::uint64_t{1} << g;
    const double cut = 1.0 - closed_transmittance[g];
    for (std::size_t i = 0; i < n; ++i) sum[i] -= cut * static_cast<double>(direct_by_group[g][i]);
    d.fraction_above = fraction_above();
  }
  d.complies = !(d.fraction_above > rule.max_fraction);
  return d;
}

}  // namespace dl
