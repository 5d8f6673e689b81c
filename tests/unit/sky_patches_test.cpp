// Unit tests of the sky patches (sky_patches.hpp): the Reinhart subdivision, its unshadowed coefficients
// against closed forms and an independent brute-force integral, and the patch-mean luminance against
// closed forms and the adaptive polar integral of the sky (spherical_integration.hpp).

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "../support/sky_test_models.hpp"

#include "daylight/error.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_patches.hpp"
#include "daylight/spherical_integration.hpp"

using namespace dl;

namespace {

constexpr double kSolidAngleTol_sr = 1e-12;
constexpr double kCoefficientTol = 1e-10;       // unshadowed coefficients vs closed forms (dimensionless)
constexpr double kBruteForceCoefficientTol = 2e-6;  // vs a 1200 × 1200 midpoint rule (its own error)
constexpr double kPatchMeanRel = 2e-5;           // default rule vs a converged rule, relative, every patch
constexpr double kSkyIntegralRel = 1e-6;         // Σ Ω L̄ vs the adaptive polar integral, relative
constexpr double kDvOverLzRel = 1e-6;            // Dv/Lz of the patch quadrature vs the adaptive integral, relative
constexpr double kOvercastRel = 1e-7;            // patch means of the CIE overcast sky vs closed form, relative

Sky make_test_sky(const sky_test::ModelCase& m, double altitude_deg, double azimuth_deg) {
  SkySpec spec;
  spec.model = m.kind;
  spec.cie_type = m.type == 0 ? 12 : m.type;
  spec.zenith_model = ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = 1000.0;
  spec.sun_model = SunIlluminanceModel::User;
  spec.sun_normal_illuminance_lx = 0.0;
  return Sky(spec, sky_test::sun_deg(altitude_deg, azimuth_deg));
}

double wrap_azimuth(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

}  // namespace

TEST(SkyPatches, CountsAndSolidAnglesOfTheReinhartSubdivisions) {
  // [Reinhart2001; Radiance genskyvec]: 144 MF² + 1 patches; Tregenza's 145 for MF 1.
  for (auto [mf, count] : {std::pair{1, 145}, {2, 577}, {4, 2305}, {6, 5185}}) {
    const SkyPatches p(mf);
    EXPECT_EQ(p.count(), count) << "MF " << mf;
    EXPECT_EQ(p.rows(), 7 * mf + 1);
    double omega = 0.0;
    for (const auto& q : p.patches()) omega += q.solid_angle_sr;
    EXPECT_NEAR(omega, kTwoPi, kSolidAngleTol_sr) << "MF " << mf;
  }
  EXPECT_THROW(SkyPatches(0), InvalidArgument);
  EXPECT_THROW(SkyPatches(SkyPatches::kMaxSubdivision + 1), InvalidArgument);
}

TEST(SkyPatches, TregenzaLayoutMatchesRadiance) {
  // Tregenza (MF 1) as Radiance numbers it (bin = index + 1): row 0 has 30 patches of 12°, patch 0 due north
  // at 6° altitude, patch 7 (bin 8) centred on 84° azimuth, row 1 starts at 30, the cap is the last patch.
  const SkyPatches p(1);
  EXPECT_NEAR(p.row_height_rad(), deg_to_rad(12.0), 1e-15);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(6.0), 0.0)), 0);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(6.0), deg_to_rad(84.0))), 7);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(6.0), deg_to_rad(354.0))), 0);  // patch 0 spans 354°…6°
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(6.0), deg_to_rad(347.0))), 29);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(18.0), 0.0)), 30);
  EXPECT_EQ(p.index({0.0, 0.0, 1.0}), 144);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(85.0), 1.0)), 144);
  EXPECT_EQ(p.index(direction_from_horizontal(deg_to_rad(83.0), 0.0)), 138);
  EXPECT_EQ(p.index({1.0, 0.0, 0.0}), 8);  // east on the horizon: 90° is the 7|8 boundary, the clockwise side wins
  EXPECT_EQ(p.index({0.0, 0.0, -0.1}), -1);
}

