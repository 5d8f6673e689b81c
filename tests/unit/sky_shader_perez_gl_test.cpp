// The renderer's analytic sky (render/gl/sky_shader.hpp) for the Perez sky: its CPU mirror equals
// dl::Sky::luminance_cd_m2 above the horizon for an ordinary hour, an hour with b ≥ 0 (gradation
// clamped) and a degenerate hour (uniform). No GL context needed (built with the GL library only).

#include <cmath>

#include <gtest/gtest.h>

#include "daylight/conventions.hpp"
#include "daylight/sky.hpp"
#include "render/gl/sky_shader.hpp"

namespace {
constexpr double kSameFormulaRel = 1e-9;
}

TEST(SkyShaderPerez, MatchesTheLibrarySkyAboveTheHorizon) {
  struct Hour { double Ib, Id, alt_deg; } hours[] = {{600.0, 120.0, 40.0}, {1000.0, 134.0, 10.0}, {40.0, 13.7, 88.0}};
  for (const Hour& h : hours) {
    dl::SkySpec spec;
    spec.model = dl::SkyModelKind::Perez;
    spec.perez.direct_normal_irradiance_W_m2 = h.Ib;
    spec.perez.diffuse_horizontal_irradiance_W_m2 = h.Id;
    const dl::Sky sky(spec, {dl::deg_to_rad(h.alt_deg), dl::deg_to_rad(200.0)});
    const render::gl::SkyShaderParams p = render::gl::sky_shader_params(sky);
    for (int i = 0; i < 45; ++i)
      for (int j = 0; j < 72; ++j) {
        const dl::Vec3 u = dl::direction_from_spherical(dl::kHalfPi * (i + 0.5) / 45.0, dl::kTwoPi * j / 72.0);
        const double want = sky.luminance_cd_m2(u);
        EXPECT_NEAR(render::gl::sky_shader_luminance_cd_m2(p, u), want, kSameFormulaRel * want + 1e-9)
            << h.Ib << " " << h.Id << " at " << i << "," << j;
      }
  }
}
