// Unit tests of the relative sky models, zenith luminance, direct sun, the Sky value and its SH
// projection (sky_models.hpp, zenith_luminance.hpp, direct_sun.hpp, sky.hpp). Published and analytic
// reference values are in tests/validation/sky_published_test.cpp.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "../support/sky_test_models.hpp"

#include "daylight/direct_sun.hpp"
#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_models.hpp"
#include "daylight/zenith_luminance.hpp"

using namespace dl;

namespace {

constexpr double kRelTol = 1e-12;         // evaluation identities (dimensionless)
constexpr double kIlluminanceRel = 1e-9;  // adaptive integrals vs closed forms (relative)

using sky_test::ModelCase;
using sky_test::all_models;
using sky_test::sun_deg;

}  // namespace

TEST(SkyModels, ZenithIsOneForEveryModelAndSun) {
  for (const auto& m : all_models())
    for (double alt : {-10.0, -0.5, 0.0, 0.5, 5.0, 30.0, 60.0, 89.9, 90.0}) {
      RelativeSkyModel r(m.kind, m.type, sun_deg(alt, 123.0));
      EXPECT_NEAR(r.relative_luminance({0.0, 0.0, 1.0}), 1.0, kRelTol) << sky_model_name(m.kind, m.type) << " h=" << alt;
      EXPECT_NEAR(r.extended_relative_luminance(Vec3{0.0, 0.0, 1.0}), 1.0, kRelTol);
    }
}

