// The sun outside the SH (DESIGN.md §4): visibility per point and the one-bounce gather of its
// interreflected light.

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "daylight/error.hpp"
#include "ray_scene_impl.hpp"

namespace dl {

namespace {

constexpr std::uint64_t kStreamSunGather = 3;
// The lit samples: the frame's pool, and the subsets of points and vertex sides (their pool offsets, the
// sides' support origins).
constexpr std::uint64_t kStreamLitPool = kStreamSunGather + 32, kStreamLitPoints = kStreamSunGather + 33,
                        kStreamLitSides = kStreamSunGather + 34;
// Stored hits: the top bit of the triangle index marks a hit on the back face (two-sided surfaces).
constexpr std::uint32_t kBackFace = StoredHit::kBackFace;

// Direction k of K over the sun's disc: uniform in solid angle within the cone of half-angle r about s
// (cos θ uniform in [cos r, 1]), a Fibonacci spiral; K = 1 is the centre.
Vec3 disc_direction(const Vec3& s, const Vec3& b1, const Vec3& b2, double cos_r, int k, int K) {
  if (K == 1) return s;
  constexpr double kInvGolden = 0.6180339887498948482;
  const double u = (k + 0.5) / K;
  const double cos_t = 1.0 - u * (1.0 - cos_r), sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double phi = kTwoPi * std::fmod(k * kInvGolden, 1.0);
  return glm::normalize(cos_t * s + sin_t * (std::cos(phi) * b1 + std::sin(phi) * b2));
}

void check_sun(const Vec3& s, double radius_rad, const SunSettings& settings) {
  const double len = glm::length(s);
  if (!(std::abs(len - 1.0) < 1e-6)) throw InvalidArgument("sun direction must be a unit vector (length " + format_value(len) + ")");
  require_in_range("sun angular radius [rad]", radius_rad, 0.0, 0.1, "rad");
  require_in_range("sun disc samples", settings.disc_samples, 1, 4096);
}

// Fraction of the disc visible from origin o (rays not reaching the scene box count as visible).
// With group_bits (one aperture-group mask per glazing) and through (one slot per group): each visible
// disc ray also adds its share to through[g] of every group g whose panes it crosses.
double disc_visibility(const RayScene::Impl& impl, const Vec3& o, const Vec3& s, const Vec3& b1, const Vec3& b2,
                       double cos_r, int K, std::vector<RTCRay>& rays, std::uint64_t& traced,
                       const std::uint64_t* group_bits = nullptr, double* through = nullptr) {
  rays.clear();
  double visible = 0.0;
  for (int k = 0; k < K; ++k) {
    const Vec3 d = disc_direction(s, b1, b2, cos_r, k, K);
    if (!impl.may_hit(o, d)) {
      visible += 1.0;
      continue;
    }
    rays.emplace_back();
    set_ray(rays.back(), o, d);
  }
  if (!rays.empty()) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcOccluded1M(impl.scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
    traced += rays.size();
    for (const RTCRay& r : rays) {
      if (r.tfar < 0.0f) continue;
      if (!impl.glass) {
        visible += 1.0;
        continue;
      }
      std::uint64_t groups = 0;
      const double tau = impl.pane_transmittance(r, nullptr, group_bits, &groups);  // × τ(θ_sun) of panes
      visible += tau;
      if (through)
        for (int g = 0; groups != 0; ++g, groups >>= 1)
          if (groups & 1u) through[g] += tau / K;
    }
  }
  return visible / K;
}

// The sun's disc seen from many origins in one Embree stream call (the rays are coherent: K directions
// shared by every origin): vis[i] = fraction of the K disc rays from origins[i] that are unoccluded.
void batch_disc_visibility(const RayScene::Impl& impl, std::span<const Vec3> origins, const Vec3& s, const Vec3& b1,
                           const Vec3& b2, double cos_r, int K, std::vector<RTCRay>& rays,
                           std::vector<std::uint32_t>& owner, std::vector<double>& vis, std::uint64_t& traced) {
  vis.assign(origins.size(), 0.0);
  rays.clear();
  owner.clear();
  const double inv_k = 1.0 / K;
  for (int k = 0; k < K; ++k) {
    const Vec3 d = disc_direction(s, b1, b2, cos_r, k, K);
    for (std::size_t i = 0; i < origins.size(); ++i) {
      if (!impl.may_hit(origins[i], d)) {
        vis[i] += inv_k;
        continue;
      }
      rays.emplace_back();
      set_ray(rays.back(), origins[i], d);
      owner.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (rays.empty()) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(impl.scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
  traced += rays.size();
  for (std::size_t j = 0; j < rays.size(); ++j)
    if (rays[j].tfar >= 0.0f) vis[owner[j]] += impl.glass ? inv_k * impl.pane_transmittance(rays[j]) : inv_k;
}

}  // namespace

void sun_visibility(const RayScene& scene, std::span<const SamplePoint> points, const Vec3& s,
                    double radius_rad, const SunSettings& settings, std::span<double> out) {
  sun_visibility_by_group(scene, points, s, radius_rad, settings, {}, out, {});
}

void sun_visibility_by_group(const RayScene& scene, std::span<const SamplePoint> points, const Vec3& s,
                             double radius_rad, const SunSettings& settings,
                             std::span<const std::uint64_t> group_bits_of_glazing, std::span<double> out,
                             std::span<double> through_group_out) {
  check_sun(s, radius_rad, settings);
  if (out.size() != points.size()) throw InvalidArgument("sun_visibility: output size must equal the point count");
  const RayScene::Impl& impl = scene.impl();
  const std::size_t n = points.size();
  int groups = 0;
  if (!group_bits_of_glazing.empty()) {
    if (group_bits_of_glazing.size() != impl.geometry.glazings.size())
      throw InvalidArgument("sun_visibility_by_group: " + std::to_string(group_bits_of_glazing.size()) +
                            " group masks for " + std::to_string(impl.geometry.glazings.size()) + " glazings");
    std::uint64_t all = 0;
    for (std::uint64_t m : group_bits_of_glazing) all |= m;
    while (groups < 64 && (all >> groups) != 0) ++groups;
  }
  if (groups == 0 ? !through_group_out.empty() : through_group_out.size() != static_cast<std::size_t>(groups) * n)
    throw InvalidArgument("sun_visibility_by_group: the per-group output must hold groups × points values");
  std::fill(through_group_out.begin(), through_group_out.end(), 0.0);
  const std::uint64_t* bits = groups > 0 ? group_bits_of_glazing.data() : nullptr;
  Vec3 b1, b2;
  orthonormal_basis(s, b1, b2);
  const double cos_r = std::cos(radius_rad);
  const double eps = scene.ray_epsilon_m();
  tbb::task_arena arena(resolve_threads(settings.threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<RTCRay> rays;
      std::vector<double> through(static_cast<std::size_t>(groups));
      std::uint64_t traced = 0;
      for (std::size_t p = r.begin(); p != r.end(); ++p) {
        const Vec3 nrm = glm::normalize(points[p].normal);
        if (s.z <= 0.0 || glm::dot(nrm, s) <= 0.0) {
          out[p] = 0.0;
          continue;
        }
        std::fill(through.begin(), through.end(), 0.0);
        out[p] = disc_visibility(impl, points[p].position + eps * nrm, s, b1, b2, cos_r, settings.disc_samples, rays,
                                 traced, bits, through.data());
        for (int g = 0; g < groups; ++g) through_group_out[static_cast<std::size_t>(g) * n + p] = through[static_cast<std::size_t>(g)];
      }
    });
  });
}

namespace {

// Cosine-distributed rays from (o, n) with the per-point seed; calls on_hit(triangle, u, v, τ) for every
// reflecting hit: front faces, and back faces of two-sided triangles (triangle | kBackFace), with ρ > 0 or
// τ_d > 0 (τ: of the panes on the way, 1 without; hits behind panes of τ = 0 are dropped).
// With `support` (a mesh vertex v of it), ray k starts at its own point of the vertex's support
// (support_origin, ray_scene_impl.hpp) instead of at o.
template <class F>
void gather_hits(const RayScene::Impl& impl, const Vec3& o, const Vec3& n, int rays, std::uint64_t h,
                 std::vector<Vec3>& dirs, std::vector<RTCRayHit>& hits, F&& on_hit,
                 const VertexSupport* support = nullptr, std::size_t v = 0) {
  if (!impl.scene || !impl.any_reflectance || !impl.anything_above(o, n)) return;
  dirs.resize(static_cast<std::size_t>(rays));
  cosine_directions(n, rays, unit_double(splitmix64(h ^ 1)), unit_double(splitmix64(h ^ 2)),
                    kTwoPi * unit_double(splitmix64(h ^ 3)), dirs);
  hits.clear();
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Vec3& d = dirs[k];
    const Vec3 ok = support ? support_origin(impl.geometry, impl.face_normal, *support, v, n, impl.epsilon_m,
                                             splitmix64(h ^ (0x5bd1e995ull + k)))
                            : o;
    if (!impl.may_hit(ok, d)) continue;
    hits.emplace_back();
    set_ray(hits.back().ray, ok, d);
    hits.back().hit.geomID = RTC_INVALID_GEOMETRY_ID;
  }
  if (hits.empty()) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1M(impl.scene, &ctx, hits.data(), static_cast<unsigned>(hits.size()), sizeof(RTCRayHit));
  for (const RTCRayHit& rh : hits) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
    const std::uint32_t tri = impl.triangle_of(rh.hit.primID);
    const double rho = impl.geometry.triangle_reflectance[tri];
    const Vec3 d{rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    const bool front = glm::dot(d, impl.face_normal[tri]) < 0.0;
    const double tau_d = impl.geometry.diffuse_transmittance(tri);
    if ((rho <= 0.0 && tau_d <= 0.0) || (!front && !impl.geometry.is_two_sided(tri))) continue;  // black / one-sided
    const double tau = impl.glass ? impl.pane_transmittance(rh.ray) : 1.0;
    if (tau > 0.0) on_hit(front ? tri : tri | kBackFace, rh.hit.u, rh.hit.v, static_cast<float>(tau));
  }
}

// The vertex side a hit on triangle `tri` (front face or not) meets at vertex x: its front when the
// vertex normal is on the face side the ray arrived at (as in the transfer's gathers).
std::uint32_t hit_side(const RayScene::Impl& impl, std::uint32_t tri, bool front, std::uint32_t x) {
  const auto& g = impl.geometry;
  return (glm::dot(impl.face_normal[tri], g.normals[x]) >= 0.0) == front
             ? x
             : static_cast<std::uint32_t>(x + g.positions.size());
}

// f interpolated at a stored hit (triangle with kBackFace, barycentrics) from the computed vertex sides:
// face_slots[2 t + back] holds the slots of the three vertex sides face (t, back) meets (−1: not computed,
// counts 0).
double interpolate(const std::vector<double>& f, const std::vector<std::array<std::int32_t, 3>>& face_slots,
                   std::uint32_t hit_tri, float u, float v) {
  const auto& k = face_slots[2 * static_cast<std::size_t>(hit_tri & ~kBackFace) + ((hit_tri & kBackFace) ? 1 : 0)];
  auto at = [&](std::int32_t slot) { return slot < 0 ? 0.0 : f[static_cast<std::size_t>(slot)]; };
  return (1.0 - static_cast<double>(u) - static_cast<double>(v)) * at(k[0]) + static_cast<double>(u) * at(k[1]) +
         static_cast<double>(v) * at(k[2]);
}

}  // namespace

namespace {

// Scratch of direct_at_hits, reused across the points of a task.
struct LitHits {
  std::vector<Vec3> origins;
  std::vector<std::uint32_t> index, owner;
  std::vector<double> weight, vis, direct;
  std::vector<RTCRay> rays;
};

// The direct sun E_d(h) = E_vn max(n_h·s, 0) V_sun(h) at each stored hit h (triangle, barycentrics) into
// L.direct (0 where the face turns away or the triangle cannot be lit); one stream call for the shadow rays.
template <class Hit, class MayBeLit>
void direct_at_hits(const RayScene::Impl& impl, std::span<const Hit> hits, const Vec3& s, double E_vn_lx, double eps,
                    const Vec3& b1, const Vec3& b2, double cos_r, int K, const MayBeLit& may_be_lit, LitHits& L,
                    std::uint64_t& traced) {
  const auto& g = impl.geometry;
  L.direct.assign(hits.size(), 0.0);
  L.origins.clear();
  L.index.clear();
  L.weight.clear();
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const Hit& h = hits[k];
    const std::uint32_t tri = h.triangle & ~kBackFace;
    const Vec3 fn = (h.triangle & kBackFace) ? -impl.face_normal[tri] : impl.face_normal[tri];  // the side hit
    const double c = glm::dot(fn, s);
    if (c <= 0.0 || !may_be_lit(tri)) continue;
    const auto& t = g.triangles[tri];
    const double u = static_cast<double>(h.u), w = static_cast<double>(h.v);
    const Vec3 x = (1.0 - u - w) * g.positions[t[0]] + u * g.positions[t[1]] + w * g.positions[t[2]];
    L.origins.push_back(x + eps * fn);
    L.index.push_back(static_cast<std::uint32_t>(k));
    L.weight.push_back(E_vn_lx * c);
  }
  if (L.origins.empty()) return;
  batch_disc_visibility(impl, L.origins, s, b1, b2, cos_r, K, L.rays, L.owner, L.vis, traced);
  for (std::size_t j = 0; j < L.index.size(); ++j) L.direct[L.index[j]] = L.weight[j] * L.vis[j];
}

// The lit-area technique of the once-reflected sun (SunSettings::lit_area_samples), combined with the
// cosine gather by the balance heuristic [Veach & Guibas 1995, "Optimally combining sampling techniques
// for Monte Carlo rendering", eq. 6]. Its M points y per gather lie on the face sides that face the sun
// (front, or the back of a two-sided face), reflect (ρ > 0, not panes) and that the gathers can reach
// (reached_sides: probe rays of their own), with the area density p_A = c ρ w / Σ_f A_f c_f ρ_f w_f
// (c = n_y·s; per face side f, uniform over each face; w = (1 + 2 × the face's vertices that see the sun)
// / 7 from the frame's culling test, so that most samples land where the sun is and partly lit faces keep
// some). For a gather from (o, n) of N cosine rays, whose density at y in area measure is a b / (π r⁴)
// with d = y − o, r² = d·d, a = n·d, b = −n_y·d, the balance weights are
//   w_c(y) = N a b / (N a b + π M p_A r⁴),  w_A(y) = 1 − w_c(y),
// 1 and 0 where the lit samples cannot produce y (a ≤ 0, b ≤ ε or p_A = 0). b ≤ ε takes in every plane
// through a vertex's own position (its support's faces): the vertex origin o lies within ε of them, and a
// crease vertex's cosine rays, spread about its averaged normal, also meet its own faces, which a lit
// sample connected from a support point on such a face cannot (b' = 0): only the cosine gather counts
// there, and near the vertex on those planes no 1/r'² connections arise. A cosine hit adds
// (1/N) w_c ρ E_d; for a point (o its origin) a lit sample adds (1/M) w_A f / p_A = ρ E_d a b /
// (N a b + π M p_A r⁴) ≤ ρ E_d / N: no 1/r² spikes near the sampled surface.
// A vertex side's cosine rays start over its support (ray_scene_impl.hpp: the gather estimates the
// φ_v-weighted mean over the vertex's triangles, not the value at o), so its lit samples connect from such
// support points too (o', drawn as the rays' origins are), with the weights still from o: for every pair
// (o', y) the two weights sum to 1, and the sum is unbiased for the cosine gather's own estimate. Its
// contribution ρ E_d a' b' r⁴ / (r'⁴ (N a b + π M p_A r⁴)) is bounded except where y is much nearer o' than
// o off the vertex's own planes, which needs y within about a support's size of the vertex. (Connecting
// from o instead moved the corner point of TransferAnalytic.LitSamplesAtTheVerticesKeepTheCosineGathers-
// Expectation by −0.3 … −0.6 % over 16 seeds; weights from o' instead of o are not complementary and
// moved the side-lit room's 15° cases by +0.25 %.)
// The samples come from a pool of P = 64 M per frame (fewer per sample for M > 16384: P ≤ 2²⁰),
// stratified in the power CDF (u₀ = (k + ξ₀)/P), whose sun visibility batches of shadow rays decide. Each
// gather takes every 64th from its own offset (a hash of the seed and its index): again a stratified
// sample of p_A, with the point in the face from a Kronecker sequence along the subset (plastic-number
// constants [Roberts 2018, "The unreasonable effectiveness of quasirandom sequences"], shifted per subset;
// square-root warp). So the vertices' errors are spread over 64 subsets instead of being one: a set
// shared by all would give every vertex the same error, which the sensors' gathers would not average out
// (measured on the side-lit room: one shared set of 64 moved its mean by several %); the mean over many
// gathers has the error of the whole pool.
struct LitSamples {
  // Pool P = stride × M: stride 64, less for M > 16384 (P ≤ 2²⁰, ~70 MB).
  static constexpr std::size_t kMaxStride = 64, kMaxPool = std::size_t{1} << 20;
  std::size_t count = 0;              // M per gather (0: none)
  std::size_t stride = 1;             // a gather's samples: every stride-th of the pool
  std::vector<Vec3> position;         // the pool, lifted by ε along the lit side's normal
  std::vector<Vec3> normal;           // unit normal of the lit side
  std::vector<double> reflected;      // ρ E_d(y) = ρ E_vn c V_sun [lx], 0 in shadow
  std::vector<double> pi_m_density;   // π M p_A [1/m²]
  std::vector<double> side_pi_m_density;  // per face side 2 t + back: π M p_A, 0 where not sampled
};

// Draws the frame's pool (above) over the face sides that `reaches` (per face side 2 t + back) marks,
// facing the sun, with ρ > 0, not panes, of weight(t) > 0 (w above; 0: cannot be lit).
template <class Weight>
void lit_samples(const RayScene::Impl& impl, const std::vector<std::uint8_t>& reaches, const Vec3& s, double E_vn_lx,
                 double eps, const Vec3& b1, const Vec3& b2, double cos_r, int K, int M, std::uint64_t seed,
                 const Weight& weight, LitSamples& S) {
  S = LitSamples();
  if (M <= 0 || !impl.scene || reaches.empty()) return;
  const auto& g = impl.geometry;
  std::vector<std::uint32_t> side;
  std::vector<double> cdf, density;
  double total = 0.0;
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const double c = glm::dot(impl.face_normal[t], s);
    const std::size_t f = 2 * t + (c < 0.0 ? 1 : 0);
    const double rho = g.triangle_reflectance[t];
    const double w = c == 0.0 || rho <= 0.0 || !reaches[f] || (c < 0.0 && !g.is_two_sided(t)) || g.is_glazing(t)
                         ? 0.0
                         : weight(static_cast<std::uint32_t>(t));
    if (!(w > 0.0)) continue;
    const auto& tri = g.triangles[t];
    const double area = 0.5 * glm::length(glm::cross(g.positions[tri[1]] - g.positions[tri[0]], g.positions[tri[2]] - g.positions[tri[0]]));
    if (!(area > 0.0)) continue;
    side.push_back(static_cast<std::uint32_t>(f));
    density.push_back(std::abs(c) * rho * w);
    total += area * density.back();
    cdf.push_back(total);
  }
  if (side.empty() || !(total > 0.0)) return;
  S.count = static_cast<std::size_t>(M);
  S.side_pi_m_density.assign(2 * g.triangles.size(), 0.0);
  const double pi_m_over_total = kPi * M / total;
  for (std::size_t i = 0; i < side.size(); ++i) S.side_pi_m_density[side[i]] = pi_m_over_total * density[i];
  constexpr double kA1 = 0.7548776662466927600, kA2 = 0.5698402909980532659;  // 1/p, 1/p² (p: plastic number)
  const double x0 = unit_double(splitmix64(seed ^ 11)), x1 = unit_double(splitmix64(seed ^ 12)),
               x2 = unit_double(splitmix64(seed ^ 13));
  S.stride = std::clamp<std::size_t>(LitSamples::kMaxPool / S.count, 1, LitSamples::kMaxStride);
  const std::size_t P = S.count * S.stride;
  std::vector<std::uint32_t> side_of(P);
  S.position.resize(P);
  S.normal.resize(P);
  for (std::size_t k = 0; k < P; ++k) {
    const double u0 = (static_cast<double>(k) + x0) / static_cast<double>(P) * total;
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), u0) - cdf.begin()), side.size() - 1);
    const std::uint32_t f = side_of[k] = side[i];
    const auto& tri = g.triangles[f / 2];
    // Kronecker along each gather's subset (k = stride j + o), shifted per subset.
    const auto j = static_cast<double>(k / S.stride), o = static_cast<double>(k % S.stride);
    const double u1 = std::fmod(x1 + o * kA2 + j * kA1, 1.0), u2 = std::fmod(x2 + o * kA1 + j * kA2, 1.0);
    const double su = std::sqrt(u1);
    S.normal[k] = (f & 1u) ? -impl.face_normal[f / 2] : impl.face_normal[f / 2];
    S.position[k] = (1.0 - su) * g.positions[tri[0]] + su * (1.0 - u2) * g.positions[tri[1]] + su * u2 * g.positions[tri[2]] + eps * S.normal[k];
  }
  // Their sun visibility in chunks of at most 2¹⁶ disc rays (in parallel; each chunk one stream call).
  std::vector<double> vis(P);
  const std::size_t chunk = std::max<std::size_t>(1, (std::size_t{1} << 16) / static_cast<std::size_t>(K));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (P + chunk - 1) / chunk, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<RTCRay> rays;
    std::vector<std::uint32_t> owner;
    std::vector<double> part;
    std::uint64_t traced = 0;
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const std::size_t b = c * chunk, e = std::min(P, b + chunk);
      batch_disc_visibility(impl, std::span<const Vec3>(S.position).subspan(b, e - b), s, b1, b2, cos_r, K, rays, owner,
                            part, traced);
      std::copy(part.begin(), part.end(), vis.begin() + static_cast<std::ptrdiff_t>(b));
    }
  });
  S.reflected.resize(P);
  S.pi_m_density.resize(P);
  for (std::size_t k = 0; k < P; ++k) {
    const std::uint32_t f = side_of[k];
    S.reflected[k] = g.triangle_reflectance[f / 2] * E_vn_lx * glm::dot(S.normal[k], s) * vis[k];
    S.pi_m_density[k] = S.side_pi_m_density[f];
  }
}

