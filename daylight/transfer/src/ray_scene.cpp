// RayScene: the Embree 3 scene of a SceneGeometry; geometry refinement; direction sets.

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>
#include <tuple>

#include "daylight/error.hpp"
#include "ray_scene_impl.hpp"

namespace dl {

int resolve_threads(int threads) {
  require_in_range("threads", threads, 0, 4096);
  if (threads > 0) return threads;
  const unsigned h = std::thread::hardware_concurrency();
  return h == 0 ? 1 : static_cast<int>(h);
}

RayScene::RayScene(const SceneGeometry& geometry) : m_impl(std::make_unique<Impl>()) {
  Impl& s = *m_impl;
  s.geometry = geometry;
  const auto& g = s.geometry;
  if (g.normals.size() != g.positions.size())
    throw InvalidArgument("scene geometry: " + std::to_string(g.normals.size()) + " normals for " +
                          std::to_string(g.positions.size()) + " positions (one per vertex required)");
  if (g.triangle_reflectance.size() != g.triangles.size())
    throw InvalidArgument("scene geometry: " + std::to_string(g.triangle_reflectance.size()) +
                          " reflectances for " + std::to_string(g.triangles.size()) + " triangles");
  if (g.triangles.size() >= (std::size_t{1} << 31) || g.positions.size() >= (std::size_t{1} << 31))
    throw InvalidArgument("scene geometry: " + std::to_string(g.triangles.size()) + " triangles, " +
                          std::to_string(g.positions.size()) + " vertices: at most 2^31 − 1 of each");
  if (!g.triangle_glazing.empty() && g.triangle_glazing.size() != g.triangles.size())
    throw InvalidArgument("scene geometry: " + std::to_string(g.triangle_glazing.size()) + " glazing indices for " +
                          std::to_string(g.triangles.size()) + " triangles (none or one per triangle)");
  for (std::size_t t = 0; t < g.triangle_glazing.size(); ++t) {
    const std::int32_t k = g.triangle_glazing[t];
    if (k < -1 || k >= static_cast<std::int32_t>(g.glazings.size()))
      throw InvalidArgument("scene geometry: triangle " + std::to_string(t) + " has glazing index " + std::to_string(k) +
                            " out of range [−1, " + std::to_string(g.glazings.size()) + ")");
  }
  for (const Glazing& gl : g.glazings) {
    gl.validate();
    s.pane_tau.emplace_back(gl);
  }
  if (!g.triangle_one_sided.empty() && g.triangle_one_sided.size() != g.triangles.size())
    throw InvalidArgument("scene geometry: " + std::to_string(g.triangle_one_sided.size()) + " sidedness flags for " +
                          std::to_string(g.triangles.size()) + " triangles (none or one per triangle)");
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const double rho = g.triangle_reflectance[t];
    require_in_range("triangle reflectance", rho, 0.0, 1.0);
    if (rho > 0.0 && !g.is_glazing(t)) s.any_reflectance = true;
  }
  if (!g.triangle_diffuse_transmittance.empty() && g.triangle_diffuse_transmittance.size() != g.triangles.size())
    throw InvalidArgument("scene geometry: " + std::to_string(g.triangle_diffuse_transmittance.size()) +
                          " diffuse transmittances for " + std::to_string(g.triangles.size()) + " triangles (none or one per triangle)");
  for (std::size_t t = 0; t < g.triangle_diffuse_transmittance.size(); ++t) {
    const double tau = g.triangle_diffuse_transmittance[t];
    require_in_range("triangle diffuse transmittance", tau, 0.0, 1.0);
    if (tau > 0.0 && g.triangle_reflectance[t] + tau > 1.0 + 1e-12)
      throw InvalidArgument("scene geometry: triangle " + std::to_string(t) + " reflects " + format_value(g.triangle_reflectance[t]) +
                            " and transmits " + format_value(tau) + ": more than it receives");
    if (tau > 0.0 && !g.is_glazing(t)) s.any_reflectance = true;  // (it sends light on: the bounce carries it)
  }
  for (const auto& t : g.triangles)
    for (auto v : t)
      if (v >= g.positions.size())
        throw InvalidArgument("scene geometry: vertex index " + std::to_string(v) + " out of range [0, " +
                              std::to_string(g.positions.size()) + ")");
  double max_abs = 1.0;
  s.lo = Vec3(0.0);
  s.hi = Vec3(0.0);
  if (!g.triangles.empty()) {
    s.lo = Vec3(std::numeric_limits<double>::infinity());
    s.hi = -s.lo;
    for (const auto& t : g.triangles)
      for (auto v : t) {
        const Vec3& p = g.positions[v];
        if (!std::isfinite(p.x + p.y + p.z)) throw InvalidArgument("scene geometry: non-finite vertex position");
        s.lo = glm::min(s.lo, p);
        s.hi = glm::max(s.hi, p);
        max_abs = std::max({max_abs, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
      }
  }
  const Vec3 ext = s.hi - s.lo;
  s.epsilon_m = 2e-5 * std::max({ext.x, ext.y, ext.z, max_abs});
  s.face_normal.resize(g.triangles.size());
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const auto& tri = g.triangles[t];
    const Vec3 c = glm::cross(g.positions[tri[1]] - g.positions[tri[0]], g.positions[tri[2]] - g.positions[tri[0]]);
    const double len = glm::length(c);
    s.face_normal[t] = len > 0.0 ? c / len : Vec3{0.0, 0.0, 1.0};
  }
  if (g.triangles.empty()) return;
  s.device = rtcNewDevice(nullptr);
  if (!s.device) throw std::runtime_error("Embree: cannot create a device (error " +
                                          std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  std::vector<std::uint32_t> opaque, panes;
  for (std::size_t t = 0; t < g.triangles.size(); ++t) (g.is_glazing(t) ? panes : opaque).push_back(static_cast<std::uint32_t>(t));
  // One Embree scene of the given triangles (all vertices: the indices stay the file's).
  auto build = [&](const std::vector<std::uint32_t>& tris) {
    RTCScene scene = rtcNewScene(s.device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    if (tris.empty()) {
      rtcCommitScene(scene);
      return scene;
    }
    RTCGeometry geom = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), g.positions.size()));
    for (std::size_t v = 0; v < g.positions.size(); ++v) {
      vb[3 * v] = static_cast<float>(g.positions[v].x);
      vb[3 * v + 1] = static_cast<float>(g.positions[v].y);
      vb[3 * v + 2] = static_cast<float>(g.positions[v].z);
    }
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int k = 0; k < 3; ++k) ib[3 * i + static_cast<std::size_t>(k)] = g.triangles[tris[i]][static_cast<std::size_t>(k)];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    return scene;
  };
  // An empty opaque scene still answers queries (nothing blocks): scenes of panes alone are valid.
  s.scene = build(opaque);
  if (!panes.empty()) {
    s.glass = build(panes);
    s.glass_triangle = std::move(panes);
    s.opaque_triangle = std::move(opaque);
  }
  if (rtcGetDeviceError(s.device) != RTC_ERROR_NONE) throw std::runtime_error("Embree: scene build failed");
}

