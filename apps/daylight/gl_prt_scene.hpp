#pragma once
// Shared by `daylight render`, `view` and `animate` (cmd_gl_*.cpp): a scene file → the renderer's per-vertex
// arrays. Steps: load (apps::SceneFrameOptions: SCENE, --up, --north, --units, --materials, as every
// program) → the input's T-junctions split, then large triangles refined (--max-edge, auto by default: per-
// vertex transfer needs vertex density; conforming_refine) → vertices split where reflectance differs
// (one ρ per vertex) → vertex transfer with Embree (dl::compute_transfer, vertex output, k bounces) →
// float arrays. Per sun direction: per-vertex sun visibility (one ray or several over the disc) and the
// sun's interreflected illuminance per lux of E_vn (dl::SunBounceGather), both optional.
// Glass materials stay panes through every step (dl::SceneGeometry::glazings, triangle_glazing): the transfer
// and the sun rays carry τ(θ) through them, and the renderer draws them transparent (SceneBuffers::panes).
// Back sides (--back-sides traced, the default): the transfer at vertices is one-sided (front = the normal's
// side), so each vertex also gets the transfer of its back side — the same rays for −n as sensors of
// compute_transfer (sky, ground and the light interreflected by the front faces; back faces reflect nothing
// in the transfer, DESIGN.md §4) — and its own sun visibility and bounce: about twice the precomputation
// and the per-sun bounce work. --back-sides front shows the front side's sky light on the back (no cost).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/scene_io.hpp"
#include "apps/sensor_options.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/transfer/transfer.hpp"
#include "render/gl/renderer.hpp"

namespace apps::glprt {

/// The shared scene options (SCENE, --up, --north, --units, --materials) plus the PRT precomputation's.
struct PrtSceneOptions : apps::SceneFrameOptions {
  bool quiet = false;             ///< no scene summary or warnings on stderr
  int bands = 4;                  ///< [1, 8]
  int rays = 256;                 ///< transfer rays per vertex, [16, 65536]
  int bounces = 8;                ///< [0, 8]
  /// "auto" (refine_within: 0.2 m, doubled until within max_triangles), "0" (no refinement; T-junctions
  /// are still split) or metres in [0.001, 1000]
  std::string max_edge = "auto";
  int max_triangles = 200000;     ///< --max-edge auto's budget of rendered triangles, [1, 1e8]
  int sun_bounce_rays = 128;      ///< 0 = no sun interreflection, else [8, 4096]
  int sun_disc_samples = 1;       ///< per-vertex sun visibility rays, [1, 256]
  int sun_bounce_lit_samples = 64;  ///< dl::SunSettings::lit_area_samples, [0, 65536] (as in study and transfer)
  int threads = 0;
  std::string back_sides = "traced";  ///< traced | front (file comment)

  void add_to(CLI::App& app) {
    apps::SceneFrameOptions::add_to(app);
    app.add_option("--bands", bands, "SH bands of sky and transfer (bands² coefficients), [1, 8]")->capture_default_str();
    app.add_option("--rays", rays, "Transfer rays per vertex, [16, 65536]")->capture_default_str();
    app.add_option("--bounces", bounces, "Interreflection bounces in the transfer, [0, 8]")->capture_default_str();
    app.add_option("--max-edge", max_edge,
                   "Refine triangles longer than this for per-vertex lighting [m], [0.001, 1000]; 0 = off; auto = "
                   "0.2 m, doubled until the mesh fits --max-triangles")
        ->capture_default_str();
    app.add_option("--max-triangles", max_triangles, "Triangle budget of --max-edge auto, [1, 1e8]")
        ->capture_default_str();
    app.add_option("--sun-bounce-rays", sun_bounce_rays,
                   "Gather rays per vertex for the sun's interreflected light, 0 = off, [8, 4096]")
        ->capture_default_str();
    app.add_option("--sun-disc-samples", sun_disc_samples,
                   "Per-vertex sun visibility rays over the disc (--shadow vertex), [1, 256]")
        ->capture_default_str();
    app.add_option("--sun-bounce-lit-samples", sun_bounce_lit_samples,
                   "Points on the sunlit surfaces per gather of the sun's interreflection (each vertex's), combined with "
                   "its rays by multiple importance sampling; 0 = the rays alone [0, 65536]")
        ->capture_default_str();
    app.add_option("--threads", threads, "Worker threads for the precomputation, 0 = all, [0, 1024]")
        ->capture_default_str();
    app.add_option("--back-sides", back_sides,
                   "Back sides of opaque surfaces: traced (their own transfer, sun visibility and bounce; about twice "
                   "the precomputation) or front (they show the front side's sky light; no cost)")
        ->capture_default_str();
  }