// The cosine hits' balance-heuristic weights: L.direct[k] (E_d at hit k, after direct_at_hits) times
// N a b / (N a b + π M p_A r⁴) where the lit samples could have produced the hit (LitSamples).
template <class Hit>
void weight_cosine_hits(const RayScene::Impl& impl, std::span<const Hit> hits, const LitSamples& S, const Vec3& o,
                        const Vec3& n, double N, double eps, LitHits& L) {
  if (S.count == 0) return;
  for (std::size_t j = 0; j < L.index.size(); ++j) {
    const std::size_t k = L.index[j];
    if (L.direct[k] == 0.0) continue;
    const std::uint32_t t = hits[k].triangle;
    const double pi_m_pa = S.side_pi_m_density[2 * static_cast<std::size_t>(t & ~kBackFace) + ((t & kBackFace) ? 1 : 0)];
    if (pi_m_pa == 0.0) continue;
    const Vec3 fn = (t & kBackFace) ? -impl.face_normal[t & ~kBackFace] : impl.face_normal[t & ~kBackFace];
    const Vec3 d = L.origins[j] - o;
    const double a = glm::dot(n, d), b = -glm::dot(fn, d);
    if (a <= 0.0 || b <= eps) continue;  // b ≤ ε: y on a plane through the gather's own vertex (LitSamples)
    const double r2 = glm::dot(d, d), nab = N * a * b;
    L.direct[k] *= nab / (nab + pi_m_pa * r2 * r2);
  }
}