TEST(SkyModels, HardCasesAreFiniteAndNonNegative) {
  // references/sky.md §5: horizon, χ = 0, sun at the zenith, sun at −0.5° and −10°.
  for (const auto& m : all_models())
    for (double alt : {-10.0, -0.5, 0.0, 0.5, 45.0, 90.0}) {
      RelativeSkyModel r(m.kind, m.type, sun_deg(alt, 200.0));
      const Vec3 s = r.model_sun_direction();
      std::vector<Vec3> dirs = {s, {1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, direction_from_horizontal(0.0, deg_to_rad(200.0)),
                                direction_from_horizontal(0.0, deg_to_rad(20.0)), {0.0, 0.0, 1.0},
                                Vec3{std::cos(kHalfPi), 0.0, std::sin(kHalfPi)},
                                Vec3{1.0, 0.0, static_cast<double>(std::cos(static_cast<float>(kHalfPi)))}};
      for (const auto& d0 : dirs) {
        const Vec3 d = glm::normalize(d0);
        const double v = r.relative_luminance(d);
        const double e = r.extended_relative_luminance(d);
        EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << sky_model_name(m.kind, m.type) << " h=" << alt << " v=" << v;
        EXPECT_TRUE(std::isfinite(e)) << sky_model_name(m.kind, m.type);
      }
      // Below the horizon: relative 0, extension finite.
      const Vec3 down = glm::normalize(Vec3{0.3, 0.2, -0.9});
      EXPECT_EQ(r.relative_luminance(down), 0.0);
      EXPECT_TRUE(std::isfinite(r.extended_relative_luminance(down)));
    }
}

TEST(SkyModels, HorizonIsTheGradationLimit) {
  // cos Z ≤ 0 → φ = 1 (the float value of cos(π/2) is −4.4e-8; the formula would give exp(+∞)).
  EXPECT_EQ(cie_gradation(0.0, 4.0, -0.7), 1.0);
  EXPECT_EQ(cie_gradation(-4.4e-8, -1.0, -0.15), 1.0);
  EXPECT_NEAR(cie_gradation(1e-3, -1.0, -0.15), 1.0, 1e-60);
  EXPECT_EQ(cie_gradation(0.5, 0.0, -1.0), 1.0);
}

TEST(SkyModels, ChiByAtan2IsAccurateNearTheSun) {
  const Vec3 s = glm::normalize(Vec3{0.3, 0.4, 0.8});
  const Vec3 axis = glm::normalize(glm::cross(s, Vec3{0.0, 0.0, 1.0}));
  const double delta = 1e-9;
  const Vec3 u = std::cos(delta) * s + std::sin(delta) * axis;
  // u carries its own rounding (~1e-17 per component), so 1e-15 absolute; acos(u·s) would give 0 or ~1e-8.
  EXPECT_NEAR(angle_between_rad(u, s), delta, 1e-15);
  EXPECT_EQ(angle_between_rad(s, s), 0.0);
  EXPECT_NEAR(angle_between_rad(s, -s), kPi, 1e-15);
}

TEST(SkyModels, ExtensionMirrorsTheGradationWithTrueChi) {
  for (const auto& m : all_models()) {
    RelativeSkyModel r(m.kind, m.type, sun_deg(35.0, 140.0));
    const Vec3 up = glm::normalize(Vec3{0.4, -0.3, 0.5});
    const Vec3 mirrored{up.x, up.y, -up.z};
    const Vec3 horizon = glm::normalize(Vec3{0.4, -0.3, 0.0});
    // Continuous at the horizon: extension == model on z = 0.
    EXPECT_NEAR(r.extended_relative_luminance(horizon), r.relative_luminance(horizon), kRelTol);
    if (r.extension() == SkyExtension::MirroredGradation) {
      // Same gradation value, indicatrix at the true χ of the mirrored direction.
      const CieSkyType* t = m.kind == SkyModelKind::CieGeneral ? &cie_sky_type(m.type) : nullptr;
      if (t != nullptr) {
        const double norm = r.relative_luminance(up) /
                            (cie_indicatrix(angle_between_rad(up, r.model_sun_direction()), t->c, t->d, t->e) *
                             cie_gradation(up.z, t->a, t->b));
        const double expect = norm * cie_indicatrix(angle_between_rad(mirrored, r.model_sun_direction()), t->c, t->d, t->e) *
                              cie_gradation(up.z, t->a, t->b);
        EXPECT_NEAR(r.extended_relative_luminance(mirrored), expect, kRelTol * expect);
      }
    } else if (r.extension() == SkyExtension::Polynomial) {
      EXPECT_NEAR(r.extended_relative_luminance(mirrored), (1.0 - 2.0 * up.z) / 3.0, kRelTol);
      EXPECT_NEAR(r.extended_relative_luminance(Vec3{0.0, 0.0, -1.0}), -1.0 / 3.0, kRelTol);
    } else if (r.extension() == SkyExtension::Constant) {
      EXPECT_EQ(r.extended_relative_luminance(mirrored), 1.0);
    }
  }
}

TEST(SkyModels, SymmetricAboutTheSolarVertical) {
  for (const auto& m : all_models()) {
    RelativeSkyModel r(m.kind, m.type, sun_deg(25.0, 90.0));  // sun due east: mirror y → −y
    const Vec3 a = glm::normalize(Vec3{0.2, 0.7, 0.4});
    EXPECT_NEAR(r.relative_luminance(a), r.relative_luminance({a.x, -a.y, a.z}), kRelTol * r.relative_luminance(a));
  }
}

TEST(SkyModels, NamesRoundTripAndBadNamesThrow) {
  for (const auto& m : all_models()) {
    SkyModelKind k{};
    int t = -1;
    parse_sky_model_name(sky_model_name(m.kind, m.type), k, t);
    EXPECT_EQ(k, m.kind);
    EXPECT_EQ(t, m.type);
  }
  SkyModelKind k{};
  int t = 0;
  for (const char* bad : {"cie:0", "cie:16", "cie:", "cie:1x", "clear", ""})
    EXPECT_THROW(parse_sky_model_name(bad, k, t), InvalidArgument) << bad;
  EXPECT_THROW(cie_sky_type(0), InvalidArgument);
  EXPECT_THROW(cie_sky_type(16), InvalidArgument);
  EXPECT_THROW(RelativeSkyModel(SkyModelKind::CieGeneral, 0, {0.5, 0.0}), InvalidArgument);
  EXPECT_THROW(RelativeSkyModel(SkyModelKind::Uniform, 0, {2.0, 0.0}), InvalidArgument);
  EXPECT_THROW(RelativeSkyModel(SkyModelKind::Uniform, 0, {std::nan(""), 0.0}), InvalidArgument);
}

TEST(SkyModels, SunPerPublishedMeaning) {
  for (int t : {1, 2, 3, 4, 5, 9}) EXPECT_FALSE(sky_model_has_sun(SkyModelKind::CieGeneral, t)) << t;
  for (int t : {6, 7, 8, 10, 11, 12, 13, 14, 15}) EXPECT_TRUE(sky_model_has_sun(SkyModelKind::CieGeneral, t)) << t;
  EXPECT_FALSE(sky_model_has_sun(SkyModelKind::CieOvercast, 0));
  EXPECT_FALSE(sky_model_has_sun(SkyModelKind::Uniform, 0));
  EXPECT_TRUE(sky_model_has_sun(SkyModelKind::CieClear, 0));
}

// ---- zenith luminance and direct sun ---------------------------------------------------------------
TEST(ZenithLuminance, FormulasAndGuards) {
  constexpr double kTol_cd_m2 = 1e-9;
  // Krochmann–Seidl: 8.6 sin h + 0.123 kcd/m².
  EXPECT_NEAR(krochmann_seidl_zenith_luminance_cd_m2(kHalfPi), 8723.0, kTol_cd_m2);
  EXPECT_NEAR(krochmann_seidl_zenith_luminance_cd_m2(0.0), 123.0, kTol_cd_m2);
  EXPECT_EQ(krochmann_seidl_zenith_luminance_cd_m2(deg_to_rad(-10.0)), 0.0);
  // Karayel: (1.376 T − 1.81) tan h + 0.38 kcd/m², clamped at 87°.
  EXPECT_NEAR(karayel_zenith_luminance_cd_m2(deg_to_rad(30.0), 2.45),
              1000.0 * ((1.376 * 2.45 - 1.81) * std::tan(deg_to_rad(30.0)) + 0.38), kTol_cd_m2);
  EXPECT_NEAR(karayel_zenith_luminance_cd_m2(kHalfPi, 2.45), karayel_zenith_luminance_cd_m2(deg_to_rad(87.0), 2.45),
              kTol_cd_m2);
  EXPECT_EQ(karayel_zenith_luminance_cd_m2(deg_to_rad(-20.0), 2.45), 0.0);
  EXPECT_THROW(karayel_zenith_luminance_cd_m2(0.5, 0.5), InvalidArgument);
  // Igawa: a ≤ 0 → 0, continuous as a → 0⁺, finite over the Kc range.
  EXPECT_EQ(igawa_zenith_luminance_cd_m2(0.0, 0.5), 0.0);
  EXPECT_EQ(igawa_zenith_luminance_cd_m2(-0.1, 0.5), 0.0);
  EXPECT_LT(igawa_zenith_luminance_cd_m2(1e-9, 0.5), 1e-6);
  for (double kc = 0.0; kc <= 1.2; kc += 0.05)
    for (double a = 0.01; a <= kHalfPi; a += 0.1) {
      const double L = igawa_zenith_luminance_cd_m2(a, kc);
      EXPECT_TRUE(std::isfinite(L) && L > 0.0) << a << " " << kc;
    }
  // exp(F) at Kc = 0: exp(1.17 ln a + 6.369).
  EXPECT_NEAR(igawa_zenith_luminance_cd_m2(0.5, 0.0), std::exp(1.17 * std::log(0.5) + 6.369), kTol_cd_m2);
  EXPECT_THROW(igawa_zenith_luminance_cd_m2(0.5, 1.3), InvalidArgument);
  EXPECT_THROW(igawa_zenith_luminance_cd_m2(0.5, -0.1), InvalidArgument);
}

TEST(DirectSun, AirMassExtinctionAndDisc) {
  // Kasten & Young 1989, eq. 3: m = 0.99971 at the zenith and 37.92 at Z = 90° (their table: 38.0868;
  // the fit is 0.44 % low there).
  EXPECT_NEAR(kasten_young_air_mass(kHalfPi), 1.0 / (1.0 + 0.50572 * std::pow(96.07995, -1.6364)), 1e-15);
  EXPECT_NEAR(kasten_young_air_mass(0.0), 1.0 / (0.50572 * std::pow(6.07995, -1.6364)), 1e-9);
  EXPECT_NEAR(kasten_young_air_mass(0.0), 38.0868, 0.2);
  EXPECT_EQ(direct_normal_illuminance_lx(0.0, 2.45), 0.0);
  EXPECT_EQ(direct_normal_illuminance_lx(-0.1, 2.45), 0.0);
  const double m = kasten_young_air_mass(kHalfPi);
  EXPECT_NEAR(direct_normal_illuminance_lx(kHalfPi, 2.0), 133800.0 * std::exp(-m * 2.0 / (9.9 + 0.043 * m)), 1e-9);
  EXPECT_NEAR(direct_normal_illuminance_lx(kHalfPi, 2.0, 0.98), direct_normal_illuminance_lx(kHalfPi, 2.0) / (0.98 * 0.98),
              1e-9);
  EXPECT_NEAR(rad_to_deg(sun_angular_radius_rad(1.0)), 0.26646, 1e-5);
  EXPECT_THROW(direct_normal_illuminance_lx(0.5, 0.5), InvalidArgument);
  EXPECT_THROW(sun_angular_radius_rad(2.0), InvalidArgument);
}

// ---- Sky -------------------------------------------------------------------------------------------
TEST(Sky, AbsoluteLevelsAndGround) {
  SkySpec spec;
  spec.model = SkyModelKind::CieGeneral;
  spec.cie_type = 12;
  spec.zenith_model = ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = 5000.0;
  spec.ground_reflectance = 0.3;
  const Sky sky(spec, sun_deg(40.0, 180.0));
  EXPECT_EQ(sky.zenith_luminance_cd_m2(), 5000.0);
  EXPECT_TRUE(sky.has_sun());
  EXPECT_GT(sky.sun_normal_illuminance_lx(), 50000.0);
  EXPECT_NEAR(sky.horizontal_sky_illuminance_lx(), 5000.0 * sky.diffuse_to_zenith_ratio_sr(), 1e-9);
  EXPECT_NEAR(sky.horizontal_sun_illuminance_lx(), sky.sun_normal_illuminance_lx() * std::sin(deg_to_rad(40.0)), 1e-9);
  const double Eh = sky.horizontal_sky_illuminance_lx() + sky.horizontal_sun_illuminance_lx();
  EXPECT_NEAR(sky.ground_luminance_cd_m2(), 0.3 * Eh / kPi, 1e-9);
  EXPECT_EQ(sky.luminance_cd_m2({0.0, 0.0, -1.0}), sky.ground_luminance_cd_m2());
  EXPECT_NEAR(sky.luminance_cd_m2({0.0, 0.0, 1.0}), 5000.0, 1e-9);
  const IlluminanceParts south = sky.vertical_illuminance(kPi);
  EXPECT_NEAR(south.ground_lx, sky.ground_luminance_cd_m2() * kPi / 2.0, 1e-9);
  EXPECT_NEAR(south.sun_lx, sky.sun_normal_illuminance_lx() * std::cos(deg_to_rad(40.0)), 1e-6);
  EXPECT_EQ(sky.vertical_illuminance(0.0).sun_lx, 0.0);  // north façade, sun in the south
  EXPECT_NEAR(sky.illuminance({0.0, 0.0, 1.0}).sky_lx, sky.horizontal_sky_illuminance_lx(), 1e-9);
  EXPECT_NEAR(sky.sun_disc_luminance_cd_m2() * sky.sun_solid_angle_sr(), sky.sun_normal_illuminance_lx(), 1e-6);
}

TEST(Sky, FromInstantAndPlaceUsesTheApparentSun) {
  const Instant t = Instant::from_civil(parse_iso8601("2024-06-21T12:00:00+02:00"));
  const Location paris = Location::from_degrees(48.85, 2.35, 35.0);
  SkySpec spec;
  const Sky a = make_sky(spec, t, paris);
  const SolarPosition pos = solar_position(t, paris);
  const Sky b(spec, pos.apparent(), pos.earth_sun_distance_au, pos.angular_radius_rad);
  EXPECT_EQ(a.sun().altitude_rad, pos.apparent_elevation_rad);
  EXPECT_EQ(a.zenith_luminance_cd_m2(), b.zenith_luminance_cd_m2());
  EXPECT_EQ(a.sun_normal_illuminance_lx(), b.sun_normal_illuminance_lx());
  EXPECT_EQ(a.sun_angular_radius_rad(), pos.angular_radius_rad);
  EXPECT_NEAR(a.earth_sun_distance_au(), 1.0163, 1e-3);  // near aphelion
}

TEST(Sky, ZenithFromDiffuseIlluminanceReproducesIt) {
  for (const auto& m : all_models()) {
    SkySpec spec;
    spec.model = m.kind;
    spec.cie_type = m.type == 0 ? 12 : m.type;
    spec.zenith_model = ZenithLuminanceModel::FromDiffuseIlluminance;
    spec.diffuse_horizontal_illuminance_lx = 20000.0;
    const Sky sky(spec, sun_deg(20.0, 100.0));
    EXPECT_NEAR(sky.horizontal_sky_illuminance_lx(), 20000.0, 20000.0 * 1e-14) << sky.model_name();
  }
}

TEST(Sky, TwilightAndNightAreDefined) {
  for (const auto& m : all_models())
    for (double alt : {-0.5, -10.0, -90.0}) {
      for (auto zm : {ZenithLuminanceModel::Automatic, ZenithLuminanceModel::Igawa, ZenithLuminanceModel::KrochmannSeidl,
                      ZenithLuminanceModel::Karayel}) {
        SkySpec spec;
        spec.model = m.kind;
        spec.cie_type = m.type == 0 ? 12 : m.type;
        spec.zenith_model = zm;
        spec.clear_sky_index = 0.7;
        const Sky sky(spec, sun_deg(alt, 250.0));
        EXPECT_FALSE(sky.has_sun());
        EXPECT_EQ(sky.sun_normal_illuminance_lx(), 0.0);
        EXPECT_TRUE(std::isfinite(sky.zenith_luminance_cd_m2()) && sky.zenith_luminance_cd_m2() >= 0.0);
        EXPECT_TRUE(std::isfinite(sky.ground_luminance_cd_m2()));
        EXPECT_TRUE(std::isfinite(sky.luminance_cd_m2(direction_from_horizontal(0.0, deg_to_rad(250.0)))));
        if (zm == ZenithLuminanceModel::Igawa) {
          EXPECT_EQ(sky.zenith_luminance_cd_m2(), 0.0);
        }
      }
    }
}

TEST(Sky, InvalidSpecsThrow) {
  SkySpec spec;
  spec.ground_reflectance = 1.5;
  EXPECT_THROW(Sky(spec, sun_deg(30, 0)), InvalidArgument);
  spec = SkySpec{};
  spec.model = SkyModelKind::CieOvercast;
  spec.sun_model = SunIlluminanceModel::User;
  spec.sun_normal_illuminance_lx = 50000.0;
  EXPECT_THROW(Sky(spec, sun_deg(30, 0)), InvalidArgument);
  spec = SkySpec{};
  spec.cie_type = 16;
  EXPECT_THROW(Sky(spec, sun_deg(30, 0)), InvalidArgument);
  spec = SkySpec{};
  EXPECT_THROW(Sky(spec, sun_deg(30, 0), 1.5), InvalidArgument);
  EXPECT_THROW(Sky(spec, sun_deg(30, 0), 1.0, 0.5), InvalidArgument);
  EXPECT_THROW(Sky(spec, sun_deg(95, 0)), InvalidArgument);
}

// ---- SH projection ---------------------------------------------------------------------------------
TEST(SkyProjection, WhiteFurnaceUniformSkyHasOnlyL00) {
  SkySpec spec;
  spec.model = SkyModelKind::Uniform;
  spec.zenith_model = ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = 1000.0;
  const Sky sky(spec, sun_deg(30, 0));
  const SkyProjector p(6);
  std::vector<double> c(36);
  p.project(sky, c);
  EXPECT_NEAR(c[0], 1000.0 * std::sqrt(4.0 * kPi), 1e-9);
  for (std::size_t i = 1; i < c.size(); ++i) EXPECT_NEAR(c[i], 0.0, 1e-10) << i;
}

TEST(SkyProjection, OvercastIsExactWithTwoBandsAndTheHorizonInTheTransfer) {
  // The polynomial extension (1 + 2 cos Z)/3 is band-limited (l ≤ 1): 2 bands (4 coefficients) with the
  // horizon-clipped transfer give Moon & Spencer's Eh = (7π/9) Lz and Ev = (π/6 + 4/9) Lz exactly.
  SkySpec spec;
  spec.model = SkyModelKind::CieOvercast;
  spec.zenith_model = ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = 1.0;
  const Sky sky(spec, sun_deg(30, 0));
  const SkyProjector p2(2);
  std::vector<double> c2(4);
  p2.project(sky, c2);
  std::vector<double> T(4);
  horizon_clipped_cosine_transfer(2, {0.0, 0.0, 1.0}, T);
  double E = 0.0;
  for (int i = 0; i < 4; ++i) E += kPi * c2[static_cast<std::size_t>(i)] * T[static_cast<std::size_t>(i)];
  EXPECT_NEAR(E, 7.0 * kPi / 9.0, 1e-12);
  horizon_clipped_cosine_transfer(2, {1.0, 0.0, 0.0}, T);
  E = 0.0;
  for (int i = 0; i < 4; ++i) E += kPi * c2[static_cast<std::size_t>(i)] * T[static_cast<std::size_t>(i)];
  EXPECT_NEAR(E, kPi / 6.0 + 4.0 / 9.0, 1e-12);
  // More bands add nothing: the coefficients of l ≥ 2 vanish.
  const SkyProjector p6(6);
  std::vector<double> c6(36);
  p6.project(sky, c6);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c6[static_cast<std::size_t>(i)], c2[static_cast<std::size_t>(i)], 1e-13);
  for (std::size_t i = 4; i < 36; ++i) EXPECT_NEAR(c6[i], 0.0, 1e-13) << i;
}

