#pragma once
// Precomputed radiance transfer with Embree 3 (DESIGN.md §4) — the only module that uses Embree; its
// headers stay inside src/. Everything here is in the ENU world frame, metres, radians.
//
// Transfer (DESIGN.md §4, transfer_data.hpp): for a point with normal n,
//   T_i = (1/π) ∫ Y_i H V max(n·ω, 0) dω,  T_g = (1/π) ∫ (1 − H) V max(n·ω, 0) dω,
// plus k bounces of interreflection. Estimator: N cosine-distributed directions per point
// (pdf cos θ / π, so (1/π)∫ f cos dω = E[f]); a Fibonacci lattice in the unit square with a Cranley–
// Patterson shift mapped by (r = √u, φ = 2πv) [Malley's method; Pharr, Jakob & Humphreys 2016, §13.6.3],
// i.e. stratified low-discrepancy directions. Per point and per part (sky rays, ground rays), the estimate
// of the blocked part is subtracted from the exact horizon-clipped unshadowed transfer when fewer than half
// of that part's rays are blocked (a control variate: an open point gets no noise), otherwise the visible
// rays are summed directly. Rays are traced per point as one rtcOccluded1M / rtcIntersect1M stream (the
// fastest mode measured in platform.md), in Morton order of the points, with the default (incoherent)
// context; the SH rows of the directions are tabulated once per direction set (DirectionMode).
//
// Interreflection (Jacobi iteration over the mesh vertices): the light reaching p after one more bounce is
// (1/N) Σ_hits ρ_t T^(b−1)(hit), T at the hit barycentrically interpolated from the hit triangle's
// vertices. So vertex transfer is computed whenever bounces > 0, even when only sensors are asked for
// (sensors gather once from the vertices' (k−1)-bounce transfer). Surfaces reflect on both faces unless
// SceneGeometry::triangle_one_sided says otherwise (then the back face occludes but is black): every mesh
// vertex has two sides with their own state, the front (where its normal points) and the back, and a hit
// gathers from the side the ray arrives at — so a wall whose normal points the wrong way reflects as well
// as one that is right. Only the sides the sensors' gathers reach (within the bounces) are computed: the
// outside of a closed room costs nothing; and of those, the least important are left out within a budget
// (TransferSettings::side_importance). The brute-force reference follows the same rules. Vertex density
// limits the accuracy of the bounce: refine_geometry() subdivides large triangles.
//
// Ray origins: offset by ε = 2·10⁻⁵ × max(scene extent, largest |coordinate|, 1 m) along the point's
// normal, and for mesh vertices by ε also toward the centroid of their incident triangles (a vertex on
// the corner of a zero-thickness wall then starts inside the room, not on the wall's plane). Embree runs
// with RTC_SCENE_FLAG_ROBUST (watertight: no leaks along shared edges).
//
// Determinism: each point's directions depend only on (seed, point index) — or, in the shared mode, on
// (seed, normal) — and each point's sums run in a fixed order, so results are bit-identical for any
// number of threads.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "daylight/conventions.hpp"
#include "daylight/glazing.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/transfer_data.hpp"

namespace dl {

/// Triangles in the ENU world frame [m] with one unit normal per vertex and a Lambertian reflectance per
/// triangle (ρ ∈ [0, 1]). Front faces are counter-clockwise seen from the side their normal points to.
///
/// Glazing: triangle t is a thin pane of glazings[triangle_glazing[t]] when triangle_glazing is not empty
/// and that index is ≥ 0. A pane does not block rays: every ray that crosses it (sky, ground, sun, the
/// interreflection gathers, the reference tracer) carries τ(θ) of its angle of incidence on the pane (either
/// side), several panes multiplying; it reflects nothing (its ρ is ignored; the pane's ~8 % Fresnel
/// reflection is not carried, references/glazing.md) and gets no vertex state. A scene without panes does
/// no transmission work.
struct SceneGeometry {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<double> triangle_reflectance;
  std::vector<Glazing> glazings;
  std::vector<std::int32_t> triangle_glazing;  ///< empty, or one per triangle: index into glazings, −1 opaque
  /// Sidedness: empty = every opaque triangle reflects on both faces (Radiance's convention, the default);
  /// else one flag per triangle, 1 = one-sided (its back face, against the winding, is black).
  std::vector<std::uint8_t> triangle_one_sided;
  /// Translucent (diffusing) surfaces: empty, or one diffuse transmittance τ_d ∈ [0, 1] per triangle (ρ + τ_d
  /// ≤ 1). Such a triangle blocks rays like an opaque one; the light it sends to either side is Lambertian,
  /// L = (ρ E_this side + τ_d E_other side)/π: it has both sides whatever its sidedness flag says.
  std::vector<double> triangle_diffuse_transmittance;