// The lit samples' part of the once-reflected sun at (o, n) for a gather of N cosine rays: Σ_j g(y_j)
// V(o', y_j) τ_panes over the gather's M samples (every stride-th of the pool from `offset`, LitSamples), by
// one batch of occlusion rays. origin_of(j): the origin o' of connection j (o for a point; a point of the
// vertex's support for a vertex side, as its cosine rays start).
template <class OriginOf>
double lit_sample_gather(const RayScene::Impl& impl, const LitSamples& S, std::uint64_t offset, const Vec3& o,
                         const Vec3& n, double N, double eps, const OriginOf& origin_of, std::vector<RTCRay>& rays,
                         std::vector<double>& value, std::uint64_t& traced) {
  if (S.count == 0) return 0.0;
  rays.clear();
  value.clear();
  std::size_t j = 0;
  for (std::size_t k = offset % S.stride; k < S.position.size(); k += S.stride, ++j) {
    if (S.reflected[k] == 0.0) continue;
    const Vec3 d = S.position[k] - o;  // the weights' geometry (y alone)
    const double a = glm::dot(n, d), b = -glm::dot(S.normal[k], d);
    if (a <= 0.0 || b <= eps) continue;  // as weight_cosine_hits
    const Vec3 o2 = origin_of(j);  // the connection's
    const Vec3 d2 = S.position[k] - o2;
    const double a2 = glm::dot(n, d2), b2 = -glm::dot(S.normal[k], d2);
    const double r2 = glm::dot(d, d), q2 = glm::dot(d2, d2), q = std::sqrt(q2);
    if (a2 <= 0.0 || b2 <= 0.0 || !(q > 2.0 * eps)) continue;
    // (1/M) w_A(y) f(o', y) / p_A with w_A from o: ρ E_d a' b' r⁴ / (r'⁴ (N a b + π M p_A r⁴)).
    value.push_back(S.reflected[k] * a2 * b2 * (r2 * r2) / ((q2 * q2) * (N * a * b + S.pi_m_density[k] * r2 * r2)));
    rays.emplace_back();
    set_ray(rays.back(), o2, d2 / q, static_cast<float>(q - eps));
  }
  if (rays.empty()) return 0.0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1M(impl.scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
  traced += rays.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (rays[i].tfar >= 0.0f) sum += impl.glass ? value[i] * impl.pane_transmittance(rays[i]) : value[i];
  return sum;
}

// The row of each point (< points) in a transfer's traced gathers (−1: none; empty when there are none),
// after checking that they fit this scene: InvalidArgument naming what does not.
std::vector<std::int32_t> rows_of_points(const GatherHits& h, std::size_t points, const char* what, bool glazed,
                                         std::size_t triangles, std::size_t sides) {
  if (h.empty()) return {};
  const std::size_t rows = h.point.size();
  auto fail = [&](const std::string& why) {
    throw InvalidArgument(std::string("SunBounceGather: the traced ") + what + " gathers (" + std::to_string(rows) +
                          " rows, " + std::to_string(h.hits.size()) + " hits) " + why);
  };
  if (h.rays.size() != rows || h.offsets.size() != rows + 1 || h.offsets.front() != 0 || h.offsets.back() != h.hits.size())
    fail("have rows, ray counts and offsets that do not match");
  if (h.tau.size() != (glazed ? h.hits.size() : 0)) fail("do not have one τ per hit in a glazed scene, none otherwise");
  const bool merged = !h.merged_side.empty();
  if (merged && (h.merged_offsets.size() != rows + 1 || h.merged_offsets.front() != 0 ||
                 h.merged_offsets.back() != h.merged_side.size() || h.merged_weight.size() != h.merged_side.size()))
    fail("have merged rows that do not match");
  std::vector<std::int32_t> row(points, -1);
  for (std::size_t r = 0; r < rows; ++r) {
    if (h.offsets[r] > h.offsets[r + 1] || (merged && h.merged_offsets[r] > h.merged_offsets[r + 1]))
      fail("have row " + std::to_string(r) + " with decreasing offsets");
    if (h.point[r] >= points || row[h.point[r]] >= 0 || h.rays[r] == 0)
      fail("have row " + std::to_string(r) + " (" + what + " " + std::to_string(h.point[r]) + ", " +
           std::to_string(h.rays[r]) + " rays) that is not one of the " + std::to_string(points) + " once, with rays ≥ 1");
    row[h.point[r]] = static_cast<std::int32_t>(r);
  }
  for (const StoredHit& x : h.hits)
    if ((x.triangle & ~kBackFace) >= triangles)
      fail("hit triangle " + std::to_string(x.triangle & ~kBackFace) + ", not one of the scene's " + std::to_string(triangles));
  for (std::uint32_t x : h.merged_side)
    if (x >= sides) fail("merge onto vertex side " + std::to_string(x) + ", not one of this scene's " + std::to_string(sides));
  return row;
}

}  // namespace