TEST(SkyProjection, RotationAboutZEqualsProjectionOfTheRotatedSky) {
  const int bands = 6, n_theta = 24, n_phi = 48;
  const SkyProjector p(bands, n_theta, n_phi);
  SkySpec spec;  // CIE 12, automatic zenith luminance
  const double step = kTwoPi / n_phi;
  for (double delta : {7.0 * step, 0.1234}) {
    const Sky a(spec, sun_deg(30.0, 100.0));
    const Sky b(spec, {deg_to_rad(30.0), deg_to_rad(100.0) + delta});
    std::vector<double> ca(36), cb(36), rot(36);
    p.project(a, ca);
    p.project(b, cb);
    // Azimuth grows clockwise; rotate_z's angle counter-clockwise: −delta.
    sh::rotate_z(ca, rot, bands, -delta);
    // A rotation by a multiple of the φ step permutes the nodes: exact. Otherwise the two projections
    // alias differently; the bound is the aliasing of this non-band-limited sky at 24 × 48 nodes.
    const double tol = delta == 7.0 * step ? 1e-9 * std::abs(ca[0]) : 2e-3 * std::abs(ca[0]);
    for (int i = 0; i < 36; ++i) EXPECT_NEAR(rot[static_cast<std::size_t>(i)], cb[static_cast<std::size_t>(i)], tol) << i;
  }
}

