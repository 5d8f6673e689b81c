// Accuracy and cost of the renderer's sun shadow map (issue 13 item 3): for the cube scene of
// renderer_shadow_gl_test (tests/unit/shadow_scene.hpp: 1 m cube on a 4 m × 4 m ground, sun 45° high from the
// south, angular radius 0.2666°), per penumbra mode (physical with pcf_radius 1 and 0, fixed 3×3) ×
// shadow_map_size × bias scale (slope_bias, constant_bias and normal_offset_texels all × 0.25, 0.5, 1, 2), prints
//   - the 10–90 % penumbra width on the ground at the cube's far shadow edge (top north edge, 1 m high) and
//     its error against the closed form (shadowscene::ground_penumbra_width_m), the penumbra's 10–90 %
//     width in map texels (perpendicular to the sun);
//   - the 50 % edge position error (m; negative: the shadow is too short / light leaks under the edge,
//     positive: too long);
//   - acne: the fraction of pixels that are certainly sunlit (rays to 13 points over a disc of 2 × the
//     sun's radius all miss the cube) but render with V < 0.98, on the ground and on the cube's sunlit faces
//     (top and south), and leak: the fraction of certainly shadowed ground pixels with V > 0.02, from an
//     oblique 480 × 360 view; and acne on a faceted sphere (sphere_acne);
//   - the wall and CPU time of a 1280 × 720 frame of the scene (static sun: the filter's cost, the map reused).
// A program that prints a table; it never fails on time. Usage: bench_gl_shadow_accuracy [--quick]

#include <time.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "../unit/shadow_scene.hpp"
#include "bench_clock.hpp"
#include "render/gl/context.hpp"
#include "render/gl/renderer.hpp"