  bool is_glazing(std::size_t t) const { return !triangle_glazing.empty() && triangle_glazing[t] >= 0; }
  double diffuse_transmittance(std::size_t t) const {
    return triangle_diffuse_transmittance.empty() ? 0.0 : triangle_diffuse_transmittance[t];
  }
  bool is_two_sided(std::size_t t) const {
    return triangle_one_sided.empty() || triangle_one_sided[t] == 0 || diffuse_transmittance(t) > 0.0;
  }
};

/// Subdivides every triangle whose longest edge exceeds max_edge_m into m² similar triangles
/// (m = ⌈longest edge / max_edge⌉), normals interpolated, reflectance and glazing kept. Panes are not
/// subdivided (they carry no vertex state). max_edge_m > 0.
SceneGeometry refine_geometry(const SceneGeometry& geometry, double max_edge_m);

/// Refinement that follows what the sensors see: triangle t is subdivided to a longest edge of
/// max(max_edge_m, max_edge_angle_rad · d_t), d_t [m] the distance between its bounding box and the focus
/// box (the sensors' bounding box; 0 where they overlap). Far surfaces then get about the same angular
/// resolution, seen from the sensors, as near ones at d = max_edge_m / max_edge_angle_rad: the cost of the
/// bounce follows the sensors, not the model (a city block around one office floor). max_edge_angle_rad
/// ∈ [0, 1] (0: refine_geometry(geometry, max_edge_m)). Measured in references/transfer_accuracy.md.
SceneGeometry refine_geometry(const SceneGeometry& geometry, double max_edge_m, const Vec3& focus_lo,
                              const Vec3& focus_hi, double max_edge_angle_rad);

/// A point where transfer, illuminance or sun visibility is wanted (a sensor): position [m], unit normal.
struct SamplePoint {
  Vec3 position;
  Vec3 normal;
};

/// Thrown when a progress callback asks to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("computation cancelled") {}
};

/// Progress in [0, 1]; return false to cancel (the call then throws Cancelled). Called from worker
/// threads, one call at a time.
using ProgressCallback = std::function<bool(double fraction)>;

/// The Embree scene of a SceneGeometry (owns copies of what it needs). Move-only.
class RayScene {
 public:
  explicit RayScene(const SceneGeometry& geometry);  ///< InvalidArgument on bad indices/normals/ρ
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  const SceneGeometry& geometry() const;
  bool empty() const;                 ///< no triangles
  Vec3 bounds_min() const;
  Vec3 bounds_max() const;
  double ray_epsilon_m() const;       ///< the origin offset ε [m]
  bool any_reflectance() const;       ///< some opaque triangle has ρ > 0
  bool any_glazing() const;           ///< some triangle is a pane

  /// Raw Embree occlusion of a batch of rays (float origins/directions, tnear 0, tfar ∞), one
  /// rtcOccluded1M call per chunk of `chunk` rays; out[k] = 1 when ray k is blocked. For benchmarks.
  void occluded_raw(std::span<const std::array<float, 3>> origins, std::span<const std::array<float, 3>> directions,
                    std::span<std::uint8_t> out, int chunk = 1024) const;

  struct Impl;
  const Impl& impl() const { return *m_impl; }

 private:
  std::unique_ptr<Impl> m_impl;
};

enum class DirectionMode {
  /// `direction_sets` direction sets (each with its SH table, built once per thread) per distinct normal;
  /// each point picks one by its seed (seed, index). Cheap — no per-ray basis evaluation — and errors
  /// spread over that many independent patterns. Meshes whose normals are all distinct fall back to one
  /// table per point (the cost of PerPoint).
  SharedPerNormal,
  PerPoint,  ///< directions rotated and shifted per point (seed, index): independent errors, basis per ray
};

/// Fewer rays for mesh vertices far from the sensors where the mesh is finer than it needs to be there:
/// a vertex whose longest incident edge e is below the target edge e_t = max(max_edge_m, angle_rad · d)
/// (d: its distance from the focus box) traces rays × (max(e, max_edge_m)/e_t)² rays, rounded down to a
/// power of two, at least min_rays. The rays per unit of solid angle seen from the sensors stay those of
/// a mesh refined to e_t (far fine input — a ground tessellated at 0.25 m — is not coarsened, but its many
/// vertices share the work); near the sensors (e_t = max_edge_m) nothing changes. angle_rad = 0: off.
struct VertexRayFalloff {
  double angle_rad = 0.0;
  double max_edge_m = 0.5;
  Vec3 focus_lo{1.0}, focus_hi{0.0};
  int min_rays = 8;
};

