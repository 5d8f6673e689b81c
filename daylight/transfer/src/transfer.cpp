// compute_transfer: shadowed and interreflected SH transfer at sensors and vertices (DESIGN.md §4).

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky_patches.hpp"
#include "ray_scene_impl.hpp"

namespace dl {

std::string TransferStats::summary() const {
  std::ostringstream s;
  s << sensor_points << " sensors, " << vertex_points << " vertex sides"
    << (sides_below_importance ? " (" + std::to_string(sides_below_importance) + " more below the side importance)"
                               : std::string())
    << " (" << points_without_rays << " open: analytic, no rays); rays: " << occlusion_rays << " occlusion + " << closest_hit_rays
    << " closest-hit, " << rays_skipped_outside_bounds << " skipped (outside the scene box); "
    << vertex_bounce_passes << " vertex bounce pass(es)"
    << (gather_entries ? "; " + std::to_string(gather_entries) + " stored gather entries" : std::string())
    << (patch_rays ? "; sky patches: " + std::to_string(patch_rays) + " rays, " + std::to_string(patch_refined_cells) +
                         " cells refined, " + std::to_string(patch_extra_rays) + " probe rays"
                   : std::string())
    << (bounce_skipped_zero_reflectance ? " (bounces skipped: every reflectance is 0)" : "") << "; " << wall_s
    << " s";
  return s.str();
}

namespace {

constexpr std::uint64_t kStreamSensors = 1;
constexpr std::uint64_t kStreamVertices = 2;

// 30-bit Morton code of a point in a box (10 bits per axis) [Morton 1966].
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3FF;
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& p) {
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const Vec3& q : p) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  const Vec3 ext = glm::max(hi - lo, Vec3(1e-30));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> key(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = static_cast<std::uint32_t>(std::clamp((p[i][a] - lo[a]) / ext[a] * 1023.0, 0.0, 1023.0));
    key[i] = {spread_bits(c[0]) | (spread_bits(c[1]) << 1) | (spread_bits(c[2]) << 2), static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = key[i].second;
  return order;
}

// out[i] += w · x[i], i < n — the inner loop of every interreflection pass (rows of SH + sky-patch
// coefficients). Compiled for AVX2 + FMA as well, chosen at run time where the processor has them; the
// same operation in the same order, so results depend on the processor only through fused multiply-adds.
__attribute__((target_clones("avx2,fma", "default"))) void axpy(std::size_t n, double w, const double* x, double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] += w * x[i];
}

struct Points {
  std::vector<Vec3> origin;  // offset ray origins
  std::vector<Vec3> normal;  // unit
  std::uint64_t stream = 0;
  int rays = 0;              // directions per point
  std::vector<int> point_rays;  // per point instead, when not empty (VertexRayFalloff)
  std::size_t index_offset = 0;
  std::vector<std::uint32_t> order;
  const VertexSupport* support = nullptr;  // mesh vertex sides: each ray starts in the vertex's support (φ_v)
  // Mesh vertex sides (compute_transfer): the side of each point, s < V the front of vertex s (the side its
  // normal points to), s ≥ V the back of vertex s − V; seeds follow the side, so a side's rays do not depend
  // on which other sides are computed.
  std::vector<std::uint32_t> side;
  std::size_t vertices = 0;
  std::uint64_t seed_index(std::size_t p) const { return side.empty() ? index_offset + p : side[p]; }
  std::size_t vertex_of(std::size_t p) const { return side.empty() ? p : side[p] % vertices; }
};

// Directions of one point (or one normal class in the shared mode) with what every estimator needs of them.
struct DirectionTable {
  std::vector<Vec3> dirs;
  std::vector<std::array<float, 3>> fdirs;  // the same, as Embree takes them
  std::vector<std::uint8_t> above;  // H(ω) = ω_z > 0
  std::vector<double> basis;        // N × nc, rows of below-horizon directions unused
  std::vector<std::int32_t> fine;   // sky patch of each direction, of its mirror image below the horizon
                                    // (TransferSettings::sky_patches)
  std::vector<std::int32_t> coarse; // sky patch of each direction (bounce_sky_patches), −1 below
};

struct NormalKey {
  double x, y, z;
  bool operator==(const NormalKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct NormalKeyHash {
  std::size_t operator()(const NormalKey& k) const {
    std::uint64_t a, b, c;
    std::memcpy(&a, &k.x, 8);
    std::memcpy(&b, &k.y, 8);
    std::memcpy(&c, &k.z, 8);
    return static_cast<std::size_t>(splitmix64(a ^ splitmix64(b ^ splitmix64(c))));
  }
};

struct SetKey {
  NormalKey normal;
  std::int64_t set;
  int rays;  // sensors and vertices may have different counts
  bool operator==(const SetKey& o) const { return normal == o.normal && set == o.set && rays == o.rays; }
};
struct SetKeyHash {
  std::size_t operator()(const SetKey& k) const {
    return NormalKeyHash{}(k.normal) ^
           static_cast<std::size_t>(splitmix64(static_cast<std::uint64_t>(k.set) ^ (static_cast<std::uint64_t>(k.rays) << 40)));
  }
};

// A point's interreflection gather, merged per mesh vertex: Σ_e weight_e × row(vertex_e) is the light the
// point receives after one more bounce (weight = ρ_hit × barycentric / N, summed over the rays that hit
// triangles around the vertex; in the order the vertices were first hit, so the sums are deterministic).
// The weight is stored in single precision (8 bytes per entry: the stored gathers of a large scene are
// the bounce's memory; a weight's relative rounding of 6e-8 is far below its Monte-Carlo noise).
struct GatherEntry {
  std::uint32_t vertex;
  float weight;
};
using GatherList = std::vector<GatherEntry>;

// Per-patch visibility counts of one point (ratio estimator), reset through the touched list.
struct PatchCounts {
  std::vector<std::uint32_t> rays;
  std::vector<double> visible;  // Σ V over the patch's rays (V = 1 open, 0 blocked, τ through panes)
  std::vector<std::uint32_t> touched;
  void resize(std::size_t k) {
    rays.assign(k, 0);
    visible.assign(k, 0.0);
  }
  void add(std::int32_t p, double vis) {
    if (p < 0) return;
    const auto q = static_cast<std::size_t>(p);
    if (rays[q]++ == 0) touched.push_back(static_cast<std::uint32_t>(p));
    visible[q] += vis;
  }
  void clear() {
    for (std::uint32_t p : touched) {
      rays[p] = 0;
      visible[p] = 0.0;
    }
    touched.clear();
  }
};

struct Scratch {
  std::vector<RTCRay> rays;
  std::vector<RTCRayHit> hits;
  std::vector<Vec3> origins;           // per-ray origins of a vertex gather (its support)
  std::vector<std::uint32_t> ray_dir;  // direction index of each traced ray
  std::vector<std::uint8_t> occluded;
  std::vector<double> tau;              // per direction: τ of the panes an unblocked ray crosses (glazed scenes)
  std::vector<double> acc, gather;
  DirectionTable own;                   // per-point table
  std::unordered_map<SetKey, DirectionTable, SetKeyHash> shared;
  std::unordered_map<NormalKey, std::pair<std::vector<double>, double>, NormalKeyHash> unshadowed_cache;
  std::unordered_map<NormalKey, std::vector<double>, NormalKeyHash> fine_cache, coarse_cache, ground_cache;
  PatchCounts coarse_counts;
  std::vector<double> merge_weight;     // per vertex, for merging a gather
  std::vector<std::uint32_t> merge_order;
  GatherList gather_list;
  std::vector<std::pair<std::uint32_t, double>> fine_row;
  // Adaptive sky-patch quadrature (Tracer::patch_direct).
  struct Cell {
    double z0, z1, a0, a1;  // the cell in (z = sin altitude, azimuth); dω = dz dA
    Vec3 dir;               // its centre
    double cos;             // max(n·dir, 0)
    std::uint32_t patch;
    std::uint8_t depth;
    std::uint8_t visible;   // not blocked by an opaque surface
    std::int32_t child;     // first of its 4 children, −1 for a leaf
    std::uint8_t panes = 0; // panes crossed (glazed scenes): cells that differ in it are refined like an edge
    double tau = 1.0;       // their τ product; the cell's visibility V = visible · tau
    bool leaf() const { return child < 0; }
  };
  struct Detector {
    std::uint32_t direction;  // index in the point's direction table
    std::uint8_t visible;
    std::int32_t leaf;
  };
  std::vector<Cell> cells;
  std::vector<Detector> detectors;
  std::vector<std::int32_t> patch_first;   // first level-1 cell of each patch, −1 when not sampled
  std::vector<std::uint8_t> marked;
  std::vector<std::uint32_t> frontier, next_frontier, traced_cells;
  std::vector<std::uint8_t> patch_mixed, patch_refine;
  std::vector<double> patch_num, patch_den;
  std::vector<double> y;
  std::uint64_t occlusion_rays = 0, closest_rays = 0, skipped = 0, open_points = 0, extra_rays = 0;
  std::uint64_t patch_rays = 0, refined_cells = 0;
};

// The direction set of point p (index in pts): (shift u, shift v, rotation) and, in the shared mode, the
// set index (the cache key with the normal); −1 in the per-point mode.
struct DirectionChoice {
  double su, sv, rot;
  std::int64_t set;
};
DirectionChoice choose_directions(const TransferSettings& s, std::uint64_t stream, std::size_t global_index,
                                  const Vec3& n) {
  const std::uint64_t hp = point_seed(s.seed, stream, global_index);
  if (s.direction_mode == DirectionMode::SharedPerNormal) {
    const auto set = static_cast<std::int64_t>(hp % static_cast<std::uint64_t>(s.direction_sets));
    const std::uint64_t h = splitmix64(splitmix64(s.seed ^ NormalKeyHash{}(NormalKey{n.x, n.y, n.z})) ^ static_cast<std::uint64_t>(set));
    return {unit_double(splitmix64(h ^ 1)), unit_double(splitmix64(h ^ 2)), kTwoPi * unit_double(splitmix64(h ^ 3)), set};
  }
  return {unit_double(splitmix64(hp ^ 1)), unit_double(splitmix64(hp ^ 2)), kTwoPi * unit_double(splitmix64(hp ^ 3)), -1};
}

// One point's gather as traced (TransferSettings::keep_gather_hits): its reflecting hits, τ of the panes
// on the way to each (glazed scenes), its ray count N and its merged gather.
struct SideHitList {
  std::vector<StoredHit> hits;
  std::vector<float> tau;
  std::uint32_t rays = 0;
  GatherList merged;  // its merged gather (vertex sides, not yet slots)
};

// What one pass over a point set computes.
struct PassSpec {
  bool trace_hits = false;        // closest-hit rays (for a gather) instead of occlusion rays
  bool direct_sh = false;         // SH + ground direct estimate into `direct` (TransferField)
  bool direct_fine = false;       // sensors: fine sky-patch direct coefficients into `fine_rows`
  bool direct_rows = false;       // vertices: [SH | coarse | ground] direct into `rows`
  const std::vector<double>* gather_source = nullptr;  // rows to gather from (V × row), or null
  std::vector<double>* gather_out = nullptr;           // gathered rows (points × row)
  std::vector<GatherList>* store_gathers = nullptr;    // keep each point's merged gather
  const std::vector<GatherList>* stored_gathers = nullptr;  // gather from these instead of tracing
  // Side importance (TransferSettings::side_importance): add I(p) · w to importance[side] for every side a
  // gather meets; I(p) = (*point_importance)[p], or sensor_importance when null.
  std::vector<std::atomic<std::uint64_t>>* importance = nullptr;
  const std::vector<double>* point_importance = nullptr;
  double sensor_importance = 1.0;
  const std::vector<std::int32_t>* side_slot = nullptr;     // traced gathers: side → row of gather_source
  std::size_t gather_row_size = 0;  // values per row of gather_source and gather_out; 0 = row_size()
  std::vector<SideHitList>* keep_hits = nullptr;  // per point: its gather's raw hits (keep_gather_hits)
};

// Importance of the vertex sides, summed in fixed point (units of 2⁻⁴⁸ ≈ 3.6·10⁻¹⁵; 0 = not met by any
// gather): integer addition is associative, so the sums are the same for any order of the updates (thread-
// independent, unlike a floating-point sum). Each term is rounded up, so a met side counts as met however
// small its weight, and a sum only over-estimates (by < 1 unit per term: keeps a side rather than drops it).
// Range: a side's importance is at most Σ_k ρ^k ≤ 1/(1 − ρ_max) over the bounces (< 2¹⁵ units of 1).
constexpr double kImportanceUnits = 0x1.0p48;
void add_importance(std::atomic<std::uint64_t>& a, double importance) {
  const double u = std::ceil(std::min(importance, 0x1.0p14) * kImportanceUnits);
  a.fetch_add(static_cast<std::uint64_t>(std::max(1.0, u)), std::memory_order_relaxed);
}
double importance_of(std::uint64_t units) { return static_cast<double>(units) / kImportanceUnits; }

// Gather lists hold vertex sides while they are traced; the rows are per computed side (slot): entries of
// sides that were not computed (−1) are dropped (they carry light only beyond the bounces asked for).
void remap(GatherList& g, const std::vector<std::int32_t>& slot) {
  std::size_t n = 0;
  for (const GatherEntry& e : g)
    if (slot[e.vertex] >= 0) g[n++] = {static_cast<std::uint32_t>(slot[e.vertex]), e.weight};
  g.resize(n);
}

class Tracer {
 public:
  Tracer(const RayScene& scene, const TransferSettings& s, std::atomic<bool>& cancel, const ProgressCallback& progress,
         double total_work)
      : m_impl(scene.impl()), m_s(s), m_nc(s.bands * s.bands), m_cancel(cancel), m_progress(progress),
        m_total_work(total_work) {
    if (s.sky_patches > 0) {
      m_fine.emplace(s.sky_patches);
      build_patch_tables();
    }
    if (s.bounce_sky_patches > 0) m_coarse.emplace(s.bounce_sky_patches, s.bounce_sky_patch_group);
  }

  // Layout of a propagated row: SH coefficients, coarse sky patches, ground.
  std::size_t coarse_count() const { return m_coarse ? static_cast<std::size_t>(m_coarse->count()) : 0; }
  std::size_t row_size() const { return static_cast<std::size_t>(m_nc) + coarse_count() + 1; }

  // One pass over a point set. direct: SH + ground direct field (when spec.direct_sh); fine_rows: per point
  // sparse fine coefficients (spec.direct_fine); rows: per point [SH | coarse | ground] direct
  // (spec.direct_rows).
  void run(const Points& pts, const PassSpec& spec, TransferField* direct,
           std::vector<std::vector<std::pair<std::uint32_t, double>>>* fine_rows, std::vector<double>* rows) {
    const std::size_t count = pts.origin.size();
    constexpr std::size_t kBlock = 32;
    const std::size_t blocks = (count + kBlock - 1) / kBlock;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      Scratch& sc = m_scratch.local();
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        if (m_cancel.load(std::memory_order_relaxed)) return;
        const std::size_t end = std::min(count, (b + 1) * kBlock);
        for (std::size_t q = b * kBlock; q < end; ++q)
          process_point(sc, pts, pts.order[q], spec, direct, fine_rows, rows);
        report(static_cast<double>(end - b * kBlock));
      }
    });
    if (m_cancel.load()) throw Cancelled();
  }

