// The Perez all-weather sky as a dl::Sky (sky.hpp, SkyModelKind::Perez) against an independent
// computation of the published formulas [Perez1990, eqs. 1–3, 7–8; Perez1993, eqs. 1, 6–8]: the
// coefficients are read here from references/data/perez1993_coefficients.csv and
// perez1990_efficacy_coefficients.csv (not from the library's typed tables), ε, Δ, W, the bin, the
// efficacies and lv(ζ, γ) are recomputed in this file, and the sky's unobstructed diffuse horizontal
// illuminance is checked against a brute-force integral of its luminance.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/csv.hpp"
#include "daylight/conventions.hpp"
#include "daylight/perez.hpp"
#include "daylight/sky.hpp"

using namespace dl;

namespace {

constexpr double kFormulaRel = 1e-12;       // the same formula evaluated twice in double, relative
constexpr double kBruteForceDvRel = 2e-5;   // 1500 × 3000 midpoint grid vs the adaptive Dv/Lz integral

// ---- An independent implementation of the formulas, from the CSV tables -------------------------
struct Tables {
  std::map<int, std::map<char, std::vector<double>>> x;    // bin → param → x1…x4
  std::map<std::string, std::map<int, std::vector<double>>> eff;  // table → bin → a…d
};

const Tables& tables() {
  static const Tables t = [] {
    Tables r;
    const std::string dir = std::string(DAYLIGHT_REFERENCES_DIR) + "/data/";
    const auto d = apps::read_csv_file(dir + "perez1993_coefficients.csv");
    for (const auto& row : d.rows) {
      auto& v = r.x[std::stoi(row[0])][row[2][0]];
      for (int i = 3; i < 7; ++i) v.push_back(apps::parse_double(row[static_cast<std::size_t>(i)], "x"));
    }
    const auto e = apps::read_csv_file(dir + "perez1990_efficacy_coefficients.csv");
    for (const auto& row : e.rows) {
      auto& v = r.eff[row[0]][std::stoi(row[1])];
      for (int i = 3; i < 7; ++i) v.push_back(apps::parse_double(row[static_cast<std::size_t>(i)], "k"));
    }
    return r;
  }();
  return t;
}

struct Hand {
  int bin;
  double Z, Delta, W, Kd, Kb;
  double a, b, c, d, e;
  double lv(double zeta, double gamma) const {
    return (1.0 + a * std::exp(b / std::cos(zeta))) * (1.0 + c * std::exp(d * gamma) + e * std::cos(gamma) * std::cos(gamma));
  }
};

// Radiance gendaymtx.c conventions (references/perez.md §3), Spencer's E0 for day `doy`.
Hand by_hand(double Ib, double Id, double Td, int doy, double altitude_rad) {
  Hand h{};
  h.Z = std::min(kHalfPi, std::max(0.0, kHalfPi - altitude_rad));
  const double Zd = h.Z * 180.0 / kPi;
  const double m = 1.0 / (std::cos(h.Z) + 0.15 * std::pow(93.885 - Zd, -1.253));
  const double G = 2.0 * kPi * (doy - 1) / 365.0;
  const double E0 = 1.00011 + 0.034221 * std::cos(G) + 0.00128 * std::sin(G) + 0.000719 * std::cos(2 * G) +
                    0.000077 * std::sin(2 * G);
  const double k = 1.041 * h.Z * h.Z * h.Z;
  const double eps = std::min(11.9, std::max(1.0, ((Id + Ib) / Id + k) / (1.0 + k)));
  h.Delta = std::min(0.6, std::max(0.01, Id * m / (1367.0 * E0)));
  const double bounds[] = {1.065, 1.23, 1.5, 1.95, 2.8, 4.5, 6.2};
  h.bin = 1;
  for (double bnd : bounds) h.bin += eps >= bnd ? 1 : 0;
  h.W = std::exp(0.07 * Td - 0.075);
  const auto& kd = tables().eff.at("diffuse").at(h.bin);
  const auto& kb = tables().eff.at("direct").at(h.bin);
  h.Kd = kd[0] + kd[1] * h.W + kd[2] * std::cos(h.Z) + kd[3] * std::log(h.Delta);
  h.Kb = std::max(0.0, kb[0] + kb[1] * h.W + kb[2] * std::exp(5.73 * h.Z - 5.0) + kb[3] * h.Delta);
  const double D = (h.bin >= 2 && h.bin <= 5) ? std::max(h.Delta, 0.2) : h.Delta;
  const auto& x = tables().x.at(h.bin);
  auto lin = [&](char p) { const auto& v = x.at(p); return v[0] + v[1] * h.Z + D * (v[2] + v[3] * h.Z); };
  h.a = lin('a'); h.b = lin('b'); h.c = lin('c'); h.d = lin('d'); h.e = lin('e');
  if (h.bin == 1) {
    const auto& c = x.at('c');
    const auto& d = x.at('d');
    h.c = std::exp(std::pow(D * (c[0] + c[1] * h.Z), c[2])) - c[3];
    h.d = -std::exp(D * (d[0] + d[1] * h.Z)) + d[2] + D * d[3];
  }
  return h;
}

SkySpec perez_spec(double Ib, double Id, double Td, int doy) {
  SkySpec s;
  s.model = SkyModelKind::Perez;
  s.perez.direct_normal_irradiance_W_m2 = Ib;
  s.perez.diffuse_horizontal_irradiance_W_m2 = Id;
  s.perez.dew_point_c = Td;
  s.perez.day_of_year = doy;
  return s;
}

struct HourCase {
  double Ib, Id, Td;
  int doy;
  double alt_deg, az_deg;
};

// One hour in each of several bins (overcast, intermediate, clear), high and low suns.
const HourCase kHours[] = {
    {0.0, 80.0, 2.0, 15, 18.0, 170.0},     // overcast, ε = 1 → bin 1
    {60.0, 180.0, 8.0, 100, 35.0, 200.0},  // bin 2
    {250.0, 200.0, 12.0, 130, 45.0, 120.0},
    {600.0, 120.0, 11.0, 172, 40.0, 180.0},  // bin 6
    {850.0, 90.0, 15.0, 200, 62.0, 230.0},   // bin 7
    {880.0, 70.0, 5.0, 250, 25.0, 250.0},    // bin 8
};

}  // namespace

