// dl::Glazing (daylight/glazing.hpp): the angular transmittance of a thin pane, against closed forms written
// independently here (the Fresnel equations in their sine/tangent form, the plate's series of internal
// reflections summed term by term, Radiance's printed transmissivity formula, the CIE 171 polynomial).

#include <cmath>

#include <gtest/gtest.h>

#include "daylight/error.hpp"
#include "daylight/glazing.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kClosedFormTol = 1e-12;  // τ, dimensionless

// The pane as a series: Σ_k (1 − r)² a^(2k+1) r^(2k) for one polarisation [Born & Wolf 1999, §7.6].
double plate_series(double r, double a) {
  double sum = 0.0, term = (1.0 - r) * (1.0 - r) * a;
  for (int k = 0; k < 200; ++k, term *= r * r * a * a) sum += term;
  return sum;
}

// Independent Fresnel interfaces at incidence θ [rad]: r_s = sin²(θ−θt)/sin²(θ+θt), r_p = tan²(θ−θt)/tan²(θ+θt)
// [Born & Wolf 1999, eqs. 1.5.(21)], and the internal transmittance along the refracted path a^(1/cos θt) for
// the single-pass internal transmittance a at normal incidence.
struct Interfaces {
  double rs, rp, at;
};
Interfaces interfaces(double theta, double n, double a) {
  const double tt = std::asin(std::sin(theta) / n);
  return {std::pow(std::sin(theta - tt) / std::sin(theta + tt), 2), std::pow(std::tan(theta - tt) / std::tan(theta + tt), 2),
          std::pow(a, 1.0 / std::cos(tt))};
}

double pane(double theta, double n, double a) {
  const Interfaces f = interfaces(theta, n, a);
  return 0.5 * (plate_series(f.rs, f.at) + plate_series(f.rp, f.at));
}

// The reflected series r + Σ_k (1 − r)² r^(2k+1) a^(2k+2) for one polarisation [Born & Wolf 1999, §7.6].
double plate_reflection_series(double r, double a) {
  double sum = r, term = (1.0 - r) * (1.0 - r) * r * a * a;
  for (int k = 0; k < 200; ++k, term *= r * r * a * a) sum += term;
  return sum;
}

double pane_reflectance(double theta, double n, double a) {
  const Interfaces f = interfaces(theta, n, a);
  return 0.5 * (plate_reflection_series(f.rs, f.at) + plate_reflection_series(f.rp, f.at));
}

}  // namespace

TEST(Glazing, ReflectanceIsThePlatesReflectedSeries) {
  for (double tau_n : {0.88, 0.6}) {
    const dl::Glazing g{dl::GlazingModel::Fresnel, tau_n, 1.52};
    const double a = dl::fresnel_internal_transmittance(tau_n, 1.52);
    for (double deg : {10.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0})
      EXPECT_NEAR(g.reflectance(std::cos(deg * kPi / 180.0)), pane_reflectance(deg * kPi / 180.0, 1.52, a), 1e-12)
          << tau_n << " " << deg;
    // Normal incidence: r = ((n − 1)/(n + 1))², R = r + (1 − r)² r a² / (1 − r² a²).
    const double r = std::pow(0.52 / 2.52, 2);
    EXPECT_NEAR(g.reflectance(1.0), r + (1.0 - r) * (1.0 - r) * r * a * a / (1.0 - r * r * a * a), kClosedFormTol);
    EXPECT_EQ(g.reflectance(0.0), 1.0);
  }
  // Lossless pane: nothing is absorbed, R + τ = 1 at every angle.
  const dl::Glazing clear{dl::GlazingModel::Fresnel, dl::fresnel_max_transmittance(1.52), 1.52};
  for (double c : {1.0, 0.8, 0.5, 0.2, 0.05}) EXPECT_NEAR(clear.reflectance(c) + clear.transmittance(c), 1.0, 1e-12) << c;
  EXPECT_NEAR(clear.reflectance(1.0), 0.0816, 1e-4);
  // Tregenza–Sharples reflects as the Fresnel pane of its τ_n; a neutral filter not at all.
  const dl::Glazing ts{dl::GlazingModel::TregenzaSharples, 0.8788, 1.52};
  EXPECT_NEAR(ts.reflectance(0.7), (dl::Glazing{dl::GlazingModel::Fresnel, 0.8788, 1.52}).reflectance(0.7), 1e-15);
  EXPECT_EQ((dl::Glazing{dl::GlazingModel::Neutral, 0.5, 1.52}).reflectance(0.7), 0.0);
  for (double c : {-1.0, 2.0, std::nan("")}) {
    const double rr = (dl::Glazing{dl::GlazingModel::Fresnel, 0.88, 1.52}).reflectance(c);
    EXPECT_TRUE(std::isfinite(rr) && rr >= 0.0 && rr <= 1.0) << c;
  }
}

TEST(Glazing, FresnelPaneMatchesTheFresnelEquationsAndThePlateSeries) {
  for (double tau_n : {0.88, 0.6, 0.3}) {
    const dl::Glazing g{dl::GlazingModel::Fresnel, tau_n, 1.52};
    const double a = dl::fresnel_internal_transmittance(tau_n, 1.52);
    EXPECT_NEAR(g.transmittance(1.0), tau_n, kClosedFormTol);
    for (double deg : {10.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0})
      EXPECT_NEAR(g.transmittance(std::cos(deg * kPi / 180.0)), pane(deg * kPi / 180.0, 1.52, a), 1e-12) << tau_n << " " << deg;
    EXPECT_EQ(g.transmittance(0.0), 0.0);
  }
  // A lossless pane: (1 − r)/(1 + r) = 0.918 at n = 1.52.
  const double r = std::pow(0.52 / 2.52, 2);
  EXPECT_NEAR(dl::fresnel_max_transmittance(1.52), (1.0 - r) / (1.0 + r), kClosedFormTol);
  EXPECT_NEAR(dl::fresnel_internal_transmittance(dl::fresnel_max_transmittance(1.52), 1.52), 1.0, 1e-12);
}