  // out[p] = Σ_e w_e src[v_e] over the stored gathers (one bounce of the Jacobi iteration), rows of R
  // values (row_size(), or fewer after column pruning).
  void apply_stored(const std::vector<GatherList>& gathers, const std::vector<double>& src, std::vector<double>& out,
                    std::size_t R) {
    const std::size_t count = gathers.size();
    out.assign(count * R, 0.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t p = r.begin(); p != r.end(); ++p) accumulate(gathers[p], src, out.data() + p * R, R);
    });
    report(static_cast<double>(count));
    if (m_cancel.load()) throw Cancelled();
  }

  void add_stats(TransferStats& st) {
    for (const Scratch& sc : m_scratch) {
      st.occlusion_rays += sc.occlusion_rays;
      st.closest_hit_rays += sc.closest_rays;
      st.rays_skipped_outside_bounds += sc.skipped;
      st.points_without_rays += sc.open_points;
      st.patch_extra_rays += sc.extra_rays;
      st.patch_rays += sc.patch_rays;
      st.patch_refined_cells += sc.refined_cells;
    }
  }

 private:
  void accumulate(const GatherList& g, const std::vector<double>& src, double* out, std::size_t R) const {
    for (const GatherEntry& e : g)
      axpy(R, static_cast<double>(e.weight), src.data() + static_cast<std::size_t>(e.vertex) * R, out);
  }

  // The four quarter cells of a (z, A) rectangle, in a fixed order.
  static std::array<std::array<double, 4>, 4> quarters(double z0, double z1, double a0, double a1) {
    const double zm = 0.5 * (z0 + z1), am = 0.5 * (a0 + a1);
    return {{{z0, zm, a0, am}, {z0, zm, am, a1}, {zm, z1, a0, am}, {zm, z1, am, a1}}};
  }
  static Vec3 cell_centre(double z0, double z1, double a0, double a1) {
    const double z = 0.5 * (z0 + z1), a = 0.5 * (a0 + a1), r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::sin(a), r * std::cos(a), z};
  }

  // Neighbours of every fine patch (same row ±1 column, overlapping patches of the rows above and below)
  // and the SH rows at the level-1 cell centres (the same for every point).
  void build_patch_tables() {
    const SkyPatches& P = *m_fine;
    const int count = P.count();
    m_neighbours.assign(static_cast<std::size_t>(count), {});
    std::vector<std::vector<int>> rows(static_cast<std::size_t>(P.rows()));
    for (int k = 0; k < count; ++k) rows[static_cast<std::size_t>(P.patch(k).row)].push_back(k);
    auto overlap = [](const SkyPatches::Patch& a, const SkyPatches::Patch& b) {
      for (double shift : {-kTwoPi, 0.0, kTwoPi})
        if (a.a0 < b.a1 + shift && b.a0 + shift < a.a1) return true;
      return false;
    };
    for (int k = 0; k < count; ++k) {
      const auto& q = P.patch(k);
      for (int dr : {-1, 0, 1}) {
        const int r = q.row + dr;
        if (r < 0 || r >= P.rows()) continue;
        for (int j : rows[static_cast<std::size_t>(r)]) {
          if (j == k) continue;
          const auto& o = P.patch(j);
          if (dr == 0) {
            const int n = static_cast<int>(rows[static_cast<std::size_t>(r)].size());
            const int c = k - rows[static_cast<std::size_t>(r)].front(), d = j - rows[static_cast<std::size_t>(r)].front();
            if ((c + 1) % n == d || (d + 1) % n == c) m_neighbours[static_cast<std::size_t>(k)].push_back(j);
          } else if (overlap(q, o)) {
            m_neighbours[static_cast<std::size_t>(k)].push_back(j);
          }
        }
      }
    }
    const auto nc = static_cast<std::size_t>(m_nc);
    m_base_y.assign(static_cast<std::size_t>(count) * nc, 0.0);
    m_base_dir.resize(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
      const auto& q = P.patch(k);
      m_base_dir[static_cast<std::size_t>(k)] = cell_centre(q.z0, q.z1, q.a0, q.a1);
      sh::evaluate_basis(m_s.bands, m_base_dir[static_cast<std::size_t>(k)],
                         {m_base_y.data() + static_cast<std::size_t>(k) * nc, nc});
    }
  }

  // Traces the cells [first, end) of sc.cells that face the point (cos > 0) and may meet the scene.
  void trace_cells(Scratch& sc, const Vec3& o, bool inside, std::size_t first, RTCIntersectContext& ctx) {
    sc.traced_cells.clear();
    sc.rays.clear();
    for (std::size_t i = first; i < sc.cells.size(); ++i) {
      auto& c = sc.cells[i];
      c.visible = 1;
      if (c.cos <= 0.0 || (!inside && !m_impl.may_hit(o, c.dir))) continue;
      sc.traced_cells.push_back(static_cast<std::uint32_t>(i));
      RTCRay r;
      set_ray(r, o, c.dir);
      sc.rays.push_back(r);
    }
    if (!sc.rays.empty())
      rtcOccluded1M(m_impl.scene, &ctx, sc.rays.data(), static_cast<unsigned>(sc.rays.size()), sizeof(RTCRay));
    for (std::size_t j = 0; j < sc.rays.size(); ++j) {
      auto& c = sc.cells[sc.traced_cells[j]];
      if (sc.rays[j].tfar < 0.0f) {
        c.visible = 0;
      } else if (m_impl.glass) {
        int panes = 0;
        c.tau = m_impl.pane_transmittance(sc.rays[j], &panes);
        c.panes = static_cast<std::uint8_t>(std::min(panes, 255));
      }
    }
    sc.patch_rays += sc.rays.size();
  }

  // Do the facing cells [first, first + 4) — and their parent's sample, when given — disagree on visibility?
  // (The parent's centre is no child's centre: a sliver it saw may fall between the children's.)
  // (With panes, cells seen through a different number of panes disagree too.)
  static int category(const Scratch::Cell& c) { return c.visible ? 1 + c.panes : 0; }
  static bool mixed(const Scratch& sc, std::size_t first, const Scratch::Cell* parent = nullptr) {
    int seen = -1;
    auto differs = [&](const Scratch::Cell& c) {
      if (c.cos <= 0.0) return false;
      const int k = category(c);
      if (seen < 0) seen = k;
      return k != seen;
    };
    bool any = parent && differs(*parent);
    for (std::size_t i = first; i < first + 4; ++i) any = differs(sc.cells[i]) || any;
    return any;
  }

  // The leaf below cell i containing (z, a), a unwrapped into the cell's azimuth range.
  static std::int32_t descend(const Scratch& sc, std::int32_t i, double z, double a) {
    for (;;) {
      const auto& c = sc.cells[static_cast<std::size_t>(i)];
      if (c.leaf()) return i;
      while (a < c.a0) a += kTwoPi;
      while (a >= c.a1 && a - kTwoPi >= c.a0) a -= kTwoPi;
      const int quarter = (z >= 0.5 * (c.z0 + c.z1) ? 2 : 0) + (a >= 0.5 * (c.a0 + c.a1) ? 1 : 0);
      i = c.child + quarter;
    }
  }

  // The leaf cell containing (z, a) (azimuth any real), or −1 where no patch was sampled.
  std::int32_t locate(const Scratch& sc, double z, double a) const {
    const int k = m_fine->index_za(z, a);
    if (k < 0) return -1;
    const std::int32_t root = sc.patch_first[static_cast<std::size_t>(k)];
    return root < 0 ? -1 : descend(sc, root, z, a);
  }

  // The direct sky light of a point by an adaptive quadrature over the fine sky patches. Each patch with
  // U_p > 0 is one cell sampled at its centre (in z = sin h and A, where cells of equal size have equal
  // solid angle). A leaf cell is refined into its 4 quarters (to TransferSettings::sky_patch_depth levels)
  // where visibility changes: when it disagrees with an edge neighbour (across patch boundaries too: an edge
  // that runs between two samples lies in one of the two cells), with its siblings or parent, or with a ray
  // of the point's ray set that falls inside it (those rays are detectors only: a sliver of sky thinner than
  // the cells shows in them). Per patch c_p = U_p Σ Ω V cos / Σ Ω cos over the leaves (open and fully blocked patches exact);
  // the SH sky row from the same leaves, as the exact unshadowed transfer minus the blocked leaves (or the
  // visible leaves when most is blocked).
  //
  // lower: the same quadrature on the patches mirrored below the horizon (ω_z → −ω_z), for the ground's
  // T_g = Σ_p c_p (into *ground_out); no SH and no patch row then.
  void patch_direct(Scratch& sc, const DirectionTable& t, const Vec3& o, const Vec3& n, bool inside,
                    RTCIntersectContext& ctx, bool lower, double* sh_out,
                    std::vector<std::pair<std::uint32_t, double>>* fine_row, double* ground_out) {
    const SkyPatches& P = *m_fine;
    const std::size_t count = static_cast<std::size_t>(P.count()), nc = static_cast<std::size_t>(m_nc);
    const double zsign = lower ? -1.0 : 1.0;
    // cos(n, mirrored ω) = (mirrored n)·ω: the lower hemisphere's U_p are the mirrored normal's.
    const auto& U = lower ? patch_unshadowed(sc.ground_cache, P, Vec3{n.x, n.y, -n.z}) : patch_unshadowed(sc.fine_cache, P, n);
    sc.cells.clear();
    sc.patch_first.assign(count, -1);
    for (std::size_t k = 0; k < count; ++k) {
      if (!(U[k] > 0.0)) continue;
      const auto& q = P.patch(static_cast<int>(k));
      sc.patch_first[k] = static_cast<std::int32_t>(sc.cells.size());
      Vec3 d = m_base_dir[k];
      d.z *= zsign;
      sc.cells.push_back({q.z0, q.z1, q.a0, q.a1, d, std::max(0.0, glm::dot(n, d)), static_cast<std::uint32_t>(k), 0, 1, -1, 0, 1.0});
    }
    trace_cells(sc, o, inside, 0, ctx);
    const int max_depth = m_s.sky_patch_depth;
    sc.marked.assign(sc.cells.size(), 0);
    sc.frontier.clear();
    auto mark = [&](std::int32_t i) {
      if (i < 0) return;
      auto& c = sc.cells[static_cast<std::size_t>(i)];
      if (!c.leaf() || c.depth >= max_depth || sc.marked[static_cast<std::size_t>(i)]) return;
      sc.marked[static_cast<std::size_t>(i)] = 1;
      sc.frontier.push_back(static_cast<std::uint32_t>(i));
    };
    auto differ = [&](std::int32_t i, std::int32_t j) {
      if (i < 0 || j < 0 || i == j) return false;
      const auto& a = sc.cells[static_cast<std::size_t>(i)];
      const auto& b = sc.cells[static_cast<std::size_t>(j)];
      return a.cos > 0.0 && b.cos > 0.0 && category(a) != category(b);
    };
    // Edge neighbours of a leaf, by points just across the midpoints of its four edges (a finer neighbour
    // along an edge finds this leaf through its own probe).
    auto check_edges = [&](std::int32_t i) {
      const auto c = sc.cells[static_cast<std::size_t>(i)];
      if (c.cos <= 0.0) return;
      const double zm = 0.5 * (c.z0 + c.z1), am = 0.5 * (c.a0 + c.a1);
      const double dz = 1e-7 * (c.z1 - c.z0), da = 1e-7 * (c.a1 - c.a0);
      const std::int32_t nb[4] = {locate(sc, c.z0 - dz, am), locate(sc, c.z1 + dz, am), locate(sc, zm, c.a0 - da),
                                  locate(sc, zm, c.a1 + da)};
      for (std::int32_t j : nb)
        if (differ(i, j)) {
          mark(i);
          mark(j);
        }
    };
    // The detectors: the point's rays in sampled patches of this hemisphere, placed in their patch's cell.
    sc.detectors.clear();
    for (std::size_t k = 0; k < t.dirs.size(); ++k) {
      if ((t.above[k] != 0) == lower || t.fine[k] < 0) continue;
      const std::int32_t f = sc.patch_first[static_cast<std::size_t>(t.fine[k])];
      if (f < 0) continue;
      sc.detectors.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint8_t>(sc.occluded[k] ? 0 : 1), f});
    }
    bool first_check = true;
    auto check_detectors = [&] {
      for (auto& det : sc.detectors) {
        const auto& leaf = sc.cells[static_cast<std::size_t>(det.leaf)];
        if (!leaf.leaf()) {
          const Vec3& d = t.dirs[det.direction];
          double a = std::atan2(d.x, d.y);
          det.leaf = descend(sc, det.leaf, zsign * d.z, a);
        } else if (!first_check) {
          continue;  // settled: its leaf was not refined
        }
        const auto& c = sc.cells[static_cast<std::size_t>(det.leaf)];
        if (c.cos > 0.0 && c.visible != det.visible) mark(det.leaf);
      }
      first_check = false;
    };
    // Base cells: edge neighbours are the neighbouring patches.
    for (std::size_t i = 0; i < sc.cells.size(); ++i) {
      const auto& c = sc.cells[i];
      if (c.cos <= 0.0) continue;
      for (int j : m_neighbours[c.patch]) {
        const std::int32_t f = sc.patch_first[static_cast<std::size_t>(j)];
        if (differ(static_cast<std::int32_t>(i), f)) {
          mark(static_cast<std::int32_t>(i));
          mark(f);
        }
      }
    }
    check_detectors();
    while (!sc.frontier.empty()) {
      const std::size_t first = sc.cells.size();
      std::swap(sc.frontier, sc.next_frontier);
      sc.frontier.clear();
      for (std::uint32_t ci : sc.next_frontier) {
        const auto parent = sc.cells[ci];
        sc.cells[ci].child = static_cast<std::int32_t>(sc.cells.size());
        for (const auto& c : quarters(parent.z0, parent.z1, parent.a0, parent.a1)) {
          Vec3 d = cell_centre(c[0], c[1], c[2], c[3]);
          d.z *= zsign;
          sc.cells.push_back({c[0], c[1], c[2], c[3], d, std::max(0.0, glm::dot(n, d)), parent.patch,
                              static_cast<std::uint8_t>(parent.depth + 1), 1, -1, 0, 1.0});
        }
      }
      sc.refined_cells += sc.next_frontier.size();
      sc.marked.resize(sc.cells.size(), 0);
      trace_cells(sc, o, inside, first, ctx);
      for (std::size_t g = 0; g < sc.next_frontier.size(); ++g) {
        const std::size_t i = first + 4 * g;
        if (mixed(sc, i, &sc.cells[sc.next_frontier[g]]))
          for (std::size_t j = i; j < i + 4; ++j) mark(static_cast<std::int32_t>(j));
      }
      for (std::size_t i = first; i < sc.cells.size(); ++i) check_edges(static_cast<std::int32_t>(i));
      check_detectors();
    }
    // Per patch Σ Ω V cos and Σ Ω cos over the leaves.
    sc.patch_num.assign(count, 0.0);
    sc.patch_den.assign(count, 0.0);
    for (const auto& c : sc.cells) {
      if (!c.leaf()) continue;
      const double w = (c.z1 - c.z0) * (c.a1 - c.a0) * c.cos;
      sc.patch_den[c.patch] += w;
      if (c.visible) sc.patch_num[c.patch] += w * c.tau;
    }
    // Per patch c_p; patches with U_p > 0 but no facing cell centre (a sliver beside n's horizon): one ray
    // through the patch's most normal-facing point.
    sc.fine_row.clear();
    std::vector<std::uint32_t> probe_patches;
    for (std::size_t k = 0; k < count; ++k) {
      if (!(U[k] > 0.0)) continue;
      if (sc.patch_den[k] > 0.0) {
        const double c = U[k] * sc.patch_num[k] / sc.patch_den[k];
        if (c > 0.0) sc.fine_row.emplace_back(static_cast<std::uint32_t>(k), c);
      } else {
        probe_patches.push_back(static_cast<std::uint32_t>(k));
      }
    }
    if (!probe_patches.empty()) {
      sc.rays.clear();
      std::vector<std::uint32_t> which;
      const Vec3 nm{n.x, n.y, zsign * n.z};
      for (std::uint32_t k : probe_patches) {
        Vec3 d = patch_probe(P, static_cast<int>(k), nm);
        d.z *= zsign;
        if (!inside && !m_impl.may_hit(o, d)) {
          sc.fine_row.emplace_back(k, U[k]);
          continue;
        }
        RTCRay r;
        set_ray(r, o, d);
        sc.rays.push_back(r);
        which.push_back(k);
      }
      if (!sc.rays.empty())
        rtcOccluded1M(m_impl.scene, &ctx, sc.rays.data(), static_cast<unsigned>(sc.rays.size()), sizeof(RTCRay));
      sc.extra_rays += sc.rays.size();
      for (std::size_t j = 0; j < sc.rays.size(); ++j)
        if (sc.rays[j].tfar >= 0.0f) {
          const double tau = m_impl.glass ? m_impl.pane_transmittance(sc.rays[j]) : 1.0;
          if (tau > 0.0) sc.fine_row.emplace_back(which[j], U[which[j]] * tau);
        }
      std::sort(sc.fine_row.begin(), sc.fine_row.end());
    }
    if (lower) {
      double g = 0.0;
      for (const auto& [k, c] : sc.fine_row) g += c;
      *ground_out = g;
      return;
    }
    if (fine_row) *fine_row = sc.fine_row;
    if (!sh_out) return;
    // SH sky row: exact unshadowed minus the blocked leaves (or the visible leaves when most is blocked).
    double blocked_mass = 0.0, total_mass = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      if (!(U[k] > 0.0)) continue;
      total_mass += U[k];
      if (sc.patch_den[k] > 0.0) blocked_mass += U[k] * (1.0 - sc.patch_num[k] / sc.patch_den[k]);
    }
    const bool subtract = 2.0 * blocked_mass < total_mass;
    std::vector<double>* un = nullptr;
    double ung = 0.0;
    ensure_unshadowed(sc, n, un, ung);
    for (std::size_t i = 0; i < nc; ++i) sh_out[i] = subtract ? (*un)[i] : 0.0;
    const double sign = subtract ? -1.0 : 1.0;
    sc.y.resize(nc);
    for (std::size_t ci = 0; ci < sc.cells.size(); ++ci) {
      const auto& c = sc.cells[ci];
      if (!c.leaf() || c.cos <= 0.0 || !(sc.patch_den[c.patch] > 0.0)) continue;
      const double V = c.visible ? c.tau : 0.0;
      const double m = subtract ? 1.0 - V : V;  // the blocked or the visible share of the leaf
      if (!(m > 0.0)) continue;
      const double w = sign * m * (c.z1 - c.z0) * (c.a1 - c.a0) * c.cos * U[c.patch] / sc.patch_den[c.patch];
      const double* y;
      if (c.depth == 0) {
        y = m_base_y.data() + static_cast<std::size_t>(c.patch) * nc;
      } else {
        sh::evaluate_basis(m_s.bands, c.dir, sc.y);
        y = sc.y.data();
      }
      for (std::size_t i = 0; i < nc; ++i) sh_out[i] += w * y[i];
    }
  }

  const DirectionTable& table_for(Scratch& sc, const Points& pts, std::size_t p) {
    const Vec3& n = pts.normal[p];
    const int N = pts.point_rays.empty() ? pts.rays : pts.point_rays[p];
    auto fill = [&](DirectionTable& t, double su, double sv, double rot) {
      const auto Ns = static_cast<std::size_t>(N);
      t.dirs.resize(Ns);
      t.above.resize(Ns);
      t.basis.resize(Ns * static_cast<std::size_t>(m_nc));
      cosine_directions(n, N, su, sv, rot, t.dirs);
      t.fdirs.resize(Ns);
      t.fine.assign(m_fine ? Ns : 0, -1);
      t.coarse.assign(m_coarse ? Ns : 0, -1);
      for (std::size_t k = 0; k < Ns; ++k) {
        const Vec3& d = t.dirs[k];
        t.fdirs[k] = {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)};
        t.above[k] = d.z > 0.0 ? 1 : 0;
        if (m_fine) t.fine[k] = m_fine->index(d.z >= 0.0 ? d : Vec3{d.x, d.y, -d.z});
        if (!t.above[k]) continue;
        sh::evaluate_basis(m_s.bands, d, std::span<double>(t.basis.data() + k * static_cast<std::size_t>(m_nc), static_cast<std::size_t>(m_nc)));
        if (m_coarse) t.coarse[k] = m_coarse->index(d);
      }
    };
    const DirectionChoice ch = choose_directions(m_s, pts.stream, pts.seed_index(p), n);
    if (ch.set >= 0) {
      const SetKey key{NormalKey{n.x, n.y, n.z}, ch.set, N};
      auto it = sc.shared.find(key);
      if (it != sc.shared.end()) return it->second;
      if (sc.shared.size() >= 256) sc.shared.clear();
      DirectionTable& t = sc.shared[key];
      fill(t, ch.su, ch.sv, ch.rot);
      return t;
    }
    fill(sc.own, ch.su, ch.sv, ch.rot);
    return sc.own;
  }

  void ensure_unshadowed(Scratch& sc, const Vec3& n, std::vector<double>*& un, double& ung) {
    const NormalKey key{n.x, n.y, n.z};
    auto it = sc.unshadowed_cache.find(key);
    if (it == sc.unshadowed_cache.end()) {
      if (sc.unshadowed_cache.size() >= 4096) sc.unshadowed_cache.clear();
      std::vector<double> v(static_cast<std::size_t>(m_nc));
      double g = 0.0;
      unshadowed_transfer(m_s.bands, n, v, g);
      it = sc.unshadowed_cache.emplace(key, std::make_pair(std::move(v), g)).first;
    }
    un = &it->second.first;
    ung = it->second.second;
  }

  // U_p(n) of every patch of a subdivision (cached per normal).
  const std::vector<double>& patch_unshadowed(std::unordered_map<NormalKey, std::vector<double>, NormalKeyHash>& cache,
                                              const SkyPatches& patches, const Vec3& n) {
    const NormalKey key{n.x, n.y, n.z};
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    if (cache.size() >= 1024) cache.clear();
    std::vector<double> u(static_cast<std::size_t>(patches.count()));
    patches.unshadowed_coefficients(n, u);
    return cache.emplace(key, std::move(u)).first->second;
  }

  // A direction in patch k with n·ω > 0 (the most normal-facing of a 3 × 3 grid over the patch), for the
  // extra ray of a patch no regular ray sampled.
  static Vec3 patch_probe(const SkyPatches& patches, int k, const Vec3& n) {
    const auto& q = patches.patch(k);
    Vec3 best = patches.centre(k);
    double best_dot = glm::dot(best, n);
    const double h0 = std::asin(q.z0), h1 = std::asin(q.z1);
    for (double fh : {1.0 / 6.0, 0.5, 5.0 / 6.0})
      for (double fa : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
        const Vec3 d = direction_from_horizontal(h0 + fh * (h1 - h0), q.a0 + fa * (q.a1 - q.a0));
        const double c = glm::dot(d, n);
        if (c > best_dot) { best = d; best_dot = c; }
      }
    return best;
  }

  // Merges the reflecting hits of a point into a gather list (the vertex sides of the hit triangles: the
  // side of each vertex the ray arrives at; a one-sided triangle's back face reflects nothing).
  void merge_hits(Scratch& sc, const DirectionTable& t, std::size_t M, double invN, SideHitList* keep) {
    const auto& g = m_impl.geometry;
    const std::size_t V = g.positions.size();
    if (sc.merge_weight.size() < 2 * V) sc.merge_weight.assign(2 * V, 0.0);
    sc.merge_order.clear();
    auto add = [&](std::uint32_t v, double w) {
      if (sc.merge_weight[v] == 0.0) sc.merge_order.push_back(v);
      sc.merge_weight[v] += w;
    };
    for (std::size_t j = 0; j < M; ++j) {
      const RTCHit& h = sc.hits[j].hit;
      if (h.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      const std::size_t k = sc.ray_dir[j];
      const std::size_t tri = m_impl.triangle_of(h.primID);
      const double panes = m_impl.glass ? sc.tau[k] : 1.0;  // × τ of the panes on the way
      const double rho = g.triangle_reflectance[tri] * panes, tau_d = g.diffuse_transmittance(tri) * panes;
      const Vec3& fn = m_impl.face_normal[tri];
      const bool front = glm::dot(t.dirs[k], fn) < 0.0;
      if ((rho <= 0.0 && tau_d <= 0.0) || (!front && !g.is_two_sided(tri))) continue;  // black / one-sided back
      if (keep) {
        keep->hits.push_back({front ? static_cast<std::uint32_t>(tri) : static_cast<std::uint32_t>(tri) | StoredHit::kBackFace,
                              h.u, h.v});
        if (m_impl.glass) keep->tau.push_back(static_cast<float>(panes));
      }
      const double u = static_cast<double>(h.u), v = static_cast<double>(h.v), w = 1.0 - u - v;
      const auto& vi = g.triangles[tri];
      // The side of vertex x the ray meets: its front when its normal is on the face side the ray arrives at.
      auto side = [&](std::uint32_t x) {
        return (glm::dot(fn, g.normals[x]) >= 0.0) == front ? x : static_cast<std::uint32_t>(x + V);
      };
      // A zero barycentric weight adds nothing; a vertex whose weights sum to exactly 0 is simply dropped.
      if (rho > 0.0) {
        if (w > 0.0) add(side(vi[0]), rho * w * invN);
        if (u > 0.0) add(side(vi[1]), rho * u * invN);
        if (v > 0.0) add(side(vi[2]), rho * v * invN);
      }
      if (tau_d > 0.0) {  // a translucent surface passes on τ_d of what its other side receives
        auto other = [&](std::uint32_t x) { const std::uint32_t sd = side(x); return sd < V ? sd + static_cast<std::uint32_t>(V) : sd - static_cast<std::uint32_t>(V); };
        if (w > 0.0) add(other(vi[0]), tau_d * w * invN);
        if (u > 0.0) add(other(vi[1]), tau_d * u * invN);
        if (v > 0.0) add(other(vi[2]), tau_d * v * invN);
      }
    }
    sc.gather_list.clear();
    for (std::uint32_t v : sc.merge_order) {
      sc.gather_list.push_back({v, static_cast<float>(sc.merge_weight[v])});
      sc.merge_weight[v] = 0.0;
    }
  }

  void process_point(Scratch& sc, const Points& pts, std::size_t p, const PassSpec& spec, TransferField* direct,
                     std::vector<std::vector<std::pair<std::uint32_t, double>>>* fine_rows, std::vector<double>* rows) {
    const std::size_t nc = static_cast<std::size_t>(m_nc);
    const std::size_t K = coarse_count(), R = row_size();
    const Vec3& o = pts.origin[p];
    const Vec3& n = pts.normal[p];
    const bool need_direct = spec.direct_sh || spec.direct_fine || spec.direct_rows;
    double* row = spec.direct_rows ? rows->data() + p * R : nullptr;
    const std::size_t GR = spec.gather_row_size ? spec.gather_row_size : R;
    double* gout = spec.gather_out ? spec.gather_out->data() + p * GR : nullptr;

    // Gather from stored lists: no rays.
    if (spec.stored_gathers) {
      accumulate((*spec.stored_gathers)[p], *spec.gather_source, gout, GR);
      return;
    }
    const bool open = !m_impl.anything_above(o, n);
    SideHitList* keep = spec.keep_hits ? &(*spec.keep_hits)[p] : nullptr;
    if (keep) *keep = {{}, {}, static_cast<std::uint32_t>(pts.point_rays.empty() ? pts.rays : pts.point_rays[p]), {}};
    if (open) {
      ++sc.open_points;
      if (spec.store_gathers) (*spec.store_gathers)[p].clear();
      if (!need_direct) return;
      std::vector<double>* un;
      double ung;
      ensure_unshadowed(sc, n, un, ung);
      if (spec.direct_sh) {
        std::copy(un->begin(), un->end(), direct->sky_row(p).begin());
        direct->ground[p] = ung;
      }
      if (row) {
        std::copy(un->begin(), un->end(), row);
        if (K) {
          const auto& u = patch_unshadowed(sc.coarse_cache, *m_coarse, n);
          std::copy(u.begin(), u.end(), row + nc);
        }
        row[nc + K] = ung;
      }
      if (spec.direct_fine) {
        const auto& u = patch_unshadowed(sc.fine_cache, *m_fine, n);
        auto& fr = (*fine_rows)[p];
        fr.clear();
        for (std::size_t k = 0; k < u.size(); ++k)
          if (u[k] > 0.0) fr.emplace_back(static_cast<std::uint32_t>(k), u[k]);
      }
      return;
    }
    const DirectionTable& t = table_for(sc, pts, p);
    const std::size_t N = t.dirs.size();
    sc.occluded.assign(N, 0);
    sc.ray_dir.clear();
    const bool inside = m_impl.contains(o);
    // Mesh vertices: ray k starts at its own point of the vertex's support (ray_scene_impl.hpp).
    const bool spread = pts.support != nullptr;
    if (spread) {
      sc.origins.resize(N);
      const std::uint64_t h = point_seed(m_s.seed, pts.stream + 64, pts.seed_index(p));
      for (std::size_t k = 0; k < N; ++k)
        sc.origins[k] = support_origin(m_impl.geometry, m_impl.face_normal, *pts.support, pts.vertex_of(p), n, m_impl.epsilon_m,
                                       splitmix64(h ^ static_cast<std::uint64_t>(k)));
    }
    auto origin_of = [&](std::size_t k) -> const Vec3& { return spread ? sc.origins[k] : o; };
    for (std::size_t k = 0; k < N; ++k) {
      if (spread ? !m_impl.contains(sc.origins[k]) && !m_impl.may_hit(sc.origins[k], t.dirs[k])
                 : !inside && !m_impl.may_hit(o, t.dirs[k])) {
        ++sc.skipped;
        continue;
      }
      sc.ray_dir.push_back(static_cast<std::uint32_t>(k));
    }
    const std::size_t M = sc.ray_dir.size();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const double invN = 1.0 / static_cast<double>(N);
    if (!spec.trace_hits) {
      sc.rays.resize(M);
      for (std::size_t j = 0; j < M; ++j) set_ray(sc.rays[j], origin_of(sc.ray_dir[j]), t.dirs[sc.ray_dir[j]]);
      if (M > 0) rtcOccluded1M(m_impl.scene, &ctx, sc.rays.data(), static_cast<unsigned>(M), sizeof(RTCRay));
      sc.occlusion_rays += M;
      for (std::size_t j = 0; j < M; ++j)
        if (sc.rays[j].tfar < 0.0f) sc.occluded[sc.ray_dir[j]] = 1;
      if (m_impl.glass) {
        sc.tau.assign(N, 1.0);
        for (std::size_t j = 0; j < M; ++j)
          if (!sc.occluded[sc.ray_dir[j]]) sc.tau[sc.ray_dir[j]] = m_impl.pane_transmittance(sc.rays[j]);
      }
    } else {
      sc.hits.resize(M);
      for (std::size_t j = 0; j < M; ++j) {
        set_ray(sc.hits[j].ray, origin_of(sc.ray_dir[j]), t.dirs[sc.ray_dir[j]]);
        sc.hits[j].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        sc.hits[j].hit.primID = RTC_INVALID_GEOMETRY_ID;
      }
      if (M > 0) rtcIntersect1M(m_impl.scene, &ctx, sc.hits.data(), static_cast<unsigned>(M), sizeof(RTCRayHit));
      sc.closest_rays += M;
      for (std::size_t j = 0; j < M; ++j)
        if (sc.hits[j].hit.geomID != RTC_INVALID_GEOMETRY_ID) sc.occluded[sc.ray_dir[j]] = 1;
      if (m_impl.glass) {  // τ along every ray up to its hit (or to infinity)
        sc.tau.assign(N, 1.0);
        for (std::size_t j = 0; j < M; ++j) sc.tau[sc.ray_dir[j]] = m_impl.pane_transmittance(sc.hits[j].ray);
      }
      if (keep) keep->hits.reserve(M);
      merge_hits(sc, t, M, invN, keep);
      if (keep) {
        keep->hits.shrink_to_fit();
        keep->merged = sc.gather_list;
      }
      if (spec.importance) {
        const double ip = spec.point_importance ? (*spec.point_importance)[p] : spec.sensor_importance;
        for (const GatherEntry& e : sc.gather_list)
          add_importance((*spec.importance)[e.vertex], ip * static_cast<double>(e.weight));
      }
      if (gout) {
        if (spec.side_slot) remap(sc.gather_list, *spec.side_slot);
        accumulate(sc.gather_list, *spec.gather_source, gout, GR);
      }
      if (spec.store_gathers) (*spec.store_gathers)[p] = sc.gather_list;
    }
    if (!need_direct) return;

    // SH and ground, direct: control variate (subtract the blocked rays from the exact unshadowed transfer)
    // when fewer than half of that part's rays are blocked, else the visible rays.
    // V_k: 0 blocked, 1 open, τ through panes; the blocked share of a ray is 1 − V_k.
    const bool glass = m_impl.glass != nullptr;
    auto vis = [&](std::size_t k) { return sc.occluded[k] ? 0.0 : glass ? sc.tau[k] : 1.0; };
    std::size_t rays_sky = 0;
    double blocked_sky = 0.0, blocked_ground = 0.0;
    for (std::size_t k = 0; k < N; ++k) {
      rays_sky += t.above[k];
      (t.above[k] ? blocked_sky : blocked_ground) += 1.0 - vis(k);
    }
    const bool subtract_sky = 2.0 * blocked_sky < static_cast<double>(rays_sky);
    const bool subtract_ground = 2.0 * blocked_ground < static_cast<double>(N - rays_sky);
    sc.acc.assign(nc + 1, 0.0);
    for (std::size_t k = 0; k < N; ++k) {
      const double v = vis(k);
      const double m = (t.above[k] ? subtract_sky : subtract_ground) ? 1.0 - v : v;
      if (!(m > 0.0)) continue;
      if (t.above[k]) {
        const double* y = t.basis.data() + k * nc;
        if (m == 1.0) {
          for (std::size_t i = 0; i < nc; ++i) sc.acc[i] += y[i];
        } else {
          for (std::size_t i = 0; i < nc; ++i) sc.acc[i] += m * y[i];
        }
      } else {
        sc.acc[nc] += m;
      }
    }
    std::vector<double>* un = nullptr;
    double ung = 0.0;
    if (subtract_sky || subtract_ground) ensure_unshadowed(sc, n, un, ung);
    auto sh_value = [&](std::size_t i) { return subtract_sky ? (*un)[i] - sc.acc[i] * invN : sc.acc[i] * invN; };
    const double ground = subtract_ground ? ung - sc.acc[nc] * invN : sc.acc[nc] * invN;
    if (spec.direct_sh) {
      std::span<double> d = direct->sky_row(p);
      if (spec.direct_fine) {
        patch_direct(sc, t, o, n, inside, ctx, false, d.data(), &(*fine_rows)[p], nullptr);
        double g = 0.0;
        patch_direct(sc, t, o, n, inside, ctx, true, nullptr, nullptr, &g);
        direct->ground[p] = g;
      } else {
        for (std::size_t i = 0; i < nc; ++i) d[i] = sh_value(i);
        direct->ground[p] = ground;
      }
    } else if (spec.direct_fine) {
      patch_direct(sc, t, o, n, inside, ctx, false, nullptr, &(*fine_rows)[p], nullptr);
    }
    if (row) {
      for (std::size_t i = 0; i < nc; ++i) row[i] = sh_value(i);
      row[nc + K] = ground;
    }
    // Sky patches, per patch the ratio estimator c_p = U_p · visible_p / rays_p.
    const double visible_fraction =
        rays_sky > 0 ? (static_cast<double>(rays_sky) - blocked_sky) / static_cast<double>(rays_sky) : 1.0;
    if (row && K) {
      const auto& u = patch_unshadowed(sc.coarse_cache, *m_coarse, n);
      sc.coarse_counts.resize(K);
      for (std::size_t k = 0; k < N; ++k) sc.coarse_counts.add(t.coarse[k], vis(k));
      for (std::size_t q = 0; q < K; ++q) {
        const std::uint32_t r = sc.coarse_counts.rays[q];
        row[nc + q] = r > 0 ? u[q] * sc.coarse_counts.visible[q] / r : u[q] * visible_fraction;
      }
      sc.coarse_counts.clear();
    }
  }

  void report(double work) {
    const double done = m_done.fetch_add(work) + work;
    if (!m_progress) return;
    std::lock_guard<std::mutex> lock(m_progress_mutex);
    if (!m_progress(std::min(1.0, done / std::max(1.0, m_total_work)))) m_cancel.store(true);
  }

  const RayScene::Impl& m_impl;
  const TransferSettings& m_s;
  int m_nc;
  std::optional<SkyPatches> m_fine, m_coarse;
  std::vector<std::vector<int>> m_neighbours;  // of the fine patches
  std::vector<double> m_base_y;   // SH rows at the fine patches' cell centres
  std::vector<Vec3> m_base_dir;   // the fine patches' cell centres (mid z, mid azimuth)
  std::atomic<bool>& m_cancel;
  const ProgressCallback& m_progress;
  double m_total_work;
  std::atomic<double> m_done{0.0};
  std::mutex m_progress_mutex;
  tbb::enumerable_thread_specific<Scratch> m_scratch;
};