struct TransferSettings {
  int bands = 3;                  ///< SH bands n (n² coefficients), [1, 64]
  int rays = 256;                 ///< rays per point, [1, 1 048 576]
  int sensor_rays = 0;            ///< rays per sensor instead, when > 0 (vertices keep `rays`), [0, 1 048 576]
  VertexRayFalloff vertex_ray_falloff;  ///< fewer rays for far vertices of a fine mesh (off by default)
  int bounces = 1;                ///< interreflection bounces k, [0, 64]
  std::uint64_t seed = 1;
  DirectionMode direction_mode = DirectionMode::SharedPerNormal;
  int direction_sets = 16;        ///< sets per normal in the shared mode, [1, 4096]
  int threads = 0;                ///< 0 = all hardware threads
  bool vertex_output = false;     ///< also return the vertices' k-bounce transfer
  std::size_t point_index_offset = 0;  ///< global index of sensor 0 (shards), enters the per-point seed
  bool direct_output = true;      ///< fill TransferResult::sensors_direct (false saves one field's memory)
  /// > 0: also the sensors' direct sky light as daylight coefficients on the sky patches of this Reinhart
  /// subdivision (sky_patches.hpp; TransferResult::sensors_direct_patches), [0, 32], by an adaptive
  /// quadrature instead of the ray set: every patch with U_p(n) > 0 is sampled at the centres of its 2 × 2
  /// quarter cells (in z = sin altitude and azimuth, equal solid angle); patches whose samples disagree on
  /// visibility, and their neighbours, are refined cell by cell into 4, recursively where the 4 disagree, to
  /// sky_patch_depth levels (cells of 1/2^depth of the patch); c_p = U_p Σ_leaves Ω V cos / Σ_leaves Ω cos
  /// with the exact unshadowed U_p (open and fully blocked patches have no error). The sensors' SH sky row
  /// comes from the same cells; `rays` then serves the ground below the horizon only. Deterministic (no
  /// random numbers). Measured in references/sky_patches.md.
  int sky_patches = 0;
  int sky_patch_depth = 4;  ///< refinement levels of the sky-patch quadrature, [1, 10]
  /// > 0: the interreflected light also on the sky patches of this subdivision, propagated through the
  /// bounces beside the SH coefficients (TransferResult::sensors_interreflected_patches), [0, 32]. The
  /// vertices' direct part uses the same ratio estimator (a patch no ray sampled takes the point's visible
  /// fraction of the sky).
  int bounce_sky_patches = 0;
  /// The interreflected light's patches are the unions of group × group patches of bounce_sky_patches
  /// (SkyPatches(bounce_sky_patches, group)), nested in the direct light's; [1, 32], must divide it.
  int bounce_sky_patch_group = 1;
  /// The interreflection gathers of the mesh vertices are traced once and kept (merged per vertex) when
  /// they fit in this many bytes; otherwise they are traced again in every bounce pass (same rays, same
  /// results, more time). [0, 2⁴⁰]
  std::size_t gather_memory_limit_bytes = std::size_t{1} << 30;
  /// Importance budget of the vertex sides (bounces > 0, ignored with vertex_output). The importance of a
  /// vertex side is the adjoint of the gathers: each of the S sensors has I = 1/S, and a side met by the
  /// gather of a computed point p with merged weight w_ps (ρ of the hit triangle × Σ barycentrics / N: the
  /// factor of the side's row in p's next bounce) gets I(s) = Σ_p I(p) w_ps — the mean over the sensors of
  /// ∂E_sensor/∂E_s along the computed chains of gathers. The least important sides met (ties: lower side
  /// index first) are left out while their importances sum to at most this; a side left out counts as black,
  /// as one beyond the bounces does. Leaving out a set D lowers the sensors' mean illuminance by
  /// Σ_D I(s) E_s ≤ side_importance × max_D E_s to first order (E_s: the side's irradiance, at most about
  /// the unobstructed horizontal illuminance D_v for sky light; the importances are under-estimates, as
  /// chains through sides computed earlier are not passed on). Office floor in a city block, 1e-5: half
  /// the sides, mean −0.05 % (references/transfer_accuracy.md). 0: every side a gather meets. [0, 1]
  double side_importance = 0.0;
  /// The sensors whose gathers decide which vertex sides are computed (their importance), when not empty:
  /// all the sensors of a sharded computation (global indices from 0; `sensors` must be the run
  /// [point_index_offset, point_index_offset + size) of them), so that every shard computes the same sides
  /// as the whole and merges stay bit-identical. Costs the other sensors' gather rays (not stored). The
  /// span must outlive the call.
  std::span<const SamplePoint> activation_sensors;
  /// Keep the gathers' hits as traced (TransferResult::gathers: every computed vertex side's and, from
  /// the bounce pass, every sensor's), for a SunBounceGather on the same scene, which then traces only what
  /// they lack. Costs 12 bytes per hit (16 in a glazed scene) and 8 per merged entry. bounces > 0 only; the
  /// sides' only while their merged gathers are stored (gather_memory_limit_bytes), the sensors' only
  /// within a quarter of that limit.
  bool keep_gather_hits = false;
};

/// A stored ray hit of a gather: the triangle (top bit kBackFace: the ray met its back face) and the
/// hit's barycentrics (Embree's u, v: x = (1 − u − v) p₀ + u p₁ + v p₂). Position, face normal and
/// reflectance follow from the triangle.
struct StoredHit {
  static constexpr std::uint32_t kBackFace = 0x80000000u;
  std::uint32_t triangle;
  float u, v;
};