TEST(SkyPatches, EveryDirectionLiesInTheRangeOfItsPatch) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int mf : {1, 2, 4, 7}) {
    const SkyPatches p(mf);
    for (int k = 0; k < p.count(); ++k) EXPECT_EQ(p.index(p.centre(k)), k) << "MF " << mf << " patch " << k;
    for (int i = 0; i < 20000; ++i) {
      const double z = u(rng), a = kTwoPi * u(rng);
      const Vec3 d{std::sqrt(1.0 - z * z) * std::sin(a), std::sqrt(1.0 - z * z) * std::cos(a), z};
      const int k = p.index(d);
      ASSERT_GE(k, 0);
      EXPECT_EQ(p.index_za(z, a), k);
      EXPECT_EQ(p.index_za(z, a - 3.0 * kTwoPi), k);
      const auto& q = p.patch(k);
      EXPECT_GE(z, q.z0 - 1e-15);
      EXPECT_LE(z, q.z1 + 1e-15);
      if (k != p.count() - 1) {
        const double rel = wrap_azimuth(a - q.a0);
        EXPECT_LE(rel, q.a1 - q.a0 + 1e-12) << "MF " << mf << " patch " << k;
      }
    }
  }
}

TEST(SkyPatches, UnshadowedCoefficientsSumToTheConfigurationFactorOfTheSkyHemisphere) {
  // Σ_p U_p(n) = (1/π) ∫_{z>0} max(n·ω, 0) dω = (1 + n_z)/2 (the plane's view factor to the sky hemisphere).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int mf : {1, 4}) {
    const SkyPatches p(mf);
    std::vector<double> u(static_cast<std::size_t>(p.count()));
    std::vector<Vec3> normals{{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, glm::normalize(Vec3{1, 1, 1}),
                              glm::normalize(Vec3{0.3, -0.2, -0.9})};
    for (int i = 0; i < 20; ++i) normals.push_back(glm::normalize(Vec3{g(rng), g(rng), g(rng)}));
    for (const Vec3& n : normals) {
      p.unshadowed_coefficients(n, u);
      double sum = 0.0;
      for (double x : u) {
        EXPECT_GE(x, -1e-15);
        sum += x;
      }
      EXPECT_NEAR(sum, 0.5 * (1.0 + n.z), kCoefficientTol) << "MF " << mf << " n " << n.x << "," << n.y << "," << n.z;
    }
  }
}

TEST(SkyPatches, UnshadowedCoefficientsOfAnUpwardPlaneAreClosedForm) {
  // n = z: U_p = (1/π) ∫ z dz dA = (z1² − z0²)(a1 − a0) / (2π).
  const SkyPatches p(4);
  std::vector<double> u(static_cast<std::size_t>(p.count()));
  p.unshadowed_coefficients({0.0, 0.0, 1.0}, u);
  for (int k = 0; k < p.count(); ++k) {
    const auto& q = p.patch(k);
    EXPECT_NEAR(u[static_cast<std::size_t>(k)], (q.z1 * q.z1 - q.z0 * q.z0) * (q.a1 - q.a0) / kTwoPi, kCoefficientTol);
  }
}