TEST(SkyProjection, HorizonTransferOfUpwardPlaneMatchesDirectIntegral) {
  // For every model, E_h from 16 bands of SH and the horizon transfer approaches the direct integral;
  // this guards the sign and normalisation conventions between Sky, SkyProjector and the transfer.
  std::vector<double> T(256), c(256);
  horizon_clipped_cosine_transfer(16, {0.0, 0.0, 1.0}, T);
  SkySpec spec;
  spec.cie_type = 3;
  const Sky sky(spec, sun_deg(40, 30));
  const SkyProjector p(16);
  p.project(sky, c);
  double E = 0.0;
  for (int i = 0; i < 256; ++i) E += kPi * c[static_cast<std::size_t>(i)] * T[static_cast<std::size_t>(i)];
  EXPECT_NEAR(E / sky.horizontal_sky_illuminance_lx(), 1.0, 1e-4);
}

// SkySeries: tabulated Dv/Lz against the Sky's own adaptive integral, for models with and without a
// sun, at altitudes between the table's nodes (worst case for the spline) and on both ends.
TEST(SkySeries, InterpolatedDiffuseRatioMatchesIntegration) {
  constexpr double kRelTol = 1e-6;
  for (const char* name : {"cie:1", "cie:7", "cie:12", "cie:15", "cie-clear", "intermediate", "cie-overcast"}) {
    SkySpec spec;
    parse_sky_model_name(name, spec.model, spec.cie_type);
    spec.zenith_model = ZenithLuminanceModel::User;
    spec.zenith_luminance_cd_m2 = 8000.0;
    const SkySeries series(spec);
    for (double h_deg : {-3.0, 0.0, 0.26, 3.7, 17.3, 44.9, 71.1, 89.8, 90.0}) {
      const HorizontalAngles sun{deg_to_rad(h_deg), deg_to_rad(123.0)};
      const Sky direct(spec, sun);
      const Sky fast = series.at(sun);
      EXPECT_NEAR(fast.diffuse_to_zenith_ratio_sr(), direct.diffuse_to_zenith_ratio_sr(),
                  kRelTol * direct.diffuse_to_zenith_ratio_sr()) << name << " h = " << h_deg;
      EXPECT_NEAR(fast.ground_luminance_cd_m2(), direct.ground_luminance_cd_m2(),
                  kRelTol * direct.ground_luminance_cd_m2() + 1e-9) << name << " h = " << h_deg;
      EXPECT_EQ(fast.sun_normal_illuminance_lx(), direct.sun_normal_illuminance_lx());
      const Vec3 d = direction_from_horizontal(deg_to_rad(20.0), deg_to_rad(200.0));
      EXPECT_EQ(fast.luminance_cd_m2(d), direct.luminance_cd_m2(d));
    }
  }
}