/// Cosine-distributed gathers as a transfer traced them (TransferSettings::keep_gather_hits): for row r,
/// its point point[r] (a vertex side: s < V the front of vertex s, s ≥ V the back of vertex s − V; or a
/// sensor index), its ray count rays[r] (the estimator's N: rays that missed, or were skipped, count), and
/// its reflecting hits hits[offsets[r] … offsets[r + 1]) — front faces, and back faces of two-sided
/// triangles, with ρ > 0 or τ_d > 0 and τ of the panes on the way > 0 — with tau (same index; empty in a
/// scene without panes) the transmittance of the panes on the way to each hit. Rows are in the order the
/// points were computed. merged_* (vertex sides): each row's hits merged per vertex side they interpolate
/// to (entries merged_offsets[r] … merged_offsets[r + 1]): merged_weight = Σ ρ τ_panes × barycentric / N
/// over the row's hits on the faces that meet side merged_side (and τ_d τ_panes × barycentric / N on the
/// other face's sides of translucent triangles), in the order the hits first meet the sides.
struct GatherHits {
  std::vector<std::uint32_t> point;
  std::vector<std::uint32_t> rays;
  std::vector<std::size_t> offsets{0};
  std::vector<StoredHit> hits;
  std::vector<float> tau;
  std::vector<std::size_t> merged_offsets{0};
  std::vector<std::uint32_t> merged_side;
  std::vector<float> merged_weight;
  bool empty() const { return point.empty(); }
};

/// The vertex sides' and the sensors' gathers of a transfer's bounce pass (keep_gather_hits).
struct TracedGathers {
  GatherHits sides;
  GatherHits sensors;  ///< point = the sensor's index in the transfer's `sensors`
};

/// What was simulated and what it cost.
struct TransferStats {
  std::size_t sensor_points = 0;
  std::size_t vertex_points = 0;              ///< vertex sides computed (TransferSettings::side_importance)
  std::size_t sides_below_importance = 0;     ///< sides a gather met that were left out (side_importance)
  /// Σ of their importances (≤ side_importance): the sensors' mean illuminance lost, to first order, per
  /// unit of the left-out sides' irradiance (≤ this × the largest of them)
  double dropped_importance = 0.0;
  std::size_t points_without_rays = 0;        ///< point-passes with nothing above the horizon: analytic, no rays
  std::uint64_t occlusion_rays = 0;
  std::uint64_t closest_hit_rays = 0;
  std::uint64_t rays_skipped_outside_bounds = 0;  ///< directions that cannot meet the scene's box
  std::uint64_t patch_rays = 0;               ///< occlusion rays of the sky-patch quadrature
  std::uint64_t patch_refined_cells = 0;      ///< cells it refined
  std::uint64_t patch_extra_rays = 0;         ///< rays for sky patches no cell centre faced
  std::uint64_t gather_entries = 0;           ///< stored (vertex, weight) pairs of the vertex gathers
  bool gathers_stored = false;                ///< vertex gathers kept (else re-traced per pass)
  int vertex_bounce_passes = 0;
  bool bounce_skipped_zero_reflectance = false;
  double wall_s = 0.0;
  std::string summary() const;  ///< one line
};

struct TransferResult {
  TransferField sensors;         ///< k-bounce transfer at the sensors (direct + interreflected)
  TransferField sensors_direct;  ///< the direct part alone (no bounce); empty unless direct_output
  TransferField sensors_interreflected;  ///< the interreflected part alone; empty without bounces
  TransferField vertices;        ///< k-bounce vertex transfer (when vertex_output; else empty)
  PatchField sensors_direct_patches;          ///< direct sky light on sky patches (TransferSettings::sky_patches)
  PatchField sensors_interreflected_patches;  ///< interreflected (TransferSettings::bounce_sky_patches)
  TracedGathers gathers;         ///< the bounce pass's gathers (TransferSettings::keep_gather_hits)
  TransferStats stats;
};

/// Sensor (and, on request, vertex) transfer of a scene. Throws InvalidArgument for settings out of
/// range, Cancelled when the callback asks.
TransferResult compute_transfer(const RayScene& scene, std::span<const SamplePoint> sensors,
                                const TransferSettings& settings, const ProgressCallback& progress = {});

/// The origins compute_transfer uses for sensors: position + ε·normal.
std::vector<Vec3> sensor_ray_origins(const RayScene& scene, std::span<const SamplePoint> points);

// ---- The sensor transfer of a daylight study (two passes) --------------------------------------------

