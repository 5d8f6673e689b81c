// Perez models (daylight/perez.hpp): the typed tables against their CSV copies in references/data/, the
// sky condition parameters, efficacies and 1993 coefficients against values computed by hand from the
// published formulas (Python, double precision, the CSV coefficients), and the documented clamps and
// guards at their boundaries.

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "apps/csv.hpp"
#include "daylight/conventions.hpp"
#include "daylight/error.hpp"
#include "daylight/perez.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"

using namespace dl;

namespace {

constexpr double kHandRel = 1e-12;          // the same formulas in double (Python vs C++), relative
constexpr double kSpencerVsEphemeris = 1.1e-3;  // Spencer 1971 vs (1 AU / r)² of SPA: max 0.98e-3 in 2023

const std::string kData = std::string(DAYLIGHT_REFERENCES_DIR) + "/data/";

double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

}  // namespace

TEST(PerezTables, EfficacyTablesMatchTheCsvCopy) {
  const auto t = apps::read_csv_file(kData + "perez1990_efficacy_coefficients.csv");
  ASSERT_EQ(t.rows.size(), 32u);
  const auto col = [&](const char* n) { return t.require_column(n, "perez1990_efficacy_coefficients.csv"); };
  int seen[4] = {0, 0, 0, 0};
  for (const auto& r : t.rows) {
    const std::string table = r[col("table")];
    const int bin = std::stoi(r[col("eps_bin")]);
    ASSERT_GE(bin, 1);
    ASSERT_LE(bin, 8);
    const std::array<PerezEfficacyRow, 8>* typed = nullptr;
    int k = 0;
    if (table == "global") typed = &kPerez1990GlobalEfficacy, k = 0;
    else if (table == "diffuse") typed = &kPerez1990DiffuseEfficacy, k = 1;
    else if (table == "direct") typed = &kPerez1990DirectEfficacy, k = 2;
    else if (table == "zenith") typed = &kPerez1990ZenithLuminance, k = 3;
    ASSERT_NE(typed, nullptr) << table;
    ++seen[k];
    const PerezEfficacyRow& e = (*typed)[static_cast<std::size_t>(bin - 1)];
    EXPECT_EQ(e.bin, bin);
    EXPECT_EQ(apps::parse_double(r[col("a")], "a"), e.a) << table << " " << bin;
    EXPECT_EQ(apps::parse_double(r[col("b")], "b"), e.b) << table << " " << bin;
    EXPECT_EQ(apps::parse_double(r[col("c")], "c"), e.c) << table << " " << bin;
    EXPECT_EQ(apps::parse_double(r[col("d")], "d"), e.d) << table << " " << bin;
    // The bin's ε range as written in the CSV matches the typed bin bounds.
    const std::string range = r[col("eps_range")];
    EXPECT_EQ(apps::parse_double(range.substr(0, range.find('-')), "lower"),
              kPerezClearnessBinLower[static_cast<std::size_t>(bin - 1)]);
  }
  for (int n : seen) EXPECT_EQ(n, 8);
}

TEST(PerezTables, DistributionTableMatchesTheCsvCopy) {
  const auto t = apps::read_csv_file(kData + "perez1993_coefficients.csv");
  ASSERT_EQ(t.rows.size(), 40u);
  const auto col = [&](const char* n) { return t.require_column(n, "perez1993_coefficients.csv"); };
  for (const auto& r : t.rows) {
    const int bin = std::stoi(r[col("eps_bin")]);
    const std::string p = r[col("param")];
    const Perez1993Row& row = kPerez1993Coefficients[static_cast<std::size_t>(bin - 1)];
    EXPECT_EQ(row.bin, bin);
    const std::array<double, 4>* x = p == "a" ? &row.a : p == "b" ? &row.b : p == "c" ? &row.c : p == "d" ? &row.d
                                   : p == "e" ? &row.e : nullptr;
    ASSERT_NE(x, nullptr) << p;
    const char* const names[4] = {"x1", "x2", "x3", "x4"};
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_EQ(apps::parse_double(r[col(names[i])], names[i]), (*x)[i]) << "bin " << bin << " " << p << " " << names[i];
  }
}

