#pragma once
// Relative sky luminance distributions L/Lz (DESIGN.md §4; facts and sources in references/sky.md).
//
// Every model gives L/Lz with L(zenith) = Lz exactly. Angles: Z zenith angle of the sky element, Zs of
// the sun, h = π/2 − Zs solar altitude, χ the angle between element and sun, all in radians.
//
// Defined behaviour at the singular points (references/sky.md §5):
//  - horizon: cos Z ≤ 0 is treated as the limit of the gradation at Z → π/2 (φ = 1 for every
//    exponential gradation here, because b < 0); cos Z is never biased;
//  - χ is computed as atan2(|u × s|, u · s), accurate at χ = 0 (no acos of a rounded dot product);
//  - sun at the zenith: χ = Z, nothing special;
//  - sun on or below the horizon ("twilight/night"): the relative distribution is evaluated with the
//    sun moved up to the horizon along its vertical (altitude clamped to 0, azimuth kept). Every model is
//    finite there (f(Zs = π/2) = 1 for the CIE skies). The absolute level then comes from the zenith
//    luminance model (zenith_luminance.hpp), which goes to 0 or stays at its documented horizon value.
//
// Extension below the horizon (for SH projection with the horizon in the transfer, DESIGN.md §4):
//  - gradation models (CIE general, CIE clear/turbid, partly overcast, Perez): mirrored gradation
//    φ(Z) = φ(π − Z), i.e. cos Z → |cos Z|, with the true χ in the indicatrix. exp(b/|cos Z|) is flat
//    (all derivatives 0) at the horizon, so the extension is C∞ there;
//  - CIE overcast (Moon & Spencer): the polynomial continuation (1 + 2 cos Z)/3 on the whole sphere. It
//    is band-limited (bands 0 and 1 only), so 2 SH bands reproduce it exactly; the mirrored form
//    (1 + 2|cos Z|)/3 would have a kink at the horizon and infinitely many bands. It is negative below
//    Z = 120° (−1/3 at the nadir); that part is never seen because the transfer clips at the horizon;
//  - uniform: 1 everywhere (band 0 only);
//  - intermediate (Matsuura): sky altitude mirrored, |π/2 − Z|, with the true χ. Z1 has a non-zero slope
//    in the sky altitude at the horizon, so this extension is continuous but has a kink there.
//
// Perez all-weather sky [Perez1993, eq. 1] (coefficients and guards: perez.hpp): the same common form
// with f0 = 1, L/Lz = lv(ζ, γ)/lv(0, Z), normalised at the zenith like every model here. Its two factors
// are each clamped at 0 (PerezDistribution::negative_clamped), b ≥ 0 is clamped to 0 so that the
// gradation stays flat at the horizon (gradation_clamped) and the mirrored extension smooth, and a
// distribution without a positive zenith value is the uniform sky (degenerate). Below the horizon the
// mirrored gradation with the true γ (γ up to π), clamped the same way.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "daylight/conventions.hpp"
#include "daylight/perez.hpp"
#include "daylight/sky_map.hpp"

