#pragma once
// The Perez models for skies from weather data (facts, sources and the tools' differences:
// references/perez.md, condensed from the project's annual-daylight research notes).
//
//  - sky condition parameters: clearness ε, brightness Δ, precipitable water W, the 8 clearness bins
//    [Perez1990, eqs. 1–3; Table 1], with Kasten's air mass [Kasten1966] and Spencer's eccentricity
//    correction [Spencer1971];
//  - luminous efficacy of global, diffuse and direct light and the zenith luminance [Perez1990, Table 4,
//    eqs. 6–10];
//  - the all-weather relative luminance distribution lv(ζ, γ) = [1 + a·exp(b / cos ζ)]·[1 + c·exp(d·γ) +
//    e·cos²γ] with a…e from (bin, Z, Δ) [Perez1993, eqs. 1, 6–8; Table 1 with the erratum].
//
// Convention where implementations differ (references/perez.md §2–3): Radiance gendaymtx.c, the
// reference implementation of climate-based daylight modelling, and the one that reproduces an IWEC
// file's own illuminance columns to 0.1 % (references/perez_validation.md): W = exp(0.07 T_d − 0.075)
// (not ladybug's 0.08), Δ = I_d·m / (1367 W/m²·E0) with Kasten 1966 air mass and Spencer's E0 (not
// 1360 W/m² without E0), ε clamped to [1, 11.9] and Δ to [0.01, 0.6] before both the efficacies and the
// distribution, the sun below the horizon taken at Z = 90°, and Δ raised to ≥ 0.2 in bins 2–5 for the
// distribution only. We differ from gendaymtx in three documented places, all outside the data-supported
// region (perez1993_distribution, references/perez.md §4): b ≥ 0 is clamped to 0, negative factors are clamped separately, and a
// distribution whose zenith value is not positive becomes uniform. We do not copy gendaymtx's Z ≥ 3°
// clamp (its zenith patch; we normalise at the zenith point) nor its 3-hour dew-point mean (a property of
// a weather series, left to the caller).
//
// Units: irradiance W/m², illuminance lx, luminance cd/m², efficacy lm/W, angles rad, W in cm.

#include <array>
#include <limits>