TEST(PerezClearness, BinsAreLowerInclusiveUpperExclusive) {
  EXPECT_EQ(perez_clearness_bin(0.5), 1);  // below the range (cannot happen for I_b ≥ 0): overcast
  EXPECT_EQ(perez_clearness_bin(1.0), 1);
  EXPECT_EQ(perez_clearness_bin(std::nextafter(1.065, 0.0)), 1);
  EXPECT_EQ(perez_clearness_bin(1.065), 2);
  EXPECT_EQ(perez_clearness_bin(1.23), 3);
  EXPECT_EQ(perez_clearness_bin(1.5), 4);
  EXPECT_EQ(perez_clearness_bin(1.95), 5);
  EXPECT_EQ(perez_clearness_bin(2.8), 6);
  EXPECT_EQ(perez_clearness_bin(4.5), 7);
  EXPECT_EQ(perez_clearness_bin(std::nextafter(6.2, 0.0)), 7);
  EXPECT_EQ(perez_clearness_bin(6.2), 8);
  EXPECT_EQ(perez_clearness_bin(1e6), 8);
  EXPECT_EQ(perez_clearness_bin(std::numeric_limits<double>::infinity()), 8);
  EXPECT_THROW(perez_clearness_bin(std::nan("")), InvalidArgument);
}

TEST(PerezParameters, HandComputedValues) {
  // Python (references/perez.md §1 formulas): Z = 50°, I_b = 600, I_d = 120 W/m², T_d = 11 °C, day 172.
  const double Z = deg_to_rad(50.0);
  EXPECT_LT(rel(kasten1966_air_mass(0.0), 0.9994939325912029), kHandRel);
  EXPECT_LT(rel(kasten1966_air_mass(deg_to_rad(60.0)), 1.9927643456208861), kHandRel);
  EXPECT_LT(rel(kasten1966_air_mass(kHalfPi), 36.510324500288725), kHandRel);
  EXPECT_EQ(kasten1966_air_mass(2.0), kasten1966_air_mass(kHalfPi));  // clamped, finite below the horizon
  EXPECT_EQ(kasten1966_air_mass(-0.1), kasten1966_air_mass(0.0));
  EXPECT_LT(rel(spencer_eccentricity_factor(1), 1.03505), kHandRel);
  EXPECT_LT(rel(spencer_eccentricity_factor(172), 0.967442787915536), kHandRel);
  EXPECT_LT(rel(spencer_eccentricity_factor(366), 1.03505), kHandRel);
  EXPECT_THROW(spencer_eccentricity_factor(0), InvalidArgument);
  EXPECT_THROW(spencer_eccentricity_factor(367), InvalidArgument);
  const double m = kasten1966_air_mass(Z);
  EXPECT_LT(rel(m, 1.5525524491732894), kHandRel);
  EXPECT_LT(rel(perez_clearness(600.0, 120.0, Z), 3.95539789119923), kHandRel);
  EXPECT_LT(rel(perez_brightness(120.0, m, spencer_eccentricity_factor(172)), 0.14087493243435786), kHandRel);
  const double W = perez_precipitable_water_cm(11.0);
  EXPECT_LT(rel(W, 2.003709073941175), kHandRel);
  const double D = 0.14087493243435786;
  EXPECT_LT(rel(perez1990_global_efficacy_lm_W(6, W, Z, D), 109.9155577028757), kHandRel);
  EXPECT_LT(rel(perez1990_diffuse_efficacy_lm_W(6, W, Z, D), 147.36085439022324), kHandRel);
  EXPECT_LT(rel(perez1990_direct_efficacy_lm_W(6, W, Z, D), 99.40922046765954), kHandRel);
  EXPECT_LT(rel(perez1990_zenith_luminance_ratio(6, Z, D), 25.838430920268536), kHandRel);
  EXPECT_THROW(perez1990_diffuse_efficacy_lm_W(0, W, Z, D), InvalidArgument);
  EXPECT_THROW(perez1990_direct_efficacy_lm_W(9, W, Z, D), InvalidArgument);
  // Direct efficacy is max(0, ·): the exp(5.73 Z − 5) term makes it negative for a sun on the horizon.
  EXPECT_EQ(perez1990_direct_efficacy_lm_W(1, 5.0, kHalfPi, 0.3), 0.0);
}

TEST(PerezParameters, SpencerAgreesWithTheEphemerisDistance) {
  // E0 = (1 AU / r)² from the solar position (NREL SPA) at noon UT of days through 2023.
  for (int doy = 1; doy <= 365; doy += 7) {
    const Instant t = Instant::from_jd_ut(julian_day(2023, 1, 1.5) + (doy - 1));
    const double r = solar_position(t, Location{0.0, 0.0, 0.0}).earth_sun_distance_au;
    EXPECT_NEAR(spencer_eccentricity_factor(doy), 1.0 / (r * r), kSpencerVsEphemeris) << doy;
  }
}