// Appends the kept gathers of points `point` to `out` (with their merged gathers when `merged`), freeing
// each list as it is copied.
void append_gathers(std::vector<SideHitList>& kept, const std::vector<std::uint32_t>& point, bool merged,
                    GatherHits& out) {
  std::size_t hits = 0, entries = 0;
  for (const SideHitList& k : kept) {
    hits += k.hits.size();
    entries += k.merged.size();
  }
  out.hits.reserve(out.hits.size() + hits);
  if (!kept.empty() && !kept.front().tau.empty()) out.tau.reserve(out.tau.size() + hits);
  if (merged) {
    out.merged_side.reserve(out.merged_side.size() + entries);
    out.merged_weight.reserve(out.merged_weight.size() + entries);
  }
  for (std::size_t i = 0; i < kept.size(); ++i) {
    out.point.push_back(point[i]);
    out.rays.push_back(kept[i].rays);
    out.hits.insert(out.hits.end(), kept[i].hits.begin(), kept[i].hits.end());
    out.tau.insert(out.tau.end(), kept[i].tau.begin(), kept[i].tau.end());
    out.offsets.push_back(out.hits.size());
    if (merged) {
      for (const GatherEntry& e : kept[i].merged) {
        out.merged_side.push_back(e.vertex);
        out.merged_weight.push_back(e.weight);
      }
      out.merged_offsets.push_back(out.merged_side.size());
    }
    kept[i] = SideHitList();
  }
}