namespace {

// The face sides (2 t + back) the gathers can reach, for the lit samples (LitSamples): those hit by probe
// rays (kProbeRaysPerPoint from each point, kProbeRaysPerSide from each vertex side; cosine-distributed,
// a seed stream of their own) and two rings around them (the face sides that share a vertex side with a
// marked one, twice: the vertex sides as in the interpolations, hit_side). The set excludes what no
// gather sees (the sunlit outside of a room's walls and roof, which would take most samples otherwise)
// and does not depend on the gathers' own ray directions: the MIS sum stays unbiased whatever it misses
// (there the cosine gather alone counts). A set taken from the gathers' own hits would not be: with few
// rays its faces are those the rays happened to hit, and their weights would then take light off those
// hits that the lit samples, confined to the same faces, do not give back (−88 % at 64 rays in the
// closed-form test). One weak coupling is left (not measured): which vertex sides exist, and so probe,
// follows the gathers' hits (the level-by-level marking); with bounces = 1 there are no sides to probe.
constexpr int kProbeRaysPerPoint = 32, kProbeRaysPerSide = 4;
constexpr std::uint64_t kStreamProbe = kStreamSunGather + 48;

std::vector<std::uint8_t> reached_sides(const RayScene::Impl& impl, const std::vector<Vec3>& point_origin,
                                        const std::vector<Vec3>& point_normal, const std::vector<Vec3>& side_origin,
                                        const std::vector<Vec3>& side_normal, std::uint64_t seed,
                                        tbb::task_arena& arena) {
  const auto& g = impl.geometry;
  const std::size_t T = g.triangles.size(), V = g.positions.size();
  std::vector<std::atomic<std::uint8_t>> hit(2 * T);
  for (auto& h : hit) h.store(0, std::memory_order_relaxed);
  const std::size_t P = point_origin.size(), n = P + side_origin.size();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<Vec3> dirs;
      std::vector<RTCRayHit> hits;
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const bool point = i < P;
        gather_hits(impl, point ? point_origin[i] : side_origin[i - P], point ? point_normal[i] : side_normal[i - P],
                    point ? kProbeRaysPerPoint : kProbeRaysPerSide, point_seed(seed, kStreamProbe, i), dirs, hits,
                    [&](std::uint32_t tri, float, float, float) {
                      hit[2 * static_cast<std::size_t>(tri & ~kBackFace) + ((tri & kBackFace) ? 1 : 0)].store(1, std::memory_order_relaxed);
                    });
      }
    });
  });
  std::vector<std::uint8_t> sides(2 * T);
  for (std::size_t f = 0; f < sides.size(); ++f) sides[f] = hit[f].load(std::memory_order_relaxed);
  std::vector<std::uint8_t> vertex_side(2 * V);
  for (int ring = 0; ring < 2; ++ring) {
    for (std::size_t f = 0; f < sides.size(); ++f)
      if (sides[f])
        for (std::uint32_t x : g.triangles[f / 2]) vertex_side[hit_side(impl, static_cast<std::uint32_t>(f / 2), f % 2 == 0, x)] = 1;
    for (std::size_t f = 0; f < sides.size(); ++f)
      for (std::uint32_t x : g.triangles[f / 2])
        if (vertex_side[hit_side(impl, static_cast<std::uint32_t>(f / 2), f % 2 == 0, x)]) sides[f] = 1;
  }
  return sides;
}

}  // namespace