TEST(PerezDistribution, CoefficientsMatchHandValues) {
  struct Case {
    int bin;
    double Z_deg, Delta;
    double a, b, c, d, e;
  };
  // Python from the CSV: eq. 6, and eqs. 7–8 for bin 1; bin 3 with Δ = 0.1 is raised to 0.2 first.
  const Case cases[] = {
      {1, 30.0, 0.3, 0.9112603550985234, -0.40398139956646223, 1.5076709243645592, -0.8785284245823136,
       -0.045074668482671214},
      {3, 40.0, 0.1, -1.0943619518441405, -0.5840171123528267, 12.914611866775912, -3.518880039480087,
       0.10221146222065808},
      {6, 50.0, 0.14087493243435786, -1.0211559860101784, -0.30491327809350116, 13.049281099757257,
       -3.452478796481812, 0.26621360629881796},
      {8, 20.0, 0.15, -0.957214800879494, -0.16780208799999152, 21.983253389092027, -5.054687182917662,
       1.583660311526409},
  };
  for (const Case& k : cases) {
    const PerezDistribution p = perez1993_distribution(k.bin, deg_to_rad(k.Z_deg), k.Delta);
    EXPECT_EQ(p.bin, k.bin);
    EXPECT_LT(rel(p.a, k.a), kHandRel) << k.bin;
    EXPECT_LT(rel(p.b, k.b), kHandRel) << k.bin;
    EXPECT_LT(rel(p.c, k.c), kHandRel) << k.bin;
    EXPECT_LT(rel(p.d, k.d), kHandRel) << k.bin;
    EXPECT_LT(rel(p.e, k.e), kHandRel) << k.bin;
    EXPECT_FALSE(p.clamped()) << k.bin;
  }
  EXPECT_EQ(perez1993_distribution(3, 0.7, 0.1).brightness, kPerezDistributionMinBrightness);
  EXPECT_EQ(perez1993_distribution(6, 0.7, 0.1).brightness, 0.1);  // bins 6–8: no Δ ≥ 0.2 clamp
  EXPECT_EQ(perez1993_distribution(1, 0.7, 0.1).brightness, 0.1);
  EXPECT_EQ(perez1993_distribution(8, 0.7, 5.0).brightness, kPerezMaxBrightness);
  EXPECT_EQ(perez1993_distribution(8, 0.7, 0.0).brightness, kPerezMinBrightness);
  EXPECT_EQ(perez1993_distribution(8, 3.0, 0.1).sun_zenith_rad, kHalfPi);
  EXPECT_THROW(perez1993_distribution(0, 0.5, 0.1), InvalidArgument);
  EXPECT_THROW(perez1993_distribution(2, std::nan(""), 0.1), InvalidArgument);
}

TEST(PerezDistribution, GuardsFlagTheCornersOutsideTheData) {
  // Bin 8, bright clear sky (Δ = 0.5): b > 0, exp(b / cos ζ) not flat at the horizon.
  const PerezDistribution b_pos = perez1993_distribution(8, deg_to_rad(30.0), 0.5);
  EXPECT_GT(b_pos.b, 0.0);
  EXPECT_TRUE(b_pos.gradation_clamped);
  // Bin 4, sun near the zenith, Δ = 0.6: the indicatrix is negative around the sun (references/perez.md §4).
  const PerezDistribution dark_sun = perez1993_distribution(4, 0.0, 0.6);
  EXPECT_TRUE(dark_sun.negative_clamped);
  EXPECT_TRUE(dark_sun.degenerate);  // and the zenith is the sun: no positive zenith value
  // Bin 4 at Z = 20°: the zenith is away from the dark circumsolar region.
  EXPECT_FALSE(perez1993_distribution(4, deg_to_rad(20.0), 0.6).degenerate);
  // Bin 6, high sun, very dark (Δ = 0.01): the gradation is negative at the zenith.
  const PerezDistribution bin6 = perez1993_distribution(6, deg_to_rad(10.0), 0.01);
  EXPECT_TRUE(bin6.negative_clamped);
  EXPECT_TRUE(bin6.degenerate);
  // Bin 1 never needs a guard (scan in references/perez.md §4): Z 0…90°, Δ 0.01…0.6.
  for (int z = 0; z <= 90; z += 5)
    for (int k = 1; k <= 60; k += 3)
      EXPECT_FALSE(perez1993_distribution(1, deg_to_rad(z), 0.01 * k).clamped()) << z << " " << k;
}