namespace dl {

// ---- Constants -------------------------------------------------------------------------------------
inline constexpr double kPerezSolarConstant_W_m2 = 1367.0;  ///< I_0 in Δ [Perez1990; Radiance gendaymtx.c]
inline constexpr double kPerezKappa = 1.041;                ///< κ in ε, Z in radians [Perez1990, eq. 1]
/// ε and Δ ranges (Radiance gendaymtx.c, irradiance input; DAYSIM uses [1, 12.1] and [0.01, 0.6]).
/// ε only selects a bin: its clamp changes no result, it only keeps ε finite when I_d → 0.
inline constexpr double kPerezMinClearness = 1.0;
inline constexpr double kPerezMaxClearness = 11.9;
inline constexpr double kPerezMinBrightness = 0.01;
inline constexpr double kPerezMaxBrightness = 0.6;
/// Δ is raised to this value in bins 2–5 for the distribution only (gendaylit.c, gendaymtx.c
/// CalcPerezParam: "correction de modele de Perez solar energy"; Radiance tests 1.065 < ε < 2.8, which
/// differs from bins 2–5 only at ε = 1.065 exactly).
inline constexpr double kPerezDistributionMinBrightness = 0.2;
/// I_b + I_d at or below this is a dark hour (Radiance gendaymtx.c: all-zero sky), W/m².
inline constexpr double kPerezDarkIrradiance_W_m2 = 1e-4;
/// Default dew point: Radiance gendaymtx.c's 11 °C (W = 2.004 cm; gendaylit and DAYSIM use W = 2 cm).
inline constexpr double kPerezDefaultDewPointC = 11.0;
/// Valid input ranges (PerezInput::validate). Irradiance: about 1.1 × the extraterrestrial maximum
/// 1367·1.0344 W/m²; dew point: below the coldest (≈ −70 °C) and above the highest (≈ 35 °C) observed.
inline constexpr double kPerezMaxIrradiance_W_m2 = 1500.0;
inline constexpr double kPerezMinDewPointC = -90.0;
inline constexpr double kPerezMaxDewPointC = 40.0;
/// A distribution whose zenith value lv(0, Z) is below this is degenerate (perez1993_distribution).
/// Over the data-supported region lv(0, Z) ≥ 0.04; the floor keeps L/Lz below ~1e7.
inline constexpr double kPerezMinZenithValue = 1e-6;

// ---- The eight clearness bins [Perez1990, Table 1; Radiance gendaymtx.c SkyClearCat] ----------------
/// Lower bounds of bins 1…8; bin i holds lower[i−1] ≤ ε < lower[i] (bin 8: ε ≥ 6.2).
inline constexpr std::array<double, 8> kPerezClearnessBinLower{1.000, 1.065, 1.230, 1.500,
                                                               1.950, 2.800, 4.500, 6.200};
/// Bin 1…8 of a clearness ε (lower bound inclusive, upper exclusive); ε < 1.065 (also ε < 1) → 1.
/// Throws InvalidArgument for NaN.
int perez_clearness_bin(double clearness);

// ---- Coefficient tables (references/data/, checked by tests/unit/perez_test.cpp) -------------------
/// One row of a Perez 1990 Table 4 model: value = a + b·W + c·f(Z) + d·g(Δ) per clearness bin.
struct PerezEfficacyRow {
  int bin;
  double a, b, c, d;
};

/// [Perez1990, Table 4] as in references/data/perez1990_efficacy_coefficients.csv (sources: Radiance
/// gendaylit.c and gendaymtx.c, ladybug skymodel.py, DAYSIM cPerezSkyModel.cpp, dtcc-solar, compared
/// number by number; ladybug's diffuse bin-3 c = −5.52 is the odd one out, −5.53 used).
/// Global K_g = a + b·W + c·cos Z + d·ln Δ, lm/W [eq. 6].
inline constexpr std::array<PerezEfficacyRow, 8> kPerez1990GlobalEfficacy{{
    {1, 96.63, -0.47, 11.50, -9.16},  {2, 107.54, 0.79, 1.79, -1.19}, {3, 98.73, 0.70, 4.40, -6.95},
    {4, 92.72, 0.56, 8.36, -8.31},    {5, 86.73, 0.98, 7.10, -10.94}, {6, 88.34, 1.39, 6.06, -7.60},
    {7, 78.63, 1.47, 4.93, -11.37},   {8, 99.65, 1.86, -4.46, -3.15},
}};
/// Diffuse K_d = a + b·W + c·cos Z + d·ln Δ, lm/W [eq. 7].
inline constexpr std::array<PerezEfficacyRow, 8> kPerez1990DiffuseEfficacy{{
    {1, 97.24, -0.46, 12.00, -8.91},  {2, 107.22, 1.15, 0.59, -3.95},  {3, 104.97, 2.96, -5.53, -8.77},
    {4, 102.39, 5.59, -13.95, -13.90}, {5, 100.71, 5.94, -22.75, -23.74}, {6, 106.42, 3.83, -36.15, -28.83},
    {7, 141.88, 1.90, -53.24, -14.03}, {8, 152.23, 0.35, -45.27, -7.98},
}};
/// Direct K_b = max(0, a + b·W + c·exp(5.73·Z − 5) + d·Δ), lm/W [eq. 8].
inline constexpr std::array<PerezEfficacyRow, 8> kPerez1990DirectEfficacy{{
    {1, 57.20, -4.55, -2.98, 117.12}, {2, 98.99, -3.46, -1.21, 12.38}, {3, 109.83, -4.90, -1.71, -8.81},
    {4, 110.34, -5.84, -1.99, -4.56}, {5, 106.36, -3.97, -1.75, -6.16}, {6, 107.19, -1.25, -1.51, -26.73},
    {7, 105.75, 0.77, -1.26, -34.44}, {8, 101.18, 1.58, -1.10, -8.29},
}};
/// Zenith luminance L_z / I_d = a + b·cos Z + c·exp(−3·Z) + d·Δ, (cd/m²)/(W/m²) [eqs. 9–10] (columns
/// a, c, c', d of the paper; from ladybug skymodel.py and dtcc-solar, which agree; not in Radiance).
inline constexpr std::array<PerezEfficacyRow, 8> kPerez1990ZenithLuminance{{
    {1, 40.86, 26.77, -29.59, -45.75}, {2, 26.58, 14.73, 58.46, -21.25}, {3, 19.34, 2.28, 100.00, 0.25},
    {4, 13.25, -1.39, 124.79, 15.66},  {5, 14.47, -5.09, 160.09, 9.13},  {6, 19.76, -3.88, 154.61, -19.21},
    {7, 28.39, -9.67, 151.58, -69.39}, {8, 42.91, -19.62, 130.80, -164.08},
}};

/// One bin of [Perez1993, Table 1] (with the Solar Energy 51(5):423 erratum): x = x1 + x2·Z + Δ·(x3 + x4·Z)
/// for x ∈ {a, b, c, d, e}; bin 1 uses eqs. 7–8 for c and d. As references/data/perez1993_coefficients.csv
/// (Radiance gendaymtx.c PerezCoeff = gendaylit.c coeff_perez, all 160 values; also DAYSIM and dtcc-solar).
struct Perez1993Row {
  int bin;
  std::array<double, 4> a, b, c, d, e;  ///< x1, x2, x3, x4
};
inline constexpr std::array<Perez1993Row, 8> kPerez1993Coefficients{{
    {1, {1.3525, -0.2576, -0.2690, -1.4366}, {-0.7670, 0.0007, 1.2734, -0.1233}, {2.8000, 0.6004, 1.2375, 1.0000},
     {1.8734, 0.6297, 0.9738, 0.2809}, {0.0356, -0.1246, -0.5718, 0.9938}},
    {2, {-1.2219, -0.7730, 1.4148, 1.1016}, {-0.2054, 0.0367, -3.9128, 0.9156}, {6.9750, 0.1774, 6.4477, -0.1239},
     {-1.5798, -0.5081, -1.7812, 0.1080}, {0.2624, 0.0672, -0.2190, -0.4285}},
    {3, {-1.1000, -0.2515, 0.8952, 0.0156}, {0.2782, -0.1812, -4.5000, 1.1766}, {24.7219, -13.0812, -37.7000, 34.8438},
     {-5.0000, 1.5218, 3.9229, -2.6204}, {-0.0156, 0.1597, 0.4199, -0.5562}},
    {4, {-0.5484, -0.6654, -0.2672, 0.7117}, {0.7234, -0.6219, -5.6812, 2.6297}, {33.3389, -18.3000, -62.2500, 52.0781},
     {-3.5000, 0.0016, 1.1477, 0.1062}, {0.4659, -0.3296, -0.0876, -0.0329}},
    {5, {-0.6000, -0.3566, -2.5000, 2.3250}, {0.2937, 0.0496, -5.6812, 1.8415}, {21.0000, -4.7656, -21.5906, 7.2492},
     {-3.5000, -0.1554, 1.4062, 0.3988}, {0.0032, 0.0766, -0.0656, -0.1294}},
    {6, {-1.0156, -0.3670, 1.0078, 1.4051}, {0.2875, -0.5328, -3.8500, 3.3750}, {14.0000, -0.9999, -7.1406, 7.5469},
     {-3.4000, -0.1078, -1.0750, 1.5702}, {-0.0672, 0.4016, 0.3017, -0.4844}},
    {7, {-1.0000, 0.0211, 0.5025, -0.5119}, {-0.3000, 0.1922, 0.7023, -1.6317}, {19.0000, -5.0000, 1.2438, -1.9094},
     {-4.0000, 0.0250, 0.3844, 0.2656}, {1.0468, -0.3788, -2.4517, 1.4656}},
    {8, {-1.0500, 0.0289, 0.4260, 0.3590}, {-0.3250, 0.1156, 0.7781, 0.0025}, {31.0625, -14.5000, -46.1148, 55.3750},
     {-7.2312, 0.4050, 13.3500, 0.6234}, {1.5000, -0.6426, 1.8564, 0.5636}},
}};

// ---- Sky condition parameters -------------------------------------------------------------------
/// Relative optical air mass [Kasten1966] as Radiance gendaymtx.c CalcAirMass uses it:
/// m = 1 / [cos Z + 0.15·(93.885 − Z°)^−1.253], Z in degrees inside the bracket. Z is clamped to
/// [0, π/2] (m = 0.99949 at the zenith, 36.51 at the horizon; below it the formula is not used:
/// the sun below the horizon is taken at Z = 90°, references/perez.md §3). Differs from kasten_young_air_mass
/// (direct_sun.hpp) by < 0.1 % below Z = 80°.
double kasten1966_air_mass(double sun_zenith_rad);

/// Eccentricity correction E0 = (r0/r)² ≈ 1.00011 + 0.034221 cos Γ + 0.00128 sin Γ + 0.000719 cos 2Γ +
/// 0.000077 sin 2Γ, Γ = 2π(doy − 1)/365 [Spencer1971; Radiance gendaymtx.c CalcEccentricity, citing
/// Sen 2008 p. 72]. day_of_year ∈ [1, 366] (366 in leap years); throws InvalidArgument otherwise.
/// Within 1e-3 of (1 AU / r)² from the solar position (largest near perihelion; tests/unit/perez_test.cpp).
double spencer_eccentricity_factor(int day_of_year);

/// Sky clearness [Perez1990, eq. 1]: ε = [(I_d + I_b)/I_d + κZ³] / (1 + κZ³), κ = 1.041, Z in rad.
/// I_b = direct normal, I_d = diffuse horizontal irradiance, W/m². Unclamped; I_d > 0 required (ε → ∞
/// as I_d → 0⁺; perez_conditions handles I_d = 0). ε ≥ 1 for I_b ≥ 0.
double perez_clearness(double direct_normal_W_m2, double diffuse_horizontal_W_m2, double sun_zenith_rad);
/// Sky brightness [Perez1990, eq. 2]: Δ = I_d·m / (I_0·E0), I_0 = 1367 W/m². Unclamped, ≥ 0.
double perez_brightness(double diffuse_horizontal_W_m2, double air_mass, double eccentricity_factor);
/// Atmospheric precipitable water [Perez1990, eq. 3, as Radiance cites it]: W = exp(0.07·T_d − 0.075) cm,
/// T_d dew point in °C (ladybug's 0.08 fits the IWEC check worse, references/perez.md §2). Any finite T_d.
double perez_precipitable_water_cm(double dew_point_c);

// ---- Perez 1990 luminous efficacy and zenith luminance -------------------------------------------
// bin 1…8 (throws InvalidArgument otherwise), W in cm, Z in rad, Δ > 0 (clamped values expected).
// perez_conditions clamps K_g and K_d at 0 too (never reached over the clamped domain).
/// [Perez1990, eq. 6] global horizontal efficacy K_g, lm/W.
double perez1990_global_efficacy_lm_W(int bin, double W_cm, double sun_zenith_rad, double brightness);
/// [Perez1990, eq. 7] diffuse horizontal efficacy K_d, lm/W (≥ 84 lm/W over the clamped domain, as the global one).
double perez1990_diffuse_efficacy_lm_W(int bin, double W_cm, double sun_zenith_rad, double brightness);
/// [Perez1990, eq. 8] direct normal efficacy K_b = max(0, ·), lm/W (0 for very low suns: the
/// exp(5.73 Z − 5) term reaches 54.6 at Z = 90°).
double perez1990_direct_efficacy_lm_W(int bin, double W_cm, double sun_zenith_rad, double brightness);
/// [Perez1990, eqs. 9–10] zenith luminance per unit diffuse irradiance, (cd/m²)/(W/m²), max(0, ·).
double perez1990_zenith_luminance_ratio(int bin, double sun_zenith_rad, double brightness);

// ---- Perez 1993 all-weather distribution ---------------------------------------------------------
/// The coefficients a…e of one sky and what was done to keep the distribution usable.
struct PerezDistribution {
  int bin = 1;
  double sun_zenith_rad = 0.0;  ///< Z used, [0, π/2]
  double brightness = 0.0;      ///< Δ used: the input, raised to ≥ 0.2 in bins 2–5
  /// [Perez1993, eqs. 6–8] as published, before the guards below.
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0, e = 0.0;
  /// b ≥ 0: exp(b / cos ζ) is not flat at the horizon (it grows without bound), so the mirrored
  /// extension below the horizon would not be smooth and the fit is far outside its data. b is clamped
  /// to 0 (gradation constant 1 + a, the b → 0⁻ limit away from the horizon). gendaylit refuses such skies
  /// ("positive Perez parameter B"); gendaymtx evaluates them (and clamps the resulting negatives).
  bool gradation_clamped = false;
  /// The gradation 1 + a·exp(b / cos ζ) or the indicatrix 1 + c·exp(dγ) + e·cos²γ is negative somewhere
  /// on the sky (ζ ≤ 90°, γ ≤ 90° + Z; the indicatrix tested at 0.5° steps of γ). Each factor is clamped
  /// at 0 where it is negative (gendaymtx and DAYSIM clamp the product; the two differ only where both
  /// factors are negative, never inside the data-supported region).
  bool negative_clamped = false;
  /// The clamped zenith value lv(0, Z) < kPerezMinZenithValue: L/Lz does not exist. The distribution is
  /// replaced by the uniform sky L/Lz = 1 (gendaymtx makes an all-zero sky uniform). Seen only far
  /// outside the data: bin 4 with Z ≤ 8° and Δ ≥ 0.56, bin 6 with Δ ≤ 0.06 (references/perez.md §4).
  bool degenerate = false;
  /// Anything above happened.
  bool clamped() const { return gradation_clamped || negative_clamped || degenerate; }
};

/// [Perez1993, eqs. 6–8] a…e for bin 1…8 (throws otherwise), sun zenith Z (clamped to [0, π/2]) and
/// brightness Δ (clamped to [kPerezMinBrightness, kPerezMaxBrightness], then to ≥ 0.2 in bins 2–5),
/// with the guards documented in PerezDistribution. Bin 1: c = exp[(Δ(c1 + c2 Z))^c3] − c4 and
/// d = −exp[Δ(d1 + d2 Z)] + d3 + Δ·d4; the base Δ(c1 + c2 Z) > 0 for Z ≥ 0.
PerezDistribution perez1993_distribution(int bin, double sun_zenith_rad, double brightness);

// ---- One hour ------------------------------------------------------------------------------------
/// An hour's weather input for the Perez sky.
struct PerezInput {
  double direct_normal_irradiance_W_m2 = 0.0;       ///< I_b, [0, 1500] W/m²
  double diffuse_horizontal_irradiance_W_m2 = 0.0;  ///< I_d, [0, 1500] W/m²
  double dew_point_c = kPerezDefaultDewPointC;      ///< T_d, [−90, 40] °C
  /// Day of the year 1…366 for Spencer's E0 (as Radiance), or 0: E0 = (1 AU / r)² from the Earth–sun
  /// distance r of the sky (its solar position; 1 AU when the sun is given as angles).
  int day_of_year = 0;
  /// Throws InvalidArgument naming the field, the value and the valid range.
  void validate() const;
};

/// Everything the Perez models give for one hour.
struct PerezConditions {
  PerezInput input;
  double sun_zenith_rad = 0.0;        ///< Z used: π/2 − altitude, clamped to [0, π/2]
  double air_mass = 0.0;              ///< Kasten 1966 at Z
  double eccentricity_factor = 1.0;   ///< E0
  double precipitable_water_cm = 0.0; ///< W
  double clearness = 1.0;             ///< ε clamped to [1, 11.9]; I_d = 0 < I_b → 11.9; dark → 1
  double brightness = 0.01;           ///< Δ clamped to [0.01, 0.6]
  int bin = 1;
  bool dark = false;                  ///< I_b + I_d ≤ kPerezDarkIrradiance_W_m2: all illuminances 0
  double global_efficacy_lm_W = 0.0, diffuse_efficacy_lm_W = 0.0, direct_efficacy_lm_W = 0.0;
  double diffuse_horizontal_illuminance_lx = 0.0;  ///< E_dh = K_d·I_d
  double direct_normal_illuminance_lx = 0.0;       ///< E_bn = K_b·I_b (the formula's value, sun up or not)
  /// E_gh = K_g·I_gh with I_gh = I_d + I_b·cos Z (the global model, not E_dh + E_bn cos Z).
  double global_horizontal_illuminance_lx = 0.0;
  double zenith_luminance_cd_m2 = 0.0;             ///< Perez 1990 L_z = I_d·ratio (a check; a Sky's Lz
                                                   ///< comes from the distribution and E_dh)
  PerezDistribution distribution;
};

/// The Perez conditions of an hour: input (validated, throws InvalidArgument), the solar altitude the
/// sky uses [rad, any value: below the horizon Z = π/2] and E0 (perez_eccentricity_factor).
PerezConditions perez_conditions(const PerezInput& input, double sun_altitude_rad, double eccentricity_factor);
/// E0 for an input: Spencer's for day_of_year 1…366, else (1 AU / r)², r ∈ [0.9, 1.1] AU.
double perez_eccentricity_factor(const PerezInput& input, double earth_sun_distance_au);

}  // namespace dl