SunBounceGather::SunBounceGather(const RayScene& scene, std::span<const SamplePoint> points, int rays,
                                 std::uint64_t seed, int threads, int bounces, int vertex_rays,
                                 double point_hit_memory_limit_bytes, TracedGathers traced)
    : m_scene(&scene), m_rays(rays), m_vertex_rays(vertex_rays == 0 ? rays : vertex_rays), m_bounces(bounces) {
  require_in_range("sun-bounce rays per point", rays, 1, 1 << 20);
  require_in_range("sun-bounce rays per vertex", m_vertex_rays, 1, 1 << 20);
  // The gathers a transfer traced on this scene: row of each vertex side and of each point, −1 where none.
  const auto& g0 = scene.impl().geometry;
  const bool glazed = scene.impl().glass != nullptr;
  const std::vector<std::int32_t> shared_row =
      rows_of_points(traced.sides, 2 * g0.positions.size(), "vertex side", glazed, g0.triangles.size(), 2 * g0.positions.size());
  const std::vector<std::int32_t> sensor_row =
      rows_of_points(traced.sensors, points.size(), "sensor", glazed, g0.triangles.size(), 2 * g0.positions.size());
  {
    // Vertex normals for the culling test (area-weighted face normals: the file's may point either way).
    const auto& g = scene.impl().geometry;
    m_cull_normal.assign(g.positions.size(), Vec3(0.0));
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      const auto& tri = g.triangles[t];
      const Vec3 a = glm::cross(g.positions[tri[1]] - g.positions[tri[0]], g.positions[tri[2]] - g.positions[tri[0]]);
      for (auto v : tri) m_cull_normal[v] += a;
    }
    for (Vec3& n : m_cull_normal) {
      const double l = glm::length(n);
      n = l > 0.0 ? n / l : Vec3{0.0, 0.0, 1.0};
    }
    m_cull_eps = scene.ray_epsilon_m();
    // A vertex on a crease lies in the plane of the adjacent surface (the floor's corner vertex on the
    // wall): its test rays start a step towards the centroids of its triangles, off that plane.
    std::vector<Vec3> towards(g.positions.size(), Vec3(0.0));
    for (const auto& tri : g.triangles) {
      const Vec3 c = (g.positions[tri[0]] + g.positions[tri[1]] + g.positions[tri[2]]) / 3.0;
      for (auto v : tri) towards[v] += c - g.positions[v];
    }
    m_cull_origin.resize(g.positions.size());
    for (std::size_t v = 0; v < g.positions.size(); ++v) {
      Vec3 t = towards[v] - glm::dot(towards[v], m_cull_normal[v]) * m_cull_normal[v];
      const double l = glm::length(t);
      m_cull_origin[v] = g.positions[v] + (l > 0.0 ? m_cull_eps * t / l : Vec3(0.0));
    }
  }
  require_in_range("sun bounces", bounces, 0, 64);
  const RayScene::Impl& impl = scene.impl();
  const double eps = scene.ray_epsilon_m();
  const bool glass = impl.glass != nullptr;
  m_points = points.size();
  m_point_hits.resize(points.size());
  m_point_tau.resize(glass ? points.size() : 0);
  m_point_own_rays.assign(points.size(), rays);
  const auto& g = impl.geometry;
  const std::size_t V = g.positions.size();
  VertexSupport support;  // the vertices' gathers start over their supports (ray_scene_impl.hpp)
  std::vector<Vec3> front_origin, front_normal;
  if (bounces >= 2) {
    vertex_ray_origins(scene, front_origin, front_normal);
    support = vertex_support(g);
    prune_hidden_support(scene, front_origin, front_normal, support);
  }
  tbb::task_arena arena(resolve_threads(threads));
  m_slot.assign(bounces >= 2 ? 2 * V : 0, -1);
  if (bounces == 0) return;
  m_shared = std::move(traced.sides);
  // The points' hits are stored while they fit the memory limit (at most 12 bytes per ray); beyond it each
  // frame traces the same rays again (same seeds: the same hits, the same numbers).
  m_store_point_hits = static_cast<double>(points.size()) * rays * sizeof(SurfaceHit) <= point_hit_memory_limit_bytes;
  m_seed = seed;
  m_point_origin.resize(points.size());
  m_point_normal.resize(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    m_point_normal[p] = glm::normalize(points[p].normal);
    m_point_origin[p] = points[p].position + eps * m_point_normal[p];
  }
  // Vertex sides (front: where the vertex normal points; back: the other face of a two-sided surface) are
  // computed only where the points' hits lead, level by level (bounces − 1 levels), in side order: the set
  // and the numbers do not depend on the thread count.
  std::vector<std::atomic<std::uint8_t>> marks(m_slot.size());
  for (auto& m : marks) m.store(0, std::memory_order_relaxed);
  auto mark_hit = [&](std::uint32_t hit_tri) {
    if (marks.empty()) return;
    const std::uint32_t tri = hit_tri & ~kBackFace;
    for (std::uint32_t x : g.triangles[tri]) {
      marks[hit_side(impl, tri, (hit_tri & kBackFace) == 0, x)].store(1, std::memory_order_relaxed);
      if (g.diffuse_transmittance(tri) > 0.0)  // a translucent surface also passes on its other side's light
        marks[hit_side(impl, tri, (hit_tri & kBackFace) != 0, x)].store(1, std::memory_order_relaxed);
    }
  };
  std::vector<std::uint8_t> reused(points.size(), 0);
  arena.execute([&] {
    // The points' hits (stored, or traced once here only to find the sides they lead to).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<Vec3> dirs(static_cast<std::size_t>(rays));
      std::vector<RTCRayHit> hits;
      for (std::size_t p = r.begin(); p != r.end(); ++p) {
        if (m_store_point_hits) m_point_hits[p].reserve(static_cast<std::size_t>(rays));  // one allocation, not log₂(rays)
        // The transfer's gather of this sensor, when it has at most `rays` rays: its hits (kept whether or not
        // the rest is stored, so that both modes give the same numbers), and rays − N more of its own.
        if (const std::int32_t q = sensor_row.empty() ? -1 : sensor_row[p];
            q >= 0 && traced.sensors.rays[static_cast<std::size_t>(q)] <= static_cast<std::uint32_t>(rays)) {
          const GatherHits& sh = traced.sensors;
          const auto row = static_cast<std::size_t>(q);
          m_point_own_rays[p] = rays - static_cast<int>(sh.rays[row]);
          for (std::size_t i = sh.offsets[row]; i < sh.offsets[row + 1]; ++i) {
            mark_hit(sh.hits[i].triangle);
            m_point_hits[p].push_back(sh.hits[i]);
            if (glass) m_point_tau[p].push_back(sh.tau[i]);
          }
          reused[p] = 1;
        }
        const int own = m_point_own_rays[p];
        if (own == 0) continue;
        gather_hits(impl, m_point_origin[p], m_point_normal[p], own, point_seed(seed, kStreamSunGather, p), dirs, hits,
                    [&](std::uint32_t tri, float u, float v, float tau) {
                      mark_hit(tri);
                      if (!m_store_point_hits) return;
                      m_point_hits[p].push_back(SurfaceHit{tri, u, v});
                      if (glass) m_point_tau[p].push_back(tau);
                    });
      }
    });
    m_reused_points = static_cast<std::size_t>(std::count(reused.begin(), reused.end(), 1));
    traced.sensors = GatherHits();
    for (int level = 0; bounces >= 2 && level < bounces - 1; ++level) {
      std::vector<std::uint32_t> frontier;
      for (std::size_t sd = 0; sd < marks.size(); ++sd)
        if (marks[sd].load(std::memory_order_relaxed) && m_slot[sd] < 0) {
          m_slot[sd] = static_cast<std::int32_t>(m_side_of_slot.size());
          m_side_of_slot.push_back(static_cast<std::uint32_t>(sd));
          frontier.push_back(static_cast<std::uint32_t>(sd));
        }
      if (frontier.empty()) break;
      const std::size_t first = m_own_hits.size();
      m_own_hits.resize(first + frontier.size());
      if (glass) m_own_tau.resize(first + frontier.size());
      for (std::uint32_t sd : frontier) {
        const std::size_t v = sd % V;
        const bool back = sd >= V;
        // The back side's origin: the front's mirrored through the surface (the tangential step kept).
        m_vertex_normal.push_back(back ? -front_normal[v] : front_normal[v]);
        m_vertex_origin.push_back(back ? front_origin[v] - 2.0 * eps * front_normal[v] : front_origin[v]);
        const std::int32_t row = shared_row.empty() ? -1 : shared_row[sd];
        m_shared_row_of_slot.push_back(row);
        m_inv_vertex_rays.push_back(row >= 0 ? 1.0 / m_shared.rays[static_cast<std::size_t>(row)] : 1.0 / m_vertex_rays);
        if (row >= 0) ++m_reused_sides;
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, frontier.size(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<Vec3> dirs(static_cast<std::size_t>(m_vertex_rays));
        std::vector<RTCRayHit> hits;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const std::size_t k = first + i;
          if (m_shared_row_of_slot[k] >= 0) {
            // Traced by the transfer: its hits (kept in m_shared) and its ray count (the far-vertex falloff
            // may have given it fewer).
            for (const SurfaceHit& h : slot_hits(k)) mark_hit(h.triangle);
            continue;
          }
          gather_hits(impl, m_vertex_origin[k], m_vertex_normal[k], m_vertex_rays,
                      point_seed(seed, kStreamSunGather + 16, frontier[i]), dirs, hits,
                      [&](std::uint32_t tri, float u, float w, float tau) {
                        mark_hit(tri);
                        m_own_hits[k].push_back(SurfaceHit{tri, u, w});
                        if (glass) m_own_tau[k].push_back(tau);
                      },
                      &support, frontier[i] % V);
        }
      });
    }
  });
  m_reached_sides = reached_sides(impl, m_point_origin, m_point_normal, m_vertex_origin, m_vertex_normal, seed, arena);
  if (bounces < 2) {
    m_shared = GatherHits();  // no vertex sides
    return;
  }
  m_support = std::make_shared<const VertexSupport>(std::move(support));
  compact_shared();
  // The slots of the vertex sides each face meets (hit_side per vertex, once per face), for the
  // interpolations at hits.
  m_face_slots.assign(2 * g.triangles.size(), {-1, -1, -1});
  for (std::size_t t = 0; t < g.triangles.size(); ++t)
    for (int back = 0; back < 2; ++back)
      for (std::size_t j = 0; j < 3; ++j)
        m_face_slots[2 * t + static_cast<std::size_t>(back)][j] =
            m_slot[hit_side(impl, static_cast<std::uint32_t>(t), back == 0, g.triangles[t][j])];
  // The vertex passes' interpolations as sparse rows, built once: each frame runs bounces − 2 passes over
  // them. (The points keep the per-hit interpolation: one use per frame, and the same arithmetic whether
  // their hits are stored or traced again.) The transfer's merged rows are not needed after.
  m_vertex_rows = vertex_rows();
  std::vector<std::size_t>().swap(m_shared.merged_offsets);
  std::vector<std::uint32_t>().swap(m_shared.merged_side);
  std::vector<float>().swap(m_shared.merged_weight);
}

