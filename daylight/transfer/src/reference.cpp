// Brute-force reference: Monte Carlo path tracing of illuminance straight from the sky function and the sun.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "daylight/error.hpp"
#include "ray_scene_impl.hpp"

namespace dl {

namespace {

constexpr std::uint64_t kStreamReference = 4;

// Sun visibility along one random direction of the disc (uniform in solid angle).
double sun_sample_visible(const RayScene::Impl& impl, const Vec3& o, const Vec3& s, const Vec3& b1, const Vec3& b2,
                          double cos_r, Rng& rng, std::uint64_t& rays) {
  const double cos_t = 1.0 - rng.next() * (1.0 - cos_r), sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double phi = kTwoPi * rng.next();
  const Vec3 d = glm::normalize(cos_t * s + sin_t * (std::cos(phi) * b1 + std::sin(phi) * b2));
  if (!impl.may_hit(o, d)) return 1.0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  set_ray(r, o, d);
  rtcOccluded1(impl.scene, &ctx, &r);
  ++rays;
  if (r.tfar < 0.0f) return 0.0;
  return impl.glass ? impl.pane_transmittance(r) : 1.0;  // × τ(θ) of the panes on the way
}

}  // namespace

ReferenceResult reference_illuminance(const RayScene& scene, std::span<const SamplePoint> points,
                                      const ReferenceSky& sky, const ReferenceSettings& s,
                                      const ProgressCallback& progress) {
  require_in_range("reference paths per point", s.paths, 1, 100'000'000);
  require_in_range("reference bounces", s.bounces, 0, 1000);
  if (!sky.sky_luminance_cd_m2) throw InvalidArgument("reference sky: no sky luminance function");
  require_in_range("ground luminance [cd/m²]", sky.ground_luminance_cd_m2, 0.0, 1e12, "cd/m²");
  if (sky.has_sun) {
    require_in_range("sun angular radius [rad]", sky.sun_angular_radius_rad, 0.0, 0.1, "rad");
    require_in_range("E_vn [lx]", sky.sun_E_vn_lx, 0.0, 1e6, "lx");
    if (!(std::abs(glm::length(sky.sun_direction) - 1.0) < 1e-6)) throw InvalidArgument("reference sky: sun direction must be a unit vector");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const RayScene::Impl& impl = scene.impl();
  const auto& g = impl.geometry;
  const double eps = scene.ray_epsilon_m();
  const bool sun = sky.has_sun && sky.sun_direction.z > 0.0 && sky.sun_E_vn_lx > 0.0;
  const Vec3 sd = sky.sun_direction;
  Vec3 sb1, sb2;
  orthonormal_basis(sd, sb1, sb2);
  const double cos_r = std::cos(sky.sun_angular_radius_rad);
  ReferenceResult res;
  res.parts.resize(points.size());
  res.standard_error_lx.resize(points.size());
  std::atomic<std::uint64_t> total_rays{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancel{false};
  std::mutex progress_mutex;
  tbb::task_arena arena(resolve_threads(s.threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t p = r.begin(); p != r.end(); ++p) {
        if (cancel.load(std::memory_order_relaxed)) return;
        Rng rng{point_seed(s.seed, kStreamReference, s.point_index_offset + p)};
        const Vec3 n0 = glm::normalize(points[p].normal);
        const Vec3 o0 = points[p].position + eps * n0;
        std::uint64_t rays = 0;
        double sum_sky = 0.0, sum_ground = 0.0, sum_inter = 0.0, sum_sun = 0.0, sum_sq = 0.0;
        const double cos_sun0 = sun ? std::max(0.0, glm::dot(n0, sd)) : 0.0;
        for (int path = 0; path < s.paths; ++path) {
          double e_sky = 0.0, e_ground = 0.0, e_inter = 0.0, e_sun = 0.0;  // radiance [cd/m²], sun [lx]
          if (cos_sun0 > 0.0)
            e_sun = sky.sun_E_vn_lx * cos_sun0 * sun_sample_visible(impl, o0, sd, sb1, sb2, cos_r, rng, rays);
          Vec3 o = o0, n = n0;
          double throughput = 1.0;
          for (int depth = 0;; ++depth) {
            Vec3 b1, b2;
            orthonormal_basis(n, b1, b2);
            const Vec3 d = cosine_direction(n, b1, b2, rng.next(), rng.next());
            bool hit = false;
            RTCRayHit rh;
            if (impl.may_hit(o, d)) {
              set_ray(rh.ray, o, d);
              rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
              RTCIntersectContext ctx;
              rtcInitIntersectContext(&ctx);
              rtcIntersect1(impl.scene, &ctx, &rh);
              ++rays;
              hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
              if (impl.glass) {  // panes before the hit (or on the way out): the path carries their τ
                throughput *= impl.pane_transmittance(rh.ray);
                if (throughput == 0.0) break;
              }
            }
            if (!hit) {
              const double L = d.z > 0.0 ? sky.sky_luminance_cd_m2(d) : sky.ground_luminance_cd_m2;
              if (depth == 0) (d.z > 0.0 ? e_sky : e_ground) = throughput * L;
              else e_inter += throughput * L;
              break;
            }
            const std::size_t tri = impl.triangle_of(rh.hit.primID);
            const double rho = g.triangle_reflectance[tri];
            const bool front = glm::dot(d, impl.face_normal[tri]) < 0.0;
            const double tau_d = g.diffuse_transmittance(tri);
            if (depth >= s.bounces || (rho <= 0.0 && tau_d <= 0.0) || (!front && !g.is_two_sided(tri))) break;
            Vec3 fn = front ? impl.face_normal[tri] : -impl.face_normal[tri];  // the side it arrived at
            if (tau_d > 0.0) {
              // Translucent: on with ρ/(ρ + τ_d) from this side, τ_d/(ρ + τ_d) from the other (unbiased).
              if (rng.next() * (rho + tau_d) < tau_d) fn = -fn;
              throughput *= rho + tau_d;
            } else {
              throughput *= rho;
            }
            const auto& t = g.triangles[tri];
            const double u = rh.hit.u, v = rh.hit.v;
            const Vec3 x = (1.0 - u - v) * g.positions[t[0]] + u * g.positions[t[1]] + v * g.positions[t[2]];
            o = x + eps * fn;
            n = fn;
            if (sun) {
              const double c = glm::dot(fn, sd);
              if (c > 0.0)  // reflected sun: ρ E_direct / π
                e_inter += throughput * sky.sun_E_vn_lx * c * sun_sample_visible(impl, o, sd, sb1, sb2, cos_r, rng, rays) / kPi;
            }
          }
          sum_sky += e_sky;
          sum_ground += e_ground;
          sum_inter += e_inter;
          sum_sun += e_sun;
          const double e = kPi * (e_sky + e_ground + e_inter) + e_sun;
          sum_sq += e * e;
        }
        const double np = s.paths;
        IlluminanceParts& parts = res.parts[p];
        parts.sky_lx = kPi * sum_sky / np;
        parts.ground_lx = kPi * sum_ground / np;
        parts.interreflected_lx = kPi * sum_inter / np;
        parts.sun_lx = sum_sun / np;
        const double mean = parts.total_lx();
        res.standard_error_lx[p] = s.paths > 1 ? std::sqrt(std::max(0.0, sum_sq / np - mean * mean) / (np - 1.0)) : 0.0;
        total_rays += rays;
        const std::size_t d = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          if (!progress(static_cast<double>(d) / static_cast<double>(points.size()))) cancel.store(true);
        }
      }
    });
  });
  if (cancel.load()) throw Cancelled();
  res.rays = total_rays.load();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::vector<double> reference_exitant_luminance(const RayScene& scene, std::span<const SamplePoint> points,
                                                std::span<const double> reflectance, const ReferenceSky& sky,
                                                const ReferenceSettings& settings, const ProgressCallback& progress) {
  if (reflectance.size() != points.size())
    throw InvalidArgument("reference_exitant_luminance: one reflectance per point required");
  for (double rho : reflectance) require_in_range("reflectance", rho, 0.0, 1.0);
  const ReferenceResult r = reference_illuminance(scene, points, sky, settings, progress);
  std::vector<double> L(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) L[p] = reflectance[p] * r.parts[p].total_lx() / kPi;
  return L;
}