  /// --max-edge in metres: 0 = off, −1 = auto; throws InvalidArgument for anything else.
  double max_edge_m() const {
    if (max_edge == "auto") return -1.0;
    double v = 0.0;
    std::size_t used = 0;
    try {
      v = std::stod(max_edge, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != max_edge.size())
      throw dl::InvalidArgument("--max-edge = '" + max_edge + "' (valid: auto, 0, or metres in [0.001, 1000])");
    if (v != 0.0) dl::require_in_range("--max-edge", v, 1e-3, 1000.0, "m");
    return v;
  }

  void validate() const {
    apps::SceneFrameOptions::validate();
    dl::require_in_range("--bands", bands, 1, 8);
    dl::require_in_range("--rays", rays, 16, 65536);
    dl::require_in_range("--bounces", bounces, 0, 8);
    max_edge_m();
    dl::require_in_range("--max-triangles", max_triangles, 1, 100'000'000);
    if (sun_bounce_rays != 0) dl::require_in_range("--sun-bounce-rays", sun_bounce_rays, 8, 4096);
    dl::require_in_range("--sun-disc-samples", sun_disc_samples, 1, 256);
    dl::require_in_range("--sun-bounce-lit-samples", sun_bounce_lit_samples, 0, 65536);
    dl::require_in_range("--threads", threads, 0, 1024);
    if (back_sides != "traced" && back_sides != "front")
      throw dl::InvalidArgument("--back-sides = '" + back_sides + "' (valid: traced, front)");
  }
};

/// The renderer's arrays of a scene plus what the sun terms need per sun direction.
class PrtScene {
 public:
  int bands = 0;
  std::vector<float> positions, normals, reflectance, transfer, ground;
  std::vector<std::uint32_t> indices;
  std::vector<float> sun_visibility, sun_bounce;  // per vertex (filled by update_sun)
  std::vector<float> transfer_direct, ground_direct;  // without interreflection (prepare(..., true))
  // The back sides (normal −n), empty with --back-sides front; same layout as the front arrays.
  std::vector<float> back_transfer, back_ground, back_sun_visibility, back_sun_bounce;
  std::vector<float> back_transfer_direct, back_ground_direct;
  std::vector<dl::Glazing> panes;            // pane types
  std::vector<std::int32_t> triangle_pane;   // per triangle (indices / 3): pane, −1 opaque; empty without panes
  std::string summary;                           // one line: triangles, vertices, transfer statistics
  double precompute_wall_s = 0.0;
  double refined_edge_m = 0.0;                   // the refinement's longest edge (∞: none)

  /// direct_only: the transfer without interreflection (needs prepare(..., with_direct = true)).
  render::gl::SceneBuffers buffers(bool direct_only = false) const {
    render::gl::SceneBuffers b;
    b.bands = bands;
    b.positions = positions;
    b.normals = normals;
    b.reflectance = reflectance;
    b.transfer = direct_only && !transfer_direct.empty() ? transfer_direct : transfer;
    b.ground_transfer = direct_only && !ground_direct.empty() ? ground_direct : ground;
    b.sun_visibility = sun_visibility;
    b.sun_bounce = sun_bounce;
    b.indices = indices;
    b.back_transfer = direct_only && !back_transfer_direct.empty() ? back_transfer_direct : back_transfer;
    b.back_ground_transfer = direct_only && !back_ground_direct.empty() ? back_ground_direct : back_ground;
    b.back_sun_visibility = back_sun_visibility;
    b.back_sun_bounce = back_sun_bounce;
    b.panes = panes;
    b.triangle_pane = triangle_pane;
    return b;
  }