// The vertex sides' stored hits as sparse rows: for each hit, ρ τ_panes × its barycentrics on the three
// vertex sides it meets (and τ_d τ_panes on the other face's sides for translucent triangles), merged per
// side in the order the row's hits first meet them (an order of the hits alone: sums independent of slot
// numbering and thread count), with a dense accumulator per slot.
SunBounceGather::SparseRows SunBounceGather::vertex_rows() const {
  const auto& g = m_scene->impl().geometry;
  const bool translucent = !g.triangle_diffuse_transmittance.empty();
  SparseRows rows;
  const bool merged = !m_shared.merged_side.empty();
  // At most the transfer's merged entries of a shared row, 3 entries per hit (6 translucent) of the others.
  std::size_t upper = 0;
  for (std::size_t k = 0; k < m_side_of_slot.size(); ++k) {
    const std::int32_t q = m_shared_row_of_slot[k];
    upper += q >= 0 && merged ? m_shared.merged_offsets[static_cast<std::size_t>(q) + 1] -
                                    m_shared.merged_offsets[static_cast<std::size_t>(q)]
                              : slot_hits(k).size() * (translucent ? 6 : 3);
  }
  rows.slot.reserve(upper);
  rows.weight.reserve(upper);
  rows.offsets.reserve(m_side_of_slot.size() + 1);
  std::vector<double> acc(m_side_of_slot.size(), 0.0);
  std::vector<std::uint32_t> touched;
  auto add = [&](std::uint32_t face, const double (&bary)[3], double w) {
    if (w == 0.0) return;
    const auto& k = m_face_slots[2 * static_cast<std::size_t>(face & ~kBackFace) + ((face & kBackFace) ? 1 : 0)];
    for (int j = 0; j < 3; ++j) {
      const std::int32_t slot = k[static_cast<std::size_t>(j)];
      if (slot < 0 || bary[j] == 0.0) continue;
      const auto q = static_cast<std::size_t>(slot);
      if (acc[q] == 0.0) touched.push_back(static_cast<std::uint32_t>(slot));
      acc[q] += w * bary[j];
    }
  };
  for (std::size_t r = 0; r < m_side_of_slot.size(); ++r) {
    if (const std::int32_t q = m_shared_row_of_slot[r]; q >= 0 && merged) {
      // The transfer merged this side's hits already: its weights (× N: this row's weights have no 1/N).
      const auto row = static_cast<std::size_t>(q);
      const double n = m_shared.rays[row];
      for (std::size_t i = m_shared.merged_offsets[row]; i < m_shared.merged_offsets[row + 1]; ++i)
        if (const std::int32_t slot = m_slot[m_shared.merged_side[i]]; slot >= 0) {
          rows.slot.push_back(static_cast<std::uint32_t>(slot));
          rows.weight.push_back(n * static_cast<double>(m_shared.merged_weight[i]));
        }
      rows.offsets.push_back(rows.slot.size());
      continue;
    }
    const std::span<const SurfaceHit> row = slot_hits(r);
    const float* tau = slot_tau(r);
    for (std::size_t i = 0; i < row.size(); ++i) {
      const SurfaceHit& h = row[i];
      const std::uint32_t tri = h.triangle & ~kBackFace;
      const double panes = tau ? static_cast<double>(tau[i]) : 1.0;
      const double bary[3] = {1.0 - static_cast<double>(h.u) - static_cast<double>(h.v), static_cast<double>(h.u),
                              static_cast<double>(h.v)};
      add(h.triangle, bary, g.triangle_reflectance[tri] * panes);
      if (translucent) add(h.triangle ^ kBackFace, bary, g.diffuse_transmittance(tri) * panes);
    }
    for (std::uint32_t k : touched) {
      rows.slot.push_back(k);
      rows.weight.push_back(acc[k]);
      acc[k] = 0.0;
    }
    rows.offsets.push_back(rows.slot.size());
    touched.clear();
  }
  if (rows.slot.size() < rows.slot.capacity() / 2) {  // mostly own rows, merged: trim the reserve
    rows.slot.shrink_to_fit();
    rows.weight.shrink_to_fit();
  }
  return rows;
}

