// Issue 12's accuracy target: against the brute-force tracer under the same Perez skies, the hourly
// illuminance at the room's sensors within 2 % on average over a stratified sample of ≥ 50 hours (18 each
// of overcast, clear and low-sun hours of the Chicago TMY3 year; every 4th sensor of the side-lit room;
// 32768 paths × 8 reflections). Measured (bench_annual_bench, all 96 sensors): bias +0.38 % ± 0.03 %,
// room mean per hour 0.41 %, noise-corrected RMS per sensor-hour 2.7 % (clear hours 3.6 %: the sun's
// interreflection spread over its nearest interreflected sky patches).

#include <cstdio>

#include <gtest/gtest.h>

#include "../support/annual_reference.hpp"

namespace {
constexpr double kMeanTol = 0.02;        // issue 12: within 2 % mean
constexpr double kPerValueRmsTol = 0.05; // per sensor and hour, the reference noise removed
}  // namespace

TEST(AnnualReferenceSlow, FiftyFourStratifiedHoursWithinTwoPercentMean) {
  const auto c = annual_reference::compare(18, 4, 32768);
  EXPECT_EQ(c.hours, 54u);
  std::printf("bias %+.2f %% ± %.2f %%, room mean per hour %.2f %%, mean |d| %.2f %% (reference SE %.2f %%), "
              "noise-corrected RMS %.2f %%\n", 100 * c.bias, 100 * c.bias_standard_error, 100 * c.room_mean_abs,
              100 * c.mean_abs, 100 * c.reference_mean_se, 100 * c.noise_corrected_rms);
  EXPECT_LT(std::abs(c.bias), kMeanTol) << "bias " << c.bias << " ± " << c.bias_standard_error;
  EXPECT_LT(c.room_mean_abs, kMeanTol);
  EXPECT_LT(c.noise_corrected_rms, kPerValueRmsTol) << "mean |d| " << c.mean_abs << ", reference SE " << c.reference_mean_se;
}