Points make_sensor_points(const RayScene& scene, std::span<const SamplePoint> sensors, const TransferSettings& s) {
  Points pts;
  pts.stream = kStreamSensors;
  pts.rays = s.sensor_rays > 0 ? s.sensor_rays : s.rays;
  pts.index_offset = s.point_index_offset;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const double len = glm::length(sensors[i].normal);
    if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(glm::dot(sensors[i].position, sensors[i].position)))
      throw InvalidArgument("sensor " + std::to_string(i) + ": position must be finite and normal non-zero");
    const Vec3 n = sensors[i].normal / len;
    pts.normal.push_back(n);
    pts.origin.push_back(sensors[i].position + scene.ray_epsilon_m() * n);
  }
  pts.order = morton_order(pts.origin);
  return pts;
}

// The longest incident edge of every vertex (opaque triangles; 0 for vertices of panes only).
std::vector<double> longest_incident_edge(const SceneGeometry& g) {
  std::vector<double> edge(g.positions.size(), 0.0);
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    if (g.is_glazing(t)) continue;
    const auto& tri = g.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      const double e = glm::length(g.positions[a] - g.positions[b]);
      edge[a] = std::max(edge[a], e);
      edge[b] = std::max(edge[b], e);
    }
  }
  return edge;
}

// Rays per mesh vertex: s.rays, or fewer far from the focus box (VertexRayFalloff); empty = s.rays for all.
std::vector<int> vertex_ray_counts(const SceneGeometry& g, const TransferSettings& s) {
  const VertexRayFalloff& f = s.vertex_ray_falloff;
  if (!(f.angle_rad > 0.0) || f.focus_lo.x > f.focus_hi.x || f.focus_lo.y > f.focus_hi.y || f.focus_lo.z > f.focus_hi.z)
    return {};
  const std::vector<double> edge = longest_incident_edge(g);
  std::vector<int> rays(g.positions.size(), s.rays);
  for (std::size_t v = 0; v < g.positions.size(); ++v) {
    const Vec3& x = g.positions[v];
    const Vec3 gap = glm::max(Vec3(0.0), glm::max(x - f.focus_hi, f.focus_lo - x));
    const double target = std::max(f.max_edge_m, f.angle_rad * glm::length(gap));
    const double share = std::min(1.0, std::pow(std::max(edge[v], f.max_edge_m) / target, 2.0));
    int n = s.rays;
    while (n > f.min_rays && n > share * s.rays) n /= 2;  // a power-of-two fraction (few direction tables)
    rays[v] = std::max(std::min(f.min_rays, s.rays), n);
  }
  return rays;
}

