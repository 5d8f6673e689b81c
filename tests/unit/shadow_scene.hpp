#pragma once
// The sun-shadow scene of renderer_shadow_gl_test and bench_gl_shadow_accuracy (no GoogleTest here): a cube
// standing on a square ground plane under a uniform sky and a sun from the south, its geometric penumbra in
// closed form, and the measurement of the rendered shadow edge from a camera looking straight down.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "daylight/conventions.hpp"
#include "render/gl/renderer.hpp"

namespace shadowscene {

using dl::Vec3;

/// The scene's parameters (metres, radians, cd/m², lx).
struct Params {
  double ground_half_m = 2.0;       ///< ground [−g, g]² at z = 0
  double cube_m = 1.0;              ///< cube [−c/2, c/2]² × [0, c]
  double sun_altitude_rad = dl::kPi / 4.0;
  double sun_azimuth_rad = dl::kPi;  ///< from the south: the shadow falls north (+y)
  double sun_angular_radius_rad = 0.004654;  ///< dl::Sky::sun_angular_radius_rad() at 1 AU (0.2666°)
  double sun_normal_illuminance_lx = 80000.0;
  double sky_luminance_cd_m2 = 5000.0;  ///< uniform: Σ L_i T_i = this for every vertex (T_00 = 1/√(4π))
  float ground_reflectance = 0.3f;
  float cube_reflectance = 0.5f;
  int ground_quads = 16;  ///< per side (the sun term is per fragment: the mesh density does not matter)

  Vec3 sun_direction() const { return dl::direction_from_horizontal(sun_altitude_rad, sun_azimuth_rad); }
};

struct Mesh {
  std::vector<float> positions, normals, reflectance, transfer;
  std::vector<std::uint32_t> indices;

  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& n, float rho, int subdiv) {
    const auto base = static_cast<std::uint32_t>(positions.size() / 3);
    for (int j = 0; j <= subdiv; ++j)
      for (int i = 0; i <= subdiv; ++i) {
        const double u = static_cast<double>(i) / subdiv, v = static_cast<double>(j) / subdiv;
        const Vec3 p = (1 - v) * ((1 - u) * a + u * b) + v * ((1 - u) * d + u * c);
        for (int k = 0; k < 3; ++k) {
          positions.push_back(static_cast<float>(p[k]));
          normals.push_back(static_cast<float>(n[k]));
        }
        reflectance.push_back(rho);
        // Clamped-cosine T_00 = (Â_0/π)·Y_00 = 1/√(4π): a uniform sky L gives Σ L_i T_i = L (white furnace).
        transfer.push_back(static_cast<float>(1.0 / std::sqrt(4.0 * dl::kPi)));
      }
    for (int j = 0; j < subdiv; ++j)
      for (int i = 0; i < subdiv; ++i) {
        const auto p0 = base + static_cast<std::uint32_t>(j * (subdiv + 1) + i);
        const auto p1 = p0 + 1, p3 = p0 + static_cast<std::uint32_t>(subdiv + 1), p2 = p3 + 1;
        indices.insert(indices.end(), {p0, p1, p2, p0, p2, p3});
      }
  }

  render::gl::SceneBuffers buffers() const {
    render::gl::SceneBuffers b;
    b.bands = 1;
    b.positions = positions;
    b.normals = normals;
    b.reflectance = reflectance;
    b.transfer = transfer;
    b.indices = indices;
    return b;
  }
};