namespace {

using dl::Vec3;
using render::gl::RenderSettings;
using render::gl::SunPenumbra;

using bench::cpu_now_s;
using bench::wall_now_s;

// Ray o + t d (t > 0) against the cube [−c/2, c/2]² × [0, c] (slabs): the entry t and the entry face's normal.
bool hit_cube(const shadowscene::Params& p, const Vec3& o, const Vec3& d, double& t_hit, Vec3& normal) {
  const Vec3 lo{-0.5 * p.cube_m, -0.5 * p.cube_m, 0.0}, hi{0.5 * p.cube_m, 0.5 * p.cube_m, p.cube_m};
  double t0 = 1e-9, t1 = 1e30;
  int axis = -1;
  double sign = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // starts inside
  t_hit = t0;
  normal = Vec3{0.0};
  normal[axis] = sign;
  return true;
}

// 0 = sky, 1 = ground, 2 + axis*2 + (sign > 0) = a cube face.
int surface_at(const shadowscene::Params& p, const Vec3& o, const Vec3& d, Vec3& point, Vec3& normal) {
  double t_cube = 0.0;
  Vec3 n_cube{0.0};
  const bool cube = hit_cube(p, o, d, t_cube, n_cube);
  const double t_ground = d.z < 0.0 ? -o.z / d.z : -1.0;
  const bool ground = t_ground > 0.0 && std::abs(o.x + t_ground * d.x) <= p.ground_half_m &&
                      std::abs(o.y + t_ground * d.y) <= p.ground_half_m;
  if (cube && (!ground || t_cube < t_ground)) {
    point = o + t_cube * d;
    normal = n_cube;
    int axis = n_cube.x != 0.0 ? 0 : (n_cube.y != 0.0 ? 1 : 2);
    return 2 + 2 * axis + (n_cube[axis] > 0.0 ? 1 : 0);
  }
  if (ground) {
    point = o + t_ground * d;
    normal = {0.0, 0.0, 1.0};
    return 1;
  }
  return 0;
}

// +1 certainly lit, −1 certainly shadowed, 0 penumbra (or close to it): rays to the sun's centre and to 12
// points on a circle of 2 r around it.
int sun_class(const shadowscene::Params& p, const Vec3& point, const Vec3& normal) {
  const Vec3 s = p.sun_direction();
  const Vec3 e1 = glm::normalize(glm::cross(s, Vec3{0.0, 0.0, 1.0}));
  const Vec3 e2 = glm::cross(s, e1);
  const Vec3 o = point + 1e-6 * normal;
  int hits = 0;
  const int n = 13;
  for (int i = 0; i < n; ++i) {
    Vec3 d = s;
    if (i > 0) {
      const double phi = dl::kTwoPi * (i - 1) / (n - 1);
      d = glm::normalize(s + std::tan(2.0 * p.sun_angular_radius_rad) * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
    double t = 0.0;
    Vec3 nn{0.0};
    hits += hit_cube(p, o, d, t, nn) ? 1 : 0;
  }
  return hits == 0 ? 1 : (hits == n ? -1 : 0);
}

// Acne on a curved receiver: a faceted UV sphere (radius 1 m, 16 rings × 32 segments, as the golden test's)
// standing on the ground, seen from the south-east. Of its pixels that face the sun (n·s ≥ 0.3 for the true
// sphere's normal at the pixel ray's hit: far from the terminator, where the facets cannot shade each other),
// the fraction where the shadow-mapped sun term is < 0.98 of the unshadowed one (SunShadow::Off, same frame
// otherwise: the ratio of the two sun terms needs no normal).
double sphere_acne(render::gl::HeadlessContext& ctx, const shadowscene::Params& p, const RenderSettings& s) {
  shadowscene::Mesh mesh;
  const double g = p.ground_half_m;
  mesh.quad({-g, -g, 0}, {g, -g, 0}, {g, g, 0}, {-g, g, 0}, {0, 0, 1}, p.ground_reflectance, 4);
  const Vec3 c{0.0, 0.0, 1.0};
  const int rings = 16, segments = 32;
  const auto base = static_cast<std::uint32_t>(mesh.positions.size() / 3);
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= segments; ++i) {
      const Vec3 n = dl::direction_from_spherical(dl::kPi * j / rings, dl::kTwoPi * i / segments);
      for (int k = 0; k < 3; ++k) {
        mesh.positions.push_back(static_cast<float>(c[k] + n[k]));
        mesh.normals.push_back(static_cast<float>(n[k]));
      }
      mesh.reflectance.push_back(p.cube_reflectance);
      mesh.transfer.push_back(static_cast<float>(1.0 / std::sqrt(4.0 * dl::kPi)));
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const auto a = base + static_cast<std::uint32_t>(j * (segments + 1) + i);
      const auto b = a + 1, cc = a + static_cast<std::uint32_t>(segments + 1), d = cc + 1;
      mesh.indices.insert(mesh.indices.end(), {a, cc, d, a, d, b});
    }
  const int w = 320, h = 320;
  render::gl::Renderer r(ctx, w, h);
  r.set_scene(mesh.buffers());
  r.set_lighting(shadowscene::make_lighting(p));
  render::gl::Camera cam;
  cam.position = {2.5, -3.0, 2.0};
  cam.target = c;
  cam.vertical_fov_rad = dl::deg_to_rad(45.0);
  r.set_settings(s);
  r.render(cam);
  const render::ImageF shadowed = r.read_luminance();
  RenderSettings off = s;
  off.sun_shadow = render::gl::SunShadow::Off;
  r.set_settings(off);
  r.render(cam);
  const render::ImageF unshadowed = r.read_luminance();
  long lit = 0, acne = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = r.pixel_direction(cam, x, y), oc = cam.position - c;
      const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - 1.0);
      if (disc < 0.0) continue;
      const Vec3 n = glm::normalize(cam.position + (-b - std::sqrt(disc)) * d - c);
      if (glm::dot(n, p.sun_direction()) < 0.3) continue;
      const double sky = static_cast<double>(p.cube_reflectance) * p.sky_luminance_cd_m2;
      const double sun_off = static_cast<double>(unshadowed.at(x, y)) - sky;
      if (sun_off <= 0.0) continue;  // the ray and the facets disagree at the silhouette
      ++lit;
      acne += (static_cast<double>(shadowed.at(x, y)) - sky) / sun_off < 0.98;
    }
  return lit ? static_cast<double>(acne) / static_cast<double>(lit) : 0.0;
}

struct Row {
  double width_m = 0.0, edge_error_m = 0.0;
  bool found = false;
  double acne_ground = 0.0, acne_faces = 0.0, leak_ground = 0.0, acne_sphere = 0.0;
  double frame_wall_ms = 0.0, frame_cpu_ms = 0.0;
};