// The mesh vertex sides `sides` as points (origins and normals of the fronts; a back side has the negated
// normal and its origins lift to the other side of the surface, support_origin).
Points make_side_points(const std::vector<Vec3>& origin, const std::vector<Vec3>& normal, const VertexSupport& support,
                        const std::vector<int>& vertex_rays, const TransferSettings& s,
                        const std::vector<std::uint32_t>& sides) {
  Points pts;
  pts.stream = kStreamVertices;
  pts.rays = s.rays;
  pts.support = &support;
  pts.vertices = origin.size();
  pts.side = sides;
  const std::size_t V = origin.size();
  for (std::uint32_t sd : sides) {
    const std::size_t v = sd % V;
    const bool back = sd >= V;
    pts.normal.push_back(back ? -normal[v] : normal[v]);
    pts.origin.push_back(origin[v]);  // (only the open-point test reads it; the rays start over the support)
    if (!vertex_rays.empty()) pts.point_rays.push_back(vertex_rays[v]);
  }
  pts.order = morton_order(pts.origin);
  return pts;
}

PatchField to_patch_field(int subdivision, int group,
                          const std::vector<std::vector<std::pair<std::uint32_t, double>>>& rows) {
  PatchField f;
  f.subdivision = subdivision;
  f.group = group;
  f.points = rows.size();
  f.offsets.reserve(rows.size() + 1);
  f.offsets.push_back(0);
  for (const auto& r : rows) {
    for (const auto& [k, v] : r) {
      f.patch.push_back(k);
      f.value.push_back(v);
    }
    f.offsets.push_back(f.value.size());
  }
  return f;
}