/// Two passes, because the two parts converge differently: the direct light of the sky through openings is
/// a discontinuous integrand that needs many rays per sensor (error ∝ rays^−¾ for the stratified set),
/// the interreflected light is smooth and needs many vertices but few rays each. Pass 1: direct only,
/// `direct_rays` per sensor. Pass 2 (when bounces > 0 and something reflects): the
/// mesh refined to `max_edge_m`, `bounce_rays` per vertex and per sensor gather; its interreflected part
/// (total − direct) is added to pass 1. Defaults: measured on the side-lit room under the CIE overcast sky
/// (references/transfer_accuracy.md): mean |ΔDF|/DF 1.2 %, max 4.8 %, bias −0.3 % against the converged
/// brute force, 0.3 s of CPU for the 96 sensors (the target: within 2 % in < 2 s).
struct SensorTransferSettings {
  int bands = 3;              ///< [1, 64]
  int direct_rays = 4096;     ///< [1, 1 048 576]
  int bounce_rays = 256;      ///< rays per bounce-mesh vertex, [1, 1 048 576]
  /// rays of each sensor's gather of the interreflected light (its last bounce, from the vertices), 0 =
  /// bounce_rays, [0, 1 048 576]. The sensors' gathers carry most of the interreflection's noise at a
  /// sensor (the vertices' noise is averaged by their interpolation), and there are few sensors: more
  /// rays here are cheap (references/transfer_accuracy.md).
  int sensor_bounce_rays = 0;
  int bounces = 8;            ///< [0, 64]
  double max_edge_m = 0.5;    ///< refinement of the bounce mesh [m], > 0
  /// > 0: the bounce mesh coarsens away from the sensors (refine_geometry with a focus box), [0, 1] rad.
  double max_edge_angle_rad = 0.0;
  /// The focus box of that refinement [m]; when min > max (the default), the box of `sensors`. A shard
  /// passes the box of all sensors, so that every shard refines the same mesh (bit-identical merges).
  Vec3 focus_lo{1.0}, focus_hi{0.0};
  /// With max_edge_angle_rad > 0: fewer rays for far vertices of a mesh finer than that (VertexRayFalloff).
  bool vertex_ray_falloff = true;
  /// Reinhart MF of the direct light's sky-patch coefficients (pass 1), 0 = SH only, [0, 32].
  int sky_patches = 0;
  int sky_patch_depth = 4;    ///< refinement levels of the sky-patch quadrature (TransferSettings), [1, 10]
  /// Reinhart MF of the interreflected light's sky-patch coefficients (pass 2), 0 = SH only, [0, 32]: the
  /// unions of (sky_patches / bounce_sky_patches)² direct-light patches, so it must divide sky_patches.
  int bounce_sky_patches = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  bool vertex_output = false;          ///< keep the refined mesh's vertex transfer (k bounces)
  std::size_t point_index_offset = 0;  ///< shards
  /// Pass 2: vertex sides below this importance are not computed (TransferSettings::side_importance), [0, 1].
  double side_importance = 0.0;
  /// Pass 2: all the sensors of a sharded computation (TransferSettings::activation_sensors); empty = `sensors`.
  std::span<const SamplePoint> activation_sensors;
  /// Pass 2: keep its gathers' hits (SensorTransfer::gathers, TransferSettings::keep_gather_hits) for a
  /// SunBounceGather on `scene`.
  bool keep_gather_hits = false;
};

struct SensorTransfer {
  std::unique_ptr<RayScene> scene;  ///< the (refined) scene: use it for sun_visibility and SunBounceGather
  SensorSkyTransfer sky;            ///< direct and interreflected parts, SH and (when asked) sky patches
  TracedGathers gathers;            ///< pass 2's gathers (keep_gather_hits), on `scene`
  TransferField sensors;            ///< SH, direct + interreflected
  TransferField vertices;           ///< of scene->geometry() when vertex_output
  TransferStats direct_stats, bounce_stats;
  std::string summary() const;
};

SensorTransfer compute_sensor_transfer(const SceneGeometry& geometry, std::span<const SamplePoint> sensors,
                                       const SensorTransferSettings& settings, const ProgressCallback& progress = {});

/// The geometry compute_sensor_transfer traces (SensorTransfer::scene): refined as the settings say when
/// it reflects and bounces (or vertex output is asked), else the geometry itself.
SceneGeometry sensor_transfer_geometry(const SceneGeometry& geometry, std::span<const SamplePoint> sensors,
                                       const SensorTransferSettings& settings);

// ---- The sun (not in the SH, DESIGN.md §4) ----------------------------------------------------------

struct VertexSupport;  // internal (transfer/src/ray_scene_impl.hpp)

struct SunSettings {
  int disc_samples = 1;  ///< rays per point over the sun's disc (1 = centre only), [1, 4096]
  int threads = 0;
  /// SunBounceGather: direct sun at the vertices' stored hits by a shadow ray each (exact second bounce;
  /// vertices × rays shadow rays per frame) instead of interpolating vertex visibility (vertices rays).
  bool exact_vertex_hits = true;
  /// SunBounceGather: no shadow ray for stored hits on triangles more than two rings of triangles away
  /// from every mesh vertex that sees the sun (one ray per vertex and frame decides; both sides of each
  /// vertex). Exact unless a sun spot is so small that it touches no vertex and no triangle within two
  /// rings of one (on the 0.5 m bounce mesh: spots under ~0.5 m), whose reflected light is then missed.
  bool cull_unlit_triangles = true;
  /// SunBounceGather: lit samples per gather. Each frame draws a pool of 64 × this many points over the
  /// sunlit face sides the gathers can reach (by reflected power ρ E_vn cos, stratified, most where the
  /// culling test finds the sun) with one shadow ray each (× disc_samples); every point's gather, and with
  /// exact_vertex_hits every vertex side's, takes its own subset of this many and connects to each by an
  /// occlusion ray. Their once-reflected sun is combined with the cosine gather's by multiple importance
  /// sampling (balance heuristic, Veach & Guibas 1995; sun.cpp). Lowers the noise where a sun patch covers
  /// a small solid angle (side-lit room, 15° sun: references/accuracy/accuracy.md §5); costs (points +
  /// vertex sides) × this many rays per frame. 0 = the cosine gather alone. [0, 65536]
  int lit_area_samples = 64;
};