namespace dl {

/// Tabulated: an HDR environment map (sky_map.hpp), L/Lz = L_map(ω)/L_map(zenith); not separable, its
/// extension below the horizon the mirror image (MirroredAltitude).
enum class SkyModelKind { CieGeneral, CieOvercast, CieClear, CieClearTurbid, Intermediate, PartlyOvercast, Uniform, Perez, Tabulated };

/// How a model is continued below the horizon for projection (see the header comment).
enum class SkyExtension { MirroredGradation, Polynomial, Constant, MirroredAltitude };

/// One CIE Standard General Sky: ISO 15469:2004(E) / CIE S 011/E:2003, Table 1 (gradation groups I–VI,
/// Table 2: a, b; indicatrix groups 1–6, Table 3: c, d, e). Copied from references/sky.md §1, which
/// checked them against five independent implementations; references/cie_general_skies.csv holds the
/// same table and tests/validation/sky_published_test.cpp compares the two.
struct CieSkyType {
  int type;                     ///< 1…15
  std::string_view gradation_group;  ///< "I"…"VI"
  int indicatrix_group;         ///< 1…6
  double a, b;                  ///< gradation φ(Z) = 1 + a·exp(b / cos Z)
  double c, d, e;               ///< indicatrix f(χ) = 1 + c·[exp(dχ) − exp(dπ/2)] + e·cos²χ
  std::string_view description;
};

// [ISO15469, Tables 1–3] via references/sky.md §1.
inline constexpr std::array<CieSkyType, 15> kCieGeneralSkyTypes{{
    {1, "I", 1, 4.0, -0.70, 0.0, -1.0, 0.00,
     "CIE standard overcast sky, steep gradation towards zenith, azimuthal uniformity"},
    {2, "I", 2, 4.0, -0.70, 2.0, -1.5, 0.15, "overcast, steep gradation, slight brightening towards the sun"},
    {3, "II", 1, 1.1, -0.80, 0.0, -1.0, 0.00, "overcast, moderately graded, azimuthal uniformity"},
    {4, "II", 2, 1.1, -0.80, 2.0, -1.5, 0.15,
     "overcast, moderately graded, slight brightening towards the sun"},
    {5, "III", 1, 0.0, -1.00, 0.0, -1.0, 0.00, "sky of uniform luminance"},
    {6, "III", 2, 0.0, -1.00, 2.0, -1.5, 0.15,
     "partly cloudy, no gradation towards zenith, slight brightening towards the sun"},
    {7, "III", 3, 0.0, -1.00, 5.0, -2.5, 0.30,
     "partly cloudy, no gradation towards zenith, brighter circumsolar region"},
    {8, "III", 4, 0.0, -1.00, 10.0, -3.0, 0.45,
     "partly cloudy, no gradation towards zenith, distinct solar corona"},
    {9, "IV", 2, -1.0, -0.55, 2.0, -1.5, 0.15, "partly cloudy, with the obscured sun"},
    {10, "IV", 3, -1.0, -0.55, 5.0, -2.5, 0.30, "partly cloudy, with brighter circumsolar region"},
    {11, "IV", 4, -1.0, -0.55, 10.0, -3.0, 0.45, "white-blue sky with distinct solar corona"},
    {12, "V", 4, -1.0, -0.32, 10.0, -3.0, 0.45, "CIE standard clear sky, low luminance turbidity"},
    {13, "V", 5, -1.0, -0.32, 16.0, -3.0, 0.30, "CIE standard clear sky, polluted atmosphere"},
    {14, "VI", 5, -1.0, -0.15, 16.0, -3.0, 0.30, "cloudless turbid sky with broad solar corona"},
    {15, "VI", 6, -1.0, -0.15, 24.0, -2.8, 0.15, "white-blue turbid sky with broad solar corona"},
}};

/// The table row of CIE type `type`; throws InvalidArgument unless 1 ≤ type ≤ 15.
const CieSkyType& cie_sky_type(int type);

/// [ISO15469, eq. 2] gradation φ(Z) = 1 + a·exp(b / cos Z). cos_Z: cos of the zenith angle, any value;
/// cos Z ≤ 0 returns the horizon limit 1 (b < 0 for every standard type). Dimensionless.
double cie_gradation(double cos_Z, double a, double b);

/// [ISO15469, eq. 3] indicatrix f(χ) = 1 + c·[exp(dχ) − exp(dπ/2)] + e·cos²χ. chi_rad ∈ [0, π].
double cie_indicatrix(double chi_rad, double c, double d, double e);

/// Angle between two unit vectors, atan2(|u × v|, u · v) ∈ [0, π]: accurate at 0 and π.
double angle_between_rad(const Vec3& u, const Vec3& v);

/// Whether the model has a direct sun term, by its published meaning: CIE types 1–4 are overcast skies
/// (the sun obscured, brightening at most), type 5 is the uniform sky and type 9 is "partly cloudy, with
/// the obscured sun" [ISO15469, Table 1]: no sun. Types 6–8 and 10–15, the CIE clear skies, the
/// intermediate sky (gensky +i) and the partly overcast sky have a sun. CIE overcast and uniform: none.
/// Perez: a sun (its E_vn from the hour's direct normal irradiance, 0 when that is 0). Tabulated: a sun
/// may be separated from the map (true here; dl::sky_spec_has_sun, sky.hpp, knows the map).
bool sky_model_has_sun(SkyModelKind kind, int cie_type);

/// Command-line name ("cie:12", "cie-overcast", "intermediate", "perez", ..., "hdr" for Tabulated).
std::string sky_model_name(SkyModelKind kind, int cie_type);

/// Parses a command-line name as produced by sky_model_name(); throws InvalidArgument naming the value
/// and the valid names otherwise. cie_type is set to 0 for models other than CieGeneral.
void parse_sky_model_name(std::string_view name, SkyModelKind& kind, int& cie_type);

/// A relative distribution for one sun position, with everything that does not depend on the sky
/// element precomputed. Cheap to copy; evaluation allocates nothing and is thread-safe.
class RelativeSkyModel {
 public:
  /// kind, cie_type (1…15, used only for CieGeneral; throws InvalidArgument otherwise) and the true sun
  /// position (altitude in [−π/2, π/2]; below the horizon see the header comment). Perez needs its
  /// coefficients: throws InvalidArgument (use the constructor below or dl::relative_sky_model, sky.hpp).
  RelativeSkyModel(SkyModelKind kind, int cie_type, HorizontalAngles sun);
  /// The Perez all-weather sky with coefficients `perez` (perez1993_distribution, normally for this sun's
  /// zenith angle) and the true sun position (as above).
  RelativeSkyModel(const PerezDistribution& perez, HorizontalAngles sun);
  /// A tabulated sky (map non-null; InvalidArgument otherwise); `sun` is only recorded (the map is fixed).
  RelativeSkyModel(SkyMapPtr map, HorizontalAngles sun);