// Splits rows [SH | coarse | ground] into a TransferField (SH + ground) and, when coarse > 0, a PatchField.
void split_rows(const std::vector<double>& rows, std::size_t points, int bands, std::size_t coarse, int subdivision,
                int group, TransferField& sh_out, PatchField* patches_out) {
  const std::size_t nc = static_cast<std::size_t>(bands * bands), R = nc + coarse + 1;
  sh_out = TransferField(bands, points);
  std::vector<std::vector<std::pair<std::uint32_t, double>>> sparse(patches_out ? points : 0);
  for (std::size_t p = 0; p < points; ++p) {
    const double* r = rows.data() + p * R;
    std::copy(r, r + nc, sh_out.sky_row(p).begin());
    sh_out.ground[p] = r[nc + coarse];
    if (patches_out)
      for (std::size_t q = 0; q < coarse; ++q)
        if (r[nc + q] != 0.0) sparse[p].emplace_back(static_cast<std::uint32_t>(q), r[nc + q]);
  }
  if (patches_out) *patches_out = to_patch_field(subdivision, group, sparse);
}

}  // namespace

VertexSupport vertex_support(const SceneGeometry& g) {
  VertexSupport vs;
  const std::size_t nv = g.positions.size();
  vs.offsets.assign(nv + 1, 0);
  for (std::size_t t = 0; t < g.triangles.size(); ++t)
    if (!g.is_glazing(t))  // a pane has no vertex state: its vertices' supports are their opaque triangles
      for (auto v : g.triangles[t]) ++vs.offsets[v + 1];
  for (std::size_t v = 0; v < nv; ++v) vs.offsets[v + 1] += vs.offsets[v];
  vs.triangle.resize(vs.offsets[nv]);
  vs.corner.resize(vs.offsets[nv]);
  vs.cdf.resize(vs.offsets[nv]);
  std::vector<std::uint32_t> fill(vs.offsets.begin(), vs.offsets.end() - 1);
  std::vector<double> area(g.triangles.size());
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    if (g.is_glazing(t)) continue;
    const auto& tri = g.triangles[t];
    area[t] = 0.5 * glm::length(glm::cross(g.positions[tri[1]] - g.positions[tri[0]], g.positions[tri[2]] - g.positions[tri[0]]));
    for (std::uint8_t c = 0; c < 3; ++c) {
      const std::uint32_t k = fill[tri[c]]++;
      vs.triangle[k] = static_cast<std::uint32_t>(t);
      vs.corner[k] = c;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    double sum = 0.0;
    for (std::uint32_t k = vs.offsets[v]; k < vs.offsets[v + 1]; ++k) sum += area[vs.triangle[k]];
    double acc = 0.0;
    for (std::uint32_t k = vs.offsets[v]; k < vs.offsets[v + 1]; ++k) {
      acc += sum > 0.0 ? area[vs.triangle[k]] / sum : 1.0 / (vs.offsets[v + 1] - vs.offsets[v]);
      vs.cdf[k] = acc;
    }
    if (vs.offsets[v + 1] > vs.offsets[v]) vs.cdf[vs.offsets[v + 1] - 1] = 1.0;
  }
  return vs;
}

void prune_hidden_support(const RayScene& scene, const std::vector<Vec3>& origin, const std::vector<Vec3>& normal,
                          VertexSupport& vs) {
  const RayScene::Impl& impl = scene.impl();
  const auto& g = impl.geometry;
  if (!impl.scene) return;
  const double eps = impl.epsilon_m;
  const std::size_t nv = g.positions.size();
  std::vector<std::uint8_t> keep(vs.triangle.size(), 1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<RTCRay> rays;
    std::vector<std::uint32_t> which;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const std::uint32_t b = vs.offsets[v], e = vs.offsets[v + 1];
      if (e - b < 2) continue;
      rays.clear();
      which.clear();
      for (std::uint32_t k = b; k < e; ++k) {
        const auto& tri = g.triangles[vs.triangle[k]];
        const Vec3& fn = impl.face_normal[vs.triangle[k]];
        const Vec3 c = (g.positions[tri[0]] + g.positions[tri[1]] + g.positions[tri[2]]) / 3.0 +
                       eps * (glm::dot(fn, normal[v]) >= 0.0 ? fn : -fn);
        const Vec3 d = c - origin[v];
        const double len = glm::length(d);
        if (!(len > 2.0 * eps)) continue;
        RTCRay ray;
        set_ray(ray, origin[v], d / len, static_cast<float>(len));
        rays.push_back(ray);
        which.push_back(k);
      }
      if (rays.empty()) continue;
      rtcOccluded1M(impl.scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
      std::size_t hidden = 0;
      for (const RTCRay& ray : rays) hidden += ray.tfar < 0.0f ? 1 : 0;
      if (hidden == 0 || hidden == e - b) continue;  // all visible, or nothing left to keep: as it is
      for (std::size_t j = 0; j < rays.size(); ++j)
        if (rays[j].tfar < 0.0f) keep[which[j]] = 0;
    }
  });
  // Rebuild the cumulative area fractions over the kept triangles (a removed one gets a zero share).
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t b = vs.offsets[v], e = vs.offsets[v + 1];
    bool any_removed = false;
    for (std::uint32_t k = b; k < e; ++k) any_removed = any_removed || !keep[k];
    if (!any_removed) continue;
    double total = 0.0, prev = 0.0;
    std::vector<double> area(e - b);
    for (std::uint32_t k = b; k < e; ++k) {
      area[k - b] = vs.cdf[k] - prev;  // the area share it had
      prev = vs.cdf[k];
      if (keep[k]) total += area[k - b];
    }
    if (!(total > 0.0)) continue;
    double acc = 0.0;
    for (std::uint32_t k = b; k < e; ++k) {
      if (keep[k]) acc += area[k - b] / total;
      vs.cdf[k] = acc;
    }
    for (std::uint32_t k = e; k-- > b;)
      if (keep[k]) {
        vs.cdf[k] = 1.0;
        break;
      }
  }
}