inline Mesh make_mesh(const Params& p) {
  Mesh m;
  const double g = p.ground_half_m, h = 0.5 * p.cube_m, c = p.cube_m;
  m.quad({-g, -g, 0}, {g, -g, 0}, {g, g, 0}, {-g, g, 0}, {0, 0, 1}, p.ground_reflectance, p.ground_quads);
  const float rc = p.cube_reflectance;
  m.quad({-h, -h, c}, {h, -h, c}, {h, h, c}, {-h, h, c}, {0, 0, 1}, rc, 1);     // top
  m.quad({-h, -h, 0}, {h, -h, 0}, {h, -h, c}, {-h, -h, c}, {0, -1, 0}, rc, 1);  // south
  m.quad({h, -h, 0}, {h, h, 0}, {h, h, c}, {h, -h, c}, {1, 0, 0}, rc, 1);       // east
  m.quad({h, h, 0}, {-h, h, 0}, {-h, h, c}, {h, h, c}, {0, 1, 0}, rc, 1);       // north
  m.quad({-h, h, 0}, {-h, -h, 0}, {-h, -h, c}, {-h, h, c}, {-1, 0, 0}, rc, 1);  // west
  return m;
}

inline render::gl::Lighting make_lighting(const Params& p) {
  render::gl::Lighting l;
  l.sky_coefficients = {p.sky_luminance_cd_m2 * std::sqrt(4.0 * dl::kPi)};
  l.sun_direction = p.sun_direction();
  l.sun_normal_illuminance_lx = p.sun_normal_illuminance_lx;
  l.sun_angular_radius_rad = p.sun_angular_radius_rad;
  return l;
}

/// Luminance of a surface of reflectance ρ with normal n under the scene's light, sun visibility V:
/// ρ (L_sky + (E_vn/π) max(n·s, 0) V)  [renderer.hpp].
inline double luminance_cd_m2(const Params& p, double rho, const Vec3& n, double visibility) {
  return rho * (p.sky_luminance_cd_m2 +
                p.sun_normal_illuminance_lx / dl::kPi * std::max(glm::dot(n, p.sun_direction()), 0.0) * visibility);
}