double RayScene::Impl::pane_transmittance(const RTCRay& ray, int* panes_out, const std::uint64_t* group_bits_of_glazing,
                                          std::uint64_t* groups_out) const {
  if (panes_out) *panes_out = 0;
  if (groups_out) *groups_out = 0;
  if (!glass || !(ray.tfar > ray.tnear)) return 1.0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const Vec3 d{ray.dir_x, ray.dir_y, ray.dir_z};
  const double len = glm::length(d);
  if (!(len > 0.0)) return 1.0;
  const float step = static_cast<float>(epsilon_m / len);
  const auto& g = geometry;
  double tau = 1.0;
  float t0 = ray.tnear;
  for (int k = 0; k < kMaxPanes && tau > 0.0; ++k) {
    RTCRayHit rh;
    rh.ray = ray;
    rh.ray.tnear = t0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(glass, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    const std::uint32_t tri = glass_triangle[rh.hit.primID];
    const double c = std::abs(glm::dot(d, face_normal[tri])) / len;
    const auto glazing = static_cast<std::size_t>(g.triangle_glazing[tri]);
    tau *= pane_tau[glazing](c);
    if (panes_out) ++*panes_out;
    if (groups_out && group_bits_of_glazing) *groups_out |= group_bits_of_glazing[glazing];
    t0 = rh.ray.tfar + step;
    if (!(t0 < ray.tfar)) break;
  }
  return tau;
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

const SceneGeometry& RayScene::geometry() const { return m_impl->geometry; }
bool RayScene::empty() const { return m_impl->scene == nullptr; }
Vec3 RayScene::bounds_min() const { return m_impl->lo; }
Vec3 RayScene::bounds_max() const { return m_impl->hi; }
double RayScene::ray_epsilon_m() const { return m_impl->epsilon_m; }
bool RayScene::any_reflectance() const { return m_impl->any_reflectance; }
bool RayScene::any_glazing() const { return m_impl->glass != nullptr; }

void RayScene::occluded_raw(std::span<const std::array<float, 3>> origins,
                            std::span<const std::array<float, 3>> directions, std::span<std::uint8_t> out,
                            int chunk) const {
  if (origins.size() != directions.size() || out.size() != origins.size())
    throw InvalidArgument("occluded_raw: origins, directions and out must have the same size");
  require_in_range("occluded_raw chunk", chunk, 1, 1 << 20);
  if (!m_impl->scene) {
    std::fill(out.begin(), out.end(), std::uint8_t{0});
    return;
  }
  std::vector<RTCRay> rays(static_cast<std::size_t>(chunk));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (std::size_t begin = 0; begin < origins.size(); begin += static_cast<std::size_t>(chunk)) {
    const std::size_t n = std::min(origins.size() - begin, static_cast<std::size_t>(chunk));
    for (std::size_t k = 0; k < n; ++k) {
      RTCRay& r = rays[k];
      r.org_x = origins[begin + k][0]; r.org_y = origins[begin + k][1]; r.org_z = origins[begin + k][2];
      r.dir_x = directions[begin + k][0]; r.dir_y = directions[begin + k][1]; r.dir_z = directions[begin + k][2];
      r.tnear = 0.0f; r.tfar = std::numeric_limits<float>::infinity(); r.time = 0.0f;
      r.mask = 0xFFFFFFFFu; r.id = 0; r.flags = 0;
    }
    rtcOccluded1M(m_impl->scene, &ctx, rays.data(), static_cast<unsigned>(n), sizeof(RTCRay));
    for (std::size_t k = 0; k < n; ++k) out[begin + k] = rays[k].tfar < 0.0f ? 1 : 0;
  }
}

namespace {

// Subdivides triangle t into m² similar triangles, m = ⌈longest edge / edge_of(t)⌉ (panes: m = 1).
template <class EdgeOf>
SceneGeometry refine_by(const SceneGeometry& g, const EdgeOf& edge_of) {
  SceneGeometry out;
  std::map<std::tuple<double, double, double, double, double, double>, std::uint32_t> index;
  auto vertex = [&](const Vec3& p, const Vec3& n) {
    const auto key = std::make_tuple(p.x, p.y, p.z, n.x, n.y, n.z);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const auto id = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(p);
    out.normals.push_back(n);
    index.emplace(key, id);
    return id;
  };
  if (!g.triangle_glazing.empty() && g.triangle_glazing.size() != g.triangles.size())
    throw InvalidArgument("refine_geometry: glazing indices must be none or one per triangle");
  if (!g.triangle_one_sided.empty() && g.triangle_one_sided.size() != g.triangles.size())
    throw InvalidArgument("refine_geometry: sidedness flags must be none or one per triangle");
  out.glazings = g.glazings;
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const auto& tri = g.triangles[t];
    const Vec3 a = g.positions.at(tri[0]), b = g.positions.at(tri[1]), c = g.positions.at(tri[2]);
    const Vec3 na = g.normals.at(tri[0]), nb = g.normals.at(tri[1]), nc = g.normals.at(tri[2]);
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    const bool pane = g.is_glazing(t);
    const double edge = pane ? 0.0 : edge_of(t, a, b, c);
    const int m = pane ? 1 : static_cast<int>(std::clamp(std::ceil(longest / edge - 1e-9), 1.0, 1e5));
    const std::size_t before = out.triangles.size();
    // Vertex (i, j) of the subdivision: a + (i/m)(b − a) + (j/m)(c − a), i + j ≤ m.
    auto at = [&](int i, int j) {
      const double u = static_cast<double>(i) / m, v = static_cast<double>(j) / m, w = 1.0 - u - v;
      const Vec3 p = i == 0 && j == 0 ? a : i == m ? b : j == m ? c : w * a + u * b + v * c;
      const Vec3 n = glm::normalize(w * na + u * nb + v * nc);
      return vertex(p, n);
    };
    for (int j = 0; j < m; ++j)
      for (int i = 0; i + j < m; ++i) {
        out.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        out.triangle_reflectance.push_back(g.triangle_reflectance.at(t));
        if (i + j + 1 < m) {
          out.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
          out.triangle_reflectance.push_back(g.triangle_reflectance.at(t));
        }
      }
    if (!g.triangle_glazing.empty()) out.triangle_glazing.insert(out.triangle_glazing.end(), out.triangles.size() - before, g.triangle_glazing[t]);
    if (!g.triangle_one_sided.empty())
      out.triangle_one_sided.insert(out.triangle_one_sided.end(), out.triangles.size() - before, g.triangle_one_sided[t]);
    if (!g.triangle_diffuse_transmittance.empty())
      out.triangle_diffuse_transmittance.insert(out.triangle_diffuse_transmittance.end(), out.triangles.size() - before,
                                                g.triangle_diffuse_transmittance[t]);
  }
  return out;
}

}  // namespace

SceneGeometry refine_geometry(const SceneGeometry& g, double max_edge_m) {
  require_in_range("refinement max edge [m]", max_edge_m, 1e-6, 1e9, "m");
  return refine_by(g, [max_edge_m](std::size_t, const Vec3&, const Vec3&, const Vec3&) { return max_edge_m; });
}

SceneGeometry refine_geometry(const SceneGeometry& g, double max_edge_m, const Vec3& focus_lo, const Vec3& focus_hi,
                              double max_edge_angle_rad) {
  require_in_range("refinement max edge [m]", max_edge_m, 1e-6, 1e9, "m");
  require_in_range("refinement max edge angle [rad]", max_edge_angle_rad, 0.0, 1.0, "rad");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(focus_lo[k]) || !std::isfinite(focus_hi[k]) || focus_lo[k] > focus_hi[k])
      throw InvalidArgument("refinement focus box must be finite with min ≤ max");
  return refine_by(g, [&](std::size_t, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Distance between the triangle's bounding box and the focus box (0 where they overlap).
    const Vec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    const Vec3 gap = glm::max(Vec3(0.0), glm::max(lo - focus_hi, focus_lo - hi));
    return std::max(max_edge_m, max_edge_angle_rad * glm::length(gap));
  });
}

