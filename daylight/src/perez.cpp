// The Perez models (see perez.hpp; facts and sources in references/perez.md).

#include "daylight/perez.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "daylight/conventions.hpp"
#include "daylight/error.hpp"

namespace dl {

namespace {

void require_bin(int bin) {
  if (bin < 1 || bin > 8)
    throw InvalidArgument("Perez clearness bin = " + std::to_string(bin) + " is out of range [1, 8]");
}

const PerezEfficacyRow& row(const std::array<PerezEfficacyRow, 8>& table, int bin) {
  require_bin(bin);
  return table[static_cast<std::size_t>(bin - 1)];
}

// x1 + x2·Z + Δ·(x3 + x4·Z) [Perez1993, eq. 6].
double linear(const std::array<double, 4>& x, double Z, double Delta) {
  return x[0] + x[1] * Z + Delta * (x[2] + x[3] * Z);
}

// Indicatrix 1 + c·exp(dγ) + e·cos²γ [Perez1993, eq. 1].
double indicatrix(double c, double d, double e, double gamma) {
  const double cg = std::cos(gamma);
  return 1.0 + c * std::exp(d * gamma) + e * cg * cg;
}

}  // namespace

int perez_clearness_bin(double clearness) {
  if (std::isnan(clearness)) throw InvalidArgument("Perez clearness = nan must be a number");
  int bin = 1;
  for (std::size_t i = 1; i < kPerezClearnessBinLower.size(); ++i)
    if (clearness >= kPerezClearnessBinLower[i]) bin = static_cast<int>(i) + 1;
  return bin;
}

double kasten1966_air_mass(double sun_zenith_rad) {
  require_finite("sun zenith (rad)", sun_zenith_rad);
  // [Kasten1966] via Radiance gendaymtx.c CalcAirMass; Z° ≤ 90 keeps the base 93.885 − Z° ≥ 3.885.
  const double Z = std::clamp(sun_zenith_rad, 0.0, kHalfPi);
  return 1.0 / (std::cos(Z) + 0.15 * std::pow(93.885 - rad_to_deg(Z), -1.253));
}

double spencer_eccentricity_factor(int day_of_year) {
  if (day_of_year < 1 || day_of_year > 366)
    throw InvalidArgument("day of year = " + std::to_string(day_of_year) + " is out of range [1, 366]");
  // [Spencer1971] as Radiance gendaymtx.c CalcEccentricity.
  const double G = kTwoPi * (day_of_year - 1) / 365.0;
  return 1.00011 + 0.034221 * std::cos(G) + 0.00128 * std::sin(G) + 0.000719 * std::cos(2.0 * G) +
         0.000077 * std::sin(2.0 * G);
}

double perez_clearness(double I_b, double I_d, double Z) {
  // [Perez1990, eq. 1].
  const double k = kPerezKappa * Z * Z * Z;
  return ((I_d + I_b) / I_d + k) / (1.0 + k);
}

double perez_brightness(double I_d, double air_mass, double E0) {
  // [Perez1990, eq. 2].
  return I_d * air_mass / (kPerezSolarConstant_W_m2 * E0);
}

double perez_precipitable_water_cm(double dew_point_c) {
  // [Perez1990, eq. 3] as Radiance gendaymtx.c CalcPrecipWater.
  return std::exp(0.07 * dew_point_c - 0.075);
}

double perez1990_global_efficacy_lm_W(int bin, double W, double Z, double Delta) {
  const auto& k = row(kPerez1990GlobalEfficacy, bin);
  return k.a + k.b * W + k.c * std::cos(Z) + k.d * std::log(Delta);  // [Perez1990, eq. 6]
}

double perez1990_diffuse_efficacy_lm_W(int bin, double W, double Z, double Delta) {
  const auto& k = row(kPerez1990DiffuseEfficacy, bin);
  return k.a + k.b * W + k.c * std::cos(Z) + k.d * std::log(Delta);  // [Perez1990, eq. 7]
}

double perez1990_direct_efficacy_lm_W(int bin, double W, double Z, double Delta) {
  const auto& k = row(kPerez1990DirectEfficacy, bin);
  // [Perez1990, eq. 8]; max(0, ·) as Radiance gendaymtx.c CalcDirectIllumRatio.
  return std::max(0.0, k.a + k.b * W + k.c * std::exp(5.73 * Z - 5.0) + k.d * Delta);
}

double perez1990_zenith_luminance_ratio(int bin, double Z, double Delta) {
  const auto& k = row(kPerez1990ZenithLuminance, bin);
  return std::max(0.0, k.a + k.b * std::cos(Z) + k.c * std::exp(-3.0 * Z) + k.d * Delta);  // [Perez1990, eq. 10]
}

PerezDistribution perez1993_distribution(int bin, double sun_zenith_rad, double brightness) {
  require_bin(bin);
  require_finite("sun zenith (rad)", sun_zenith_rad);
  require_finite("Perez brightness", brightness);
  PerezDistribution p;
  p.bin = bin;
  p.sun_zenith_rad = std::clamp(sun_zenith_rad, 0.0, kHalfPi);
  double Delta = std::clamp(brightness, kPerezMinBrightness, kPerezMaxBrightness);
  if (bin >= 2 && bin <= 5) Delta = std::max(Delta, kPerezDistributionMinBrightness);
  p.brightness = Delta;
  const double Z = p.sun_zenith_rad;
  const Perez1993Row& x = kPerez1993Coefficients[static_cast<std::size_t>(bin - 1)];
  p.a = linear(x.a, Z, Delta);
  p.b = linear(x.b, Z, Delta);
  p.e = linear(x.e, Z, Delta);
  if (bin == 1) {
    // [Perez1993, eqs. 7–8]; Δ(c1 + c2 Z) ≥ 0.01·2.8 > 0, so the power is real.
    p.c = std::exp(std::pow(Delta * (x.c[0] + x.c[1] * Z), x.c[2])) - x.c[3];
    p.d = -std::exp(Delta * (x.d[0] + x.d[1] * Z)) + x.d[2] + Delta * x.d[3];
  } else {
    p.c = linear(x.c, Z, Delta);
    p.d = linear(x.d, Z, Delta);
  }
  p.gradation_clamped = p.b >= 0.0;
  const double b = std::min(p.b, 0.0);
  // The gradation is monotone in ζ between its zenith value 1 + a·e^b and its horizon limit 1 (b < 0) or
  // constant 1 + a (b = 0): its minimum over the sky is the smaller of the two.
  const double gradation_zenith = 1.0 + p.a * std::exp(b);
  bool negative = gradation_zenith < 0.0;
  const double gamma_max = kHalfPi + Z;  // the largest sun–element angle above the horizon
  const int steps = static_cast<int>(std::ceil(gamma_max / deg_to_rad(0.5)));
  for (int k = 0; k <= steps && !negative; ++k)
    negative = indicatrix(p.c, p.d, p.e, gamma_max * k / steps) < 0.0;
  p.negative_clamped = negative;
  const double zenith_value = std::max(gradation_zenith, 0.0) * std::max(indicatrix(p.c, p.d, p.e, Z), 0.0);
  p.degenerate = !(zenith_value >= kPerezMinZenithValue);
  return p;
}

void PerezInput::validate() const {
  require_in_range("direct normal irradiance", direct_normal_irradiance_W_m2, 0.0, kPerezMaxIrradiance_W_m2, "W/m2");
  require_in_range("diffuse horizontal irradiance", diffuse_horizontal_irradiance_W_m2, 0.0,
                   kPerezMaxIrradiance_W_m2, "W/m2");
  require_in_range("dew point", dew_point_c, kPerezMinDewPointC, kPerezMaxDewPointC, "degC");
  if (day_of_year < 0 || day_of_year > 366)
    throw InvalidArgument("day of year = " + std::to_string(day_of_year) +
                          " is out of range [1, 366] (0: from the Earth-sun distance)");
}

double perez_eccentricity_factor(const PerezInput& input, double earth_sun_distance_au) {
  if (input.day_of_year != 0) return spencer_eccentricity_factor(input.day_of_year);
  require_in_range("Earth-sun distance", earth_sun_distance_au, 0.9, 1.1, "AU");
  return 1.0 / (earth_sun_distance_au * earth_sun_distance_au);
}

PerezConditions perez_conditions(const PerezInput& input, double sun_altitude_rad, double eccentricity_factor) {
  input.validate();
  require_finite("sun altitude (rad)", sun_altitude_rad);
  require_in_range("eccentricity factor E0", eccentricity_factor, 0.9, 1.1);
  PerezConditions c;
  c.input = input;
  // Sun below the horizon: Z = 90° (Radiance gendaymtx.c ComputeSky), so m, ε and the efficacies stay finite.
  c.sun_zenith_rad = std::clamp(kHalfPi - sun_altitude_rad, 0.0, kHalfPi);
  const double Z = c.sun_zenith_rad;
  c.air_mass = kasten1966_air_mass(Z);
  c.eccentricity_factor = eccentricity_factor;
  c.precipitable_water_cm = perez_precipitable_water_cm(input.dew_point_c);
  const double I_b = input.direct_normal_irradiance_W_m2, I_d = input.diffuse_horizontal_irradiance_W_m2;
  c.dark = I_b + I_d <= kPerezDarkIrradiance_W_m2;
  if (c.dark) {
    c.clearness = kPerezMinClearness;
  } else if (I_d > 0.0) {
    c.clearness = std::clamp(perez_clearness(I_b, I_d, Z), kPerezMinClearness, kPerezMaxClearness);
  } else {
    c.clearness = kPerezMaxClearness;  // the limit I_d → 0⁺ with I_b > 0
  }
  c.brightness = std::clamp(perez_brightness(I_d, c.air_mass, eccentricity_factor), kPerezMinBrightness,
                            kPerezMaxBrightness);
  c.bin = perez_clearness_bin(c.clearness);
  const double W = c.precipitable_water_cm, D = c.brightness;
  c.global_efficacy_lm_W = std::max(0.0, perez1990_global_efficacy_lm_W(c.bin, W, Z, D));
  c.diffuse_efficacy_lm_W = std::max(0.0, perez1990_diffuse_efficacy_lm_W(c.bin, W, Z, D));
  c.direct_efficacy_lm_W = perez1990_direct_efficacy_lm_W(c.bin, W, Z, D);
  if (!c.dark) {
    c.diffuse_horizontal_illuminance_lx = c.diffuse_efficacy_lm_W * I_d;
    c.direct_normal_illuminance_lx = c.direct_efficacy_lm_W * I_b;
    c.global_horizontal_illuminance_lx = c.global_efficacy_lm_W * (I_d + I_b * std::cos(Z));
    c.zenith_luminance_cd_m2 = perez1990_zenith_luminance_ratio(c.bin, Z, D) * I_d;
  }
  c.distribution = perez1993_distribution(c.bin, Z, D);
  return c;
}

}  // namespace dl