  SkyModelKind kind() const { return m_kind; }
  int cie_type() const { return m_cie_type; }
  SkyExtension extension() const;
  /// The sun direction the formulas use: the true one, with the altitude clamped to [0, π/2].
  const Vec3& model_sun_direction() const { return m_sun; }
  /// Solar altitude the formulas use, clamped to [0, π/2].
  double model_sun_altitude_rad() const { return m_sun_altitude_rad; }
  /// The Perez coefficients and guard flags (kind() == Perez), else nullptr.
  const PerezDistribution* perez_distribution() const { return m_kind == SkyModelKind::Perez ? &m_perez : nullptr; }
  /// The map of a Tabulated model, else nullptr.
  const SkyMap* map() const { return m_kind == SkyModelKind::Tabulated ? m_map.get() : nullptr; }

  /// L/Lz for a unit direction at or above the horizon (z ≥ 0); 0 below the horizon (no sky there).
  double relative_luminance(const Vec3& unit_dir) const;

  /// Above the horizon every model but the intermediate one is a product L/Lz = F(χ) · Φ(cos Z) of an
  /// indicatrix and a gradation (for the overcast and uniform skies F = 1): then separable() is true and
  /// relative_luminance(u) = indicatrix(u·s) · gradation(u_z) for u_z ≥ 0 (to rounding), so an evaluator
  /// can share Φ along rows of equal Z. χ from cos χ by acos, or atan2 of the sine where cos χ > 0.9999.
  bool separable() const { return m_kind != SkyModelKind::Intermediate && m_kind != SkyModelKind::Tabulated; }
  double indicatrix(double cos_chi) const;  ///< F, including the zenith normalisation
  double gradation(double cos_Z) const;     ///< Φ, cos Z ∈ [0, 1]
  /// L/Lz on the whole sphere: the model above the horizon, its extension (header comment) below.
  double extended_relative_luminance(const Vec3& unit_dir) const;
  /// Batch form of extended_relative_luminance: out[k] = value at dirs[k]; out.size() ≥ dirs.size().
  void extended_relative_luminance(std::span<const Vec3> dirs, std::span<double> out) const;

