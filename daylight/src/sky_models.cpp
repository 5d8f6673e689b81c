// Relative sky luminance distributions (see sky_models.hpp; formulas in references/sky.md).

#include "daylight/sky_models.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "daylight/error.hpp"
#include "daylight/math.hpp"

namespace dl {

const CieSkyType& cie_sky_type(int type) {
  if (type < 1 || type > 15)
    throw InvalidArgument("CIE sky type = " + std::to_string(type) + " is out of range [1, 15]");
  return kCieGeneralSkyTypes[static_cast<std::size_t>(type - 1)];
}

double cie_gradation(double cos_Z, double a, double b) {
  // [ISO15469, eq. 2]; cos Z ≤ 0 → the limit at the horizon (exp(b/cos Z) → 0 for b < 0).
  if (!(cos_Z > 0.0) || a == 0.0) return 1.0;
  return 1.0 + a * std::exp(b / cos_Z);
}

double cie_indicatrix(double chi_rad, double c, double d, double e) {
  // [ISO15469, eq. 3], including the −exp(dπ/2) term that makes f(π/2) = 1.
  const double cos_chi = std::cos(chi_rad);
  return 1.0 + c * (std::exp(d * chi_rad) - std::exp(d * kHalfPi)) + e * cos_chi * cos_chi;
}

double angle_between_rad(const Vec3& u, const Vec3& v) {
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

bool sky_model_has_sun(SkyModelKind kind, int cie_type) {
  switch (kind) {
    case SkyModelKind::CieGeneral:
      return cie_type >= 6 && cie_type != 9;
    case SkyModelKind::CieOvercast:
    case SkyModelKind::Uniform:
      return false;
    case SkyModelKind::CieClear:
    case SkyModelKind::CieClearTurbid:
    case SkyModelKind::Intermediate:
    case SkyModelKind::PartlyOvercast:
    case SkyModelKind::Perez:
    case SkyModelKind::Tabulated:
      return true;
  }
  return false;
}

std::string sky_model_name(SkyModelKind kind, int cie_type) {
  switch (kind) {
    case SkyModelKind::CieGeneral: return "cie:" + std::to_string(cie_type);
    case SkyModelKind::CieOvercast: return "cie-overcast";
    case SkyModelKind::CieClear: return "cie-clear";
    case SkyModelKind::CieClearTurbid: return "cie-clear-turbid";
    case SkyModelKind::Intermediate: return "intermediate";
    case SkyModelKind::PartlyOvercast: return "partly-overcast";
    case SkyModelKind::Uniform: return "uniform";
    case SkyModelKind::Perez: return "perez";
    case SkyModelKind::Tabulated: return "hdr";
  }
  return "unknown";
}

void parse_sky_model_name(std::string_view name, SkyModelKind& kind, int& cie_type) {
  static constexpr std::string_view kValid =
      "valid: cie:1 … cie:15, cie-overcast, cie-clear, cie-clear-turbid, intermediate, partly-overcast, uniform, "
      "perez, hdr:FILE.exr";
  cie_type = 0;
  if (name.rfind("cie:", 0) == 0) {
    const std::string_view digits = name.substr(4);
    int n = 0;
    bool ok = !digits.empty() && digits.size() <= 2;
    for (char ch : digits) {
      if (ch < '0' || ch > '9') ok = false;
      else n = 10 * n + (ch - '0');
    }
    if (!ok || n < 1 || n > 15)
      throw InvalidArgument("sky = '" + std::string(name) + "': CIE type must be an integer in [1, 15] (" +
                            std::string(kValid) + ")");
    kind = SkyModelKind::CieGeneral;
    cie_type = n;
    return;
  }
  static constexpr std::pair<std::string_view, SkyModelKind> kNames[] = {
      {"cie-overcast", SkyModelKind::CieOvercast},     {"cie-clear", SkyModelKind::CieClear},
      {"cie-clear-turbid", SkyModelKind::CieClearTurbid}, {"intermediate", SkyModelKind::Intermediate},
      {"partly-overcast", SkyModelKind::PartlyOvercast}, {"uniform", SkyModelKind::Uniform},
      {"perez", SkyModelKind::Perez}};
  for (const auto& [n, k] : kNames)
    if (name == n) {
      kind = k;
      return;
    }
  throw InvalidArgument("sky = '" + std::string(name) + "' is not a sky model (" + std::string(kValid) + ")");
}

namespace {

// [Matsuura1987] as Radiance gensky/EnergyPlus use it (references/sky.md §2), φsky = sky altitude,
// φsun = solar altitude, both radians. Z1 > 0.33 and Z2 > 0 for every argument, so the ratio is finite.
double matsuura_z1(double sky_altitude_rad, double z1_sun) {
  return (z1_sun * (std::sin(3.59 * sky_altitude_rad - 0.009) + 2.31) + sky_altitude_rad + 4.799) / 2.326;
}
double matsuura_z2(double chi_rad, double sky_altitude_rad, double z2_sun) {
  return std::exp(-0.563 * chi_rad * (z2_sun * (sky_altitude_rad + 1.059) + 0.812));
}

}  // namespace

void RelativeSkyModel::init_sun(HorizontalAngles sun) {
  require_finite("sun altitude (rad)", sun.altitude_rad);
  require_finite("sun azimuth (rad)", sun.azimuth_rad);
  require_in_range("sun altitude", sun.altitude_rad, -kHalfPi, kHalfPi, "rad");
  // Twilight/night: the formulas see the sun on the horizon (header comment).
  m_sun_altitude_rad = std::clamp(sun.altitude_rad, 0.0, kHalfPi);
  m_sun = direction_from_horizontal(m_sun_altitude_rad, sun.azimuth_rad);
  if (m_sun_altitude_rad == kHalfPi) m_sun = Vec3{0.0, 0.0, 1.0};
}

RelativeSkyModel::RelativeSkyModel(SkyModelKind kind, int cie_type, HorizontalAngles sun) : m_kind(kind) {
  init_sun(sun);
  switch (kind) {
    case SkyModelKind::CieGeneral: {
      const CieSkyType& t = cie_sky_type(cie_type);
      m_cie_type = cie_type;
      // [ISO15469, eqs. 1–3]: f0 = 1 − c·exp(dπ/2).
      m_f0 = 1.0 - t.c * std::exp(t.d * kHalfPi);
      m_c = t.c; m_d = t.d; m_e = t.e; m_a = t.a; m_b = t.b;
      break;
    }
    case SkyModelKind::CieClear:
      // [Kittler1967; CIE1973; ISO15469-1997] (references/sky.md §2).
      m_f0 = 0.91; m_c = 10.0; m_d = -3.0; m_e = 0.45; m_a = -1.0; m_b = -0.32;
      break;
    case SkyModelKind::CieClearTurbid:
      m_f0 = 0.856; m_c = 16.0; m_d = -3.0; m_e = 0.30; m_a = -1.0; m_b = -0.32;
      break;
    case SkyModelKind::PartlyOvercast:
      // [IESRP21-1984] as in the thesis, correct form (references/sky.md §2).
      m_f0 = 0.526; m_c = 5.0; m_d = -1.5; m_e = 0.0; m_a = -1.0; m_b = -0.80;
      break;
    case SkyModelKind::Uniform:
    case SkyModelKind::CieOvercast:
      m_f0 = 1.0; m_c = 0.0; m_e = 0.0; m_a = 0.0;
      break;
    case SkyModelKind::Intermediate:
      m_z1_sun = 1.35 * std::sin(2.6 * m_sun_altitude_rad + 0.316);
      m_z2_sun = m_sun_altitude_rad - 0.008;
      break;
    case SkyModelKind::Perez:
      throw InvalidArgument("sky perez needs its coefficients (perez1993_distribution): use "
                            "RelativeSkyModel(PerezDistribution, sun) or relative_sky_model(SkySpec, sun)");
    case SkyModelKind::Tabulated:
      throw InvalidArgument("a tabulated sky needs its map: use RelativeSkyModel(SkyMapPtr, sun) or "
                            "relative_sky_model(SkySpec, sun) with SkySpec::map");
  }
  init_norm();
}

RelativeSkyModel::RelativeSkyModel(const PerezDistribution& perez, HorizontalAngles sun)
    : m_kind(SkyModelKind::Perez), m_perez(perez) {
  init_sun(sun);
  // [Perez1993, eq. 1] in the common form with f0 = 1; guards as perez.hpp documents them.
  m_clamp_factors = true;
  m_f0 = 1.0; m_c = perez.c; m_d = perez.d; m_e = perez.e; m_a = perez.a; m_b = std::min(perez.b, 0.0);
  if (perez.b >= 0.0) {
    // Gradation constant (1 + a)⁺: it cancels in the zenith normalisation unless it is 0.
    if (!(1.0 + perez.a > 0.0)) m_perez.degenerate = true;
    m_a = 0.0;
  }
  m_norm = 1.0;
  const double zenith_value = gradation_indicatrix(Vec3{0.0, 0.0, 1.0}, 1.0);
  if (!(zenith_value >= kPerezMinZenithValue)) m_perez.degenerate = true;
  if (m_perez.degenerate) {  // the uniform sky
    m_c = 0.0; m_e = 0.0; m_a = 0.0; m_d = -1.0; m_b = -1.0;
    return;
  }
  m_norm = 1.0 / zenith_value;
}

RelativeSkyModel::RelativeSkyModel(SkyMapPtr map, HorizontalAngles sun)
    : m_kind(SkyModelKind::Tabulated), m_map(std::move(map)) {
  if (!m_map) throw InvalidArgument("tabulated sky: no map given");
  init_sun(sun);
  m_map_zenith_cd_m2 = m_map->zenith_luminance_cd_m2();  // > 0 (SkyMap checks it)
}

void RelativeSkyModel::init_norm() {
  const double Zs = kHalfPi - m_sun_altitude_rad;
  const double cos_Zs = m_sun.z;
  if (m_kind == SkyModelKind::Intermediate) {
    // Normalised exactly at the zenith (φsky = π/2, χ = Zs) instead of the fitted Z3·Z4.
    m_norm = 1.0 / (matsuura_z1(kHalfPi, m_z1_sun) * matsuura_z2(Zs, kHalfPi, m_z2_sun));
  } else if (m_kind != SkyModelKind::CieOvercast) {
    const double f_sun = m_f0 + m_c * std::exp(m_d * Zs) + m_e * cos_Zs * cos_Zs;
    const double phi_zenith = 1.0 + m_a * std::exp(m_b);
    m_norm = 1.0 / (f_sun * phi_zenith);
  }
}

SkyExtension RelativeSkyModel::extension() const {
  switch (m_kind) {
    case SkyModelKind::CieOvercast: return SkyExtension::Polynomial;
    case SkyModelKind::Uniform: return SkyExtension::Constant;
    case SkyModelKind::Intermediate:
    case SkyModelKind::Tabulated: return SkyExtension::MirroredAltitude;
    default: return SkyExtension::MirroredGradation;
  }
}

double RelativeSkyModel::gradation_indicatrix(const Vec3& u, double cos_Z) const {
  double f = m_f0;
  if (m_c != 0.0 || m_e != 0.0) {
    const double cos_chi = glm::dot(u, m_sun);
    if (m_c != 0.0) f += m_c * std::exp(m_d * std::atan2(glm::length(glm::cross(u, m_sun)), cos_chi));
    f += m_e * cos_chi * cos_chi;
  }
  // cos Z ≤ 0 → horizon limit φ = 1 (b < 0 for every model using this form; Perez b ≥ 0 has a = 0 here).
  const double phi = (m_a != 0.0 && cos_Z > 0.0) ? 1.0 + m_a * std::exp(m_b / cos_Z) : 1.0;
  if (m_clamp_factors) return std::max(f, 0.0) * std::max(phi, 0.0) * m_norm;
  return f * phi * m_norm;
}

IndicatrixTable::IndicatrixTable(const RelativeSkyModel& model)
    : m_f0(model.m_f0), m_c(model.m_c), m_e(model.m_e), m_norm(model.m_norm), m_clamp(model.m_clamp_factors) {
  m_constant = model.m_kind == SkyModelKind::CieOvercast || model.m_kind == SkyModelKind::Uniform;
  m_has_exp = !m_constant && model.m_c != 0.0;
  if (!m_has_exp) return;
  const double d = model.m_d;
  m_h = std::sqrt(0.5) / kIntervals;
  const std::size_t n = kIntervals + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * m_h;
    const double a = 2.0 * std::asin(x), dchi = 2.0 / std::sqrt(1.0 - x * x);  // dχ/ds = 2/√(1 − s²)
    m_near[i] = std::exp(d * a);
    m_near_d[i] = m_near[i] * d * dchi;
    m_far[i] = std::exp(d * (kPi - a));  // χ = π − 2 asin c
    m_far_d[i] = -m_far[i] * d * dchi;
  }
}

double RelativeSkyModel::indicatrix(double cos_chi) const {
  switch (m_kind) {
    case SkyModelKind::CieOvercast:
    case SkyModelKind::Uniform:
      return 1.0;
    default: break;
  }
  double f = m_f0;
  if (m_c != 0.0) {
    const double c = std::clamp(cos_chi, -1.0, 1.0);
    const double chi = c > 0.9999 ? std::atan2(std::sqrt((1.0 - c) * (1.0 + c)), c) : std::acos(c);
    f += m_c * std::exp(m_d * chi);
  }
  f += m_e * cos_chi * cos_chi;
  if (m_clamp_factors) f = std::max(f, 0.0);
  return f * m_norm;
}

double RelativeSkyModel::gradation(double cos_Z) const {
  switch (m_kind) {
    case SkyModelKind::CieOvercast: return (1.0 + 2.0 * cos_Z) / 3.0;
    case SkyModelKind::Uniform: return 1.0;
    default: break;
  }
  const double phi = (m_a != 0.0 && cos_Z > 0.0) ? 1.0 + m_a * std::exp(m_b / cos_Z) : 1.0;
  return m_clamp_factors ? std::max(phi, 0.0) : phi;
}

double RelativeSkyModel::intermediate(const Vec3& u, double sky_altitude_rad) const {
  const double chi = angle_between_rad(u, m_sun);
  return matsuura_z1(sky_altitude_rad, m_z1_sun) * matsuura_z2(chi, sky_altitude_rad, m_z2_sun) * m_norm;
}

double RelativeSkyModel::relative_luminance(const Vec3& u) const {
  if (u.z < 0.0) return 0.0;
  switch (m_kind) {
    case SkyModelKind::CieOvercast:
      return (1.0 + 2.0 * u.z) / 3.0;  // [MoonSpencer1942; CIE1955]
    case SkyModelKind::Uniform:
      return 1.0;
    case SkyModelKind::Intermediate:
      return intermediate(u, std::atan2(u.z, std::hypot(u.x, u.y)));
    case SkyModelKind::Tabulated:
      return m_map->luminance_cd_m2(u) / m_map_zenith_cd_m2;
    default:
      return gradation_indicatrix(u, u.z);
  }
}

double RelativeSkyModel::extended_relative_luminance(const Vec3& u) const {
  switch (m_kind) {
    case SkyModelKind::CieOvercast:
      return (1.0 + 2.0 * u.z) / 3.0;  // polynomial continuation, band-limited
    case SkyModelKind::Uniform:
      return 1.0;
    case SkyModelKind::Intermediate:
      return intermediate(u, std::abs(std::atan2(u.z, std::hypot(u.x, u.y))));
    case SkyModelKind::Tabulated:
      return m_map->luminance_cd_m2(u) / m_map_zenith_cd_m2;  // the mirror image below the horizon
    default:
      return gradation_indicatrix(u, std::abs(u.z));
  }
}

void RelativeSkyModel::extended_relative_luminance(std::span<const Vec3> dirs, std::span<double> out) const {
  const std::size_t n = std::min(dirs.size(), out.size());
  for (std::size_t k = 0; k < n; ++k) out[k] = extended_relative_luminance(dirs[k]);
}

}  // namespace dl
