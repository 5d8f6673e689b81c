// Perez 1990 luminous efficacy against a weather file's own illuminance columns: for the Chicago O'Hare
// TMY3 EPW (references/weather/), our global, direct normal and diffuse horizontal illuminance (and the
// Perez zenith luminance) over the daylight hours, as ratios to EPW fields 17, 18, 19 (and 20). The sun
// is at mid-hour (NREL SPA, apparent), W from the hour's dew point, E0 from the record's day of year
// (Radiance gendaymtx conventions, references/perez.md §3). Selection as the research notes' check
// (annual.md §1.7): sun above 5°, I_d > 20 W/m²; direct normal only where I_b > 50 W/m².
// The figures are in references/perez_validation.md; this test asserts them with the tolerances below.
//
// TMY3's illuminance columns are model output of NREL's own processing, not measurements: the notes
// found the Amsterdam IWEC columns reproduced to a median of 0.999, Chicago's global and zenith values
// to ~1 % but direct and diffuse off by a few per cent (a different input or variant, not identified).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/weather.hpp"
#include "daylight/perez.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"

namespace {

// The figures were measured with this code (references/perez_validation.md). Tolerances on the ratios:
// 0.1 % on the medians, 0.2 % on the 5 % and 95 % points. Each alternative convention tried there (W with
// 0.08 or fixed at 2 cm, the sun at the start or end of the hour, Δ without E0) moves at least one of
// these figures by more than its tolerance (by 0.3–1 %), so the test pins the convention.
constexpr double kMedianTol = 1e-3;
constexpr double kQuantileTol = 2e-3;

const std::string kChicago = std::string(DAYLIGHT_REFERENCES_DIR) + "/weather/chicago_ohare_tmy3.epw";

struct Stats {
  std::size_t n = 0;
  double median = 0.0, p05 = 0.0, p95 = 0.0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) {
    const double x = p * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(x);
    const double t = x - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - t) + v[i + 1] * t : v[i];
  };
  s.median = q(0.5);
  s.p05 = q(0.05);
  s.p95 = q(0.95);
  return s;
}

struct Ratios {
  std::vector<double> global_model, global_sum, direct, diffuse, zenith;
  std::vector<int> bins;               // per selected hour
  std::vector<double> diffuse_by_hour;  // per selected hour (NaN without field 19)
};

Ratios chicago_ratios() {
  const apps::WeatherData w = apps::read_epw(kChicago);
  const dl::Location where = w.location->location();
  Ratios r;
  for (const auto& rec : w.records) {
    const auto pos = dl::solar_position(dl::Instant::from_jd_ut(rec.jd_ut), where);
    const double h = pos.apparent().altitude_rad;
    if (!(h > dl::deg_to_rad(5.0)) || !(rec.diffuse_horizontal_irradiance_W_m2 > 20.0)) continue;
    const dl::PerezInput in = rec.perez_input();
    const dl::PerezConditions c = dl::perez_conditions(in, h, dl::perez_eccentricity_factor(in, pos.earth_sun_distance_au));
    r.bins.push_back(c.bin);
    r.diffuse_by_hour.push_back(std::nan(""));
    if (rec.diffuse_horizontal_illuminance_lx && *rec.diffuse_horizontal_illuminance_lx > 0.0) {
      r.diffuse.push_back(c.diffuse_horizontal_illuminance_lx / *rec.diffuse_horizontal_illuminance_lx);
      r.diffuse_by_hour.back() = r.diffuse.back();
    }
    if (rec.direct_normal_irradiance_W_m2 > 50.0 && rec.direct_normal_illuminance_lx && *rec.direct_normal_illuminance_lx > 0.0)
      r.direct.push_back(c.direct_normal_illuminance_lx / *rec.direct_normal_illuminance_lx);
    if (rec.global_horizontal_illuminance_lx && *rec.global_horizontal_illuminance_lx > 0.0) {
      const double E = *rec.global_horizontal_illuminance_lx;
      // The global model on the file's own GHI (field 14) [Perez1990, eq. 6] …
      if (rec.global_horizontal_irradiance_W_m2)
        r.global_model.push_back(c.global_efficacy_lm_W * *rec.global_horizontal_irradiance_W_m2 / E);
      // … and what our Perez sky puts on an unobstructed horizontal plane: E_dh + E_bn sin h.
      r.global_sum.push_back((c.diffuse_horizontal_illuminance_lx + c.direct_normal_illuminance_lx * std::sin(h)) / E);
    }
    if (rec.zenith_luminance_cd_m2 && *rec.zenith_luminance_cd_m2 > 0.0)
      r.zenith.push_back(c.zenith_luminance_cd_m2 / *rec.zenith_luminance_cd_m2);
  }
  return r;
}

void expect_stats(const char* what, const Stats& s, double median, double p05, double p95) {
  std::printf("%-44s n = %4zu  median %.5f  [5 %% %.5f, 95 %% %.5f]\n", what, s.n, s.median, s.p05, s.p95);
  EXPECT_NEAR(s.median, median, kMedianTol) << what;
  EXPECT_NEAR(s.p05, p05, kQuantileTol) << what;
  EXPECT_NEAR(s.p95, p95, kQuantileTol) << what;
  ::testing::Test::RecordProperty(std::string(what) + " median", std::to_string(s.median));
}

}  // namespace

TEST(PerezEpwValidation, ChicagoTmy3IlluminanceColumns) {
  const Ratios r = chicago_ratios();
  ASSERT_GT(r.diffuse.size(), 3500u);
  ASSERT_GT(r.direct.size(), 2000u);
  expect_stats("global: K_g x GHI / field 17", stats(r.global_model), 1.01071, 0.98502, 1.04249);
  expect_stats("global: E_dh + E_bn sin h / field 17", stats(r.global_sum), 1.00846, 0.97827, 1.05439);
  expect_stats("direct normal: K_b x DNI / field 18", stats(r.direct), 0.96265, 0.80573, 1.01795);
  expect_stats("diffuse horizontal: K_d x DHI / field 19", stats(r.diffuse), 1.04231, 0.97636, 1.20947);
  expect_stats("zenith luminance: Perez 1990 / field 20", stats(r.zenith), 0.99996, 0.98938, 1.01187);
  // Per bin: the overcast bin agrees to 0.5 %; the intermediate bins carry the difference.
  std::vector<double> overcast;
  for (std::size_t k = 0; k < r.bins.size(); ++k)
    if (r.bins[k] == 1) overcast.push_back(r.diffuse_by_hour[k]);
  expect_stats("diffuse horizontal, bin 1 only", stats(overcast), 0.99519, 0.97624, 1.00402);
  int count[9] = {};
  for (int b : r.bins) ++count[b];
  std::printf("clearness bins 1…8 (%% of %zu hours):", r.bins.size());
  for (int b = 1; b <= 8; ++b) std::printf(" %.1f", 100.0 * count[b] / static_cast<double>(r.bins.size()));
  std::printf("\n");
}