 private:
  void init_sun(HorizontalAngles sun);
  void init_norm();
  double gradation_indicatrix(const Vec3& u, double cos_Z) const;
  double intermediate(const Vec3& u, double sky_altitude_rad) const;

  SkyModelKind m_kind;
  int m_cie_type = 0;
  Vec3 m_sun{0.0, 0.0, 1.0};
  double m_sun_altitude_rad = kHalfPi;
  // Common form (f0 + c·exp(dχ) + e·cos²χ)·(1 + a·exp(b / cos Z))·m_norm for every model but the
  // intermediate and overcast ones.
  double m_f0 = 1.0, m_c = 0.0, m_d = -1.0, m_e = 0.0, m_a = 0.0, m_b = -1.0;
  double m_norm = 1.0;
  bool m_clamp_factors = false;  // Perez: each factor max(0, ·)
  PerezDistribution m_perez;
  SkyMapPtr m_map;           // Tabulated
  double m_map_zenith_cd_m2 = 1.0;
  // Matsuura intermediate sky: terms that depend on the sun only.
  double m_z1_sun = 0.0;   // 1.35·sin(2.6 φsun + 0.316)
  double m_z2_sun = 0.0;   // φsun − 0.008
  friend class IndicatrixTable;
};

/// RelativeSkyModel::indicatrix at many directions without an acos and an exp per call (the sky-patch
/// projector evaluates it at ~12 000 nodes per sky): the circumsolar term exp(dχ) from cubic Hermite tables
/// in s = sin(χ/2) for χ ≤ π/2 and c = cos(χ/2) for χ > π/2 (χ = 2 asin s, π − 2 asin c: smooth in both,
/// unlike in cos χ at χ = 0 and π), 256 intervals on [0, √½] each, values and exact derivatives at the
/// nodes; everything else (f0, e cos²χ, the Perez clamp, the normalisation) exact. Relative error of
/// exp(dχ) ≲ (2d)⁴ h⁴ / 384 with h = √½/256: < 1e-8 for |d| ≤ 12 (tested against indicatrix()). Building
/// costs 514 asin + exp.
class IndicatrixTable {
 public:
  explicit IndicatrixTable(const RelativeSkyModel& model);
  double operator()(double cos_chi) const {
    if (m_constant) return 1.0;
    double f = m_f0;
    if (m_has_exp) {
      const double t = std::clamp(cos_chi, -1.0, 1.0);
      const bool near = t >= 0.0;
      const double x = std::sqrt(0.5 * (near ? 1.0 - t : 1.0 + t)) / m_h;  // ∈ [0, kIntervals]
      const int i = std::min(static_cast<int>(x), kIntervals - 1);
      const double u = x - i, u2 = u * u, v = 1.0 - u;
      const auto& val = near ? m_near : m_far;
      const auto& der = near ? m_near_d : m_far_d;
      const auto k = static_cast<std::size_t>(i);
      f += m_c * ((1.0 + 2.0 * u) * v * v * val[k] + u * v * v * m_h * der[k] + u2 * (3.0 - 2.0 * u) * val[k + 1] -
                  u2 * v * m_h * der[k + 1]);
    }
    f += m_e * cos_chi * cos_chi;
    if (m_clamp) f = std::max(f, 0.0);
    return f * m_norm;
  }

 private:
  static constexpr int kIntervals = 256;
  double m_f0, m_c, m_e, m_norm;
  bool m_clamp;
  bool m_constant = false;  // overcast / uniform: F = 1
  bool m_has_exp = false;
  double m_h = 0.0;
  // exp(dχ) and its derivative per unit s (near: χ ≤ π/2) or c (far), at the kIntervals + 1 nodes.
  std::array<double, kIntervals + 1> m_near{}, m_near_d{}, m_far{}, m_far_d{};
};

}  // namespace dl
