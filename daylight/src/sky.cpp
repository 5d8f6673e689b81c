// The absolute sky and its SH projection (see sky.hpp).

#include "daylight/sky.hpp"
#include "daylight/transfer_data.hpp"

#include <cmath>

#include "daylight/direct_sun.hpp"
#include "daylight/error.hpp"
#include "daylight/math.hpp"
#include "daylight/spherical_integration.hpp"
#include "daylight/zenith_luminance.hpp"

namespace dl {

std::string to_string(ZenithLuminanceModel m) {
  switch (m) {
    case ZenithLuminanceModel::Automatic: return "auto";
    case ZenithLuminanceModel::User: return "user";
    case ZenithLuminanceModel::Igawa: return "igawa";
    case ZenithLuminanceModel::KrochmannSeidl: return "krochmann";
    case ZenithLuminanceModel::Karayel: return "karayel";
    case ZenithLuminanceModel::FromDiffuseIlluminance: return "diffuse";
  }
  return "unknown";
}

ZenithLuminanceModel parse_zenith_luminance_model(std::string_view text) {
  for (auto m : {ZenithLuminanceModel::Automatic, ZenithLuminanceModel::User, ZenithLuminanceModel::Igawa,
                 ZenithLuminanceModel::KrochmannSeidl, ZenithLuminanceModel::Karayel,
                 ZenithLuminanceModel::FromDiffuseIlluminance})
    if (text == to_string(m)) return m;
  throw InvalidArgument("zenith model = '" + std::string(text) +
                        "' is not one of auto, user, igawa, krochmann, karayel, diffuse");
}

void SkySpec::validate() const {
  if (model == SkyModelKind::CieGeneral) cie_sky_type(cie_type);
  require_in_range("zenith luminance", zenith_luminance_cd_m2, 0.0, 1e6, "cd/m2");
  require_in_range("clear-sky index Kc", clear_sky_index, 0.0, 1.2);
  require_in_range("turbidity T", turbidity, 1.0, 10.0);
  require_in_range("diffuse horizontal illuminance", diffuse_horizontal_illuminance_lx, 0.0, 2e5, "lx");
  require_in_range("sun normal illuminance", sun_normal_illuminance_lx, 0.0, 1.5e5, "lx");
  require_in_range("ground reflectance", ground_reflectance, 0.0, 1.0);
  require_in_range("integration tolerance", integration_tolerance, 1e-14, 1e-2);
  if (model == SkyModelKind::Perez) perez.validate();
  if (model == SkyModelKind::Tabulated) {
    if (!map) throw InvalidArgument("sky hdr: no map given (SkySpec::map)");
    if (zenith_model == ZenithLuminanceModel::Igawa || zenith_model == ZenithLuminanceModel::KrochmannSeidl ||
        zenith_model == ZenithLuminanceModel::Karayel)
      throw InvalidArgument("zenith model = " + to_string(zenith_model) +
                            " does not apply to a tabulated sky (its level is the map's, a user value or a given Dv)");
  }
  if (sun_model == SunIlluminanceModel::User && sun_normal_illuminance_lx > 0.0 &&
      !sky_model_has_sun(model, cie_type))
    throw InvalidArgument("sun normal illuminance = " + format_value(sun_normal_illuminance_lx) +
                          " lx given for sky " + sky_model_name(model, cie_type) +
                          ", which has no direct sun (must be 0)");
}

bool sky_spec_has_sun(const SkySpec& spec) {
  if (spec.model != SkyModelKind::Tabulated) return sky_model_has_sun(spec.model, spec.cie_type);
  if (spec.sun_model == SunIlluminanceModel::User) return spec.sun_normal_illuminance_lx > 0.0;
  return spec.map && spec.map->sun().found;
}

double relative_illuminance_sr(const RelativeSkyModel& model, const Vec3& n_in, double relative_tolerance) {
  const Vec3 n = glm::normalize(n_in);
  if (const SkyMap* map = model.map()) return map->illuminance_lx(n) / map->zenith_luminance_cd_m2();
  const Vec3 s = model.model_sun_direction();
  auto f = [&](const Vec3& w) { return model.relative_luminance(w) * std::max(0.0, glm::dot(n, w)); };
  PolarIntegrationOptions opt;
  opt.relative_tolerance = relative_tolerance;
  const Vec3 up{0.0, 0.0, 1.0};
  if (n.z >= 1.0 - 1e-15) {
    opt.symmetry_axis = up;  // every model depends on Z and χ only: mirror symmetric about the sun's vertical
    return integrate_polar(s, std::span<const Vec3>(&up, 1), f, opt).value;
  }
  const Vec3 normals[2] = {up, n};
  return integrate_polar(s, normals, f, opt).value;
}

double diffuse_to_zenith_ratio_sr(const RelativeSkyModel& model, double relative_tolerance) {
  return relative_illuminance_sr(model, Vec3{0.0, 0.0, 1.0}, relative_tolerance);
}

namespace {
PerezConditions perez_conditions_of(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au) {
  return perez_conditions(spec.perez, sun.altitude_rad, perez_eccentricity_factor(spec.perez, earth_sun_distance_au));
}
}  // namespace

RelativeSkyModel relative_sky_model(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au) {
  spec.validate();
  if (spec.model == SkyModelKind::Tabulated) return RelativeSkyModel(spec.map, sun);
  if (spec.model == SkyModelKind::Perez)
    return RelativeSkyModel(perez_conditions_of(spec, sun, earth_sun_distance_au).distribution, sun);
  return RelativeSkyModel(spec.model, spec.model == SkyModelKind::CieGeneral ? spec.cie_type : 0, sun);
}

namespace {
// The sun a Sky of this spec uses: the map's separated sun for a Tabulated spec that asks for it.
HorizontalAngles effective_sun(const SkySpec& spec, HorizontalAngles sun) {
  if (spec.model == SkyModelKind::Tabulated && spec.sun_direction_from_map && spec.map && spec.map->sun().found)
    return spec.map->sun().angles;
  return sun;
}

// Dv/Lz of a spec's relative model for this sun, integrated adaptively (validates the spec first).
double integrated_ratio_sr(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au) {
  return diffuse_to_zenith_ratio_sr(relative_sky_model(spec, sun, earth_sun_distance_au), spec.integration_tolerance);
}
}  // namespace

Sky::Sky(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au, double sun_angular_radius)
    : Sky(spec, sun, earth_sun_distance_au, sun_angular_radius,
          integrated_ratio_sr(spec, effective_sun(spec, sun), earth_sun_distance_au)) {}

Sky::Sky(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au, double sun_angular_radius,
         double dv_over_lz_sr)
    : m_spec(spec), m_sun(effective_sun(spec, sun)), m_model(relative_sky_model(spec, m_sun, earth_sun_distance_au)),
      m_distance_au(earth_sun_distance_au) {
  require_in_range("Earth-sun distance", earth_sun_distance_au, 0.9, 1.1, "AU");
  if (!(dv_over_lz_sr > 0.0 && std::isfinite(dv_over_lz_sr)))
    throw InvalidArgument("Dv/Lz = " + format_value(dv_over_lz_sr) + " sr must be positive and finite");
  m_sun.azimuth_rad = wrap_two_pi(m_sun.azimuth_rad);
  m_sun_dir = direction_from_horizontal(m_sun);
  if (sun_angular_radius == kSunRadiusFromDistance) {
    m_sun_radius_rad = dl::sun_angular_radius_rad(earth_sun_distance_au);
  } else {
    require_in_range("sun angular radius", sun_angular_radius, 1e-6, 0.1, "rad");
    m_sun_radius_rad = sun_angular_radius;
  }
  init(dv_over_lz_sr);
}

void Sky::init(double dv_over_lz_sr) {
  const SkySpec& spec = m_spec;
  const HorizontalAngles sun = m_sun;
  const double earth_sun_distance_au = m_distance_au;
  m_Dv_over_Lz_sr = dv_over_lz_sr;

  const bool with_sun = sky_spec_has_sun(spec);
  const double h = sun.altitude_rad;
  ZenithLuminanceModel zm = spec.zenith_model;
  double Dv_given_lx = spec.diffuse_horizontal_illuminance_lx;
  if (spec.model == SkyModelKind::Perez) {
    m_perez = perez_conditions_of(spec, sun, earth_sun_distance_au);
    if (zm == ZenithLuminanceModel::Automatic) {
      zm = ZenithLuminanceModel::FromDiffuseIlluminance;
      Dv_given_lx = m_perez->diffuse_horizontal_illuminance_lx;
    }
  }
  if (spec.model == SkyModelKind::Tabulated && zm == ZenithLuminanceModel::Automatic) {
    zm = ZenithLuminanceModel::User;  // the map's own level: pixel values in cd/m²
    m_Lz_cd_m2 = spec.map->zenith_luminance_cd_m2();
  }
  if (zm == ZenithLuminanceModel::Automatic)
    zm = with_sun ? ZenithLuminanceModel::Karayel : ZenithLuminanceModel::KrochmannSeidl;
  switch (zm) {
    case ZenithLuminanceModel::Automatic:
    case ZenithLuminanceModel::User:
      if (spec.model != SkyModelKind::Tabulated || spec.zenith_model == ZenithLuminanceModel::User)
        m_Lz_cd_m2 = spec.zenith_luminance_cd_m2;
      break;
    case ZenithLuminanceModel::Igawa: m_Lz_cd_m2 = igawa_zenith_luminance_cd_m2(h, spec.clear_sky_index); break;
    case ZenithLuminanceModel::KrochmannSeidl: m_Lz_cd_m2 = krochmann_seidl_zenith_luminance_cd_m2(h); break;
    case ZenithLuminanceModel::Karayel: m_Lz_cd_m2 = karayel_zenith_luminance_cd_m2(h, spec.turbidity); break;
    case ZenithLuminanceModel::FromDiffuseIlluminance:
      m_Lz_cd_m2 = Dv_given_lx / m_Dv_over_Lz_sr;  // Dv/Lz ≥ ~1.3 sr, never 0
      break;
  }
  // The given Dv exactly (Lz·(Dv/Lz) may differ from it in the last bit).
  m_Dv_lx = zm == ZenithLuminanceModel::FromDiffuseIlluminance ? Dv_given_lx : m_Lz_cd_m2 * m_Dv_over_Lz_sr;

  if (with_sun && h > 0.0) {
    if (spec.sun_model == SunIlluminanceModel::User) m_E_vn_lx = spec.sun_normal_illuminance_lx;
    else if (m_perez) m_E_vn_lx = m_perez->direct_normal_illuminance_lx;
    else if (spec.model == SkyModelKind::Tabulated) m_E_vn_lx = spec.map->sun().normal_illuminance_lx;
    else m_E_vn_lx = direct_normal_illuminance_lx(h, spec.turbidity, earth_sun_distance_au);
  }
  // [RadianceGensky]: uniform ground of luminance ρ_g·E_h/π (Lambertian, lit by sky and sun).
  m_Lg_cd_m2 = spec.ground_reflectance * (m_Dv_lx + horizontal_sun_illuminance_lx()) / kPi;
}

SkySeries::SkySeries(const SkySpec& spec, double step_deg) : m_spec(spec) {
  spec.validate();
  require_in_range("SkySeries step", step_deg, 0.05, 5.0, "deg");
  const int n = static_cast<int>(std::ceil(90.0 / step_deg));
  m_step_rad = deg_to_rad(90.0 / n);
  if (spec.model == SkyModelKind::Perez || spec.model == SkyModelKind::Tabulated) return;  // not tabulated (sky.hpp)
  m_ratio_sr.resize(static_cast<std::size_t>(n) + 1);
  const int type = spec.model == SkyModelKind::CieGeneral ? spec.cie_type : 0;
  for (int k = 0; k <= n; ++k) {
    const RelativeSkyModel model(spec.model, type, {k * m_step_rad, 0.0});
    m_ratio_sr[static_cast<std::size_t>(k)] = dl::diffuse_to_zenith_ratio_sr(model, spec.integration_tolerance);
  }
}

double SkySeries::diffuse_to_zenith_ratio_sr(double sun_altitude_rad) const {
  if (m_ratio_sr.empty()) {
    const double h = std::clamp(sun_altitude_rad, -kHalfPi, kHalfPi);
    return integrated_ratio_sr(m_spec, {h, 0.0}, 1.0);
  }
  // Catmull–Rom through the tabulated values; clamped ends (h ≤ 0 → the horizon value, h ≥ 90° → zenith).
  const std::size_t n = m_ratio_sr.size() - 1;
  const double x = std::clamp(sun_altitude_rad / m_step_rad, 0.0, static_cast<double>(n));
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 1);
  const double t = x - static_cast<double>(i);
  auto at = [&](std::ptrdiff_t k) {
    // Beyond either end: the quadratic through the three end values (Dv/Lz is smooth in h on [0, 90°] but
    // neither even nor flat at the ends: the CIE indicatrix normalisation exp(d·Zs) has a kink at Zs = 0).
    const auto v = [&](std::size_t j) { return m_ratio_sr[j]; };
    if (k < 0) return 3.0 * v(0) - 3.0 * v(1) + v(2);
    if (static_cast<std::size_t>(k) > n) return 3.0 * v(n) - 3.0 * v(n - 1) + v(n - 2);
    return v(static_cast<std::size_t>(k));
  };
  const auto ii = static_cast<std::ptrdiff_t>(i);
  const double p0 = at(ii - 1), p1 = at(ii), p2 = at(ii + 1), p3 = at(ii + 2);
  return p1 + 0.5 * t * (p2 - p0 + t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
}

Sky SkySeries::at(HorizontalAngles sun, double earth_sun_distance_au, double sun_angular_radius_rad) const {
  require_in_range("sun altitude", sun.altitude_rad, -kHalfPi, kHalfPi, "rad");
  if (m_ratio_sr.empty()) return Sky(m_spec, sun, earth_sun_distance_au, sun_angular_radius_rad);
  return Sky(m_spec, sun, earth_sun_distance_au, sun_angular_radius_rad, diffuse_to_zenith_ratio_sr(sun.altitude_rad));
}

Sky make_sky(const SkySpec& spec, const Instant& instant, const Location& where, const Atmosphere& air,
             SunAlgorithm algorithm) {
  const SolarPosition pos = solar_position(instant, where, air, algorithm);
  return Sky(spec, pos.apparent(), pos.earth_sun_distance_au, pos.angular_radius_rad);
}

double Sky::luminance_cd_m2(const Vec3& u) const {
  return u.z >= 0.0 ? m_Lz_cd_m2 * m_model.relative_luminance(u) : m_Lg_cd_m2;
}

double Sky::extended_sky_luminance_cd_m2(const Vec3& u) const {
  return m_Lz_cd_m2 * m_model.extended_relative_luminance(u);
}

void Sky::extended_sky_luminance_cd_m2(std::span<const Vec3> dirs, std::span<double> out) const {
  m_model.extended_relative_luminance(dirs, out);
  const std::size_t n = std::min(dirs.size(), out.size());
  for (std::size_t k = 0; k < n; ++k) out[k] *= m_Lz_cd_m2;
}

double Sky::relative_luminance(const Vec3& u) const { return m_model.relative_luminance(u); }

std::string Sky::model_name() const {
  if (m_spec.model == SkyModelKind::Tabulated && m_spec.map) return "hdr:" + m_spec.map->name();
  return sky_model_name(m_spec.model, m_spec.cie_type);
}

double Sky::sun_solid_angle_sr() const { return kTwoPi * (1.0 - std::cos(m_sun_radius_rad)); }

double Sky::sun_disc_luminance_cd_m2() const { return m_E_vn_lx > 0.0 ? m_E_vn_lx / sun_solid_angle_sr() : 0.0; }

IlluminanceParts Sky::horizontal_illuminance() const {
  return {m_Dv_lx, 0.0, horizontal_sun_illuminance_lx()};
}

IlluminanceParts Sky::illuminance(const Vec3& n_in) const {
  const Vec3 n = glm::normalize(n_in);
  IlluminanceParts p;
  p.sky_lx = n.z >= 1.0 ? m_Dv_lx : m_Lz_cd_m2 * relative_illuminance_sr(m_model, n, 1e-2 * m_spec.integration_tolerance);
  p.ground_lx = m_Lg_cd_m2 * kPi * (1.0 - n.z) / 2.0;  // ∫_{z<0} max(n·ω,0) dω = π(1 − n_z)/2
  p.sun_lx = has_sun() ? m_E_vn_lx * std::max(0.0, glm::dot(n, m_sun_dir)) : 0.0;
  return p;
}

IlluminanceParts Sky::vertical_illuminance(double facing_azimuth_rad) const {
  return illuminance(direction_from_horizontal(0.0, facing_azimuth_rad));
}

double horizon_clipped_cosine_transfer(int bands, const Vec3& n_in, std::span<double> sky_transfer) {
  // One implementation of the horizon-clipped transfer in the library: transfer_data.hpp's exact lune
  // quadrature (tested there against brute-force integration and the clamped cosine).
  double ground = 0.0;
  unshadowed_transfer(bands, glm::normalize(n_in), sky_transfer, ground);
  return ground;
}

namespace {
int default_n_theta(int bands, int n_theta) { return n_theta > 0 ? n_theta : std::max(2 * bands, 24); }
int default_n_phi(int bands, int n_theta, int n_phi) {
  return n_phi > 0 ? n_phi : 2 * default_n_theta(bands, n_theta);
}
}  // namespace

SkyProjector::SkyProjector(int bands, int n_theta, int n_phi, sh::Window window)
    : m_quadrature(bands, default_n_theta(bands, n_theta), default_n_phi(bands, n_theta, n_phi)), m_window(window) {}

void SkyProjector::project(const Sky& sky, std::span<double> coefficients, std::span<double> scratch) const {
  const std::size_t n = scratch_size();
  if (scratch.size() < n)
    throw InvalidArgument("SkyProjector::project: scratch size = " + std::to_string(scratch.size()) +
                          " is smaller than the node count " + std::to_string(n));
  const std::span<double> samples = scratch.first(n);
  const RelativeSkyModel& model = sky.relative_model();
  const auto dirs = m_quadrature.directions();
  if (model.separable()) {
    // Lz·F(cos χ)·Φ(z) with Φ once per row of the rule (the nodes of a row share z); the mirrored
    // gradation takes |z|, the overcast polynomial its own continuation (sky_models.hpp).
    const bool mirrored = model.extension() == SkyExtension::MirroredGradation;
    const Vec3 s = model.model_sun_direction();
    const double Lz = sky.zenith_luminance_cd_m2();
    const auto n_phi = static_cast<std::size_t>(m_quadrature.n_phi());
    for (std::size_t row = 0; row < n; row += n_phi) {
      const double z = dirs[row].z;
      const double phi = Lz * model.gradation(mirrored ? std::abs(z) : z);
      for (std::size_t k = row; k < row + n_phi; ++k) samples[k] = phi * model.indicatrix(glm::dot(dirs[k], s));
    }
  } else {
    sky.extended_sky_luminance_cd_m2(dirs, samples);
  }
  m_quadrature.project(samples, coefficients);
  if (m_window != sh::Window::None) sh::apply_window(coefficients, bands(), m_window);
}

void SkyProjector::project(const Sky& sky, std::span<double> coefficients) const {
  std::vector<double> scratch(scratch_size());
  project(sky, coefficients, scratch);
}

}  // namespace dl