/// Visible fraction of a uniform disc of radius 1 whose centre lies t radii above a straight edge (the
/// occluder below the edge): the circular segment's area / π, f(t) = 1 − (acos t − t√(1 − t²))/π, t ∈ [−1, 1]
/// (0 at t = −1, ½ at t = 0, 1 at t = 1).
inline double disc_visible_fraction(double t) {
  t = std::clamp(t, -1.0, 1.0);
  return 1.0 - (std::acos(t) - t * std::sqrt(1.0 - t * t)) / dl::kPi;
}
/// The t where disc_visible_fraction(t) = f, f ∈ (0, 1), by bisection (f = 0.9: t ≈ 0.687).
inline double disc_edge_offset(double f) {
  double lo = -1.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (disc_visible_fraction(mid) < f ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Geometric penumbra on the ground of a horizontal edge at height h_m, perpendicular to the sun's azimuth,
/// for a sun of altitude α and angular radius r (a uniform disc, as the renderer draws it).
///
/// Derivation: a ground point at horizontal distance x beyond the edge (away from the sun) sees the edge at
/// elevation β = atan(h/x). Near the sun's azimuth the edge is a straight line across the disc (its
/// curvature over 2r is O(r²)), so the point sees the fraction f((α − β)/r) of the disc
/// (disc_visible_fraction; the disc is above the edge when α > β). The fraction f lies between f₁ and f₂
/// where β ∈ [α − t₂r, α − t₁r] with t = disc_edge_offset(f), i.e. x ∈ [h cot(α − t₁r), h cot(α − t₂r)]:
///   width(f₁ → f₂) = h [cot(α − t₂ r) − cot(α − t₁ r)]  (m, along the ground in the sun's azimuth)
/// For the 10–90 % width t₂ = −t₁ = disc_edge_offset(0.9) ≈ 0.687, and the full width (0 → 1) is
/// h [cot(α − r) − cot(α + r)] = h sin 2r / (sin(α − r) sin(α + r)) ≈ 2 r h / sin²α (cf. the perpendicular
/// width 2 r h / sin α of the PCSS formula w = 2 (d_r − d_o) tan r with d_r − d_o = h / sin α, stretched by
/// 1 / sin α on the ground). The 50 % point lies at x = h cot α.
/// Domain: 0 < r < α < π/2 − r; at the horizon (α → r) the width diverges (cot(α − r) → ∞).
inline double ground_penumbra_width_m(double h_m, double alpha_rad, double r_rad, double f_from, double f_to) {
  const double t1 = disc_edge_offset(f_from), t2 = disc_edge_offset(f_to);
  return h_m * (1.0 / std::tan(alpha_rad - t2 * r_rad) - 1.0 / std::tan(alpha_rad - t1 * r_rad));
}

/// A camera straight above the ground point (x, y), at height_m, whose vertical view covers span_m on the
/// ground (image rows run along y, row 0 = north).
inline render::gl::Camera camera_above(double x_m, double y_m, double height_m, double span_m) {
  render::gl::Camera cam;
  cam.position = {x_m, y_m, height_m};
  cam.target = {x_m, y_m, 0.0};
  cam.up = {0.0, 1.0, 0.0};
  cam.vertical_fov_rad = 2.0 * std::atan(0.5 * span_m / height_m);
  return cam;
}

/// The ground point a pixel (centre) sees, z = 0.
inline Vec3 ground_point(const render::gl::Renderer& r, const render::gl::Camera& cam, double x, double y) {
  const Vec3 d = r.pixel_direction(cam, x, y);
  return cam.position + (-cam.position.z / d.z) * d;
}

struct EdgeProfile {
  std::vector<double> y_m, visibility;  ///< ascending y; V = (L − L_shadow) / (L_sun − L_shadow)
};

/// The rendered profile across an edge along y, from an image of camera_above(): per row, the mean
/// luminance of the central `columns` columns, normalised with the closed-form full-shadow and full-sun
/// luminances of the ground.
inline EdgeProfile edge_profile(const render::gl::Renderer& r, const render::gl::Camera& cam, const render::ImageF& lum,
                                const Params& p, int columns) {
  const double l_shadow = luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 0.0);
  const double l_sun = luminance_cd_m2(p, p.ground_reflectance, {0, 0, 1}, 1.0);
  EdgeProfile e;
  const int x0 = lum.width() / 2 - columns / 2;
  for (int y = lum.height() - 1; y >= 0; --y) {  // row 0 = north: bottom row first for ascending y
    double sum = 0.0;
    for (int x = x0; x < x0 + columns; ++x) sum += static_cast<double>(lum.at(x, y));
    e.y_m.push_back(ground_point(r, cam, lum.width() / 2.0 - 0.5, y).y);
    e.visibility.push_back((sum / columns - l_shadow) / (l_sun - l_shadow));
  }
  return e;
}

/// The y where V first reaches `level` coming from the shadow side (low y), linear between rows.
inline std::optional<double> crossing_m(const EdgeProfile& e, double level) {
  for (std::size_t i = 1; i < e.y_m.size(); ++i)
    if (e.visibility[i - 1] < level && e.visibility[i] >= level) {
      const double f = (level - e.visibility[i - 1]) / (e.visibility[i] - e.visibility[i - 1]);
      return e.y_m[i - 1] + f * (e.y_m[i] - e.y_m[i - 1]);
    }
  return std::nullopt;
}

/// The far edge of the cube's shadow (cast by the top north edge): its geometric 50 % position (y, m) and
/// 10–90 % width (m) on the ground, for a sun from the south.
inline double far_edge_y_m(const Params& p) {
  return 0.5 * p.cube_m + p.cube_m / std::tan(p.sun_altitude_rad);
}
inline double far_edge_width_10_90_m(const Params& p) {
  return ground_penumbra_width_m(p.cube_m, p.sun_altitude_rad, p.sun_angular_radius_rad, 0.1, 0.9);
}

/// Light-space texel of the renderer's shadow map for this scene (renderer.cpp: the map covers the bounding
/// sphere, radius × 1.01): metres perpendicular to the sun.
inline double shadow_texel_m(const Params& p, int map_size) {
  const double g = p.ground_half_m;
  const double radius = 0.5 * std::sqrt(8.0 * g * g + p.cube_m * p.cube_m) * 1.01;
  return 2.0 * radius / map_size;
}

}  // namespace shadowscene