TEST(SkyPatches, UnshadowedCoefficientsAgreeWithABruteForceIntegralWhereTheHorizonCutsThePatch) {
  // Independent check: a midpoint rule in (z, A) with 1200² cells, max(n·ω, 0) evaluated directly.
  const SkyPatches p(1);
  const Vec3 n = glm::normalize(Vec3{0.4, -0.7, 0.3});
  std::vector<double> u(static_cast<std::size_t>(p.count()));
  p.unshadowed_coefficients(n, u);
  int checked = 0;
  for (int k = 0; k < p.count(); k += 7) {
    const auto& q = p.patch(k);
    constexpr int kCells = 1200;
    double sum = 0.0;
    for (int i = 0; i < kCells; ++i)
      for (int j = 0; j < kCells; ++j) {
        const double z = q.z0 + (q.z1 - q.z0) * (i + 0.5) / kCells;
        const double a = q.a0 + (q.a1 - q.a0) * (j + 0.5) / kCells;
        const double r = std::sqrt(1.0 - z * z);
        sum += std::max(0.0, n.x * r * std::sin(a) + n.y * r * std::cos(a) + n.z * z);
      }
    sum *= (q.z1 - q.z0) * (q.a1 - q.a0) / (static_cast<double>(kCells) * kCells) / kPi;
    EXPECT_NEAR(u[static_cast<std::size_t>(k)], sum, kBruteForceCoefficientTol) << "patch " << k;
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST(SkyPatches, UniformAndOvercastPatchMeansAreExact) {
  const SkyPatches p(4);
  const SkyPatchProjector proj(p);
  std::vector<double> mean(static_cast<std::size_t>(p.count()));
  const Sky uniform = make_test_sky({SkyModelKind::Uniform, 0}, 40.0, 180.0);
  const auto ru = proj.project(uniform, mean);
  for (double m : mean) EXPECT_NEAR(m, 1000.0, 1e-9);
  EXPECT_NEAR(ru.patch_error_bound_lx, 0.0, 1e-9);
  // CIE overcast L = Lz (1 + 2 sin h)/3 = Lz (1 + 2z)/3 is linear in z: mean = Lz (1 + z0 + z1)/3 (the rule
  // in (h, A) integrates it to ~1e-8 relative).
  const Sky overcast = make_test_sky({SkyModelKind::CieOvercast, 0}, 40.0, 180.0);
  proj.project(overcast, mean);
  for (int k = 0; k < p.count() - 1; ++k) {
    const auto& q = p.patch(k);
    const double exact = 1000.0 * (1.0 + q.z0 + q.z1) / 3.0;
    EXPECT_NEAR(mean[static_cast<std::size_t>(k)], exact, kOvercastRel * exact) << k;
  }
  // The cap: mean of (1 + 2z)/3 over z ∈ [z0, 1] with dω = dz dA.
  const auto& cap = p.patch(p.count() - 1);
  EXPECT_NEAR(mean.back(), 1000.0 * (1.0 + cap.z0 + 1.0) / 3.0, kOvercastRel * 1000.0);
}

TEST(SkyPatches, PatchMeansIntegrateToTheSkyForEveryModelAndSun) {
  // Σ_p Ω_p L̄_p = ∫_{z ≥ 0} L dω, the right side by the adaptive polar integral about the sun.
  const SkyPatches p(4);
  const SkyPatchProjector proj(p);
  std::vector<double> mean(static_cast<std::size_t>(p.count()));
  const Vec3 up{0.0, 0.0, 1.0};
  for (const auto& m : sky_test::all_models())
    for (double alt : {0.0, 3.0, 15.0, 37.0, 60.0, 86.0, 90.0}) {
      const Sky sky = make_test_sky(m, alt, 157.0);
      proj.project(sky, mean);
      double sum = 0.0;
      for (int k = 0; k < p.count(); ++k) sum += p.patch(k).solid_angle_sr * mean[static_cast<std::size_t>(k)];
      PolarIntegrationOptions opt;
      opt.relative_tolerance = 1e-11;
      const auto ref = integrate_polar(sky.relative_model().model_sun_direction(), std::span<const Vec3>(&up, 1),
                                       [&](const Vec3& w) { return sky.extended_sky_luminance_cd_m2(w); }, opt);
      EXPECT_NEAR(sum / ref.value, 1.0, kSkyIntegralRel) << sky.model_name() << " h=" << alt;
    }
}

TEST(SkyPatches, HorizontalIntegralOfTheRelativeSkyIsItsDiffuseToZenithRatio) {
  // Result::horizontal_illuminance_lx of L/Lz (scale 1) = ∫ (L/Lz) cos Z dω = Dv/Lz, the reference the
  // adaptive integral at 1e-11 (diffuse_to_zenith_ratio_sr); the scaled form gives Lz × the same.
  const SkyPatches p(4);
  const SkyPatchProjector proj(p);
  std::vector<double> nodes(proj.node_count()), mean(static_cast<std::size_t>(p.count()));
  for (const auto& m : sky_test::all_models())
    for (double alt : {0.0, 3.0, 15.0, 37.0, 60.0, 86.0, 90.0}) {
      const Sky sky = make_test_sky(m, alt, 157.0);
      const RelativeSkyModel& model = sky.relative_model();
      proj.node_relative_luminance(model, nodes);
      const double ratio = proj.project_from_nodes(model, 1.0, nodes, mean).horizontal_illuminance_lx;
      const double ref = diffuse_to_zenith_ratio_sr(model, 1e-11);
      EXPECT_NEAR(ratio / ref, 1.0, kDvOverLzRel) << sky.model_name() << " h=" << alt;
      EXPECT_NEAR(proj.project(sky, mean).horizontal_illuminance_lx / (sky.zenith_luminance_cd_m2() * ref), 1.0,
                  kDvOverLzRel) << sky.model_name() << " h=" << alt;
    }
}

TEST(SkyPatches, PerezSkiesNormalisedByThePatchQuadratureMatchTheAdaptiveIntegral) {
  // SkyBasisProjector::make_sky: Dv/Lz from the fine patches instead of the adaptive integral. Perez skies of
  // every clearness bin (I_b, I_d pairs from overcast to very clear) at low to high suns; the sky keeps the
  // given Dv exactly and its Lz is Dv over that ratio.
  const SkyBasisProjector basis(SkyBasisSettings{});
  const std::pair<double, double> irradiance_W_m2[] = {{0.0, 80.0},    {20.0, 150.0}, {150.0, 200.0}, {300.0, 180.0},
                                                        {500.0, 150.0}, {700.0, 110.0}, {850.0, 70.0},  {900.0, 30.0}};
  std::set<int> bins;
  for (const auto& [Ib, Id] : irradiance_W_m2)
    for (double alt : {0.5, 2.0, 6.0, 15.0, 30.0, 50.0, 72.0}) {
      SkySpec spec;
      spec.model = SkyModelKind::Perez;
      spec.perez.direct_normal_irradiance_W_m2 = Ib;
      spec.perez.diffuse_horizontal_irradiance_W_m2 = Id;
      spec.perez.dew_point_c = 8.0;
      spec.perez.day_of_year = 172;
      spec.integration_tolerance = 1e-11;
      const auto sun = sky_test::sun_deg(alt, 203.0);
      const Sky reference(spec, sun);
      const auto made = basis.make_sky(spec, sun);
      bins.insert(reference.perez()->bin);
      EXPECT_NEAR(made.sky.diffuse_to_zenith_ratio_sr() / reference.diffuse_to_zenith_ratio_sr(), 1.0, kDvOverLzRel)
          << "I_b=" << Ib << " I_d=" << Id << " h=" << alt << " bin " << reference.perez()->bin;
      EXPECT_EQ(made.sky.horizontal_sky_illuminance_lx(), reference.horizontal_sky_illuminance_lx());
      EXPECT_NEAR(made.sky.zenith_luminance_cd_m2() / reference.zenith_luminance_cd_m2(), 1.0, kDvOverLzRel);
      // The coefficients are those of project() on the made sky.
      const SkyCoefficients c = basis.project(made.sky);
      ASSERT_EQ(c.basis, made.coefficients.basis);
      for (std::size_t k = 0; k < c.direct_patches_cd_m2.size(); ++k)
        EXPECT_NEAR(made.coefficients.direct_patches_cd_m2[k], c.direct_patches_cd_m2[k],
                    1e-12 * c.direct_patches_cd_m2[k]);
    }
  EXPECT_GE(bins.size(), 6u) << "the cases should span most clearness bins";
}

TEST(SkyPatches, DefaultPatchMeansMatchAConvergedRule) {
  for (int mf : {1, 4}) {
    const SkyPatches p(mf);
    const SkyPatchProjector proj(p);
    const SkyPatchProjector fine(p, 0.006, 6.0, 40);
    std::vector<double> a(static_cast<std::size_t>(p.count())), b(a.size());
    for (const auto& m : sky_test::all_models())
      for (double alt : {0.0, 4.0, 20.0, 75.0, 89.0}) {
        const Sky sky = make_test_sky(m, alt, 200.0);
        proj.project(sky, a);
        fine.project(sky, b);
        double worst = 0.0;
        std::size_t at = 0;
        for (std::size_t k = 0; k < a.size(); ++k)
          if (std::abs(a[k] / b[k] - 1.0) > worst) { worst = std::abs(a[k] / b[k] - 1.0); at = k; }
        EXPECT_LT(worst, kPatchMeanRel) << "MF " << mf << " " << sky.model_name() << " h=" << alt << " patch " << at
                                        << " at " << rad_to_deg(angle_between_rad(p.centre(static_cast<int>(at)), sky.relative_model().model_sun_direction())) << " deg from the sun, z0 " << p.patch(static_cast<int>(at)).z0;
      }
  }
}

TEST(SkyPatches, ErrorBoundsAreZeroWhereTheRepresentationIsExact) {
  const SkyPatches p(4);
  const SkyPatchProjector proj(p);
  const Sky overcast = make_test_sky({SkyModelKind::CieOvercast, 0}, 30.0, 180.0);
  const SkyProjector sh(3);
  std::vector<double> c(9);
  sh.project(overcast, c);
  EXPECT_LT(proj.sh_error_bound_lx(overcast, c), 1e-9);  // (1 + 2 cos Z)/3 is exact in 2 bands
  const Sky clear = make_test_sky({SkyModelKind::CieGeneral, 12}, 30.0, 180.0);
  sh.project(clear, c);
  std::vector<double> mean(static_cast<std::size_t>(p.count()));
  const double patch_bound = proj.project(clear, mean).patch_error_bound_lx;
  const double sh_bound = proj.sh_error_bound_lx(clear, c);
  EXPECT_GT(sh_bound, 0.05 * clear.horizontal_sky_illuminance_lx());  // 3-band SH of a clear sky is poor
  EXPECT_LT(patch_bound, 0.2 * sh_bound);
  // Stopped early (the decision "SH misses the target" needs no more): a lower bound past the stop.
  std::vector<double> nodes(proj.node_count());
  proj.node_luminance(clear, nodes);
  EXPECT_DOUBLE_EQ(proj.sh_error_bound_from_nodes(nodes, c), sh_bound);
  const double stop = 1e-4 * clear.horizontal_sky_illuminance_lx();
  const double partial = proj.sh_error_bound_from_nodes(nodes, c, stop);
  EXPECT_GT(partial, stop);
  EXPECT_LE(partial, sh_bound);
  EXPECT_LT(partial, 0.5 * sh_bound);  // it did stop early
  // The overcast sky never reaches a stop above its (zero) bound: the full scan, the exact value.
  std::vector<double> co(9);
  sh.project(overcast, co);
  proj.node_luminance(overcast, nodes);
  EXPECT_EQ(proj.sh_error_bound_from_nodes(nodes, co, 1e-4 * overcast.horizontal_sky_illuminance_lx()),
            proj.sh_error_bound_from_nodes(nodes, co));
}

TEST(SkyPatches, GroupsAreExactUnionsOfTheFinePatches) {
  // SkyPatches(4, 4): 145 groups of 4 × 4 MF-4 patches (the cap alone); SkyPatches(4, 2): 577 of 2 × 2.
  for (auto [group, count] : {std::pair{4, 145}, {2, 577}, {1, 2305}}) {
    const SkyPatches fine(4), groups(4, group);
    ASSERT_EQ(groups.count(), count);
    std::vector<double> omega(static_cast<std::size_t>(groups.count()), 0.0);
    std::vector<int> members(omega.size(), 0);
    for (int k = 0; k < fine.count(); ++k) {
      const int g = groups.index(fine.centre(k));
      ASSERT_GE(g, 0);
      const auto& f = fine.patch(k);
      const auto& q = groups.patch(g);
      EXPECT_GE(f.z0, q.z0 - 1e-15);
      EXPECT_LE(f.z1, q.z1 + 1e-15);
      if (k != fine.count() - 1) {
        EXPECT_GE(f.a0, q.a0 - 1e-12) << k;
        EXPECT_LE(f.a1, q.a1 + 1e-12) << k;
      }
      omega[static_cast<std::size_t>(g)] += f.solid_angle_sr;
      ++members[static_cast<std::size_t>(g)];
    }
    for (int g = 0; g < groups.count(); ++g) {
      EXPECT_NEAR(omega[static_cast<std::size_t>(g)], groups.patch(g).solid_angle_sr, kSolidAngleTol_sr) << g;
      EXPECT_EQ(members[static_cast<std::size_t>(g)], g == groups.count() - 1 ? 1 : group * group) << g;
    }
  }
  EXPECT_THROW(SkyPatches(4, 3), InvalidArgument);
}