  /// Loads and precomputes (seconds to minutes: Embree transfer of every vertex).
  /// with_direct: also the transfer without interreflection (for a viewer's toggle; one more pass).
  void prepare(const PrtSceneOptions& o, const dl::ProgressCallback& progress = {}, bool with_direct = false) {
    o.validate();
    m_options = o;
    const auto t0 = std::chrono::steady_clock::now();
    apps::SceneLoadReport report;
    const apps::Mesh mesh = o.load(&report);
    o.print_summary(mesh, report, o.quiet);
    dl::SceneGeometry g = mesh.geometry();
    const double max_edge_m = o.max_edge_m();
    if (max_edge_m < 0.0) {
      g = refine_within(g, static_cast<std::size_t>(o.max_triangles), refined_edge_m);
    } else {
      refined_edge_m = max_edge_m > 0.0 ? max_edge_m : std::numeric_limits<double>::infinity();
      g = conforming_refine(g, refined_edge_m);
    }
    g = split_by_reflectance(g);
    m_scene = std::make_unique<dl::RayScene>(g);
    const std::size_t nv = g.positions.size();
    side_points(*m_scene, o.back_sides == "traced", m_points, m_back_points);

    dl::TransferSettings ts;
    ts.bands = o.bands;
    ts.rays = o.rays;
    ts.bounces = o.bounces;
    ts.threads = o.threads;
    ts.vertex_output = true;
    const dl::TransferResult tr = dl::compute_transfer(*m_scene, m_back_points, ts, progress);
    bands = o.bands;
    const std::size_t k = static_cast<std::size_t>(bands * bands);
    if (tr.vertices.points != nv || tr.vertices.bands != bands)
      throw std::runtime_error("transfer returned " + std::to_string(tr.vertices.points) + " vertices, expected " +
                               std::to_string(nv));
    positions.resize(3 * nv);
    normals.resize(3 * nv);
    reflectance.assign(nv, 0.0f);
    transfer.resize(nv * k);
    ground.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      for (int c = 0; c < 3; ++c) {
        positions[3 * v + static_cast<std::size_t>(c)] = static_cast<float>(g.positions[v][c]);
        normals[3 * v + static_cast<std::size_t>(c)] = static_cast<float>(g.normals[v][c]);
      }
      for (std::size_t i = 0; i < k; ++i) transfer[v * k + i] = static_cast<float>(tr.vertices.sky[v * k + i]);
      ground[v] = static_cast<float>(tr.vertices.ground[v]);
    }
    const bool back = !m_back_points.empty();
    back_transfer = back ? to_floats(tr.sensors.sky) : std::vector<float>{};
    back_ground = back ? to_floats(tr.sensors.ground) : std::vector<float>{};
    back_transfer_direct = back && with_direct ? to_floats(tr.sensors_direct.sky) : std::vector<float>{};
    back_ground_direct = back && with_direct ? to_floats(tr.sensors_direct.ground) : std::vector<float>{};
    transfer_direct.clear();
    ground_direct.clear();
    if (with_direct && o.bounces > 0) {
      ts.bounces = 0;
      const dl::TransferResult td = dl::compute_transfer(*m_scene, {}, ts, progress);
      transfer_direct.resize(nv * k);
      ground_direct.resize(nv);
      for (std::size_t i = 0; i < nv * k; ++i) transfer_direct[i] = static_cast<float>(td.vertices.sky[i]);
      for (std::size_t v = 0; v < nv; ++v) ground_direct[v] = static_cast<float>(td.vertices.ground[v]);
    } else if (with_direct) {
      transfer_direct = transfer;
      ground_direct = ground;
    }
    indices.clear();
    indices.reserve(3 * g.triangles.size());
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      for (std::uint32_t v : g.triangles[t]) {
        indices.push_back(v);
        reflectance[v] = static_cast<float>(g.triangle_reflectance[t]);
      }
    }
    panes = g.glazings;
    triangle_pane = g.triangle_glazing;
    std::vector<dl::SamplePoint> gather_points = m_points;  // the back points after the front ones
    gather_points.insert(gather_points.end(), m_back_points.begin(), m_back_points.end());
    m_bounce.reset();
    if (o.sun_bounce_rays > 0) m_bounce = std::make_unique<dl::SunBounceGather>(*m_scene, gather_points, o.sun_bounce_rays, 7, o.threads);
    sun_visibility.assign(nv, 1.0f);
    sun_bounce.assign(nv, 0.0f);
    back_sun_visibility.assign(back ? nv : 0, 1.0f);
    back_sun_bounce.assign(back ? nv : 0, 0.0f);
    precompute_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary = std::to_string(report.triangles_read) + " triangles read, " + std::to_string(g.triangles.size()) +
              " rendered (" + std::to_string(std::count_if(triangle_pane.begin(), triangle_pane.end(), [](std::int32_t p) { return p >= 0; })) +
              " panes; " + (std::isinf(refined_edge_m) ? std::string("not refined") : "edges <= " + dl::format_value(refined_edge_m) + " m") +
              "), " + std::to_string(nv) + " vertices" + (back ? " (both sides)" : "") + "; transfer: " + tr.stats.summary();
  }