Vec3 support_origin(const SceneGeometry& g, const std::vector<Vec3>& face_normal, const VertexSupport& vs,
                    std::size_t v, const Vec3& n, double eps, std::uint64_t bits) {
  const std::uint32_t b = vs.offsets[v], e = vs.offsets[v + 1];
  if (b == e) return g.positions[v] + eps * n;
  const double u0 = unit_double(splitmix64(bits ^ 0x11)), u1 = unit_double(splitmix64(bits ^ 0x22)),
               u2 = unit_double(splitmix64(bits ^ 0x33)), u3 = unit_double(splitmix64(bits ^ 0x44)),
               u4 = unit_double(splitmix64(bits ^ 0x55));
  std::uint32_t k = b;
  while (k + 1 < e && vs.cdf[k] <= u0) ++k;
  const auto& tri = g.triangles[vs.triangle[k]];
  const int c = vs.corner[k];
  const double bv = std::max(std::min(u1, u2), std::min(std::max(u1, u2), u3));  // median of three: Beta(2, 2)
  const Vec3& pv = g.positions[tri[c]];
  const Vec3& pa = g.positions[tri[(c + 1) % 3]];
  const Vec3& pb = g.positions[tri[(c + 2) % 3]];
  const Vec3 x = bv * pv + (1.0 - bv) * (u4 * pa + (1.0 - u4) * pb);
  const Vec3& fn = face_normal[vs.triangle[k]];
  return x + eps * (glm::dot(fn, n) >= 0.0 ? fn : -fn);
}

void vertex_ray_origins(const RayScene& scene, std::vector<Vec3>& origin, std::vector<Vec3>& normal) {
  const auto& g = scene.geometry();
  const std::size_t nv = g.positions.size();
  std::vector<Vec3> centroid_sum(nv, Vec3(0.0));
  for (std::size_t ti = 0; ti < g.triangles.size(); ++ti) {
    if (g.is_glazing(ti)) continue;
    const auto& t = g.triangles[ti];
    const Vec3 c = (g.positions[t[0]] + g.positions[t[1]] + g.positions[t[2]]) / 3.0;
    for (auto v : t) centroid_sum[v] += c - g.positions[v];
  }
  const double eps = scene.ray_epsilon_m();
  origin.resize(nv);
  normal.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double len = glm::length(g.normals[v]);
    const Vec3 n = len > 0.0 && std::isfinite(len) ? g.normals[v] / len : Vec3{0.0, 0.0, 1.0};
    Vec3 tdir = centroid_sum[v] - glm::dot(centroid_sum[v], n) * n;
    const double tl = glm::length(tdir);
    tdir = tl > 0.0 ? tdir / tl : Vec3(0.0);
    normal[v] = n;
    origin[v] = g.positions[v] + eps * n + eps * tdir;
  }
}

void transfer_direct_rays(const RayScene& scene, std::span<const SamplePoint> sensors, const TransferSettings& s,
                          std::vector<std::array<float, 3>>& origins, std::vector<std::array<float, 3>>& directions) {
  require_in_range("rays per point", s.rays, 1, 1 << 20);
  const Points pts = make_sensor_points(scene, sensors, s);
  const RayScene::Impl& impl = scene.impl();
  origins.clear();
  directions.clear();
  std::vector<Vec3> dirs(static_cast<std::size_t>(s.rays));
  for (std::uint32_t p : pts.order) {
    const Vec3& o = pts.origin[p];
    const Vec3& n = pts.normal[p];
    if (!impl.anything_above(o, n)) continue;
    const DirectionChoice ch = choose_directions(s, pts.stream, pts.index_offset + p, n);
    cosine_directions(n, s.rays, ch.su, ch.sv, ch.rot, dirs);
    for (const Vec3& d : dirs) {
      if (!impl.may_hit(o, d)) continue;
      origins.push_back({static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.z)});
      directions.push_back({static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)});
    }
  }
}