/// Fraction of the sun's disc (centre unit_sun_direction, angular radius [rad], [0, 0.1]) visible from
/// each point, in [0, 1]; 0 where the sun is below the horizon or behind the point (n·s ≤ 0), without
/// rays. Disc samples: a fixed Fibonacci pattern uniform over the disc's solid angle.
void sun_visibility(const RayScene& scene, std::span<const SamplePoint> points, const Vec3& unit_sun_direction,
                    double sun_angular_radius_rad, const SunSettings& settings, std::span<double> visibility_out);

/// sun_visibility split by aperture group (IES LM-83 window groups): group_bits_of_glazing holds one mask
/// per SceneGeometry::glazings entry (bit g: the glazing belongs to group g; empty = no groups, then
/// through_group_out must be empty). through_group_out (groups × points, group-major; groups = one past the
/// highest bit used, ≤ 64) receives the part of visibility_out that passed a pane of each group: a disc ray
/// through panes of two groups counts in both; a ray through an opening without a grouped pane in none.
/// visibility_out is the same as sun_visibility's.
void sun_visibility_by_group(const RayScene& scene, std::span<const SamplePoint> points, const Vec3& unit_sun_direction,
                             double sun_angular_radius_rad, const SunSettings& settings,
                             std::span<const std::uint64_t> group_bits_of_glazing, std::span<double> visibility_out,
                             std::span<double> through_group_out);

/// The sun's interreflected illuminance (method measured in references/transfer_accuracy.md).
/// Precomputation: `rays` cosine-distributed rays per point and `vertex_rays` per mesh vertex find the
/// surfaces they see (stored per hit: triangle and barycentrics). The points' first bounce, with its sharp
/// sun patches, needs many rays; the vertices' passes carry the smoother later bounces. Given the gathers
/// a transfer's bounce pass traced on the same scene (TracedGathers), it takes their hits instead of
/// tracing its own (the vertex sides, and the first N of each point's `rays`): the same estimators from
/// other random rays (the side-lit room under cie:7 with a 15° sun, 40 seeds: mean error 1.11 % with them,
/// 1.12 % without). In the example study the sun's part then takes 0.08 s of CPU instead of 0.27 s, and
/// the transfer 0.02 s more for keeping the hits.
/// Per sun direction s (every frame), with E_d(x) = V_sun(x) E_vn max(n_x·s, 0) the direct sun:
///   1. once-reflected sun at the vertices E_1(v) = (1/N) Σ_hits ρ_h E_d(h) — a shadow ray per stored hit
///      (SunSettings::exact_vertex_hits, default) or E_d interpolated from the vertices' own visibility;
///   2. k − 2 further passes E_j(v) = (1/N) Σ_hits ρ_h E_{j−1}(h), hit values interpolated barycentrically
///      from the hit triangle's vertices; E_ind = Σ_j E_j (k − 1 bounces);
///   3. at each point E_sun,ir = (1/N) Σ_hits ρ_h [E_d(h) + E_ind(h)] — the first bounce with an exact
///      shadow ray per stored hit (sharp sun patches), later bounces from the vertices.
/// (Cosine-weighted estimator of E = ∫ L cos dω with the hit's radiance L = ρ E/π.) The once-reflected
/// sun of steps 1 (exact_vertex_hits) and 3 also takes SunSettings::lit_area_samples points drawn each
/// frame over the sunlit surfaces the gathers reach, each connected by an occlusion ray, combined with the
/// cosine hits by multiple importance sampling (balance heuristic): where a sun patch covers a small solid
/// angle — a low sun through a window seen from the back of the room — the cosine rays meet it a few
/// times, the lit samples always (side-lit room, 15° sun, over seeds 1–8: 1.16–1.18 % → 0.64–0.65 % mean
/// error; sun.cpp gives the estimator). Cost per frame: stored point hits + stored vertex hits shadow rays
/// (exact_vertex_hits) or + vertices; (points + vertex sides with exact_vertex_hits) × lit_area_samples
/// occlusion rays and min(64, 2²⁰ / lit_area_samples) × lit_area_samples × disc_samples shadow rays (the
/// pool); and (k − 2) × sparse-row entries multiply-adds (the vertex sides' hits merged per side they
/// interpolate from, built once: at most 3 per hit, 6 on translucent surfaces; equal to the per-hit sums to
/// rounding). In render, view and animate the points are the rendered mesh's vertices: each new sun
/// position costs vertices × lit_area_samples occlusion rays more than the rays alone.
/// Memory: 12 bytes per stored hit (triangle and barycentrics; 16 in a glazed scene, with τ of the panes on
/// the way), 12 per sparse-row entry, ~60 per vertex side and 26 per triangle (its faces' slots, and which
/// faces the gathers reach: found once by 32 probe rays per point and 4 per vertex side, also when no lit
/// samples are asked for), the vertices' supports; the
/// points' own hits only up to 256 MB (kPointHitMemoryLimitBytes; beyond, each frame traces them again, the
/// transfer's hits of a point being kept either way: the same numbers). Rows of the traced gathers that no
/// computed side uses are dropped once they are over a tenth of its hits. bounces = 0 gives 0.
class SunBounceGather {
 public:
  /// rays, vertex_rays in [1, 1 048 576]; vertex_rays = 0 means the same as rays. traced: the gathers a
  /// transfer's bounce pass traced on this same scene for these points (TransferSettings::keep_gather_hits;
  /// may be empty). A vertex side found in traced.sides takes its hits and ray count instead of tracing
  /// vertex_rays of its own; a point with a row in traced.sensors of N ≤ rays rays takes those hits (kept
  /// also when the points' own hits are traced again every frame) and traces rays − N more. The transfer
  /// traces the same kind of cosine
  /// gather from the same origins (over the same vertex supports): the same estimators with other random
  /// directions. InvalidArgument if its rows do not fit this scene and these points.
  SunBounceGather(const RayScene& scene, std::span<const SamplePoint> points, int rays, std::uint64_t seed = 7,
                  int threads = 0, int bounces = 8, int vertex_rays = 0,
                  double point_hit_memory_limit_bytes = kPointHitMemoryLimitBytes, TracedGathers traced = {});
  /// The points' hits are stored up to this many bytes (else re-traced each frame, same results).
  static constexpr double kPointHitMemoryLimitBytes = 256.0 * 1024 * 1024;
  bool stores_point_hits() const { return m_store_point_hits; }
  std::size_t points() const { return m_points; }
  std::size_t stored_hits() const;  ///< the points' (when stored) and the vertex sides' hits
  std::size_t vertex_sides() const { return m_side_of_slot.size(); }  ///< computed vertex sides
  std::size_t reused_sides() const { return m_reused_sides; }         ///< of them, taken from traced.sides
  std::size_t reused_points() const { return m_reused_points; }       ///< points that took traced.sensors
  int bounces() const { return m_bounces; }
  /// E_sun,ir [lx] per point for a sun of direct normal illuminance E_vn [lx].
  void evaluate(const Vec3& unit_sun_direction, double E_vn_lx, double sun_angular_radius_rad,
                const SunSettings& settings, std::span<double> out_lx) const;