TEST(SkySeries, FromDiffuseIlluminanceKeepsDv) {
  SkySpec spec;
  spec.model = SkyModelKind::CieGeneral;
  spec.cie_type = 12;
  spec.zenith_model = ZenithLuminanceModel::FromDiffuseIlluminance;
  spec.diffuse_horizontal_illuminance_lx = 20000.0;
  const SkySeries series(spec);
  EXPECT_NEAR(series.at({deg_to_rad(33.3), 1.0}).horizontal_sky_illuminance_lx(), 20000.0, 1e-9);
  EXPECT_THROW(SkySeries(spec, 0.0), InvalidArgument);
}

TEST(SkyModels, SeparableModelsAreIndicatrixTimesGradation) {
  // RelativeSkyModel::separable(): L/Lz = F(u·s) Φ(u_z) above the horizon (every model but the intermediate).
  for (const auto& m : all_models())
    for (double alt : {0.0, 7.0, 33.0, 61.0, 90.0}) {
      RelativeSkyModel r(m.kind, m.type, sun_deg(alt, 211.0));
      if (m.kind == SkyModelKind::Intermediate) {
        EXPECT_FALSE(r.separable());
        continue;
      }
      ASSERT_TRUE(r.separable());
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j < 24; ++j) {
          const Vec3 u = direction_from_horizontal(deg_to_rad(90.0 * i / 40.0), kTwoPi * j / 24.0);
          const double direct = r.relative_luminance(u);
          const double product = r.indicatrix(glm::dot(u, r.model_sun_direction())) * r.gradation(u.z);
          EXPECT_NEAR(product, direct, kRelTol * std::max(1.0, direct)) << sky_model_name(m.kind, m.type);
        }
    }
}

