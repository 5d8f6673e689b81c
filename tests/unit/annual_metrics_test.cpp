// Climate-based metrics (annual_metrics.hpp) against a hand-computed small case: 3 sensors, a synthetic
// "year" of 6 hours (one unoccupied with bright values that must not count, one dark), every value worked
// out in the comments below; LEED points at their boundaries; EN 17037's daylight-hour selection with ties;
// both EN 17037 readings; the LM-83 blinds rule on synthetic per-sensor direct sun.

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "daylight/annual_metrics.hpp"
#include "daylight/error.hpp"

namespace {

constexpr double kPctTol = 1e-9;  // percentages of small counts: exact up to rounding

// hours × sensors [lx]; hour 4 is unoccupied, hour 5 is night.
const std::vector<float> kE = {
    0.0f,    150.0f,  5000.0f,  // h0
    300.0f,  299.0f,  3000.0f,  // h1
    100.0f,  2999.0f, 3001.0f,  // h2
    50.0f,   600.0f,  0.0f,     // h3
    9999.0f, 9999.0f, 9999.0f,  // h4 (not counted)
    0.0f,    0.0f,    0.0f,     // h5
};
const std::vector<std::uint8_t> kOccupied = {1, 1, 1, 1, 0, 1};  // 5 counted hours

dl::HourlyValues matrix() { return {kE, 6, 3}; }

}  // namespace

TEST(AnnualMetrics, DaylightAutonomyCountsOccupiedHoursIncludingDarkOnes) {
  // ≥ 300 lx over the 5 counted hours: s0 {300} = 1 → 20 %; s1 {2999, 600} → 40 %; s2 {5000, 3000, 3001} → 60 %.
  const auto da = dl::daylight_autonomy_pct(matrix(), kOccupied, 300.0);
  ASSERT_EQ(da.size(), 3u);
  EXPECT_NEAR(da[0], 20.0, kPctTol);
  EXPECT_NEAR(da[1], 40.0, kPctTol);
  EXPECT_NEAR(da[2], 60.0, kPctTol);
}

TEST(AnnualMetrics, ContinuousDaylightAutonomyGivesPartialCredit) {
  // min(1, E/300): s0 0 + 1 + 1/3 + 1/6 + 0 = 1.5 → 30 %; s1 0.5 + 299/300 + 1 + 1 + 0 → 69.93 %;
  // s2 1 + 1 + 1 + 0 + 0 = 3 → 60 %.
  const auto cda = dl::continuous_daylight_autonomy_pct(matrix(), kOccupied, 300.0);
  EXPECT_NEAR(cda[0], 30.0, kPctTol);
  EXPECT_NEAR(cda[1], 100.0 * (2.5 + 299.0 / 300.0) / 5.0, kPctTol);
  EXPECT_NEAR(cda[2], 60.0, kPctTol);
}

TEST(AnnualMetrics, UsefulDaylightIlluminanceBinsAtTheirBoundaries) {
  // Bins E < 100 | 100 ≤ E < 300 | 300 ≤ E ≤ 3000 | E > 3000 over the 5 counted hours.
  const auto udi = dl::useful_daylight_illuminance(matrix(), kOccupied);
  // s0: {0, 50, 0} short, {100} supplementary, {300} autonomous.
  EXPECT_NEAR(udi[0].fell_short, 60.0, kPctTol);
  EXPECT_NEAR(udi[0].supplementary, 20.0, kPctTol);
  EXPECT_NEAR(udi[0].autonomous, 20.0, kPctTol);
  EXPECT_NEAR(udi[0].exceeded, 0.0, kPctTol);
  // s1: {0} short, {150, 299} supplementary, {2999, 600} autonomous.
  EXPECT_NEAR(udi[1].fell_short, 20.0, kPctTol);
  EXPECT_NEAR(udi[1].supplementary, 40.0, kPctTol);
  EXPECT_NEAR(udi[1].autonomous, 40.0, kPctTol);
  EXPECT_NEAR(udi[1].achieved(), 80.0, kPctTol);
  // s2: {0, 0} short, {3000} autonomous (3000 is inside), {5000, 3001} exceeded.
  EXPECT_NEAR(udi[2].fell_short, 40.0, kPctTol);
  EXPECT_NEAR(udi[2].supplementary, 0.0, kPctTol);
  EXPECT_NEAR(udi[2].autonomous, 20.0, kPctTol);
  EXPECT_NEAR(udi[2].exceeded, 40.0, kPctTol);
  for (const auto& u : udi) EXPECT_NEAR(u.fell_short + u.supplementary + u.autonomous + u.exceeded, 100.0, kPctTol);
}