 private:
  using SurfaceHit = StoredHit;
  const RayScene* m_scene;
  int m_rays;
  int m_vertex_rays;
  int m_bounces;
  std::size_t m_points = 0;
  std::vector<std::vector<SurfaceHit>> m_point_hits;  // per point (when stored)
  std::vector<std::vector<float>> m_point_tau;        // τ of the panes on the way to each hit (glazed scenes)
  // Rays each point traces itself (rays, or rays − N after the N hits of the transfer's gather, which are
  // kept in m_point_hits even when the rest is traced again every frame).
  std::vector<int> m_point_own_rays;
  bool m_store_point_hits = true;
  std::uint64_t m_seed = 0;
  std::vector<Vec3> m_point_origin, m_point_normal;
  // Vertex sides computed (slots): origin, normal and stored hits per slot; m_slot maps side (s < V front
  // of vertex s, s ≥ V back of vertex s − V) → slot, −1 where not computed.
  std::vector<Vec3> m_vertex_origin, m_vertex_normal;
  std::vector<std::int32_t> m_slot;
  std::vector<std::array<std::int32_t, 3>> m_face_slots;  // per face (2 t + back): its vertices' side slots
  std::vector<std::uint32_t> m_side_of_slot;
  // A slot's hits: the transfer's row m_shared_row_of_slot[k] of m_shared (traced.sides taken in), or,
  // where that is −1, m_own_hits[k] traced here (τ likewise: m_shared.tau, m_own_tau; glazed scenes only).
  GatherHits m_shared;
  std::vector<std::int32_t> m_shared_row_of_slot;
  std::vector<std::vector<SurfaceHit>> m_own_hits;
  std::vector<std::vector<float>> m_own_tau;
  std::span<const SurfaceHit> slot_hits(std::size_t k) const;
  void compact_shared();
  const float* slot_tau(std::size_t k) const;  // null without panes
  std::vector<double> m_inv_vertex_rays;  // per slot: 1/N of its gather
  std::size_t m_reused_sides = 0, m_reused_points = 0;
  // The barycentric interpolations of a row's stored hits, merged per vertex side (in the order the hits
  // first meet them: sums independent of slot numbering): row r's value for per-slot f is Σ weight[i] f[slot[i]].
  struct SparseRows {
    std::vector<std::size_t> offsets{0};
    std::vector<std::uint32_t> slot;
    std::vector<double> weight;
    double dot(std::size_t row, const std::vector<double>& f) const {
      double sum = 0.0;
      for (std::size_t i = offsets[row]; i < offsets[row + 1]; ++i) sum += weight[i] * f[slot[i]];
      return sum;
    }
  };
  SparseRows vertex_rows() const;
  SparseRows m_vertex_rows;  // per slot: Σ ρ τ_panes (and τ_d τ_panes of the other side) over its stored hits
  // Per face side 2 t + back: the lit samples may lie there (probe rays' hits and two rings around them).
  std::vector<std::uint8_t> m_reached_sides;
  std::shared_ptr<const VertexSupport> m_support;  // the vertices' supports (their gathers' ray origins)
  std::vector<Vec3> m_cull_normal;  // per scene vertex, area-weighted (culling test)
  std::vector<Vec3> m_cull_origin;  // per scene vertex, a step into its triangles (culling test)
  double m_cull_eps = 0.0;
};

