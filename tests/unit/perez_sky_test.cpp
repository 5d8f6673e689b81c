// SkyModelKind::Perez in the sky machinery (sky_models.hpp, sky.hpp): names, validation, the guards of
// the distribution (b ≥ 0, negative factors, degenerate zenith) as a Sky sees them, dark and twilight
// hours, the Earth–sun distance in Δ, SkySeries, and SH projection of the Perez sky.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daylight/conventions.hpp"
#include "daylight/error.hpp"
#include "daylight/perez.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_models.hpp"

using namespace dl;

namespace {

SkySpec perez_spec(double Ib, double Id, double Td = 11.0, int doy = 0) {
  SkySpec s;
  s.model = SkyModelKind::Perez;
  s.perez.direct_normal_irradiance_W_m2 = Ib;
  s.perez.diffuse_horizontal_irradiance_W_m2 = Id;
  s.perez.dew_point_c = Td;
  s.perez.day_of_year = doy;
  return s;
}

HorizontalAngles sun_deg(double alt, double az) { return {deg_to_rad(alt), deg_to_rad(az)}; }

// Luminance is finite and non-negative on a 2° grid of the whole sphere (extension included).
void expect_finite_non_negative(const Sky& sky) {
  for (int i = 0; i <= 90; ++i)
    for (int j = 0; j < 180; ++j) {
      const Vec3 u = direction_from_spherical(kPi * i / 90.0, kTwoPi * j / 180.0);
      const double L = sky.extended_sky_luminance_cd_m2(u);
      ASSERT_TRUE(std::isfinite(L)) << i << " " << j;
      ASSERT_GE(L, 0.0) << i << " " << j;
      ASSERT_GE(sky.luminance_cd_m2(u), 0.0);
    }
}

}  // namespace

TEST(PerezSkyModel, NameParsingAndSun) {
  SkyModelKind k{};
  int t = -1;
  parse_sky_model_name("perez", k, t);
  EXPECT_EQ(k, SkyModelKind::Perez);
  EXPECT_EQ(t, 0);
  EXPECT_EQ(sky_model_name(SkyModelKind::Perez, 0), "perez");
  EXPECT_TRUE(sky_model_has_sun(SkyModelKind::Perez, 0));
  // The kind-only constructor cannot know ε and Δ.
  EXPECT_THROW(RelativeSkyModel(SkyModelKind::Perez, 0, sun_deg(30, 180)), InvalidArgument);
}

TEST(PerezSkyModel, ValidationIsStrictWithRanges) {
  SkySpec s = perez_spec(2000.0, 100.0);
  try {
    s.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "direct normal irradiance = 2000 W/m2 is out of range [0, 1500] W/m2");
  }
  EXPECT_THROW(Sky(perez_spec(100.0, -1.0), sun_deg(30, 180)), InvalidArgument);
  EXPECT_THROW(Sky(perez_spec(100.0, 100.0, 55.0), sun_deg(30, 180)), InvalidArgument);
  EXPECT_THROW(Sky(perez_spec(100.0, 100.0, 11.0, 400), sun_deg(30, 180)), InvalidArgument);
  // A non-Perez spec ignores the Perez fields (their defaults are valid anyway).
  SkySpec cie;
  cie.perez.direct_normal_irradiance_W_m2 = 5000.0;
  EXPECT_NO_THROW(cie.validate());
}

TEST(PerezSkyModel, DarkAndTwilightHoursStayFinite) {
  const Sky night(perez_spec(0.0, 0.0), sun_deg(-30, 0));
  EXPECT_TRUE(night.perez()->dark);
  EXPECT_EQ(night.zenith_luminance_cd_m2(), 0.0);
  EXPECT_EQ(night.horizontal_sky_illuminance_lx(), 0.0);
  EXPECT_FALSE(night.has_sun());
  expect_finite_non_negative(night);
  // Twilight: diffuse light, the sun just below the horizon (Z = 90° in the formulas, no sun term).
  const Sky dusk(perez_spec(40.0, 25.0), sun_deg(-1.0, 270));
  EXPECT_FALSE(dusk.has_sun());
  EXPECT_EQ(dusk.perez()->sun_zenith_rad, kHalfPi);
  EXPECT_GT(dusk.horizontal_sky_illuminance_lx(), 0.0);
  EXPECT_EQ(dusk.horizontal_sky_illuminance_lx(), dusk.perez()->diffuse_horizontal_illuminance_lx);
  expect_finite_non_negative(dusk);
  // The sun at the zenith is a regular case (γ = ζ).
  const Sky noon(perez_spec(900.0, 100.0), sun_deg(90.0, 0.0));
  EXPECT_NEAR(noon.relative_luminance({0.0, 0.0, 1.0}), 1.0, 1e-12);
  expect_finite_non_negative(noon);
}

