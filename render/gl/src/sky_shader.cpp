#include "render/gl/sky_shader.hpp"

#include <algorithm>
#include <cmath>

#include "daylight/math.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_models.hpp"

namespace render::gl {
namespace {

// Unnormalised relative luminance of the formula, for cos Z > 0 (see sky_shader.hpp for the sources).
double unnormalised(const SkyShaderParams& p, const Vec3& u) {
  const Vec3 s = glm::normalize(p.sun_direction);
  const double cos_z = u.z;
  const double chi = std::atan2(glm::length(glm::cross(u, s)), glm::dot(u, s));
  switch (p.formula) {
    case SkyFormula::MoonSpencer:
      return (1.0 + 2.0 * cos_z) / 3.0;
    case SkyFormula::Matsuura: {
      const double gamma = dl::kHalfPi - dl::safe_acos(cos_z);
      const double h = dl::kHalfPi - dl::safe_acos(s.z);
      const double z1 =
          (1.35 * (std::sin(3.59 * gamma - 0.009) + 2.31) * std::sin(2.6 * h + 0.316) + gamma + 4.799) / 2.326;
      const double z2 = std::exp(-0.563 * chi * ((h - 0.008) * (gamma + 1.059) + 0.812));
      return z1 * z2;
    }
    case SkyFormula::GradationIndicatrix:
    default: {
      const double phi = cos_z > 0.0 ? 1.0 + p.a * std::exp(p.b / cos_z) : 1.0;
      const double cos_chi = std::cos(chi);
      const double f = p.f0 + p.c * std::exp(p.d * chi) + p.e * cos_chi * cos_chi;
      return f * phi;
    }
  }
}

}  // namespace

void normalise_at_zenith(SkyShaderParams& p) {
  if (p.formula == SkyFormula::MoonSpencer) {
    p.normalisation = 1.0;
    return;
  }
  p.normalisation = 1.0;
  const double at_zenith = unnormalised(p, Vec3{0.0, 0.0, 1.0});
  p.normalisation = at_zenith > 0.0 && std::isfinite(at_zenith) ? 1.0 / at_zenith : 0.0;
}

SkyShaderParams cie_general_sky_params(double a, double b, double c, double d, double e, double lz,
                                       const Vec3& sun, double lg) {
  SkyShaderParams p;
  p.formula = SkyFormula::GradationIndicatrix;
  p.a = a; p.b = b; p.c = c; p.d = d; p.e = e;
  p.f0 = 1.0 - c * std::exp(d * dl::kHalfPi);  // ISO 15469: f(χ) = 1 + c[exp(dχ) − exp(dπ/2)] + e cos²χ
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  p.sun_direction = sun;
  normalise_at_zenith(p);
  return p;
}

SkyShaderParams cie_clear_sky_params(bool turbid, double lz, const Vec3& sun, double lg) {
  SkyShaderParams p;
  p.a = -1.0; p.b = -0.32;
  p.f0 = turbid ? 0.856 : 0.91;
  p.c = turbid ? 16.0 : 10.0;
  p.d = -3.0;
  p.e = turbid ? 0.30 : 0.45;
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  p.sun_direction = sun;
  normalise_at_zenith(p);
  return p;
}

SkyShaderParams partly_overcast_sky_params(double lz, const Vec3& sun, double lg) {
  SkyShaderParams p;
  p.a = -1.0; p.b = -0.80;
  p.f0 = 0.526; p.c = 5.0; p.d = -1.5; p.e = 0.0;
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  p.sun_direction = sun;
  normalise_at_zenith(p);
  return p;
}

SkyShaderParams moon_spencer_sky_params(double lz, double lg) {
  SkyShaderParams p;
  p.formula = SkyFormula::MoonSpencer;
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  return p;
}

SkyShaderParams intermediate_sky_params(double lz, const Vec3& sun, double lg) {
  SkyShaderParams p;
  p.formula = SkyFormula::Matsuura;
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  p.sun_direction = sun;
  normalise_at_zenith(p);
  return p;
}

SkyShaderParams uniform_sky_params(double lz, double lg) {
  SkyShaderParams p;
  p.a = 0.0; p.c = 0.0; p.e = 0.0; p.f0 = 1.0;
  p.zenith_luminance_cd_m2 = lz;
  p.ground_luminance_cd_m2 = lg;
  return p;
}

SkyShaderParams sky_shader_params(const dl::Sky& sky) {
  const dl::RelativeSkyModel& m = sky.relative_model();
  const double lz = sky.zenith_luminance_cd_m2();
  const double lg = sky.ground_luminance_cd_m2();
  const Vec3 sun = m.model_sun_direction();
  switch (m.kind()) {
    case dl::SkyModelKind::CieGeneral: {
      const dl::CieSkyType& t = dl::cie_sky_type(m.cie_type());
      return cie_general_sky_params(t.a, t.b, t.c, t.d, t.e, lz, sun, lg);
    }
    case dl::SkyModelKind::CieOvercast: return moon_spencer_sky_params(lz, lg);
    case dl::SkyModelKind::CieClear: return cie_clear_sky_params(false, lz, sun, lg);
    case dl::SkyModelKind::CieClearTurbid: return cie_clear_sky_params(true, lz, sun, lg);
    case dl::SkyModelKind::Intermediate: return intermediate_sky_params(lz, sun, lg);
    case dl::SkyModelKind::PartlyOvercast: return partly_overcast_sky_params(lz, sun, lg);
    case dl::SkyModelKind::Perez: {
      // [Perez1993, eq. 1]: the common form with f0 = 1 and the coefficients the model evaluates
      // (sky_models.hpp: b ≥ 0 → a constant gradation, which cancels; degenerate → uniform).
      const dl::PerezDistribution& pd = *m.perez_distribution();
      if (pd.degenerate) return uniform_sky_params(lz, lg);
      const bool flat = pd.b >= 0.0;
      SkyShaderParams p = cie_general_sky_params(flat ? 0.0 : pd.a, flat ? -1.0 : pd.b, pd.c, pd.d, pd.e, lz, sun, lg);
      p.f0 = 1.0;
      normalise_at_zenith(p);
      return p;
    }
    case dl::SkyModelKind::Tabulated:
      // The renderer has no map texture: the background of an HDR sky is the uniform sky of the same
      // horizontal illuminance, L = Dv/π (the lighting, SH and sun, is the map's).
      return uniform_sky_params(sky.horizontal_sky_illuminance_lx() / dl::kPi, lg);
    case dl::SkyModelKind::Uniform:
    default: return uniform_sky_params(lz, lg);
  }
}

double sky_shader_luminance_cd_m2(const SkyShaderParams& p, const Vec3& dir) {
  const Vec3 u = glm::normalize(dir);
  if (!(u.z > 0.0)) return p.ground_luminance_cd_m2;
  const double n = p.formula == SkyFormula::MoonSpencer ? 1.0 : p.normalisation;
  return std::max(0.0, p.zenith_luminance_cd_m2 * n * unnormalised(p, u));
}

std::string_view sky_shader_glsl() {
  return R"GLSL(
// Analytic sky (render/gl/sky_shader.hpp documents the formulas and their sources).
float daylight_sky_luminance(vec3 dir, int formula, vec4 grad, vec4 ind, vec4 sun_ground) {
  vec3 u = normalize(dir);
  float cos_z = u.z;
  if (!(cos_z > 0.0)) return sun_ground.w;
  vec3 s = normalize(sun_ground.xyz);
  float chi = atan(length(cross(u, s)), dot(u, s));
  float rel;
  if (formula == 1) {
    rel = (1.0 + 2.0 * cos_z) / 3.0;
    return max(0.0, grad.z * rel);
  } else if (formula == 2) {
    const float half_pi = 1.57079632679;
    float gamma = half_pi - acos(clamp(cos_z, -1.0, 1.0));
    float h = half_pi - acos(clamp(s.z, -1.0, 1.0));
    float z1 = (1.35 * (sin(3.59 * gamma - 0.009) + 2.31) * sin(2.6 * h + 0.316) + gamma + 4.799) / 2.326;
    float z2 = exp(-0.563 * chi * ((h - 0.008) * (gamma + 1.059) + 0.812));
    rel = z1 * z2;
  } else {
    float phi = 1.0 + grad.x * exp(grad.y / cos_z);
    float cc = cos(chi);
    float f = ind.x + ind.y * exp(ind.z * chi) + ind.w * cc * cc;
    rel = f * phi;
  }
  return max(0.0, grad.z * rel);
}
)GLSL";
}

}  // namespace render::gl