TEST(Glazing, InternalTransmittanceIsRadiancesTransmissivity) {
  // Radiance reference manual, "glass": tn = (√(0.8402528435 + 0.0072522239 Tn²) − 0.9166530661)
  // / 0.0036261119 / Tn for n = 1.52 (its constants are (1 − r)⁴, 4r², (1 − r)², 2r², to 10 digits; their
  // rounding, amplified by the cancellation in the numerator at small Tn, limits the agreement to ~1e-6).
  for (double Tn : {0.88, 0.75, 0.4, 0.1}) {
    const double tn = (std::sqrt(0.8402528435 + 0.0072522239 * Tn * Tn) - 0.9166530661) / 0.0036261119 / Tn;
    EXPECT_NEAR(dl::fresnel_internal_transmittance(Tn, 1.52), tn, 2e-6 * tn) << Tn;
  }
}

TEST(Glazing, TregenzaSharplesIsTheCie171Polynomial) {
  auto P = [](double c) {
    return -0.028378 + 3.156075 * c - 3.058376 * std::pow(c, 2) - 1.428919 * std::pow(c, 3) + 4.014235 * std::pow(c, 4) -
           1.775827 * std::pow(c, 5);
  };
  const dl::Glazing g{dl::GlazingModel::TregenzaSharples, P(1.0), 1.52};
  EXPECT_NEAR(P(1.0), 0.87881, 1e-5);  // CIE 171: τ(0°) ≈ 0.8788
  for (double c : {1.0, 0.9, 0.7, 0.5, 0.3, 0.1, 0.02}) EXPECT_NEAR(g.transmittance(c), P(c), kClosedFormTol) << c;
  EXPECT_EQ(g.transmittance(0.005), 0.0);  // P < 0 below c ≈ 0.009: clamped
  const dl::Glazing half{dl::GlazingModel::TregenzaSharples, 0.5 * P(1.0), 1.52};
  EXPECT_NEAR(half.transmittance(0.6), 0.5 * P(0.6), kClosedFormTol);
}

TEST(Glazing, DiffuseTransmittanceIsTheCosineWeightedMean) {
  // 2∫τ(c)c dc by the midpoint rule on 200 000 intervals (independent of the library's Gauss rule).
  for (const dl::Glazing& g : {dl::Glazing{dl::GlazingModel::Fresnel, 0.88, 1.52},
                               dl::Glazing{dl::GlazingModel::TregenzaSharples, 0.87883, 1.52},
                               dl::Glazing{dl::GlazingModel::Neutral, 0.4, 1.52}}) {
    constexpr int kN = 200000;
    double sum = 0.0;
    for (int i = 0; i < kN; ++i) {
      const double c = (i + 0.5) / kN;
      sum += g.transmittance(c) * c / kN;
    }
    EXPECT_NEAR(g.diffuse_transmittance(), 2.0 * sum, 1e-7) << dl::to_string(g.model);
  }
  // Plausibility, not validation: clear glass passes ~0.9 of its τ_n to a uniform sky.
  const double ratio = (dl::Glazing{dl::GlazingModel::Fresnel, 0.88, 1.52}).diffuse_transmittance() / 0.88;
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 0.95);
}

TEST(Glazing, HardCasesAndBadValues) {
  const dl::Glazing g{dl::GlazingModel::Fresnel, 0.88, 1.52};
  for (double c : {-1.0, -0.0, 1e-300, 2.0, std::nan("")}) {
    const double t = g.transmittance(c);
    EXPECT_TRUE(std::isfinite(t) && t >= 0.0 && t <= 1.0) << c;
  }
  EXPECT_EQ((dl::Glazing{dl::GlazingModel::Neutral, 1.0, 1.52}).transmittance(0.01), 1.0);
  EXPECT_THROW((dl::Glazing{dl::GlazingModel::Fresnel, 0.95, 1.52}).validate(), dl::InvalidArgument);
  EXPECT_NO_THROW((dl::Glazing{dl::GlazingModel::Neutral, 0.0, 1.52}).validate());  // a black pane
  EXPECT_EQ((dl::Glazing{dl::GlazingModel::Neutral, 0.0, 1.52}).diffuse_transmittance(), 0.0);
  EXPECT_THROW((dl::Glazing{dl::GlazingModel::Neutral, -0.01, 1.52}).validate(), dl::InvalidArgument);
  EXPECT_THROW((dl::Glazing{dl::GlazingModel::Fresnel, 0.0, 1.52}).validate(), dl::InvalidArgument);
  EXPECT_THROW((dl::Glazing{dl::GlazingModel::Neutral, 1.2, 1.52}).validate(), dl::InvalidArgument);
  EXPECT_THROW((dl::Glazing{dl::GlazingModel::Fresnel, 0.5, 0.9}).validate(), dl::InvalidArgument);
  EXPECT_NO_THROW((dl::Glazing{dl::GlazingModel::Neutral, 1.0, 1.52}).validate());
  EXPECT_THROW(dl::parse_glazing_model("clear"), dl::InvalidArgument);
  EXPECT_EQ(dl::parse_glazing_model("tregenza-sharples"), dl::GlazingModel::TregenzaSharples);
}