TEST(AnnualMetrics, SpatialDaylightAutonomyIsTheAreaWithHalfTheHours) {
  const auto da = dl::daylight_autonomy_pct(matrix(), kOccupied, 300.0);  // 20, 40, 60
  EXPECT_NEAR(dl::spatial_daylight_autonomy_pct(da), 100.0 / 3.0, kPctTol);
  const std::vector<double> weights{1.0, 1.0, 2.0};
  EXPECT_NEAR(dl::spatial_daylight_autonomy_pct(da, 50.0, weights), 50.0, kPctTol);
  // DA exactly at the limit counts: 40 % ≥ 40 %.
  EXPECT_NEAR(dl::spatial_daylight_autonomy_pct(da, 40.0), 200.0 / 3.0, kPctTol);
}

TEST(AnnualMetrics, AnnualSunlightExposureFromDirectSunHours) {
  // Taking kE as direct sun: hours ≥ 1000 lx: s0 0, s1 1 {2999}, s2 3 {5000, 3000, 3001}.
  const auto h = dl::hours_passing(matrix(), kOccupied, 1000.0);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0], 0u);
  EXPECT_EQ(h[1], 1u);
  EXPECT_EQ(h[2], 3u);
  EXPECT_NEAR(dl::annual_sunlight_exposure_pct(h, 2.0), 100.0 / 3.0, kPctTol);  // more than 2 h: s2
  EXPECT_NEAR(dl::annual_sunlight_exposure_pct(h, 3.0), 0.0, kPctTol);          // LM-83: more than
  EXPECT_NEAR(dl::annual_sunlight_exposure_pct(h, 3.0, dl::ThresholdRule::AtLeast), 100.0 / 3.0, kPctTol);  // honeybee ≥
  // The illuminance boundary: E > 3000 (honeybee's rule at another threshold) drops s2's 3000.
  EXPECT_EQ(dl::hours_passing(matrix(), kOccupied, 3000.0, dl::ThresholdRule::Above)[2], 2u);
  EXPECT_EQ(dl::hours_passing(matrix(), kOccupied, 3000.0, dl::ThresholdRule::AtLeast)[2], 3u);
}

TEST(AnnualMetrics, LeedPointsAtTheirBoundaries) {
  EXPECT_EQ(dl::leed_v41_daylight_points(39.99), 0);
  EXPECT_EQ(dl::leed_v41_daylight_points(40.0), 1);
  EXPECT_EQ(dl::leed_v41_daylight_points(54.99), 1);
  EXPECT_EQ(dl::leed_v41_daylight_points(55.0), 2);
  EXPECT_EQ(dl::leed_v41_daylight_points(74.99), 2);
  EXPECT_EQ(dl::leed_v41_daylight_points(75.0), 3);
  EXPECT_EQ(dl::leed_v41_daylight_points(100.0), 3);
  EXPECT_EQ(dl::leed_v4_daylight_points(60.0, 10.0), 2);
  EXPECT_EQ(dl::leed_v4_daylight_points(60.0, 10.5), 0);  // ASE above 10 % disqualifies in v4
  EXPECT_EQ(dl::leed_v4_daylight_points(80.0, 0.0), 3);
  EXPECT_EQ(dl::leed_v4_daylight_points(50.0, 0.0), 0);   // v4 has no 1-point step at 40 %
  EXPECT_THROW(dl::leed_v41_daylight_points(101.0), dl::InvalidArgument);
}