void cosine_directions(const Vec3& unit_normal, int count, double shift_u, double shift_v, double rotation_rad,
                       std::span<Vec3> out) {
  if (count < 1 || out.size() < static_cast<std::size_t>(count))
    throw InvalidArgument("cosine_directions: count = " + std::to_string(count) + " must be in [1, out.size()]");
  Vec3 b1, b2;
  orthonormal_basis(unit_normal, b1, b2);
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  const Vec3 t1 = c * b1 + s * b2, t2 = -s * b1 + c * b2;
  constexpr double kInvGolden = 0.6180339887498948482;
  for (int k = 0; k < count; ++k) {
    double u = (k + 0.5) / count + shift_u;
    double v = std::fmod(k * kInvGolden, 1.0) + shift_v;
    u -= std::floor(u);
    v -= std::floor(v);
    out[static_cast<std::size_t>(k)] = cosine_direction(unit_normal, t1, t2, u, v);
  }
}

std::vector<Vec3> sensor_ray_origins(const RayScene& scene, std::span<const SamplePoint> points) {
  std::vector<Vec3> o(points.size());
  for (std::size_t p = 0; p < points.size(); ++p)
    o[p] = points[p].position + scene.ray_epsilon_m() * points[p].normal;
  return o;
}

}  // namespace dl
