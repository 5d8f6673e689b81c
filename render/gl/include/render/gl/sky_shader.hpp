#pragma once
// The analytic sky of the renderer's background, evaluated per pixel in GLSL, with a double-precision
// CPU mirror of exactly the same formula (for tests) and converters from the sky models' parameters.
//
// Relative luminance above the horizon (Z zenith angle of the view direction, χ its angle to the sun):
//   GradationIndicatrix   L/Lz = N · f(χ) · φ(Z),  φ(Z) = 1 + a·exp(b / cos Z),  f(χ) = f0 + c·exp(d·χ) + e·cos²χ
//     - CIE general sky [ISO15469, CIE S 011/E:2003, eqs. for φ and f]: f0 = 1 − c·exp(d·π/2), any type 1–15;
//     - CIE clear sky [CIE 22-1973 / Kittler]: a = −1, b = −0.32, f0 = 0.91, c = 10, d = −3, e = 0.45;
//       turbid variant f0 = 0.856, c = 16, e = 0.30;
//     - IES partly cloudy (the thesis' "partly overcast") [IES RP-21-1984]: a = −1, b = −0.80, f0 = 0.526,
//       c = 5, d = −1.5, e = 0;
//     - uniform: a = 0, c = 0, e = 0, f0 = 1;
//     N = 1 / (f(Zs)·φ(0)) so that L(zenith) = Lz (computed on the CPU by evaluating the formula at +z).
//   MoonSpencer           L/Lz = (1 + 2 cos Z) / 3   [Moon & Spencer 1942; CIE 1955 overcast sky]
//   Matsuura              L/Lz = N · Z1 · Z2 (intermediate sky as in Radiance gensky ±i) with sky altitude
//     γ = π/2 − Z and sun altitude h: Z1 = [1.35 (sin(3.59 γ − 0.009) + 2.31) sin(2.6 h + 0.316) + γ + 4.799]
//     / 2.326, Z2 = exp(−0.563 χ [(h − 0.008)(γ + 1.059) + 0.812]), N = 1/(Z1·Z2 at the zenith).
// Units: Lz and the result in cd/m²; angles in radians. Domain: view directions with cos Z > 0 (above the
// horizon); at and below the horizon (cos Z ≤ 0) the background shows the uniform ground luminance L_g.
// Singular points: cos Z → 0⁺ gives exp(b / cos Z) → 0 (b < 0), i.e. the limit φ = 1 — never NaN;
// χ is computed as atan2(|u × s|, u · s), accurate at the sun.

#include <string_view>

#include "daylight/conventions.hpp"

namespace dl { class Sky; }

namespace render::gl {

using Vec3 = dl::Vec3;

enum class SkyFormula : int { GradationIndicatrix = 0, MoonSpencer = 1, Matsuura = 2 };

struct SkyShaderParams {
  SkyFormula formula = SkyFormula::GradationIndicatrix;
  double a = 0.0, b = -1.0;             ///< gradation φ(Z) = 1 + a exp(b / cos Z)
  double f0 = 1.0, c = 0.0, d = -1.0, e = 0.0;  ///< indicatrix f(χ) = f0 + c exp(dχ) + e cos²χ
  double normalisation = 1.0;           ///< N (dimensionless)
  double zenith_luminance_cd_m2 = 0.0;  ///< Lz, ≥ 0
  double ground_luminance_cd_m2 = 0.0;  ///< L_g shown at and below the horizon, ≥ 0
  Vec3 sun_direction{0.0, 0.0, 1.0};    ///< unit ENU vector (may be below the horizon)
};

/// Sets N so that the relative luminance at the zenith is 1 (no-op for MoonSpencer).
void normalise_at_zenith(SkyShaderParams& params);

/// CIE general sky with the standard's a…e (f0 = 1 − c·exp(d π/2)), normalised.
SkyShaderParams cie_general_sky_params(double a, double b, double c, double d, double e,
                                       double zenith_luminance_cd_m2, const Vec3& sun_direction,
                                       double ground_luminance_cd_m2);
SkyShaderParams cie_clear_sky_params(bool turbid, double zenith_luminance_cd_m2, const Vec3& sun_direction,
                                     double ground_luminance_cd_m2);
SkyShaderParams partly_overcast_sky_params(double zenith_luminance_cd_m2, const Vec3& sun_direction,
                                           double ground_luminance_cd_m2);
SkyShaderParams moon_spencer_sky_params(double zenith_luminance_cd_m2, double ground_luminance_cd_m2);
SkyShaderParams intermediate_sky_params(double zenith_luminance_cd_m2, const Vec3& sun_direction,
                                        double ground_luminance_cd_m2);
SkyShaderParams uniform_sky_params(double zenith_luminance_cd_m2, double ground_luminance_cd_m2);

/// The background of a dl::Sky: its model (RelativeSkyModel kind and CIE type), the model's sun
/// direction (altitude clamped to [0, π/2], sky_models.hpp), Lz and L_g. Agrees with
/// Sky::luminance_cd_m2 (a test checks it at sampled directions). A tabulated (HDR map) sky is drawn as
/// the uniform sky of its horizontal illuminance, L = Dv/π: the background has no map texture.
SkyShaderParams sky_shader_params(const dl::Sky& sky);

/// CPU mirror (double) of the GLSL: luminance in cd/m² of the background in unit direction `dir`
/// (no sun disc).
double sky_shader_luminance_cd_m2(const SkyShaderParams& params, const Vec3& dir);

/// GLSL (450 core) source of
///   float daylight_sky_luminance(vec3 dir, int formula, vec4 grad, vec4 ind, vec4 sun_ground)
/// with grad = (a, b, N·Lz, unused), ind = (f0, c, d, e), sun_ground = (sun direction xyz, L_g).
std::string_view sky_shader_glsl();

}  // namespace render::gl