TEST(PerezConditions, OneHourAsComputedByHand) {
  PerezInput in;
  in.direct_normal_irradiance_W_m2 = 600.0;
  in.diffuse_horizontal_irradiance_W_m2 = 120.0;
  in.dew_point_c = 11.0;
  in.day_of_year = 172;
  const PerezConditions c = perez_conditions(in, deg_to_rad(40.0), perez_eccentricity_factor(in, 1.0));
  EXPECT_LT(rel(c.eccentricity_factor, 0.967442787915536), kHandRel);
  EXPECT_LT(rel(c.clearness, 3.95539789119923), kHandRel);
  EXPECT_LT(rel(c.brightness, 0.14087493243435786), kHandRel);
  EXPECT_EQ(c.bin, 6);
  EXPECT_FALSE(c.dark);
  EXPECT_LT(rel(c.diffuse_horizontal_illuminance_lx, 147.36085439022324 * 120.0), 1e-11);
  EXPECT_LT(rel(c.direct_normal_illuminance_lx, 99.40922046765954 * 600.0), 1e-11);
  EXPECT_LT(rel(c.global_horizontal_illuminance_lx, 109.9155577028757 * (120.0 + 600.0 * std::cos(deg_to_rad(50.0)))),
            1e-11);
  EXPECT_LT(rel(c.zenith_luminance_cd_m2, 25.838430920268536 * 120.0), 1e-11);
  EXPECT_EQ(c.distribution.bin, 6);
  // Day 0: E0 from the distance.
  in.day_of_year = 0;
  EXPECT_DOUBLE_EQ(perez_eccentricity_factor(in, 1.01), 1.0 / (1.01 * 1.01));
  EXPECT_THROW(perez_eccentricity_factor(in, 1.2), InvalidArgument);
}

TEST(PerezConditions, DarkHoursZeroDiffuseAndSunBelowTheHorizon) {
  PerezInput in;
  const PerezConditions night = perez_conditions(in, deg_to_rad(-20.0), 1.0);
  EXPECT_TRUE(night.dark);
  EXPECT_EQ(night.sun_zenith_rad, kHalfPi);
  EXPECT_EQ(night.bin, 1);
  EXPECT_EQ(night.diffuse_horizontal_illuminance_lx, 0.0);
  EXPECT_EQ(night.direct_normal_illuminance_lx, 0.0);
  EXPECT_TRUE(std::isfinite(night.air_mass));
  // I_d = 0 with a sun: ε → its clamp (the limit I_d → 0⁺), Δ → its lower clamp.
  in.direct_normal_irradiance_W_m2 = 300.0;
  const PerezConditions no_diffuse = perez_conditions(in, deg_to_rad(30.0), 1.0);
  EXPECT_EQ(no_diffuse.clearness, kPerezMaxClearness);
  EXPECT_EQ(no_diffuse.bin, 8);
  EXPECT_EQ(no_diffuse.brightness, kPerezMinBrightness);
  EXPECT_EQ(no_diffuse.diffuse_horizontal_illuminance_lx, 0.0);
  EXPECT_GT(no_diffuse.direct_normal_illuminance_lx, 0.0);
  // Twilight with diffuse light: Z = 90°, everything finite.
  in.direct_normal_irradiance_W_m2 = 0.0;
  in.diffuse_horizontal_irradiance_W_m2 = 15.0;
  const PerezConditions dusk = perez_conditions(in, deg_to_rad(-2.0), 1.0);
  EXPECT_EQ(dusk.sun_zenith_rad, kHalfPi);
  EXPECT_EQ(dusk.bin, 1);  // ε = 1 exactly with I_b = 0
  EXPECT_GT(dusk.diffuse_horizontal_illuminance_lx, 0.0);
  EXPECT_TRUE(std::isfinite(dusk.brightness));
}

TEST(PerezConditions, EfficaciesStayPositiveOverTheClampedDomain) {
  for (int bin = 1; bin <= 8; ++bin)
    for (int z = 0; z <= 90; z += 3)
      for (int k = 1; k <= 60; k += 3)
        for (double Td : {-90.0, -20.0, 11.0, 40.0}) {
          const double W = perez_precipitable_water_cm(Td), Z = deg_to_rad(z), D = 0.01 * k;
          EXPECT_GT(perez1990_diffuse_efficacy_lm_W(bin, W, Z, D), 80.0);
          EXPECT_GT(perez1990_global_efficacy_lm_W(bin, W, Z, D), 80.0);
          EXPECT_GE(perez1990_direct_efficacy_lm_W(bin, W, Z, D), 0.0);
        }
}

TEST(PerezInput, ValidationNamesTheFieldAndRange) {
  PerezInput in;
  in.direct_normal_irradiance_W_m2 = -1.0;
  try {
    in.validate();
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "direct normal irradiance = -1 W/m2 is out of range [0, 1500] W/m2");
  }
  in = PerezInput{};
  in.diffuse_horizontal_irradiance_W_m2 = std::nan("");
  EXPECT_THROW(in.validate(), InvalidArgument);
  in = PerezInput{};
  in.dew_point_c = 99.9;  // the EPW missing-value code
  EXPECT_THROW(in.validate(), InvalidArgument);
  in = PerezInput{};
  in.day_of_year = 367;
  EXPECT_THROW(in.validate(), InvalidArgument);
  EXPECT_THROW(perez_conditions(PerezInput{}, std::nan(""), 1.0), InvalidArgument);
}