// IndicatrixTable (the sky-patch projector's F without acos/exp per node) against
// RelativeSkyModel::indicatrix: every separable CIE model and Perez skies of every clearness bin over a
// range of sun zenith angles and brightnesses (their d reaches the table's design bound |d| ≈ 12 only in
// extreme bins), at cos χ spread over [−1, 1] including ±1, 0 and the neighbours of the table nodes.
TEST(IndicatrixTable, MatchesTheDirectIndicatrix) {
  std::vector<dl::RelativeSkyModel> models;
  for (int type = 1; type <= 15; ++type)
    for (double alt : {0.0, 5.0, 30.0, 60.0, 90.0})
      models.emplace_back(dl::SkyModelKind::CieGeneral, type, dl::HorizontalAngles{dl::deg_to_rad(alt), 1.0});
  models.emplace_back(dl::SkyModelKind::CieClear, 0, dl::HorizontalAngles{0.5, 1.0});
  models.emplace_back(dl::SkyModelKind::CieClearTurbid, 0, dl::HorizontalAngles{0.2, 1.0});
  models.emplace_back(dl::SkyModelKind::PartlyOvercast, 0, dl::HorizontalAngles{0.7, 1.0});
  models.emplace_back(dl::SkyModelKind::CieOvercast, 0, dl::HorizontalAngles{0.5, 1.0});
  models.emplace_back(dl::SkyModelKind::Uniform, 0, dl::HorizontalAngles{0.5, 1.0});
  for (int bin = 1; bin <= 8; ++bin)
    for (double zenith : {5.0, 40.0, 75.0, 89.0})
      for (double delta : {0.05, 0.2, 0.5})
        models.emplace_back(dl::perez1993_distribution(bin, dl::deg_to_rad(zenith), delta),
                            dl::HorizontalAngles{dl::deg_to_rad(90.0 - zenith), 2.0});
  std::vector<double> cs{-1.0, -0.5, 0.0, 0.5, 1.0, std::nextafter(1.0, 0.0), std::nextafter(-1.0, 0.0), 1e-300, -1e-300};
  for (int i = 0; i <= 4000; ++i) cs.push_back(std::cos(dl::kPi * i / 4000.0));
  for (int i = 0; i <= 512; ++i) {  // table nodes and their neighbours (s or c = i·√½/256)
    const double x = std::sqrt(0.5) * i / 256.0;
    for (double t : {1.0 - 2.0 * x * x, 2.0 * x * x - 1.0}) {
      cs.push_back(t);
      cs.push_back(std::nextafter(t, 2.0));
      cs.push_back(std::nextafter(t, -2.0));
    }
  }
  for (const auto& m : models) {
    if (!m.separable()) continue;
    const dl::IndicatrixTable table(m);
    double scale = 0.0;
    for (double c : cs) scale = std::max(scale, std::abs(m.indicatrix(c)));
    for (double c : cs) {
      const double want = m.indicatrix(c), got = table(c);
      ASSERT_TRUE(std::isfinite(got));
      ASSERT_NEAR(got, want, 1e-8 * scale) << static_cast<int>(m.kind()) << " type " << m.cie_type() << " cos χ " << c;
    }
  }
}