TransferResult compute_transfer(const RayScene& scene, std::span<const SamplePoint> sensors,
                                const TransferSettings& settings, const ProgressCallback& progress) {
  require_in_range("transfer bands", settings.bands, 1, sh::kMaxBands);
  require_in_range("rays per point", settings.rays, 1, 1 << 20);
  require_in_range("rays per sensor", settings.sensor_rays, 0, 1 << 20);
  require_in_range("bounces", settings.bounces, 0, 64);
  require_in_range("direction sets", settings.direction_sets, 1, 4096);
  require_in_range("sky patch subdivision (Reinhart MF)", settings.sky_patches, 0, SkyPatches::kMaxSubdivision);
  require_in_range("bounce sky patch subdivision (Reinhart MF)", settings.bounce_sky_patches, 0,
                   SkyPatches::kMaxSubdivision);
  require_in_range("bounce sky patch group", settings.bounce_sky_patch_group, 1, SkyPatches::kMaxSubdivision);
  if (settings.bounce_sky_patches > 0 && settings.bounce_sky_patches % settings.bounce_sky_patch_group != 0)
    throw InvalidArgument("bounce sky patch group = " + std::to_string(settings.bounce_sky_patch_group) +
                          " must divide the bounce sky patch subdivision = " + std::to_string(settings.bounce_sky_patches));
  require_in_range("sky patch refinement depth", settings.sky_patch_depth, 1, 10);
  require_in_range("gather memory limit", static_cast<double>(settings.gather_memory_limit_bytes), 0.0, 0x1.0p40, "bytes");
  require_in_range("side importance", settings.side_importance, 0.0, 1.0);
  if (!settings.activation_sensors.empty() &&
      settings.point_index_offset + sensors.size() > settings.activation_sensors.size())
    throw InvalidArgument("sensors " + std::to_string(settings.point_index_offset) + " … " +
                          std::to_string(settings.point_index_offset + sensors.size()) + " are not within the " +
                          std::to_string(settings.activation_sensors.size()) + " activation sensors");
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = resolve_threads(settings.threads);
  TransferResult res;
  TransferStats& st = res.stats;
  const bool reflect = scene.any_reflectance() && !scene.empty();
  const int bounces = reflect ? settings.bounces : 0;
  st.bounce_skipped_zero_reflectance = settings.bounces > 0 && !reflect && !scene.empty();
  TransferSettings s = settings;
  if (bounces == 0) s.bounce_sky_patches = 0;  // nothing interreflected to put on patches
  const bool need_vertices = bounces > 0 || s.vertex_output;
  // Jacobi passes over the vertex sides: X_j = X_{j−1} + G Δ_{j−1} holds j bounces; the sensors gather from
  // X_{k−1} (their own gather is the k-th bounce), the vertex output is X_k.
  const int passes_for_sensors = bounces > 0 ? bounces - 1 : 0;
  const int passes = s.vertex_output ? bounces : passes_for_sensors;
  const Points sp = make_sensor_points(scene, sensors, s);
  const std::size_t S = sp.origin.size();
  const auto& geom = scene.geometry();
  const std::size_t V = need_vertices ? geom.positions.size() : 0;
  std::vector<Vec3> v_origin, v_normal;
  VertexSupport support;
  std::vector<int> vertex_rays;
  if (need_vertices) {
    vertex_ray_origins(scene, v_origin, v_normal);
    support = vertex_support(geom);
    prune_hidden_support(scene, v_origin, v_normal, support);
    vertex_rays = vertex_ray_counts(geom, s);
  }
  st.sensor_points = S;
  const double entry_bytes = static_cast<double>(sizeof(GatherEntry));
  double rays_per_vertex = s.rays;
  if (!vertex_rays.empty() && V > 0)
    rays_per_vertex = std::accumulate(vertex_rays.begin(), vertex_rays.end(), 0.0) / static_cast<double>(V);
  // Stored while (an upper bound of) the gathers of every side that may be computed fit the memory limit.
  const bool store = bounces > 0 && 3.0 * static_cast<double>(V) * rays_per_vertex * entry_bytes <=
                                        static_cast<double>(s.gather_memory_limit_bytes);
  const double sensor_rays = s.sensor_rays > 0 ? s.sensor_rays : s.rays;
  // The sensors' gathers are traced first (they decide which vertex sides are computed) and kept for the
  // final gather while ~one entry per ray fits half the limit (merged lists hold fewer: several rays
  // meet the same vertex side); otherwise they are traced again at the end (same rays, same numbers).
  const bool store_sensors = bounces > 0 && static_cast<double>(S) * sensor_rays * entry_bytes <=
                                                0.5 * static_cast<double>(s.gather_memory_limit_bytes);
  st.gathers_stored = store;
  // A shard's activation: the gathers of the other sensors of the whole computation, for their importance
  // only (the shard's own sensors are traced below, as in the whole).
  std::vector<Points> others;
  if (bounces > 0 && !s.activation_sensors.empty()) {
    const std::span<const SamplePoint> all = s.activation_sensors;
    const std::size_t b = s.point_index_offset, e = b + S;
    TransferSettings so = s;
    so.point_index_offset = 0;
    if (b > 0) others.push_back(make_sensor_points(scene, all.subspan(0, b), so));
    so.point_index_offset = e;
    if (e < all.size()) others.push_back(make_sensor_points(scene, all.subspan(e), so));
  }
  double other_sensors = 0.0;
  for (const Points& o : others) other_sensors += static_cast<double>(o.origin.size());
  const double total_work = static_cast<double>(S) * (bounces > 0 && !store_sensors ? 2.0 : 1.0) + other_sensors +
                            static_cast<double>(V) * (1.0 + passes);
  std::atomic<bool> cancel{false};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    Tracer tracer(scene, s, cancel, progress, total_work);
    const std::size_t R = tracer.row_size(), K = tracer.coarse_count();
    TransferField direct(s.bands, S);
    std::vector<std::vector<std::pair<std::uint32_t, double>>> fine_rows(s.sky_patches > 0 ? S : 0);

    // Which vertex sides to compute: those the sensors' gathers meet, then those their gathers meet, ...
    // (bounces levels: a side h gathers from the sensors carries light to them only through its first
    // k − h bounces), and every front when the vertex output is asked — less the least important ones while
    // their importances sum to at most s.side_importance (TransferSettings). Importance, the adjoint of the
    // gathers: a sensor has I = 1/S (S sensors, all of them in a shard's computation), and a side met by the
    // gather of a computed point p with merged weight w_ps gets I(s) = Σ_p I(p) w_ps, so that I(s) is the
    // mean over the sensors of ∂E_sensor/∂E_s along the computed chains, and leaving a set D of sides out
    // (their light counts as 0) lowers the sensors' mean illuminance by Σ_D I(s) E_s to first order
    // (E_s: the side's irradiance). Sides are computed level by level in side order and the sums are exact
    // (fixed point), so the set and every number are independent of the thread count; sides no sensor can
    // reach (the outside of a closed room, the back of a one-sided wall) cost nothing. A side's importance
    // is what it has when its level is activated: later levels may raise that of a side left out, which is
    // then reconsidered (the budget applies to the sides left out at the end), and they add to computed
    // sides without passing on (a truncation: the importances are under-estimates).
    std::vector<std::int32_t> slot(2 * V, -1);
    std::vector<std::uint32_t> side_of_slot;
    std::vector<std::atomic<std::uint64_t>> importance(2 * V);
    for (auto& m : importance) m.store(0, std::memory_order_relaxed);
    const double activation_sensors = static_cast<double>(s.activation_sensors.empty() ? S : s.activation_sensors.size());
    std::vector<GatherList> sensor_gathers(store_sensors ? S : 0);
    if (bounces > 0) {
      PassSpec spec;
      spec.trace_hits = true;
      spec.importance = &importance;
      spec.sensor_importance = 1.0 / std::max(1.0, activation_sensors);
      for (const Points& o : others) tracer.run(o, spec, nullptr, nullptr, nullptr);
      if (store_sensors) {  // this pass is the sensors' pass: direct light and the stored gathers
        spec.direct_sh = true;
        spec.direct_fine = s.sky_patches > 0;
        spec.store_gathers = &sensor_gathers;
      }
      // Kept within a quarter of the memory limit (SunBounceGather's own limit for points' hits, by default).
      const bool keep_sensors = s.keep_gather_hits && static_cast<double>(S) * sensor_rays * sizeof(StoredHit) <=
                                                         0.25 * static_cast<double>(s.gather_memory_limit_bytes);
      std::vector<SideHitList> kept(keep_sensors ? S : 0);
      spec.keep_hits = kept.empty() ? nullptr : &kept;
      tracer.run(sp, spec, store_sensors ? &direct : nullptr, store_sensors ? &fine_rows : nullptr, nullptr);
      std::vector<std::uint32_t> index(kept.size());
      std::iota(index.begin(), index.end(), 0u);
      append_gathers(kept, index, false, res.gathers.sensors);
    }
    others.clear();
    // The vertex output wants every side its vertices' gathers meet: no budget.
    const auto budget_units =
        static_cast<std::uint64_t>(std::floor((s.vertex_output ? 0.0 : s.side_importance) * kImportanceUnits));
    std::vector<double> X;  // rows per computed side (slot)
    std::vector<GatherList> gathers;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> candidates;  // (importance units, side)
    for (int level = 0; need_vertices && level <= bounces; ++level) {
      candidates.clear();
      for (std::size_t sd = 0; sd < 2 * V; ++sd) {
        const std::uint64_t u = importance[sd].load(std::memory_order_relaxed);
        const bool forced = s.vertex_output && sd < V;
        if (slot[sd] < 0 && (u > 0 || forced))
          candidates.emplace_back(forced ? std::numeric_limits<std::uint64_t>::max() : u, static_cast<std::uint32_t>(sd));
      }
      if (budget_units > 0) {  // leave out the least important (ties: the lower side first) within the budget
        std::sort(candidates.begin(), candidates.end());
        std::uint64_t left_out = 0;
        std::size_t k = 0;
        while (k < candidates.size() && left_out + candidates[k].first <= budget_units) left_out += candidates[k++].first;
        candidates.erase(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(k));
        std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
      }
      if (candidates.empty()) break;
      std::vector<std::uint32_t> frontier;
      std::vector<double> frontier_importance;
      for (const auto& [u, sd] : candidates) {
        slot[sd] = static_cast<std::int32_t>(side_of_slot.size());
        side_of_slot.push_back(sd);
        frontier.push_back(sd);
        frontier_importance.push_back(importance_of(importance[sd].load(std::memory_order_relaxed)));
      }
      const Points vp = make_side_points(v_origin, v_normal, support, vertex_rays, s, frontier);
      std::vector<double> rows(frontier.size() * R, 0.0);
      std::vector<GatherList> lists(store ? frontier.size() : 0);
      // Kept while the merged gathers are (store: within the memory limit).
      std::vector<SideHitList> kept(s.keep_gather_hits && bounces > 0 && store ? frontier.size() : 0);
      PassSpec spec;
      spec.trace_hits = bounces > 0;
      spec.direct_rows = true;
      spec.store_gathers = store ? &lists : nullptr;
      spec.keep_hits = kept.empty() ? nullptr : &kept;
      // The last level's gathers lead beyond the bounces: no importance from them.
      spec.importance = bounces > 0 && level < bounces ? &importance : nullptr;
      spec.point_importance = &frontier_importance;
      tracer.run(vp, spec, nullptr, nullptr, &rows);
      append_gathers(kept, frontier, true, res.gathers.sides);
      X.insert(X.end(), rows.begin(), rows.end());
      for (auto& g : lists) gathers.push_back(std::move(g));
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>>().swap(candidates);
    const std::size_t A = side_of_slot.size();
    st.vertex_points = A;
    std::uint64_t left_out = 0;
    for (std::size_t sd = 0; sd < 2 * V; ++sd) {
      const std::uint64_t u = importance[sd].load(std::memory_order_relaxed);
      if (u > 0 && slot[sd] < 0) {
        ++st.sides_below_importance;
        left_out += u;
      }
    }
    st.dropped_importance = importance_of(left_out);
    std::vector<std::atomic<std::uint64_t>>().swap(importance);
    if (store)
      for (auto& g : gathers) {
        remap(g, slot);
        st.gather_entries += g.size();
      }
    for (auto& g : sensor_gathers) remap(g, slot);

    // Column pruning: the passes only mix rows, so a column that is zero in every direct row (a sky patch no
    // computed side sees directly, e.g. behind the walls of a side-lit room) stays zero. The stored passes
    // run on the used columns only, the same operations on the same values in the same order (identical
    // results), and the rows are expanded after.
    std::vector<std::size_t> used_columns;
    if (store && passes > 0) {
      std::vector<char> used(R, 0);
      for (std::size_t i = 0; i < X.size(); ++i)
        if (X[i] != 0.0) used[i % R] = 1;
      for (std::size_t c = 0; c < R; ++c)
        if (used[c]) used_columns.push_back(c);
      if (used_columns.size() == R) used_columns.clear();
    }
    const std::size_t Rp = used_columns.empty() ? R : used_columns.size();
    auto compact = [&](std::vector<double>& rows) {
      for (std::size_t a = 0; a < A; ++a)
        for (std::size_t j = 0; j < Rp; ++j) rows[a * Rp + j] = rows[a * R + used_columns[j]];
      rows.resize(A * Rp);
    };
    auto expand = [&](std::vector<double>& rows, std::size_t count) {
      std::vector<double> full(count * R, 0.0);
      for (std::size_t a = 0; a < count; ++a)
        for (std::size_t j = 0; j < Rp; ++j) full[a * R + used_columns[j]] = rows[a * Rp + j];
      rows.swap(full);
    };
    if (!used_columns.empty()) compact(X);
    std::vector<double> delta = X, next, X_sensors;
    if (bounces > 0 && passes_for_sensors == 0) X_sensors = X;
    std::optional<Points> all_sides;  // for re-traced gathers
    if (!store && passes > 0) all_sides.emplace(make_side_points(v_origin, v_normal, support, vertex_rays, s, side_of_slot));
    for (int pass = 1; pass <= passes; ++pass) {
      if (store) {
        tracer.apply_stored(gathers, delta, next, Rp);
      } else {
        next.assign(A * R, 0.0);
        PassSpec spec;
        spec.trace_hits = true;
        spec.gather_source = &delta;
        spec.gather_out = &next;
        spec.side_slot = &slot;
        tracer.run(*all_sides, spec, nullptr, nullptr, nullptr);
      }
      for (std::size_t i = 0; i < X.size(); ++i) X[i] += next[i];
      std::swap(delta, next);
      ++st.vertex_bounce_passes;
      if (pass == passes_for_sensors) X_sensors = X;
    }
    std::vector<double>().swap(delta);
    std::vector<double>().swap(next);
    if (!used_columns.empty() && s.vertex_output) expand(X, A);
    // The sensors: direct light from their own rays; with bounces, the gather of X_{k−1} from the same rays.
    // (X_sensors keeps the used columns only: the gathered rows are expanded after.)
    std::vector<double> gathered;
    if (bounces > 0) gathered.assign(S * Rp, 0.0);
    if (bounces > 0 && store_sensors) {
      PassSpec spec;
      spec.stored_gathers = &sensor_gathers;
      spec.gather_source = &X_sensors;
      spec.gather_out = &gathered;
      spec.gather_row_size = Rp;
      tracer.run(sp, spec, nullptr, nullptr, nullptr);
    } else {
      PassSpec spec;
      spec.trace_hits = bounces > 0;
      spec.direct_sh = true;
      spec.direct_fine = s.sky_patches > 0;
      if (bounces > 0) {
        spec.gather_source = &X_sensors;
        spec.gather_out = &gathered;
        spec.gather_row_size = Rp;
        spec.side_slot = &slot;
      }
      tracer.run(sp, spec, &direct, &fine_rows, nullptr);
    }
    if (!used_columns.empty() && bounces > 0) expand(gathered, S);
    if (bounces > 0) {
      split_rows(gathered, S, s.bands, K, s.bounce_sky_patches, s.bounce_sky_patch_group, res.sensors_interreflected,
                 K ? &res.sensors_interreflected_patches : nullptr);
      res.sensors = direct;
      for (std::size_t i = 0; i < res.sensors.sky.size(); ++i) res.sensors.sky[i] += res.sensors_interreflected.sky[i];
      for (std::size_t i = 0; i < S; ++i) res.sensors.ground[i] += res.sensors_interreflected.ground[i];
    } else {
      res.sensors = direct;
    }
    if (s.direct_output) res.sensors_direct = std::move(direct);
    if (s.sky_patches > 0) res.sensors_direct_patches = to_patch_field(s.sky_patches, 1, fine_rows);
    if (s.vertex_output) {
      std::vector<double> fronts(V * R);  // every front was computed (seeded above)
      for (std::size_t v = 0; v < V; ++v)
        std::copy_n(X.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(slot[v]) * R), R,
                    fronts.begin() + static_cast<std::ptrdiff_t>(v * R));
      split_rows(fronts, V, s.bands, K, 0, 1, res.vertices, nullptr);
    }
    tracer.add_stats(st);
  });
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dl