Row measure(render::gl::HeadlessContext& ctx, const shadowscene::Params& p, const RenderSettings& s) {
  Row row;
  const shadowscene::Mesh mesh = shadowscene::make_mesh(p);
  const render::gl::Lighting light = shadowscene::make_lighting(p);
  {  // edge profile from straight above (as renderer_shadow_gl_test)
    render::gl::Renderer r(ctx, 32, 256);
    r.set_scene(mesh.buffers());
    r.set_lighting(light);
    r.set_settings(s);
    const double y_edge = shadowscene::far_edge_y_m(p);
    const render::gl::Camera cam = shadowscene::camera_above(0.0, y_edge, 3.0, 0.3);
    r.render(cam);
    const shadowscene::EdgeProfile e = shadowscene::edge_profile(r, cam, r.read_luminance(), p, 8);
    const auto y10 = shadowscene::crossing_m(e, 0.1), y50 = shadowscene::crossing_m(e, 0.5),
               y90 = shadowscene::crossing_m(e, 0.9);
    row.found = y10 && y50 && y90;
    if (row.found) {
      row.width_m = *y90 - *y10;
      row.edge_error_m = *y50 - y_edge;
    }
  }
  {  // acne and leak from an oblique view
    const int w = 480, h = 360;
    render::gl::Renderer r(ctx, w, h);
    r.set_scene(mesh.buffers());
    r.set_lighting(light);
    r.set_settings(s);
    render::gl::Camera cam;
    cam.position = {2.4, -2.6, 2.2};
    cam.target = {0.0, 0.4, 0.3};
    cam.vertical_fov_rad = dl::deg_to_rad(55.0);
    r.render(cam);
    const render::ImageF lum = r.read_luminance();
    std::vector<int> id(static_cast<std::size_t>(w * h));
    std::vector<Vec3> pts(id.size()), nrm(id.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y * w + x);
        id[i] = surface_at(p, cam.position, r.pixel_direction(cam, x, y), pts[i], nrm[i]);
      }
    long lit_ground = 0, acne_ground = 0, lit_faces = 0, acne_faces = 0, dark_ground = 0, leak_ground = 0;
    for (int y = 1; y + 1 < h; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y * w + x);
        const int s_id = id[i];
        if (s_id == 0 || id[i - 1] != s_id || id[i + 1] != s_id || id[i - static_cast<std::size_t>(w)] != s_id ||
            id[i + static_cast<std::size_t>(w)] != s_id)
          continue;  // silhouettes: the rasteriser and the ray may disagree
        const double cos_i = glm::dot(nrm[i], p.sun_direction());
        if (cos_i < 0.1) continue;  // faces turned from the sun (or grazing)
        const double rho = static_cast<double>(s_id == 1 ? p.ground_reflectance : p.cube_reflectance);
        const double l0 = shadowscene::luminance_cd_m2(p, rho, nrm[i], 0.0);
        const double l1 = shadowscene::luminance_cd_m2(p, rho, nrm[i], 1.0);
        const double v = (static_cast<double>(lum.at(x, y)) - l0) / (l1 - l0);
        const int c = sun_class(p, pts[i], nrm[i]);
        if (c > 0) {
          if (s_id == 1) {
            ++lit_ground;
            acne_ground += v < 0.98;
          } else {
            ++lit_faces;
            acne_faces += v < 0.98;
          }
        } else if (c < 0 && s_id == 1) {
          ++dark_ground;
          leak_ground += v > 0.02;
        }
      }
    row.acne_ground = lit_ground ? static_cast<double>(acne_ground) / static_cast<double>(lit_ground) : 0.0;
    row.acne_faces = lit_faces ? static_cast<double>(acne_faces) / static_cast<double>(lit_faces) : 0.0;
    row.leak_ground = dark_ground ? static_cast<double>(leak_ground) / static_cast<double>(dark_ground) : 0.0;
  }
  row.acne_sphere = sphere_acne(ctx, p, s);
  {  // frame time, 1280 × 720, default view, static sun
    render::gl::Renderer r(ctx, 1280, 720);
    r.set_scene(mesh.buffers());
    r.set_lighting(light);
    r.set_settings(s);
    const render::gl::Camera cam = render::gl::frame_bounds(render::gl::focus_bounds_of(mesh.positions), 1280.0 / 720.0);
    r.render(cam);
    ctx.gl().Finish();
    const int frames = 6;
    const double w0 = wall_now_s(), c0 = cpu_now_s();
    for (int f = 0; f < frames; ++f) {
      r.render(cam);
      ctx.gl().Finish();
    }
    row.frame_wall_ms = 1e3 * (wall_now_s() - w0) / frames;
    row.frame_cpu_ms = 1e3 * (cpu_now_s() - c0) / frames;
  }
  return row;
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace

int main(int argc, char** argv) {
  render::gl::set_malloc_tunables_for_llvmpipe();
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  try {
    render::gl::HeadlessContext ctx;
    const shadowscene::Params p;
    const double expected_m = shadowscene::far_edge_width_10_90_m(p);
    std::printf("## Sun shadow map accuracy: 1 m cube on 4 m × 4 m ground, sun altitude 45°, r = 0.2666°\n");
    std::printf("Renderer: %s; load average at start: %s\n", ctx.renderer().c_str(), load_average().c_str());
    std::printf("Geometric 10–90 %% penumbra width on the ground at the far edge (top edge, h = 1 m): %.2f mm;\n"
                "bias ×k scales slope_bias (2), constant_bias (2) and normal_offset_texels (1.5) together.\n\n",
                1e3 * expected_m);
    std::printf("| penumbra | map size | texel [mm] | bias | penumbra 10–90 [texels] | width [mm] | width error | "
                "edge error [mm] | acne ground | acne cube faces | acne sphere | leak ground | frame wall [ms] | frame CPU [ms] |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const std::vector<int> sizes = quick ? std::vector<int>{2048} : std::vector<int>{512, 1024, 2048, 4096};
    // mode 0: physical, 1: physical with pcf_radius 0 (minimum radius ½ texel; bias ×1 only), 2: fixed 3×3.
    for (const int mode : {0, 1, 2})
      for (const int size : sizes)
        for (const double k : {0.25, 0.5, 1.0, 2.0}) {
          if (mode == 1 && k != 1.0) continue;
          RenderSettings s;
          s.sun_penumbra = mode == 2 ? SunPenumbra::Fixed : SunPenumbra::Physical;
          if (mode == 1) s.pcf_radius = 0;
          s.shadow_map_size = size;
          s.slope_bias = static_cast<float>(k) * s.slope_bias;
          s.constant_bias = static_cast<float>(k) * s.constant_bias;
          s.normal_offset_texels = static_cast<float>(k) * s.normal_offset_texels;
          const Row r = measure(ctx, p, s);
          const double texel_m = shadowscene::shadow_texel_m(p, size);
          const char* name = mode == 0 ? "physical" : (mode == 1 ? "physical, min r ½" : "fixed 3×3");
          if (r.found)
            std::printf("| %s | %d | %.2f | ×%.2g | %.1f | %.2f | %+.0f %% | %+.2f | %.2f %% | %.2f %% | %.2f %% | %.2f %% | %.1f | %.1f |\n",
                        name, size, 1e3 * texel_m, k, expected_m * std::sin(p.sun_altitude_rad) / texel_m,
                        1e3 * r.width_m, 100.0 * (r.width_m / expected_m - 1.0), 1e3 * r.edge_error_m,
                        100.0 * r.acne_ground, 100.0 * r.acne_faces, 100.0 * r.acne_sphere, 100.0 * r.leak_ground, r.frame_wall_ms,
                        r.frame_cpu_ms);
          else
            std::printf("| %s | %d | %.2f | ×%.2g | %.1f | no edge | | | %.2f %% | %.2f %% | %.2f %% | %.2f %% | %.1f | %.1f |\n",
                        name, size, 1e3 * texel_m, k, expected_m * std::sin(p.sun_altitude_rad) / texel_m,
                        100.0 * r.acne_ground, 100.0 * r.acne_faces, 100.0 * r.acne_sphere, 100.0 * r.leak_ground, r.frame_wall_ms,
                        r.frame_cpu_ms);
          std::fflush(stdout);
        }
    std::printf("\nload average at end: %s\n", load_average().c_str());
  } catch (const render::gl::ContextError& e) {
    std::printf("no OpenGL context (%s): shadow accuracy table skipped\n", e.what());
  }
  return 0;
}