TEST(PerezSky, LevelAndSunAreThePerez1990Illuminances) {
  for (const HourCase& hc : kHours) {
    const Hand h = by_hand(hc.Ib, hc.Id, hc.Td, hc.doy, deg_to_rad(hc.alt_deg));
    const Sky sky(perez_spec(hc.Ib, hc.Id, hc.Td, hc.doy), {deg_to_rad(hc.alt_deg), deg_to_rad(hc.az_deg)});
    ASSERT_NE(sky.perez(), nullptr);
    EXPECT_EQ(sky.perez()->bin, h.bin) << hc.Ib << " " << hc.Id;
    // Dv is the Perez diffuse illuminance exactly (not to rounding of Lz·(Dv/Lz)).
    EXPECT_EQ(sky.horizontal_sky_illuminance_lx(), sky.perez()->diffuse_horizontal_illuminance_lx);
    EXPECT_NEAR(sky.horizontal_sky_illuminance_lx(), h.Kd * hc.Id, kFormulaRel * h.Kd * hc.Id) << h.bin;
    EXPECT_NEAR(sky.sun_normal_illuminance_lx(), h.Kb * hc.Ib, kFormulaRel * h.Kb * hc.Ib + 1e-12) << h.bin;
    EXPECT_EQ(sky.has_sun(), hc.Ib > 0.0);
    EXPECT_NEAR(sky.zenith_luminance_cd_m2() * sky.diffuse_to_zenith_ratio_sr(), sky.horizontal_sky_illuminance_lx(),
                1e-12 * sky.horizontal_sky_illuminance_lx());
  }
}