TEST(PerezSkyModel, GuardsActAndAreReported) {
  // b ≥ 0 with a > 0 (bin 6, a low sun with a bright diffuse sky: I_b = 1000, I_d = 134 W/m² at 10°):
  // unclamped, exp(b / cos ζ) would make the horizon infinitely bright. Gradation constant, finite,
  // extension equal on both sides of the horizon.
  const Sky low(perez_spec(1000.0, 134.0), sun_deg(10.0, 180.0));
  const PerezDistribution* p = low.relative_model().perez_distribution();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->bin, 6);
  EXPECT_GT(p->b, 0.0);
  EXPECT_GT(p->a, 0.0);
  EXPECT_TRUE(p->gradation_clamped);
  EXPECT_FALSE(p->degenerate);
  const Vec3 up = direction_from_horizontal(1e-6, 0.3), down = direction_from_horizontal(-1e-6, 0.3);
  EXPECT_NEAR(low.relative_model().extended_relative_luminance(up), low.relative_model().extended_relative_luminance(down),
              1e-5);  // the indicatrix's true γ changes by ~2e-6 rad across the horizon
  expect_finite_non_negative(low);
  // A sky whose zenith has no positive value (bin 6, I_b = 40, I_d = 13.7 W/m², sun at 88°): uniform, flagged.
  const Sky odd(perez_spec(40.0, 13.7), sun_deg(88.0, 0.0));
  EXPECT_TRUE(odd.relative_model().perez_distribution()->degenerate);
  EXPECT_EQ(odd.relative_luminance(direction_from_horizontal(0.2, 1.0)), 1.0);
  EXPECT_EQ(odd.horizontal_sky_illuminance_lx(), odd.perez()->diffuse_horizontal_illuminance_lx);
  EXPECT_NEAR(odd.diffuse_to_zenith_ratio_sr(), kPi, 1e-9);  // the uniform sky's Dv/Lz = π
  // Directly from coefficients: bin 8, Z = 30°, Δ = 0.5 has b > 0.
  const PerezDistribution pd = perez1993_distribution(8, deg_to_rad(30.0), 0.5);
  ASSERT_TRUE(pd.gradation_clamped);
  const RelativeSkyModel m(pd, sun_deg(60.0, 180.0));
  for (double alt : {0.0, 1e-9, 1.0, 10.0, 45.0})
    EXPECT_TRUE(std::isfinite(m.relative_luminance(direction_from_horizontal(deg_to_rad(alt), 1.0))));
  // The gradation is constant: L/Lz depends on γ only.
  const Vec3 s = m.model_sun_direction();
  const double g1 = angle_between_rad(direction_from_horizontal(deg_to_rad(80.0), 0.0), s);
  // A direction with the same γ but a different ζ: rotate about the sun.
  const Vec3 a = direction_from_horizontal(deg_to_rad(80.0), 0.0);
  const Vec3 b = 2.0 * glm::dot(a, s) * s - a;  // reflection through the sun axis keeps γ
  ASSERT_GT(b.z, 0.0);
  EXPECT_NEAR(angle_between_rad(b, s), g1, 1e-12);
  EXPECT_NEAR(m.relative_luminance(a), m.relative_luminance(b), 1e-12 * m.relative_luminance(a));
  // Degenerate: bin 6, Δ = 0.01 (negative gradation at the zenith) → uniform, flagged.
  const RelativeSkyModel u(perez1993_distribution(6, deg_to_rad(20.0), 0.01), sun_deg(70.0, 90.0));
  EXPECT_TRUE(u.perez_distribution()->degenerate);
  EXPECT_TRUE(u.perez_distribution()->negative_clamped);
  for (double alt : {0.0, 10.0, 45.0, 80.0}) EXPECT_EQ(u.relative_luminance(direction_from_horizontal(deg_to_rad(alt), 2.0)), 1.0);
  // Negative indicatrix around a high sun (bin 4, Z = 10°, Δ = 0.6, references/perez.md §4): clamped at 0
  // there (the sun itself is black), the zenith 10° away is positive.
  const PerezDistribution n4 = perez1993_distribution(4, deg_to_rad(10.0), 0.6);
  ASSERT_TRUE(n4.negative_clamped);
  ASSERT_FALSE(n4.degenerate);
  const RelativeSkyModel m4(n4, sun_deg(80.0, 0.0));
  EXPECT_EQ(m4.relative_luminance(m4.model_sun_direction()), 0.0);
  EXPECT_EQ(m4.relative_luminance({0.0, 0.0, 1.0}), 1.0);
}

