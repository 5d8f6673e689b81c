// The annual run's hourly illuminance against the brute-force path tracer under the same Perez skies —
// the light version (3 hours: one overcast, one clear, one low sun; 8 sensors; 4096 paths, whose noise of
// ~6 % per value sets the tolerances). The 54-hour version is annual_reference_slow_test.cpp; the figures
// are printed by tests/bench/annual_bench.cpp (section 5).

#include <cstdio>

#include <gtest/gtest.h>

#include "../support/annual_reference.hpp"

namespace {
// 24 values of ~6 % noise each: the bias's standard error is ~1.2 %; the model's own bias is +0.4 %
// (bench). Loose enough never to fail on noise, tight enough to catch a lost term (the sun's
// interreflection is ~4 % of the light in sunny hours, the ground several %).
constexpr double kBiasTol = 0.05;
constexpr double kRoomMeanTol = 0.06;
}  // namespace

TEST(AnnualReference, ThreeStratifiedHoursAgreeWithThePathTracer) {
  const auto c = annual_reference::compare(1, 12, 4096);
  EXPECT_EQ(c.hours, 3u);
  EXPECT_EQ(c.values, 24u);
  std::printf("bias %+.2f %% ± %.2f %%, room mean per hour %.2f %%, mean |d| %.2f %% (reference SE %.2f %%), "
              "noise-corrected RMS %.2f %%\n", 100 * c.bias, 100 * c.bias_standard_error, 100 * c.room_mean_abs,
              100 * c.mean_abs, 100 * c.reference_mean_se, 100 * c.noise_corrected_rms);
  EXPECT_LT(std::abs(c.bias), kBiasTol) << "bias " << c.bias << " ± " << c.bias_standard_error;
  EXPECT_LT(c.room_mean_abs, kRoomMeanTol);
}
