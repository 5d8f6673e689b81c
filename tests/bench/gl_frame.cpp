// Frame-time benchmark of the GL PRT renderer (issue 5 §6). Prints two tables:
//  1. the per-frame CPU update (sun position, Sky, SH projection, upload) for 16 and 25 coefficients;
//  2. frame time at 1280×720 for 50k and 1M vertices with 16 and 25 coefficients, static sun (shadow map
//     reused) and moving sun (shadow map re-rendered every frame), wall and CPU time per frame and the
//     process CPU time (all llvmpipe threads). On llvmpipe the "GPU" is the CPU: compare wall times only on
//     the same machine, and read CPU/frame as the work done when the machine is shared.
// Usage: bench_gl_frame [--quick]   (--quick: 50k only, for a smoke run)

#include <malloc.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <string>
#include <vector>

#include "daylight/glazing.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"
#include "bench_clock.hpp"
#include "render/gl/context.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_lighting.hpp"

namespace {

using bench::cpu_now_s;
using bench::wall_now_s;

// A rolling terrain (heightfield) of about `target_vertices` vertices over 200 m × 200 m with
// clamped-cosine transfer of `bands` bands (the cost of the shader does not depend on the values).
struct Terrain {
  std::vector<float> positions, normals, reflectance, transfer, ground;
  std::vector<std::uint32_t> indices;
};

Terrain make_terrain(std::size_t target_vertices, int bands) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(target_vertices))));
  const std::size_t k = static_cast<std::size_t>(bands * bands);
  Terrain t;
  const std::size_t nv = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  t.positions.reserve(3 * nv);
  t.normals.reserve(3 * nv);
  t.reflectance.assign(nv, 0.3f);
  t.transfer.resize(nv * k);
  t.ground.assign(nv, 0.0f);
  std::vector<double> tv(k);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -100.0 + 200.0 * i / (n - 1), y = -100.0 + 200.0 * j / (n - 1);
      const double z = 3.0 * std::sin(0.08 * x) * std::cos(0.06 * y);
      const dl::Vec3 nrm = glm::normalize(dl::Vec3{-0.24 * std::cos(0.08 * x) * std::cos(0.06 * y),
                                                   0.18 * std::sin(0.08 * x) * std::sin(0.06 * y), 1.0});
      t.positions.insert(t.positions.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
      t.normals.insert(t.normals.end(), {static_cast<float>(nrm.x), static_cast<float>(nrm.y), static_cast<float>(nrm.z)});
      const std::size_t v = static_cast<std::size_t>(j) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
      if (v < 64 || (i % 16 == 0 && j % 16 == 0)) dl::sh::clamped_cosine_transfer(bands, nrm, tv);  // sampled
      for (std::size_t c = 0; c < k; ++c) t.transfer[v * k + c] = static_cast<float>(tv[c]);
      t.ground[v] = static_cast<float>(0.5 * (1.0 - nrm.z));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * n + i), b = a + 1, c = a + static_cast<std::uint32_t>(n),
                 d = c + 1;
      t.indices.insert(t.indices.end(), {a, b, d, a, d, c});
    }
  return t;
}

dl::Sky make_sky(double jd_ut) {
  const dl::Instant instant = dl::Instant::from_jd_ut(jd_ut, 69.0);
  const dl::Location where = dl::Location::from_degrees(48.14, 11.58, 520.0);
  const dl::SolarPosition sun = dl::solar_position(instant, where);
  dl::SkySpec spec;
  spec.model = dl::SkyModelKind::CieGeneral;
  spec.cie_type = 12;
  return dl::Sky(spec, sun.apparent(), sun.earth_sun_distance_au, sun.angular_radius_rad);
}