std::vector<ViewHit> trace_view_rays(const RayScene& scene, std::span<const Vec3> origins,
                                     std::span<const Vec3> directions, int threads) {
  if (origins.size() != directions.size())
    throw InvalidArgument("trace_view_rays: " + std::to_string(origins.size()) + " origins for " +
                          std::to_string(directions.size()) + " directions");
  for (std::size_t k = 0; k < origins.size(); ++k) {
    const double len = glm::length(directions[k]);
    if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(origins[k].x + origins[k].y + origins[k].z))
      throw InvalidArgument("trace_view_rays: ray " + std::to_string(k) + " has a non-finite origin or a zero direction");
  }
  std::vector<ViewHit> out(origins.size());
  const RayScene::Impl& impl = scene.impl();
  if (!impl.scene) return out;
  const auto& g = impl.geometry;
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        const Vec3 d = glm::normalize(directions[k]);
        ViewHit& h = out[k];
        RTCRayHit rh;
        set_ray(rh.ray, origins[k], d);
        rh.ray.tnear = 0.0f;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(impl.scene, &ctx, &rh);
        const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        if (impl.glass) h.pane_transmittance = impl.pane_transmittance(rh.ray);  // up to the hit, or all the way
        if (!hit) continue;
        const std::uint32_t tri = impl.triangle_of(rh.hit.primID);
        const auto& t = g.triangles[tri];
        const double u = rh.hit.u, v = rh.hit.v;
        h.triangle = static_cast<std::int64_t>(tri);
        h.distance_m = static_cast<double>(rh.ray.tfar);
        h.position = (1.0 - u - v) * g.positions[t[0]] + u * g.positions[t[1]] + v * g.positions[t[2]];
        const Vec3 fn = impl.face_normal[tri];
        h.back_face = glm::dot(fn, d) > 0.0;
        h.normal = h.back_face ? -fn : fn;
      }
    });
  });
  return out;
}

}  // namespace dl