// Keeps only the rows of m_shared that slots use (the transfer may have computed sides the gather does not
// need, e.g. every front for its vertex output), when they are under 90 % of its hits.
void SunBounceGather::compact_shared() {
  std::size_t used = 0;
  for (std::size_t k = 0; k < m_side_of_slot.size(); ++k)
    if (m_shared_row_of_slot[k] >= 0) used += slot_hits(k).size();
  if (static_cast<double>(used) >= 0.9 * static_cast<double>(m_shared.hits.size())) return;
  GatherHits kept;
  const bool merged = !m_shared.merged_side.empty();
  for (std::size_t k = 0; k < m_side_of_slot.size(); ++k) {
    const std::int32_t q = m_shared_row_of_slot[k];
    if (q < 0) continue;
    const auto r = static_cast<std::size_t>(q);
    const auto b = static_cast<std::ptrdiff_t>(m_shared.offsets[r]), e = static_cast<std::ptrdiff_t>(m_shared.offsets[r + 1]);
    kept.point.push_back(m_shared.point[r]);
    kept.rays.push_back(m_shared.rays[r]);
    kept.hits.insert(kept.hits.end(), m_shared.hits.begin() + b, m_shared.hits.begin() + e);
    if (!m_shared.tau.empty()) kept.tau.insert(kept.tau.end(), m_shared.tau.begin() + b, m_shared.tau.begin() + e);
    kept.offsets.push_back(kept.hits.size());
    if (merged) {
      const auto mb = static_cast<std::ptrdiff_t>(m_shared.merged_offsets[r]);
      const auto me = static_cast<std::ptrdiff_t>(m_shared.merged_offsets[r + 1]);
      kept.merged_side.insert(kept.merged_side.end(), m_shared.merged_side.begin() + mb, m_shared.merged_side.begin() + me);
      kept.merged_weight.insert(kept.merged_weight.end(), m_shared.merged_weight.begin() + mb,
                                m_shared.merged_weight.begin() + me);
      kept.merged_offsets.push_back(kept.merged_side.size());
    }
    m_shared_row_of_slot[k] = static_cast<std::int32_t>(kept.point.size() - 1);
  }
  m_shared = std::move(kept);
}

std::span<const StoredHit> SunBounceGather::slot_hits(std::size_t k) const {
  const std::int32_t row = m_shared_row_of_slot[k];
  if (row < 0) return m_own_hits[k];
  const auto q = static_cast<std::size_t>(row);
  return {m_shared.hits.data() + m_shared.offsets[q], m_shared.offsets[q + 1] - m_shared.offsets[q]};
}

const float* SunBounceGather::slot_tau(std::size_t k) const {
  if (m_scene->impl().glass == nullptr) return nullptr;
  const std::int32_t row = m_shared_row_of_slot[k];
  return row < 0 ? m_own_tau[k].data() : m_shared.tau.data() + m_shared.offsets[static_cast<std::size_t>(row)];
}

std::size_t SunBounceGather::stored_hits() const {
  std::size_t n = 0;
  for (const auto& h : m_point_hits) n += h.size();
  for (std::size_t k = 0; k < m_side_of_slot.size(); ++k) n += slot_hits(k).size();
  return n;
}