TEST(PerezSky, RelativeDistributionMatchesTheFormulaByHand) {
  for (const HourCase& hc : kHours) {
    const double alt = deg_to_rad(hc.alt_deg), az = deg_to_rad(hc.az_deg);
    const Hand h = by_hand(hc.Ib, hc.Id, hc.Td, hc.doy, alt);
    ASSERT_LT(h.b, 0.0);  // these hours are inside the data: no guard acts
    const Sky sky(perez_spec(hc.Ib, hc.Id, hc.Td, hc.doy), {alt, az});
    EXPECT_FALSE(sky.relative_model().perez_distribution()->clamped());
    const Vec3 s = direction_from_horizontal(alt, az);
    const double zenith = h.lv(0.0, h.Z);
    // Zenith, near the sun, antisolar, low in the sky, and two arbitrary directions.
    const std::pair<double, double> dirs[] = {{90.0, 0.0},          {hc.alt_deg + 3.0, hc.az_deg + 2.0},
                                              {20.0, hc.az_deg + 180.0}, {2.0, hc.az_deg + 90.0},
                                              {55.0, 10.0},         {33.0, 300.0}};
    for (const auto& [alt_deg, az_deg] : dirs) {
      const Vec3 u = direction_from_horizontal(deg_to_rad(alt_deg), deg_to_rad(az_deg));
      const double zeta = kHalfPi - deg_to_rad(alt_deg);
      const double gamma = std::acos(std::clamp(glm::dot(u, s), -1.0, 1.0));
      const double want = h.lv(zeta, gamma) / zenith;
      EXPECT_NEAR(sky.relative_luminance(u), want, 1e-9 * want) << "bin " << h.bin << " at " << alt_deg << "/" << az_deg;
      EXPECT_NEAR(sky.luminance_cd_m2(u), sky.zenith_luminance_cd_m2() * want, 1e-9 * sky.zenith_luminance_cd_m2() * want);
    }
  }
}

TEST(PerezSky, DiffuseIlluminanceAgreesWithABruteForceIntegral) {
  // Dv = ∫ L cos ζ dω over the upper hemisphere, midpoint rule in (ζ, φ); independent of the adaptive
  // integrator that gave Dv/Lz.
  for (const HourCase& hc : {kHours[0], kHours[3], kHours[5]}) {
    const Sky sky(perez_spec(hc.Ib, hc.Id, hc.Td, hc.doy), {deg_to_rad(hc.alt_deg), deg_to_rad(hc.az_deg)});
    const int nz = 1500, np = 3000;
    double sum = 0.0;
    for (int i = 0; i < nz; ++i) {
      const double zeta = kHalfPi * (i + 0.5) / nz;
      double ring = 0.0;
      for (int j = 0; j < np; ++j)
        ring += sky.luminance_cd_m2(direction_from_spherical(zeta, kTwoPi * (j + 0.5) / np));
      sum += ring * std::cos(zeta) * std::sin(zeta);
    }
    const double Dv = sum * (kHalfPi / nz) * (kTwoPi / np);
    EXPECT_NEAR(Dv, sky.horizontal_sky_illuminance_lx(), kBruteForceDvRel * Dv) << "DHI " << hc.Id;
  }
}

TEST(PerezSky, ExtensionBelowTheHorizonIsContinuousAndMirrored) {
  const HourCase hc = kHours[4];
  const Sky sky(perez_spec(hc.Ib, hc.Id, hc.Td, hc.doy), {deg_to_rad(hc.alt_deg), deg_to_rad(hc.az_deg)});
  const RelativeSkyModel& m = sky.relative_model();
  EXPECT_EQ(m.extension(), SkyExtension::MirroredGradation);
  for (double az = 0.0; az < 360.0; az += 15.0) {
    const Vec3 up = direction_from_horizontal(1e-7, deg_to_rad(az));
    const Vec3 down = direction_from_horizontal(-1e-7, deg_to_rad(az));
    const Vec3 on = direction_from_horizontal(0.0, deg_to_rad(az));
    EXPECT_NEAR(m.extended_relative_luminance(up), m.extended_relative_luminance(down), 1e-6);
    EXPECT_NEAR(m.extended_relative_luminance(on), m.relative_luminance(up), 1e-6);
    // Below: the gradation mirrored (|cos ζ|) with the true γ.
    const Vec3 low = direction_from_horizontal(deg_to_rad(-30.0), deg_to_rad(az));
    const Vec3 mirrored = direction_from_horizontal(deg_to_rad(30.0), deg_to_rad(az));
    const PerezDistribution& p = *m.perez_distribution();
    const double gamma_low = angle_between_rad(low, m.model_sun_direction());
    const double gamma_up = angle_between_rad(mirrored, m.model_sun_direction());
    auto f = [&](double g) { return 1.0 + p.c * std::exp(p.d * g) + p.e * std::cos(g) * std::cos(g); };
    EXPECT_NEAR(m.extended_relative_luminance(low) / m.relative_luminance(mirrored), f(gamma_low) / f(gamma_up), 1e-9);
    EXPECT_GE(m.extended_relative_luminance(low), 0.0);
    EXPECT_EQ(m.relative_luminance(low), 0.0);
  }
}