TEST(AnnualMetrics, En17037DaylightHoursAreTheBrightestWithTiesBySunAltitude) {
  const std::vector<double> dv{1.0, 0.0, 0.0, 2.0};
  const std::vector<double> alt{0.0, 0.1, 0.2, 0.0};
  const auto m = dl::en17037_daylight_hours(dv, alt, 3);
  EXPECT_EQ(m, (std::vector<std::uint8_t>{1, 0, 1, 1}));  // 2, 1, then the zero hour with the higher sun
  const std::vector<double> same{0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(dl::en17037_daylight_hours(same, same, 2), (std::vector<std::uint8_t>{1, 1, 0, 0}));  // then the earlier
  EXPECT_THROW(dl::en17037_daylight_hours(dv, alt, 5), dl::InvalidArgument);
}

TEST(AnnualMetrics, En17037ClimateBasedBothReadings) {
  const std::vector<std::uint8_t> daylight_hours{1, 1, 1, 1, 0, 0};
  // Minimum level (E_T 300 over 50 %, E_TM 100 over 95 %). Per hour: h0 ≥300 on 1/3, ≥100 on 2/3 → neither;
  // h1 2/3 and 3/3 → both; h2 2/3 and 3/3 → both; h3 1/3 and 1/3 → neither. 2 of 4 hours = 50 % each: pass.
  // Per sensor over the 4 hours: DA300 = 25, 50, 75 % → 2/3 of the area ≥ 50 % (needs 50 %);
  // DA100 = 50, 100, 75 % → all the area (needs 95 %): pass.
  const auto minimum = dl::evaluate_en17037_climate(matrix(), daylight_hours, dl::en17037_level("minimum"));
  EXPECT_EQ(minimum.daylight_hours, 4u);
  EXPECT_EQ(minimum.hours_target_met, 2u);
  EXPECT_EQ(minimum.hours_minimum_target_met, 2u);
  EXPECT_NEAR(minimum.hours_target_met_pct, 50.0, kPctTol);
  EXPECT_TRUE(minimum.per_hour_pass);
  EXPECT_NEAR(minimum.area_da_target_pct, 200.0 / 3.0, kPctTol);
  EXPECT_NEAR(minimum.area_da_minimum_target_pct, 100.0, kPctTol);
  EXPECT_TRUE(minimum.per_sensor_pass);
  // Medium (500 over 50 %, 300 over 95 %): per hour ≥500 on 1/3, 1/3, 2/3, 1/3 → 1 of 4 hours: fail;
  // per sensor DA500 = 0, 50, 75 % → 2/3 ≥ 50 % but DA300 ≥ 50 % on 2/3 < 95 %: fail.
  const auto medium = dl::evaluate_en17037_climate(matrix(), daylight_hours, dl::en17037_level("medium"));
  EXPECT_EQ(medium.hours_target_met, 1u);
  EXPECT_FALSE(medium.per_hour_pass);
  EXPECT_NEAR(medium.area_da_target_pct, 200.0 / 3.0, kPctTol);
  EXPECT_NEAR(medium.area_da_minimum_target_pct, 200.0 / 3.0, kPctTol);
  EXPECT_FALSE(medium.per_sensor_pass);
}

TEST(AnnualMetrics, BadInputIsRefused) {
  const std::vector<std::uint8_t> short_mask{1, 1};
  EXPECT_THROW(dl::daylight_autonomy_pct(matrix(), short_mask, 300.0), dl::InvalidArgument);
  const std::vector<float> bad{1.0f, -1.0f};
  EXPECT_THROW((dl::HourlyValues{bad, 1, 2}.validate()), dl::InvalidArgument);
  EXPECT_THROW((dl::HourlyValues{bad, 2, 2}.validate()), dl::InvalidArgument);
  EXPECT_NO_THROW(matrix().validate());
  dl::UdiBands b;
  b.upper_lx = 200.0;  // below the autonomous limit
  EXPECT_THROW(dl::useful_daylight_illuminance(matrix(), kOccupied, b), dl::InvalidArgument);
}

// ---- LM-83 blinds ------------------------------------------------------------------------------------

namespace {
std::vector<float> points_at(std::size_t n, std::initializer_list<std::pair<std::size_t, float>> lit) {
  std::vector<float> v(n, 0.0f);
  for (auto [i, e] : lit) v[i] = e;
  return v;
}
}  // namespace

TEST(Lm83Blinds, HighestOffenderClosesFirstUntilAtMostTwoPercent) {
  // 100 points: group 0 puts 3 points at 1500 lx, group 1 two others at 1200 lx → 5 % of the points get
  // direct sun > 2 %: group 0 (3 offenders) closes; its points drop to 75 lx; 2 % remain, not more: stop.
  const auto g0 = points_at(100, {{0, 1500.0f}, {1, 1500.0f}, {2, 1500.0f}});
  const auto g1 = points_at(100, {{10, 1200.0f}, {11, 1200.0f}});
  const std::vector<std::span<const float>> groups{g0, g1};
  const std::vector<double> tau{0.05, 0.05};
  const auto d = dl::lm83_blinds_decision(groups, tau);
  EXPECT_EQ(d.closed_groups, 0b01u);
  EXPECT_TRUE(d.complies);
  EXPECT_NEAR(d.fraction_above_open, 0.05, 1e-12);
  EXPECT_NEAR(d.fraction_above, 0.02, 1e-12);
}

TEST(Lm83Blinds, TiesCloseTheLowerGroupFirstAndBothCloseWhenNeeded) {
  const auto g0 = points_at(100, {{0, 1500.0f}, {1, 1500.0f}, {2, 1500.0f}});
  const auto g1 = points_at(100, {{10, 1200.0f}, {11, 1200.0f}, {12, 1200.0f}});
  const std::vector<std::span<const float>> groups{g0, g1};
  const std::vector<double> tau{0.05, 0.05};
  const auto d = dl::lm83_blinds_decision(groups, tau);
  EXPECT_EQ(d.closed_groups, 0b11u);  // closing group 0 leaves 3 % > 2 %: group 1 closes too
  EXPECT_TRUE(d.complies);
  EXPECT_NEAR(d.fraction_above, 0.0, 1e-12);
}

TEST(Lm83Blinds, BoundariesAndFailureToComply) {
  // Exactly 2 % of the points at exactly 1000 lx: "more than 2 %" is not met, blinds stay open.
  const auto two = points_at(100, {{0, 1000.0f}, {1, 1000.0f}});
  const std::vector<std::span<const float>> one{two};
  const std::vector<double> tau{0.05};
  EXPECT_EQ(dl::lm83_blinds_decision(one, tau).closed_groups, 0u);
  // 3 points at 1000 lx (≥ counts): closes.
  const auto three = points_at(100, {{0, 1000.0f}, {1, 1000.0f}, {2, 1000.0f}});
  const std::vector<std::span<const float>> one3{three};
  EXPECT_EQ(dl::lm83_blinds_decision(one3, tau).closed_groups, 1u);
  // Blinds that pass 90 % cannot bring 5000 lx below 1000 lx: closed, and the hour does not comply.
  const auto bright = points_at(100, {{0, 5000.0f}, {1, 5000.0f}, {2, 5000.0f}});
  const std::vector<std::span<const float>> b{bright};
  const std::vector<double> leaky{0.9};
  const auto d = dl::lm83_blinds_decision(b, leaky);
  EXPECT_EQ(d.closed_groups, 1u);
  EXPECT_FALSE(d.complies);
  const std::vector<double> wrong{0.05, 0.05};
  EXPECT_THROW(dl::lm83_blinds_decision(b, wrong), dl::InvalidArgument);
}