TEST(PerezSkyModel, DistanceEntersDeltaWhenNoDayIsGiven) {
  // Day 0: E0 = (1 AU / r)²; the same sky at r = 0.983 AU (perihelion) and 1 AU differs in Δ by 1/r².
  const Sky a(perez_spec(300.0, 150.0), sun_deg(35.0, 150.0), 1.0);
  const Sky b(perez_spec(300.0, 150.0), sun_deg(35.0, 150.0), 0.983);
  EXPECT_NEAR(a.perez()->brightness / b.perez()->brightness, 1.0 / (0.983 * 0.983), 1e-12);
  // With a day of year, Spencer's E0 is used and the distance does not matter.
  const Sky c(perez_spec(300.0, 150.0, 11.0, 3), sun_deg(35.0, 150.0), 1.0);
  const Sky d(perez_spec(300.0, 150.0, 11.0, 3), sun_deg(35.0, 150.0), 0.983);
  EXPECT_EQ(c.perez()->brightness, d.perez()->brightness);
  EXPECT_EQ(c.perez()->eccentricity_factor, spencer_eccentricity_factor(3));
}

TEST(PerezSkyModel, UserLevelAndSunOverrideTheEfficacies) {
  SkySpec s = perez_spec(500.0, 100.0);
  s.zenith_model = ZenithLuminanceModel::FromDiffuseIlluminance;
  s.diffuse_horizontal_illuminance_lx = 12345.0;  // e.g. a measured Dv (EPW field 19)
  s.sun_model = SunIlluminanceModel::User;
  s.sun_normal_illuminance_lx = 54321.0;
  const Sky sky(s, sun_deg(45.0, 180.0));
  EXPECT_EQ(sky.horizontal_sky_illuminance_lx(), 12345.0);
  EXPECT_EQ(sky.sun_normal_illuminance_lx(), 54321.0);
}

TEST(PerezSkyModel, SkySeriesIntegratesEachSky) {
  const SkySpec s = perez_spec(500.0, 120.0, 8.0, 200);
  const SkySeries series(s);
  for (double alt : {3.0, 21.5, 47.0, 80.0}) {
    const Sky direct(s, sun_deg(alt, 200.0));
    const Sky via = series.at(sun_deg(alt, 200.0));
    EXPECT_EQ(via.diffuse_to_zenith_ratio_sr(), direct.diffuse_to_zenith_ratio_sr()) << alt;
    EXPECT_EQ(via.zenith_luminance_cd_m2(), direct.zenith_luminance_cd_m2());
    EXPECT_NEAR(series.diffuse_to_zenith_ratio_sr(deg_to_rad(alt)), direct.diffuse_to_zenith_ratio_sr(),
                1e-6 * direct.diffuse_to_zenith_ratio_sr());
  }
}

TEST(PerezSkyModel, ShProjectionReproducesDvWithBands) {
  // An overcast and a clear Perez hour: Dv from the projected sky and the horizon-clipped cosine transfer
  // converges to the sky's Dv as bands grow (the clear sky's circumsolar peak is not band-limited).
  for (const auto& [Ib, Id, alt] : {std::tuple{0.0, 90.0, 20.0}, std::tuple{800.0, 90.0, 40.0}}) {
    const Sky sky(perez_spec(Ib, Id), sun_deg(alt, 180.0));
    double previous_error = 1e9;
    for (int bands : {4, 8, 16}) {
      const SkyProjector projector(bands);
      std::vector<double> L(static_cast<std::size_t>(bands * bands)), T(L.size());
      projector.project(sky, L);
      horizon_clipped_cosine_transfer(bands, {0.0, 0.0, 1.0}, T);
      double E = 0.0;
      for (std::size_t i = 0; i < L.size(); ++i) E += kPi * L[i] * T[i];
      const double err = std::abs(E - sky.horizontal_sky_illuminance_lx()) / sky.horizontal_sky_illuminance_lx();
      EXPECT_LT(err, bands >= 16 ? 2e-3 : 0.05) << Ib << " bands " << bands;
      EXPECT_LE(err, previous_error * 1.5) << Ib << " bands " << bands;
      previous_error = err;
    }
  }
}
