#pragma once
// Internal: the Embree side of RayScene, shared by the transfer, sun and reference sources.

#include <embree3/rtcore.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "daylight/transfer/transfer.hpp"

namespace dl {

struct RayScene::Impl {
  SceneGeometry geometry;
  std::vector<Vec3> face_normal;  // unit, counter-clockwise
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;  // the opaque triangles: what blocks rays
  RTCScene glass = nullptr;  // the panes (SceneGeometry::glazings), nullptr when there are none
  std::vector<std::uint32_t> opaque_triangle;  // primID in `scene` → triangle (empty: the identity)
  std::vector<std::uint32_t> glass_triangle;   // primID in `glass` → triangle
  std::vector<GlazingTransmittance> pane_tau;  // τ(c) of each SceneGeometry::glazings entry, constants computed once
  Vec3 lo{0.0}, hi{0.0};
  double epsilon_m = 1e-5;
  bool any_reflectance = false;

  ~Impl() {
    if (glass) rtcReleaseScene(glass);
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  std::uint32_t triangle_of(unsigned prim_id) const {
    return opaque_triangle.empty() ? prim_id : opaque_triangle[prim_id];
  }

  // The product of τ(θ) of the panes the ray crosses between its tnear and tfar (after rtcOccluded1M of an
  // unblocked ray: its whole length; after rtcIntersect1M: up to the opaque hit). 1 without panes. Panes are
  // found one after the other by closest-hit queries on `glass`, each next query starting ε past the last
  // pane (so a ray through the shared edge of two triangles of one pane counts it once; panes of a
  // double-glazing unit, millimetres apart, both count). At most kMaxPanes panes per ray.
  static constexpr int kMaxPanes = 64;
  // panes_out (optional): how many panes the ray crossed. group_bits_of_glazing (optional, one mask per
  // SceneGeometry::glazings entry) with groups_out: the OR of the masks of the panes crossed (aperture
  // groups, sun_visibility_by_group).
  double pane_transmittance(const RTCRay& ray, int* panes_out = nullptr,
                            const std::uint64_t* group_bits_of_glazing = nullptr, std::uint64_t* groups_out = nullptr) const;

  // Slab test: can a ray from o along d (t > 0) meet the (slightly enlarged) scene box?
  bool may_hit(const Vec3& o, const Vec3& d) const {
    if (!scene) return false;
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double lo_a = lo[a] - epsilon_m, hi_a = hi[a] + epsilon_m;
      if (d[a] == 0.0) {
        if (o[a] < lo_a || o[a] > hi_a) return false;
        continue;
      }
      const double inv = 1.0 / d[a];
      double ta = (lo_a - o[a]) * inv, tb = (hi_a - o[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Is o inside the (slightly enlarged) scene box? Then every ray may hit: no slab test needed.
  bool contains(const Vec3& o) const {
    if (!scene) return false;
    for (int a = 0; a < 3; ++a)
      if (o[a] < lo[a] - epsilon_m || o[a] > hi[a] + epsilon_m) return false;
    return true;
  }

  // Is anything of the scene in the open half-space in front of (o, n)? (8 corners of the box.)
  bool anything_above(const Vec3& o, const Vec3& n) const {
    if (!scene) return false;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
      if (glm::dot(n, p - o) > 0.0) return true;
    }
    return false;
  }
};

inline void set_ray(RTCRay& r, const Vec3& o, const Vec3& d, float tfar = std::numeric_limits<float>::infinity()) {
  r.org_x = static_cast<float>(o.x);
  r.org_y = static_cast<float>(o.y);
  r.org_z = static_cast<float>(o.z);
  r.tnear = 0.0f;
  r.dir_x = static_cast<float>(d.x);
  r.dir_y = static_cast<float>(d.y);
  r.dir_z = static_cast<float>(d.z);
  r.time = 0.0f;
  r.tfar = tfar;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

// SplitMix64 [Steele, Lea & Flood 2014]: a per-point seed from (seed, stream, index).
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline std::uint64_t point_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ index);
}
inline double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Small fast generator for the path tracer (SplitMix64 stream).
struct Rng {
  std::uint64_t state;
  double next() {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return unit_double(z ^ (z >> 31));
  }
};

// Orthonormal basis about n [Duff et al. 2017, "Building an orthonormal basis, revisited", listing 3].
inline void orthonormal_basis(const Vec3& n, Vec3& b1, Vec3& b2) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  b1 = Vec3{1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
  b2 = Vec3{b, sign + n.y * n.y * a, -n.y};
}

// Cosine-distributed direction about n from (u, v) ∈ [0,1)²: r = √u, φ = 2πv (Malley).
inline Vec3 cosine_direction(const Vec3& n, const Vec3& b1, const Vec3& b2, double u, double v) {
  const double r = std::sqrt(u), phi = 2.0 * 3.14159265358979323846 * v;
  const double z = std::sqrt(std::max(0.0, 1.0 - u));
  return glm::normalize(r * std::cos(phi) * b1 + r * std::sin(phi) * b2 + z * n);
}

int resolve_threads(int threads);

// Ray origins of the mesh vertices: position + ε·n + ε·(unit tangent toward the incident triangles'
// centroids), so that a vertex on the corner of a zero-thickness wall starts inside the room.
void vertex_ray_origins(const RayScene& scene, std::vector<Vec3>& origin, std::vector<Vec3>& normal);

// The support of each mesh vertex's hat function φ_v (its incident triangles), for gathers whose rays
// start at points x drawn with density ∝ φ_v(x) over it instead of at the vertex: the vertex value is then
// the φ_v-weighted mean ∫φ_v E dA / ∫φ_v dA (a lumped Galerkin projection), so the linear interpolation of
// the vertex values keeps every surface's integral of E exactly (in expectation). Sampling at the vertex
// itself underestimates where E is concave along a surface — towards every concave corner of a room,
// where the corner vertex's low value is spread over its triangles (measured: −1 % of the interreflected
// light in the side-lit room at 0.5 m edges with a low sun; references/transfer_accuracy.md).
struct VertexSupport {
  std::vector<std::uint32_t> offsets;   // vertices + 1
  std::vector<std::uint32_t> triangle;  // incident triangles of each vertex
  std::vector<double> cdf;              // cumulative area fraction, last = 1 per vertex
  std::vector<std::uint8_t> corner;     // the vertex's corner (0, 1, 2) in that triangle
};
VertexSupport vertex_support(const SceneGeometry& g);

// Removes from each vertex's support the incident triangles whose centroid the vertex does not see (a
// wall standing on a tessellated ground hides the ground triangles under it from the vertex at its foot:
// rays started there would begin inside the building). Keeps a support whole when all or none is hidden.
// One short occlusion ray per (vertex, incident triangle).
void prune_hidden_support(const RayScene& scene, const std::vector<Vec3>& origin, const std::vector<Vec3>& normal,
                          VertexSupport& vs);

// Ray origin k of vertex v: a point of its support with density ∝ φ_v (triangle by area, then the
// vertex's barycentric weight ~ Beta(2, 2) as the median of three uniforms, the rest uniform), lifted by
// ε along the triangle's face normal (the side of the vertex normal n). `bits` is one hash per ray.
Vec3 support_origin(const SceneGeometry& g, const std::vector<Vec3>& face_normal, const VertexSupport& vs,
                    std::size_t v, const Vec3& n, double eps, std::uint64_t bits);

}  // namespace dl