// ---- Brute-force reference (no SH) --------------------------------------------------------------------

/// The light of a generic sky, so the tracer does not depend on a sky model: luminance above the horizon
/// [cd/m²] (no sun disc), a uniform ground luminance below it [cd/m²], and an optional sun.
struct ReferenceSky {
  std::function<double(const Vec3& unit_direction)> sky_luminance_cd_m2;
  double ground_luminance_cd_m2 = 0.0;
  bool has_sun = false;
  Vec3 sun_direction{0.0, 0.0, 1.0};
  double sun_E_vn_lx = 0.0;
  double sun_angular_radius_rad = 0.004654;  ///< 0.2666°, mean solar radius
};

struct ReferenceSettings {
  int paths = 4096;   ///< paths per point, [1, 1e8]
  int bounces = 8;    ///< reflections per path, [0, 1000]
  std::uint64_t seed = 12345;
  int threads = 0;
  std::size_t point_index_offset = 0;
};

struct ReferenceResult {
  std::vector<IlluminanceParts> parts;     ///< per point [lx]
  std::vector<double> standard_error_lx;   ///< of the total, per point
  std::uint64_t rays = 0;
  double wall_s = 0.0;
};

/// Monte Carlo path tracing of illuminance at points: cosine-sampled paths, Lambertian reflection
/// (throughput × ρ per bounce, × τ(θ) of every pane a path segment or a sun ray crosses), next-event estimation of the sun at every path vertex (one ray over the
/// disc), the sky function where a path escapes above the horizon and L_g below it.
ReferenceResult reference_illuminance(const RayScene& scene, std::span<const SamplePoint> points,
                                      const ReferenceSky& sky, const ReferenceSettings& settings,
                                      const ProgressCallback& progress = {});

/// Exitant luminance L_o = ρ E / π [cd/m²] of Lambertian surface points of reflectance ρ (one per point).
std::vector<double> reference_exitant_luminance(const RayScene& scene, std::span<const SamplePoint> points,
                                                std::span<const double> reflectance, const ReferenceSky& sky,
                                                const ReferenceSettings& settings,
                                                const ProgressCallback& progress = {});

/// What a view ray (a camera's pixel) sees: the first opaque triangle, or nothing.
struct ViewHit {
  std::int64_t triangle = -1;        ///< −1: no opaque triangle (the ray leaves the scene)
  bool back_face = false;            ///< arrived on the side opposite the face normal (counter-clockwise)
  double distance_m = 0.0;           ///< along the unit direction
  Vec3 position{0.0};                ///< [m]
  Vec3 normal{0.0, 0.0, 1.0};        ///< unit face normal of the side the ray arrives at
  double pane_transmittance = 1.0;   ///< τ(θ) product of the panes before the hit (or along the whole ray)
};
/// First hits of rays from origins[k] along directions[k] (any length > 0): closest opaque triangle
/// (tnear 0: the caller offsets an origin on a surface), τ of the panes on the way. For reference images.
/// InvalidArgument for a size mismatch, a non-finite origin or a zero direction.
std::vector<ViewHit> trace_view_rays(const RayScene& scene, std::span<const Vec3> origins,
                                     std::span<const Vec3> directions, int threads = 0);

// ---- Helpers shared with tests and benchmarks -------------------------------------------------------

/// The N cosine-distributed unit directions about n that compute_transfer uses for a point: shift
/// (s1, s2) ∈ [0,1)² and rotation angle α about n. Fibonacci lattice u_k = (k + ½)/N, v_k = frac(k/φ).
void cosine_directions(const Vec3& unit_normal, int count, double shift_u, double shift_v, double rotation_rad,
                       std::span<Vec3> out);

/// The rays the direct (shadow) pass of compute_transfer traces for `sensors` with `settings` (same
/// points, Morton order, directions and skipping), as float origins and directions — so that a benchmark
/// can time raw Embree on exactly the same rays.
void transfer_direct_rays(const RayScene& scene, std::span<const SamplePoint> sensors, const TransferSettings& settings,
                          std::vector<std::array<float, 3>>& origins, std::vector<std::array<float, 3>>& directions);

}  // namespace dl