  bool has_bounce() const { return m_bounce != nullptr; }
  /// The scene as rendered (refined, split by reflectance), after prepare().
  const dl::RayScene& ray_scene() const { return *m_scene; }

  // Refinement without T-junctions, in two steps.
  // 1. split_t_junctions: a vertex of another triangle that lies inside one of a triangle's edges (two
  //    zero-thickness walls meeting at a corner, one of them cut by a window, share the corner line with
  //    different vertices) splits the triangle there — recursively, toward the opposite corner — so that
  //    both sides of every edge end up with the same end points. The rasteriser otherwise leaves sub-pixel
  //    cracks along such lines through which the sunlit outside shows (single bright pixels along the wall
  //    corners; references/render_accuracy.md). "Inside": within 1e-7 × the scene's extent of the segment
  //    and not at its ends. The T-vertex keeps its exact position; its normal is interpolated along the
  //    edge from the edge's lexicographically smaller end, so that both triangles of the edge (which see it
  //    in opposite directions) get the same normal and share the vertex. Candidates come from a hash grid of
  //    the distinct vertex positions, cells of the median edge length (at least extent/65536).
  // 2. bisect: conforming bisection (dl::refine_geometry subdivides each triangle m × m with its own m, so
  //    neighbours of different size meet with different vertex counts): an edge is bisected at its midpoint
  //    exactly when it is longer than max_edge_m, a decision that depends on the edge alone, so both
  //    triangles sharing an edge split it identically. Per triangle: no long edge → keep; otherwise bisect
  //    the longest edge (toward the opposite corner) and repeat on both halves. Midpoint normals:
  //    normalised mean of the endpoint normals.
  // Panes are split like the rest (they carry no vertex state, but a pane left whole beside a split wall
  // would leave a crack). bisect returns nullopt once more than max_triangles would be written.
  struct Corner {
    dl::Vec3 p, n;
  };
  // Output triangles with their vertices keyed by (position, normal): equal corners share one vertex.
  class MeshBuilder {
   public:
    explicit MeshBuilder(const dl::SceneGeometry& g) : m_in(g) { out.glazings = g.glazings; }
    void add(const std::array<Corner, 3>& c, std::size_t source_triangle) {
      out.triangles.push_back({vertex(c[0]), vertex(c[1]), vertex(c[2])});
      out.triangle_reflectance.push_back(m_in.triangle_reflectance[source_triangle]);
      if (!m_in.triangle_glazing.empty()) out.triangle_glazing.push_back(m_in.triangle_glazing[source_triangle]);
      if (!m_in.triangle_one_sided.empty()) out.triangle_one_sided.push_back(m_in.triangle_one_sided[source_triangle]);
      if (!m_in.triangle_diffuse_transmittance.empty())
        out.triangle_diffuse_transmittance.push_back(m_in.triangle_diffuse_transmittance[source_triangle]);
    }
    dl::SceneGeometry out;