void SunBounceGather::evaluate(const Vec3& s, double E_vn_lx, double radius_rad, const SunSettings& settings,
                               std::span<double> out) const {
  check_sun(s, radius_rad, settings);
  require_in_range("E_vn [lx]", E_vn_lx, 0.0, 1e6, "lx");
  require_in_range("lit area samples", settings.lit_area_samples, 0, 65536);
  if (out.size() != points()) throw InvalidArgument("SunBounceGather::evaluate: output size must equal the point count");
  std::fill(out.begin(), out.end(), 0.0);
  if (s.z <= 0.0 || E_vn_lx == 0.0 || m_bounces == 0) return;
  const RayScene::Impl& impl = m_scene->impl();
  Vec3 b1, b2;
  orthonormal_basis(s, b1, b2);
  const double cos_r = std::cos(radius_rad);
  const std::size_t nv = m_vertex_origin.size();
  std::vector<double> e_direct(nv, 0.0), e_ind(nv, 0.0), e_prev(nv, 0.0), e_next(nv, 0.0);
  const double inv_n = 1.0 / m_rays;
  const auto& g = impl.geometry;
  const double eps = m_scene->ray_epsilon_m();
  // ρ of a stored vertex hit h, times τ of the panes on the way to it (tau: null without panes); τ_d
  // likewise (translucent hits, which pass on the light of their other side: the hit with its face flipped).
  auto vertex_weight = [&](const SurfaceHit& h, const float* tau, std::size_t k) {
    const double rho = g.triangle_reflectance[h.triangle & ~kBackFace];
    return tau ? rho * static_cast<double>(tau[k]) : rho;
  };
  auto vertex_trans_weight = [&](const SurfaceHit& h, const float* tau, std::size_t k) {
    const double t = g.diffuse_transmittance(h.triangle & ~kBackFace);
    return tau ? t * static_cast<double>(tau[k]) : t;
  };
  const bool translucent = !g.triangle_diffuse_transmittance.empty();
  auto flipped = [](std::span<const SurfaceHit> hits, std::vector<SurfaceHit>& flip) {
    flip.assign(hits.begin(), hits.end());
    for (SurfaceHit& h : flip) h.triangle ^= kBackFace;
  };
  tbb::task_arena arena(resolve_threads(settings.threads));
  // Which triangles can be sunlit this frame: those within two rings of a mesh vertex that sees the sun
  // (one ray per vertex, disc centre). Stored hits on the others get no shadow ray (E_d = 0): exact unless a
  // sun spot is smaller than the two rings of triangles around it and touches no vertex (a very small
  // opening; then its light is missed beyond the first bounce... and in it), documented in transfer.hpp.
  std::vector<std::uint8_t> maybe_lit;
  if (settings.cull_unlit_triangles) {
    std::vector<std::uint8_t> lit(g.positions.size(), 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.positions.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<RTCRay> rays;
        std::uint64_t traced = 0;
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
          const Vec3& n = m_cull_normal[v];
          // Both sides: a vertex on a thin wall may face away from the sun with the sunlit side behind it.
          for (double side : {1.0, -1.0})
            if (!lit[v] && disc_visibility(impl, m_cull_origin[v] + side * m_cull_eps * n, s, b1, b2, cos_r, 1, rays, traced) > 0.0)
              lit[v] = 1;
        }
      });
    });
    maybe_lit.assign(g.triangles.size(), 0);
    std::vector<std::uint8_t> ring(g.positions.size(), 0);
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t t = 0; t < g.triangles.size(); ++t) {
        const auto& tri = g.triangles[t];
        // pass 0: 1 + the number of sunlit vertices (the lit samples' weights); pass 1: 1 in the rings.
        const int n = lit[tri[0]] + lit[tri[1]] + lit[tri[2]];
        if (n > 0 && maybe_lit[t] == 0) maybe_lit[t] = static_cast<std::uint8_t>(pass == 0 ? 1 + n : 1);
      }
      if (pass == 1) break;
      for (std::size_t t = 0; t < g.triangles.size(); ++t)
        if (maybe_lit[t])
          for (auto v : g.triangles[t]) ring[v] = 1;
      for (std::size_t v = 0; v < ring.size(); ++v) lit[v] = lit[v] | ring[v];
    }
  }
  auto may_be_lit = [&](std::uint32_t tri) { return maybe_lit.empty() || maybe_lit[tri] != 0; };
  // The lit samples' relative density per triangle: (1 + 2 × its sunlit vertices) / 7 (1 without culling),
  // so that most samples land where the sun is, and the ring triangles keep some (partly lit ones too).
  auto lit_weight = [&](std::uint32_t tri) { return maybe_lit.empty() ? 1.0 : maybe_lit[tri] == 0 ? 0.0 : (2.0 * maybe_lit[tri] - 1.0) / 7.0; };
  // The other side of translucent hits only (no shadow rays for the others).
  auto may_be_lit_through = [&](std::uint32_t tri) { return g.diffuse_transmittance(tri) > 0.0 && may_be_lit(tri); };
  // The frame's lit samples (SunSettings::lit_area_samples), gathered with the cosine hits by MIS.
  LitSamples lit;
  arena.execute([&] {
    lit_samples(impl, m_reached_sides, s, E_vn_lx, eps, b1, b2, cos_r, settings.disc_samples,
                settings.lit_area_samples, point_seed(m_seed, kStreamLitPool, 0), lit_weight, lit);
  });
  arena.execute([&] {
    if (m_bounces >= 2) {
      // E_1 at the vertices.
      if (!settings.exact_vertex_hits) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& r) {
          std::vector<RTCRay> rays;
          std::uint64_t traced = 0;
          for (std::size_t v = r.begin(); v != r.end(); ++v) {
            const double c = glm::dot(m_vertex_normal[v], s);
            e_direct[v] = c <= 0.0 ? 0.0
                                   : E_vn_lx * c *
                                         disc_visibility(impl, m_vertex_origin[v], s, b1, b2, cos_r, settings.disc_samples,
                                                         rays, traced);
          }
        });
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 64), [&](const tbb::blocked_range<std::size_t>& r) {
        LitHits lit_hits, lit_through;
        std::vector<SurfaceHit> other;
        std::vector<RTCRay> area_rays;
        std::vector<double> area_value;
        std::uint64_t traced = 0;
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
          double sum = 0.0;
          const std::span<const SurfaceHit> hits = slot_hits(v);
          const float* tau = slot_tau(v);
          if (translucent) flipped(hits, other);
          if (!settings.exact_vertex_hits) {
            sum = m_vertex_rows.dot(v, e_direct);
          } else {
            direct_at_hits(impl, hits, s, E_vn_lx, eps, b1, b2, cos_r, settings.disc_samples, may_be_lit, lit_hits, traced);
            weight_cosine_hits(impl, hits, lit, m_vertex_origin[v], m_vertex_normal[v], 1.0 / m_inv_vertex_rays[v], eps,
                               lit_hits);
            for (std::size_t k = 0; k < hits.size(); ++k) sum += vertex_weight(hits[k], tau, k) * lit_hits.direct[k];
            if (translucent) {
              direct_at_hits(impl, std::span<const SurfaceHit>(other), s, E_vn_lx, eps, b1, b2, cos_r, settings.disc_samples,
                             may_be_lit_through, lit_through, traced);
              for (std::size_t k = 0; k < hits.size(); ++k) sum += vertex_trans_weight(hits[k], tau, k) * lit_through.direct[k];
            }
          }
          e_prev[v] = sum * m_inv_vertex_rays[v];
          if (settings.exact_vertex_hits) {
            const std::uint64_t h = point_seed(m_seed, kStreamLitSides, m_side_of_slot[v]);
            const std::size_t x = m_side_of_slot[v] % g.positions.size();
            e_prev[v] += lit_sample_gather(
                impl, lit, h, m_vertex_origin[v], m_vertex_normal[v], 1.0 / m_inv_vertex_rays[v], eps,
                [&](std::size_t j) {
                  return support_origin(g, impl.face_normal, *m_support, x, m_vertex_normal[v], eps, splitmix64(h ^ (j + 1)));
                },
                area_rays, area_value, traced);
          }
          e_ind[v] = e_prev[v];
        }
      });
      for (int pass = 2; pass < m_bounces; ++pass) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t v = r.begin(); v != r.end(); ++v) e_next[v] = m_vertex_rows.dot(v, e_prev) * m_inv_vertex_rays[v];
        });
        for (std::size_t v = 0; v < nv; ++v) e_ind[v] += e_next[v];
        std::swap(e_prev, e_next);
      }
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
      LitHits lit_hits, lit_through;
      std::vector<SurfaceHit> other;
      std::uint64_t traced = 0;
      std::vector<SurfaceHit> retraced;
      std::vector<float> retraced_tau;
      std::vector<RTCRay> area_rays;
      std::vector<double> area_value;
      std::vector<Vec3> dirs;
      std::vector<RTCRayHit> rtc_hits;
      for (std::size_t p = r.begin(); p != r.end(); ++p) {
        std::span<const SurfaceHit> hits;
        const float* tau = nullptr;  // τ of the panes on the way to each hit, null without panes
        if (m_store_point_hits) {
          hits = m_point_hits[p];
          if (!m_point_tau.empty()) tau = m_point_tau[p].data();
        } else {
          // The transfer's hits of this point (kept), then its own rays traced again (same seeds).
          retraced.assign(m_point_hits[p].begin(), m_point_hits[p].end());
          retraced_tau.clear();
          if (!m_point_tau.empty()) retraced_tau.assign(m_point_tau[p].begin(), m_point_tau[p].end());
          if (m_point_own_rays[p] > 0)
            gather_hits(impl, m_point_origin[p], m_point_normal[p], m_point_own_rays[p],
                        point_seed(m_seed, kStreamSunGather, p), dirs, rtc_hits,
                        [&](std::uint32_t tri, float u, float v, float t) {
                          retraced.push_back(SurfaceHit{tri, u, v});
                          retraced_tau.push_back(t);
                        });
          hits = retraced;
          if (impl.glass) tau = retraced_tau.data();
        }
        direct_at_hits(impl, hits, s, E_vn_lx, eps, b1, b2, cos_r, settings.disc_samples, may_be_lit, lit_hits, traced);
        weight_cosine_hits(impl, hits, lit, m_point_origin[p], m_point_normal[p], m_rays, eps, lit_hits);
        if (translucent) {
          flipped(hits, other);
          direct_at_hits(impl, std::span<const SurfaceHit>(other), s, E_vn_lx, eps, b1, b2, cos_r, settings.disc_samples,
                         may_be_lit_through, lit_through, traced);
        }
        double sum = 0.0;
        for (std::size_t k = 0; k < hits.size(); ++k) {
          const SurfaceHit& h = hits[k];
          const std::uint32_t tri = h.triangle & ~kBackFace;
          const double panes = tau ? static_cast<double>(tau[k]) : 1.0;
          const bool later = m_bounces >= 2;
          const double e = (later ? interpolate(e_ind, m_face_slots, h.triangle, h.u, h.v) : 0.0) + lit_hits.direct[k];
          sum += g.triangle_reflectance[tri] * panes * e;
          if (translucent && g.diffuse_transmittance(tri) > 0.0) {
            const double e_other = (later ? interpolate(e_ind, m_face_slots, h.triangle ^ kBackFace, h.u, h.v) : 0.0) +
                                   lit_through.direct[k];
            sum += g.diffuse_transmittance(tri) * panes * e_other;
          }
        }
        out[p] = sum * inv_n + lit_sample_gather(impl, lit, point_seed(m_seed, kStreamLitPoints, p), m_point_origin[p],
                                                 m_point_normal[p], m_rays, eps,
                                                 [&](std::size_t) { return m_point_origin[p]; }, area_rays, area_value, traced);
      }
    });
  });
}

}  // namespace dl