void cpu_update_table() {
  std::printf("\n## Per-frame CPU update (sun position + Sky + SH projection + upload), %s\n", "mean of 200 frames");
  std::printf("Sky ctor: `integrated` = dl::Sky (adaptive Dv/Lz per frame); `series` = dl::SkySeries::at (Dv/Lz\n"
              "tabulated once per sky model, < 1e-6 relative).\n\n");
  std::printf("| coefficients | Sky | sun SPA [ms] | Sky ctor [ms] | SH projection [ms] | total wall [ms] | total CPU [ms] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const double jd0 = dl::julian_day(2024, 6, 21.25);
  dl::SkySpec spec;
  spec.cie_type = 12;
  const dl::SkySeries series(spec);
  for (const int bands : {4, 5})
    for (const bool use_series : {false, true}) {
      render::gl::LightingUpdater updater(bands);
      const int frames = 200;
      double t_sun = 0.0, t_sky = 0.0, t_proj = 0.0;
      const double w0 = wall_now_s(), c0 = cpu_now_s();
      for (int f = 0; f < frames; ++f) {
        const double jd = jd0 + f * (1.0 / 1440.0);  // one minute per frame
        const double a = wall_now_s();
        const dl::SolarPosition sun = dl::solar_position(dl::Instant::from_jd_ut(jd, 69.0),
                                                         dl::Location::from_degrees(48.14, 11.58, 520.0));
        const double b = wall_now_s();
        const dl::Sky sky = use_series ? series.at(sun.apparent(), sun.earth_sun_distance_au, sun.angular_radius_rad)
                                       : dl::Sky(spec, sun.apparent(), sun.earth_sun_distance_au, sun.angular_radius_rad);
        const double c = wall_now_s();
        updater.update(sky);
        const double d = wall_now_s();
        t_sun += b - a;
        t_sky += c - b;
        t_proj += d - c;
      }
      const double w1 = wall_now_s(), c1 = cpu_now_s();
      std::printf("| %d | %s | %.4f | %.4f | %.4f | %.4f | %.4f |\n", bands * bands, use_series ? "series" : "integrated",
                  1e3 * t_sun / frames, 1e3 * t_sky / frames, 1e3 * t_proj / frames, 1e3 * (w1 - w0) / frames,
                  1e3 * (c1 - c0) / frames);
    }
}

void frame_table(render::gl::HeadlessContext& ctx, bool quick) {
  std::printf("\n## Frame time at 1280×720 on %s\n", ctx.renderer().c_str());
  std::printf("| vertices | coefficients | sun | frames | wall/frame [ms] | CPU/frame [ms] | fps (wall) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<std::size_t> sizes = {50000};
  if (!quick) sizes.push_back(1000000);
  const double jd0 = dl::julian_day(2024, 6, 21.4);
  for (const std::size_t nv : sizes)
    for (const int bands : {4, 5}) {
      Terrain t = make_terrain(nv, bands);
      render::gl::Renderer renderer(ctx, 1280, 720);
      render::gl::SceneBuffers sb;
      sb.bands = bands;
      sb.positions = t.positions;
      sb.normals = t.normals;
      sb.reflectance = t.reflectance;
      sb.transfer = t.transfer;
      sb.ground_transfer = t.ground;
      sb.indices = t.indices;
      renderer.set_scene(sb);
      render::gl::LightingUpdater updater(bands);
      renderer.set_lighting(updater.update(make_sky(jd0)));
      const render::gl::Camera cam = render::gl::frame_bounds(renderer.scene_bounds(), 1280.0 / 720.0);
      renderer.render(cam);  // warm-up (shader JIT, first shadow map)
      ctx.gl().Finish();
      if (nv < 100000 && bands == 5) {
        // Where the time goes (50k vertices, 25 coefficients, static sun).
        struct Variant { const char* name; render::gl::RenderSettings s; };
        std::vector<Variant> variants;
        variants.push_back({"full (shadow map, physical penumbra, sky)", {}});
        render::gl::RenderSettings v = {};
        v.sun_penumbra = render::gl::SunPenumbra::Fixed;
        variants.push_back({"fixed PCF 3x3 (the former default)", v});
        v.pcf_radius = 0;
        variants.push_back({"fixed PCF 1 tap", v});
        v.pcf_radius = 2;
        variants.push_back({"fixed PCF 5x5", v});
        v = {};
        v.sun_shadow = render::gl::SunShadow::Off;
        variants.push_back({"no shadow", v});
        v.draw_sky = false;
        variants.push_back({"no shadow, no sky", v});
        v.sun_term = false;
        v.sky_term = false;
        variants.push_back({"no lighting at all (raster only)", v});
        // `moving`: a new sun every frame (shadow map, and with panes the sun-transmittance map, re-rendered).
        auto time_variant = [&](const char* name, bool moving) {
          renderer.render(cam);
          ctx.gl().Finish();
          const int frames = 8;
          const double w0 = wall_now_s(), c0 = cpu_now_s();
          for (int f = 0; f < frames; ++f) {
            if (moving) renderer.set_lighting(updater.update(make_sky(jd0 + (f + 1) * (10.0 / 1440.0))));
            renderer.render(cam);
            ctx.gl().Finish();
          }
          std::printf("|   variant: %s | | | %d | %.1f | %.1f | |\n", name, frames,
                      1e3 * (wall_now_s() - w0) / frames, 1e3 * (cpu_now_s() - c0) / frames);
        };
        for (const auto& var : variants) {
          renderer.set_settings(var.s);
          time_variant(var.name, false);
        }
        // The shadow filter's cost, physical penumbra vs the fixed 3×3 PCF: interleaved rounds of 2 frames
        // each, so that the load of a shared machine drifts over both alike (the map is not re-rendered: the
        // penumbra mode does not change it).
        {
          render::gl::RenderSettings modes[2] = {{}, {}};
          modes[1].sun_penumbra = render::gl::SunPenumbra::Fixed;
          double wall_s[2] = {0.0, 0.0}, cpu_s[2] = {0.0, 0.0};
          const int rounds = 12, per_round = 2;
          for (int round = 0; round < rounds; ++round)
            for (int m = 0; m < 2; ++m) {
              renderer.set_settings(modes[m]);
              renderer.render(cam);
              ctx.gl().Finish();
              const double w0 = wall_now_s(), c0 = cpu_now_s();
              for (int f = 0; f < per_round; ++f) {
                renderer.render(cam);
                ctx.gl().Finish();
              }
              wall_s[m] += wall_now_s() - w0;
              cpu_s[m] += cpu_now_s() - c0;
            }
          const char* names[2] = {"A/B interleaved: physical penumbra (PCSS)", "A/B interleaved: fixed PCF 3x3"};
          for (int m = 0; m < 2; ++m)
            std::printf("|   variant: %s | | | %d | %.1f | %.1f | |\n", names[m], rounds * per_round,
                        1e3 * wall_s[m] / (rounds * per_round), 1e3 * cpu_s[m] / (rounds * per_round));
        }
        renderer.set_settings({});
        // Glazing: 16 horizontal clear panes of 20 m × 20 m, 8 m above the terrain's centre (a third of
        // the view), then back-side transfer arrays (the front's data: the cost is the same).
        Terrain glazed = t;
        const std::vector<dl::Glazing> panes = {dl::Glazing{}};
        std::vector<std::int32_t> triangle_pane(t.indices.size() / 3, -1);
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            const auto base = static_cast<std::uint32_t>(glazed.positions.size() / 3);
            for (const auto& [dx, dy] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
              glazed.positions.insert(glazed.positions.end(), {-44.0f + 22.0f * static_cast<float>(i + dx) - 2.0f * static_cast<float>(dx),
                                                               -44.0f + 22.0f * static_cast<float>(j + dy) - 2.0f * static_cast<float>(dy), 8.0f});
              glazed.normals.insert(glazed.normals.end(), {0.0f, 0.0f, 1.0f});
              glazed.reflectance.push_back(0.0f);
              glazed.ground.push_back(0.0f);
              glazed.transfer.insert(glazed.transfer.end(), static_cast<std::size_t>(bands * bands), 0.0f);
            }
            glazed.indices.insert(glazed.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
            triangle_pane.insert(triangle_pane.end(), {0, 0});
          }
        render::gl::SceneBuffers gb = sb;
        gb.positions = glazed.positions;
        gb.normals = glazed.normals;
        gb.reflectance = glazed.reflectance;
        gb.transfer = glazed.transfer;
        gb.ground_transfer = glazed.ground;
        gb.indices = glazed.indices;
        gb.panes = panes;
        gb.triangle_pane = triangle_pane;
        renderer.set_scene(gb);
        time_variant("16 panes (transparent pass + sun-transmittance map), static sun", false);
        time_variant("16 panes, moving sun", true);
        render::gl::SceneBuffers bb = sb;
        bb.back_transfer = t.transfer;
        bb.back_ground_transfer = t.ground;
        renderer.set_scene(bb);
        time_variant("no panes, back-side transfer arrays", false);
        renderer.set_scene(sb);
        time_variant("no panes, moving sun", true);
        renderer.set_lighting(updater.update(make_sky(jd0)));
      }
      for (const bool moving : {false, true}) {
        const int frames = nv > 100000 ? 3 : 12;
        const double w0 = wall_now_s(), c0 = cpu_now_s();
        for (int f = 0; f < frames; ++f) {
          if (moving) renderer.set_lighting(updater.update(make_sky(jd0 + (f + 1) * (10.0 / 1440.0))));
          renderer.render(cam);
          ctx.gl().Finish();
        }
        const double w1 = wall_now_s(), c1 = cpu_now_s();
        const double wall_ms = 1e3 * (w1 - w0) / frames;
        std::printf("| %zu | %d | %s | %d | %.1f | %.1f | %.1f |\n", t.positions.size() / 3, bands * bands,
                    moving ? "moving (shadow map each frame)" : "static", frames, wall_ms, 1e3 * (c1 - c0) / frames,
                    1e3 / wall_ms);
        std::fflush(stdout);
      }
    }
}

}  // namespace

int main(int argc, char** argv) {
  render::gl::set_malloc_tunables_for_llvmpipe();
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  cpu_update_table();
  try {
    render::gl::HeadlessContext ctx;
    frame_table(ctx, quick);
  } catch (const render::gl::ContextError& e) {
    std::printf("\nno OpenGL context (%s): frame-time table skipped\n", e.what());
  }
  return 0;
}