   private:
    struct Key {
      double v[6];
      bool operator==(const Key& o) const { return std::equal(v, v + 6, o.v); }
    };
    struct KeyHash {
      std::size_t operator()(const Key& k) const {
        std::size_t h = 0;
        for (double d : k.v) h = h * 1000003u ^ std::hash<double>{}(d);
        return h;
      }
    };
    std::uint32_t vertex(const Corner& c) {
      const Key key{{c.p.x, c.p.y, c.p.z, c.n.x, c.n.y, c.n.z}};
      auto [it, added] = m_index.emplace(key, static_cast<std::uint32_t>(out.positions.size()));
      if (added) {
        out.positions.push_back(c.p);
        out.normals.push_back(c.n);
      }
      return it->second;
    }
    const dl::SceneGeometry& m_in;
    std::unordered_map<Key, std::uint32_t, KeyHash> m_index;
  };
  static std::array<Corner, 3> corners(const dl::SceneGeometry& g, std::size_t t) {
    const auto& tri = g.triangles[t];
    return {Corner{g.positions[tri[0]], g.normals[tri[0]]}, Corner{g.positions[tri[1]], g.normals[tri[1]]},
            Corner{g.positions[tri[2]], g.normals[tri[2]]}};
  }

  static dl::SceneGeometry split_t_junctions(const dl::SceneGeometry& g) {
    MeshBuilder mb(g);
    if (g.triangles.empty()) return std::move(mb.out);
    dl::Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& p : g.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-9});
    std::vector<double> lengths;
    lengths.reserve(3 * g.triangles.size());
    for (const auto& t : g.triangles)
      for (int e = 0; e < 3; ++e)
        lengths.push_back(glm::length(g.positions[t[static_cast<std::size_t>((e + 1) % 3)]] - g.positions[t[static_cast<std::size_t>(e)]]));
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2), lengths.end());
    const double cell = std::max(lengths[lengths.size() / 2], extent / 65536.0), tol = 1e-7 * extent;
    auto cell_key = [&](const dl::Vec3& p, int dx, int dy, int dz) {
      const auto c = [&](double v, double l, int d) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor((v - l) / cell)) + d + 1) & 0x1fffffu;
      };
      return c(p.x, lo.x, dx) | c(p.y, lo.y, dy) << 21 | c(p.z, lo.z, dz) << 42;
    };
    std::unordered_map<std::uint64_t, std::vector<dl::Vec3>> grid;
    {
      struct PosHash {
        std::size_t operator()(const dl::Vec3& p) const {
          return std::hash<double>{}(p.x) * 1000003u ^ std::hash<double>{}(p.y) * 10007u ^ std::hash<double>{}(p.z);
        }
      };
      std::unordered_set<dl::Vec3, PosHash> distinct(g.positions.begin(), g.positions.end());
      for (const auto& p : distinct) grid[cell_key(p, 0, 0, 0)].push_back(p);
    }
    // Parameter t ∈ (0, 1) of p strictly inside segment ab, or −1.
    auto inside = [&](const dl::Vec3& p, const dl::Vec3& a, const dl::Vec3& b) {
      const dl::Vec3 ab = b - a;
      const double len = glm::length(ab);
      if (!(len > 2.0 * tol)) return -1.0;
      const double along = glm::dot(p - a, ab) / len;
      if (along <= tol || along >= len - tol) return -1.0;
      if (glm::length(p - a - (along / len) * ab) > tol) return -1.0;
      return along / len;
    };
    std::vector<dl::Vec3> candidates;
    auto t_points_of = [&](const dl::Vec3& a, const dl::Vec3& b) {
      const int steps = static_cast<int>(std::ceil(glm::length(b - a) / cell));
      for (int k = 0; k <= steps; ++k) {
        const dl::Vec3 q = a + (steps > 0 ? static_cast<double>(k) / steps : 0.0) * (b - a);
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const auto it = grid.find(cell_key(q, dx, dy, dz));
              if (it == grid.end()) continue;
              for (const dl::Vec3& p : it->second)
                if (inside(p, a, b) > 0.0 && std::find(candidates.begin(), candidates.end(), p) == candidates.end())
                  candidates.push_back(p);
            }
      }
    };
    auto lexicographically_less = [](const dl::Vec3& x, const dl::Vec3& y) {
      return std::tie(x.x, x.y, x.z) < std::tie(y.x, y.y, y.z);
    };
    std::vector<std::array<Corner, 3>> stack;
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      const std::array<Corner, 3> whole = corners(g, t);
      candidates.clear();
      for (int e = 0; e < 3; ++e)
        t_points_of(whole[static_cast<std::size_t>(e)].p, whole[static_cast<std::size_t>((e + 1) % 3)].p);
      if (candidates.empty()) {
        mb.add(whole, t);
        continue;
      }
      stack.push_back(whole);
      while (!stack.empty()) {
        const std::array<Corner, 3> c = stack.back();
        stack.pop_back();
        bool split = false;
        for (int e = 0; e < 3 && !split; ++e) {
          const Corner& a = c[static_cast<std::size_t>(e)];
          const Corner& b = c[static_cast<std::size_t>((e + 1) % 3)];
          const Corner& o = c[static_cast<std::size_t>((e + 2) % 3)];
          for (const dl::Vec3& p : candidates) {
            if (inside(p, a.p, b.p) < 0.0) continue;
            // The normal from the edge's smaller end: the same for the triangle on the other side.
            const bool a_first = lexicographically_less(a.p, b.p);
            const Corner& e0 = a_first ? a : b;
            const Corner& e1 = a_first ? b : a;
            const double u = inside(p, e0.p, e1.p);
            const Corner m{p, e0.n == e1.n ? e0.n : glm::normalize((1.0 - u) * e0.n + u * e1.n)};
            stack.push_back({a, m, o});
            stack.push_back({m, b, o});
            split = true;
            break;
          }
        }
        if (!split) mb.add(c, t);
      }
    }
    return std::move(mb.out);
  }

  // Step 2 on a T-junction-free mesh; `bisected` (if given) says whether any edge was longer than max_edge_m.
  static std::optional<dl::SceneGeometry> bisect(const dl::SceneGeometry& g, double max_edge_m, std::size_t max_triangles,
                                                 bool* bisected = nullptr) {
    MeshBuilder mb(g);
    if (bisected) *bisected = false;
    std::vector<std::array<Corner, 3>> stack;
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      stack.push_back(corners(g, t));
      while (!stack.empty()) {
        const std::array<Corner, 3> c = stack.back();
        stack.pop_back();
        int longest = -1;
        double longest_len = max_edge_m;
        for (int e = 0; e < 3; ++e) {
          const double len = glm::length(c[static_cast<std::size_t>((e + 1) % 3)].p - c[static_cast<std::size_t>(e)].p);
          if (len > longest_len) {
            longest_len = len;
            longest = e;
          }
        }
        if (longest < 0) {
          if (mb.out.triangles.size() >= max_triangles) return std::nullopt;
          mb.add(c, t);
          continue;
        }
        if (bisected) *bisected = true;
        const Corner& a = c[static_cast<std::size_t>(longest)];
        const Corner& b = c[static_cast<std::size_t>((longest + 1) % 3)];
        const Corner& o = c[static_cast<std::size_t>((longest + 2) % 3)];
        const Corner m{0.5 * (a.p + b.p), glm::normalize(a.n + b.n)};  // (a+b)/2 = (b+a)/2 exactly
        stack.push_back({a, m, o});
        stack.push_back({m, b, o});
      }
    }
    return std::move(mb.out);
  }

  /// Steps 1 and 2; max_edge_m = ∞: step 1 only. nullopt once more than max_triangles would be written.
  static std::optional<dl::SceneGeometry> conforming_refine(const dl::SceneGeometry& g, double max_edge_m,
                                                            std::size_t max_triangles) {
    return bisect(split_t_junctions(g), max_edge_m, max_triangles);
  }
  /// Without a budget.
  static dl::SceneGeometry conforming_refine(const dl::SceneGeometry& g, double max_edge_m) {
    return *conforming_refine(g, max_edge_m, std::numeric_limits<std::size_t>::max());
  }

  /// --max-edge auto: the first of 0.2, 0.4, 0.8, … m whose refinement stays within max_triangles (if even
  /// the T-junction split alone exceeds it, or no edge is that long, the split alone). Fills the edge
  /// chosen (∞ for none). The T-junction split runs once.
  static dl::SceneGeometry refine_within(const dl::SceneGeometry& g, std::size_t max_triangles, double& edge_m) {
    dl::SceneGeometry split = split_t_junctions(g);
    if (split.triangles.size() <= max_triangles)
      for (edge_m = kAutoMaxEdgeStart_m;; edge_m *= 2.0) {
        bool bisected = false;
        auto r = bisect(split, edge_m, max_triangles, &bisected);
        if (!bisected) break;  // no edge this long: the split mesh itself
        if (r) return std::move(*r);
      }
    edge_m = std::numeric_limits<double>::infinity();
    return split;
  }
  // 0.2 m: the side-lit room's interior within 6 % (cie:12) and 8 % (overcast) RMS of the reference with no
  // junction pixel above 1.5 × (0.25 m left one at 1.50 ×), 1.3–1.6 s of precomputation
  // (references/render_accuracy.md).
  static constexpr double kAutoMaxEdgeStart_m = 0.2;

  /// Per-vertex sun visibility and interreflected sun (per lux of E_vn) for this sky's sun; zeros without
  /// a sun. `visibility` / `bounce` select what is recomputed.
  void update_sun(const dl::Sky& sky, bool visibility, bool bounce) {
    const std::size_t nv = m_points.size();
    std::vector<double> buf(nv, 0.0);
    if (!sky.has_sun()) {
      for (auto* a : {&sun_visibility, &sun_bounce, &back_sun_visibility, &back_sun_bounce}) std::fill(a->begin(), a->end(), 0.0f);
      return;
    }
    dl::SunSettings ss;
    ss.disc_samples = m_options.sun_disc_samples;
    ss.threads = m_options.threads;
    if (visibility) {
      dl::sun_visibility(*m_scene, m_points, sky.sun_direction(), sky.sun_angular_radius_rad(), ss, buf);
      for (std::size_t v = 0; v < nv; ++v) sun_visibility[v] = static_cast<float>(buf[v]);
      if (!m_back_points.empty()) {
        dl::sun_visibility(*m_scene, m_back_points, sky.sun_direction(), sky.sun_angular_radius_rad(), ss, buf);
        for (std::size_t v = 0; v < nv; ++v) back_sun_visibility[v] = static_cast<float>(buf[v]);
      }
    }
    if (bounce && m_bounce) {
      ss.disc_samples = 1;
      ss.lit_area_samples = m_options.sun_bounce_lit_samples;
      buf.resize(m_bounce->points());
      m_bounce->evaluate(sky.sun_direction(), 1.0, sky.sun_angular_radius_rad(), ss, buf);  // per lux of E_vn
      for (std::size_t v = 0; v < nv; ++v) sun_bounce[v] = static_cast<float>(buf[v]);
      if (!m_back_points.empty())
        for (std::size_t v = 0; v < nv; ++v) back_sun_bounce[v] = static_cast<float>(buf[nv + v]);
    }
  }

 private:
  // One reflectance per vertex: a vertex shared by triangles of different ρ is duplicated per ρ.
  static dl::SceneGeometry split_by_reflectance(const dl::SceneGeometry& g) {
    dl::SceneGeometry out;
    out.triangles.reserve(g.triangles.size());
    out.triangle_reflectance = g.triangle_reflectance;
    out.glazings = g.glazings;
    out.triangle_glazing = g.triangle_glazing;
    out.triangle_one_sided = g.triangle_one_sided;
    out.triangle_diffuse_transmittance = g.triangle_diffuse_transmittance;
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    std::vector<double> distinct;  // reflectance values, by id
    std::unordered_map<double, std::uint32_t> rho_id;
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      const double rho = g.triangle_reflectance[t];
      auto [it, inserted] = rho_id.emplace(rho, static_cast<std::uint32_t>(distinct.size()));
      if (inserted) distinct.push_back(rho);
      std::array<std::uint32_t, 3> tri{};
      for (std::size_t c = 0; c < 3; ++c) {
        const std::uint32_t v = g.triangles[t][c];
        const std::uint64_t key = (static_cast<std::uint64_t>(it->second) << 32) | v;
        auto [vi, added] = index.emplace(key, static_cast<std::uint32_t>(out.positions.size()));
        if (added) {
          out.positions.push_back(g.positions[v]);
          out.normals.push_back(g.normals[v]);
        }
        tri[c] = vi->second;
      }
      out.triangles.push_back(tri);
    }
    return out;
  }

  static std::vector<float> to_floats(const std::vector<double>& values) {
    return std::vector<float>(values.begin(), values.end());
  }

  // Both sides of every vertex as gather and sun-ray points: normal n (front) and −n (back), each moved
  // by the ray offset ε toward the centroids of its opaque triangles in the tangent plane (as
  // compute_transfer moves the vertices' own origins). Without the move, a vertex on the junction of a
  // ceiling and a zero-thickness wall starts on the wall's plane, and its rays toward the wall leak through
  // it (the sunlit outside face then lit the inside corner 10× too bright: references/render_accuracy.md).
  static void side_points(const dl::RayScene& scene, bool with_back, std::vector<dl::SamplePoint>& front,
                          std::vector<dl::SamplePoint>& back) {
    const dl::SceneGeometry& g = scene.geometry();
    const std::size_t nv = g.positions.size();
    std::vector<dl::Vec3> toward(nv, dl::Vec3(0.0));
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      if (g.is_glazing(t)) continue;
      const auto& tri = g.triangles[t];
      const dl::Vec3 c = (g.positions[tri[0]] + g.positions[tri[1]] + g.positions[tri[2]]) / 3.0;
      for (std::uint32_t v : tri) toward[v] += c - g.positions[v];
    }
    front.resize(nv);
    back.resize(with_back ? nv : 0);
    for (std::size_t v = 0; v < nv; ++v) {
      const dl::Vec3 n = glm::normalize(g.normals[v]);
      dl::Vec3 tangent = toward[v] - glm::dot(toward[v], n) * n;
      const double len = glm::length(tangent);
      tangent = len > 0.0 ? tangent / len : dl::Vec3(0.0);
      const dl::Vec3 p = g.positions[v] + scene.ray_epsilon_m() * tangent;
      front[v] = {p, n};
      if (with_back) back[v] = {p, -n};
    }
  }

  PrtSceneOptions m_options;
  std::unique_ptr<dl::RayScene> m_scene;
  std::vector<dl::SamplePoint> m_points, m_back_points;
  std::unique_ptr<dl::SunBounceGather> m_bounce;
};


/// "x,y,z" → vector; throws InvalidArgument naming the option.
inline dl::Vec3 parse_vec3(const std::string& text, const std::string& option) {
  dl::Vec3 v{0.0};
  std::size_t pos = 0;
  for (int c = 0; c < 3; ++c) {
    const std::size_t end = c < 2 ? text.find(',', pos) : text.size();
    if (end == std::string::npos) throw dl::InvalidArgument(option + " = '" + text + "' is not x,y,z (metres)");
    try {
      std::size_t used = 0;
      const std::string part = text.substr(pos, end - pos);
      v[c] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw dl::InvalidArgument(option + " = '" + text + "' is not x,y,z (metres)");
    }
    dl::require_in_range(option, v[c], -1e7, 1e7, "m");
    pos = end + 1;
  }
  return v;
}

}  // namespace apps::glprt
