#pragma once
// Annual climate-based daylight (the project's issue 12) as a library function: a scene, sample points,
// a place and a year of weather hours → the hourly illuminance at every point, the per-point metrics (DA,
// cDA, UDI, direct-sun hours) and the area metrics (sDA, ASE, EN 17037's climate-based method, LEED
// points), definitions in annual_metrics.hpp. No files: `daylight annual` (apps/daylight/cmd_annual.cpp)
// reads the weather file and writes the outputs.
//
// Speed by design (DESIGN.md §4):
//   - transfer once (compute_sensor_transfer, the study's settings: sky patches for Perez skies);
//   - per hour only the hour's Perez sky (dl::Sky, perez.hpp) projected into the sky basis
//     (SkyBasisProjector::project) and, per point, a dot product with the transfer — done for blocks of
//     kHourBlock hours at once as a sparse × dense product (patch rows × hour columns), so the inner loop
//     runs over contiguous hours;
//   - the direct sun exact per point and hour: one visibility ray (or sun_disc_samples rays) per point and
//     sunny hour, E_sun = V·E_vn·max(n·s, 0) (a precomputed table over the sun's annual path was measured
//     slower at equal error: tests/bench/annual_bench.cpp);
//   - the sun's interreflected light (SunBounceMethod): by default the sun's E_vn is added to the
//     interreflected light's sky patches, spread over the 4 patches nearest the sun with weights
//     1/(1.002 − cos θ) and divided by each patch's solid angle, as Radiance gendaymtx.c AddDirect puts the
//     sun into a sky matrix (references/annual.md §3.2) — so the sun's interreflection costs nothing per
//     hour; its error against SunBounceGather and the brute-force tracer is measured
//     (tests/bench/annual_bench.cpp). With SH interreflection (bounce_sky_patches = 0) the sun enters as
//     its SH projection E_vn·Y_i(s). `Gather` evaluates dl::SunBounceGather per hour (slow, the study's
//     method); `None` leaves it out.
//   - night hours (I_b + I_d ≤ kPerezDarkIrradiance_W_m2) cost nothing: no sky, no sun, no product (their
//     illuminance is 0 and they still count in the occupied hours, annual_metrics.hpp).
// Deterministic: each hour's sky and sun depend only on that hour; the products run in a fixed order; the
// results do not depend on the thread count.
//
// LM-83 blinds (annual_metrics.hpp lm83_blinds_decision), decided in the occupied hours with a sun:
//   - aperture groups (AnnualSettings::aperture_groups, IES LM-83 "window groups"; the program makes one
//     per `--aperture-group` list of glass materials): each hour's direct sun through each group's panes
//     (sun_visibility_by_group) decides which groups close, largest offender first, until at most 2 % of
//     the points get ≥ 1000 lx of direct sun. A closed group passes closed_transmittance of the light
//     that enters through its panes (a neutral filter, on sky, sun and interreflected light alike):
//         E_blinds = E − Σ_{g closed} (1 − τ_g)(E − E_g⁰),
//     E_g⁰ = the illuminance with group g's panes black (neutral filters of τ = 0): a second transfer of the scene so
//     changed, computed only for groups that close in some occupied hour (simulate only what an hour
//     needs). It traces the same rays through the same geometry as the scene's own transfer (only τ
//     changes), so for light that crosses one group's panes once E_blinds equals a run with the closed
//     panes dimmed to τ_g·τ (tested to float precision); light through panes of two groups (a window seen
//     through another) is taken off twice.
//     Panes outside every group and unglazed openings have no blinds.
//   - no groups: the scene's openings form one group, and closing it scales all the light by
//     blinds_transmittance (E_blinds = τ E; no second transfer).
// Unoccupied hours keep the blinds open. sDA is reported with and without blinds. Cost: the decisions
// need every occupied sunny hour's direct sun before the hourly blocks (to know which closed states to
// simulate), so those sun rays are traced twice — once for the decision, once in the block (split by group
// there only where some group closes); on the corner room's year 0.09 s of ~3 s (tests/bench/annual_bench.cpp
// section 6), each closed state's transfer ~0.6 s.
//
// Units: illuminance lx, irradiance W/m², angles rad, times Instant (UT + ΔT).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "daylight/annual_metrics.hpp"
#include "daylight/location.hpp"
#include "daylight/perez.hpp"
#include "daylight/pipeline/study.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"
#include "daylight/transfer/transfer.hpp"

namespace dl {

/// One hour of weather: the instant its values stand for (an EPW record's mid-hour), its Perez input and
/// whether it counts in the analysis schedule.
struct AnnualHour {
  Instant instant;
  PerezInput perez;       ///< I_b, I_d [W/m²], dew point [°C], day of year (perez.hpp)
  bool occupied = false;  ///< counted by DA, cDA, UDI, sDA and ASE
};

enum class SunBounceMethod {
  Patches,  ///< the sun in the interreflected light's sky patches (or SH), no per-hour cost (default)
  Gather,   ///< dl::SunBounceGather per hour (the study's method; vertices × rays per hour)
  None,     ///< no interreflected sunlight
};
std::string to_string(SunBounceMethod m);          ///< "patches", "gather", "none"
SunBounceMethod parse_sun_bounce_method(std::string_view text);  ///< InvalidArgument listing the names

/// An IES LM-83 aperture group: the panes of some glazings whose blinds open and close together.
struct ApertureGroup {
  std::string name;                    ///< for the outputs (the program: its glass material names)
  std::vector<std::int32_t> glazings;  ///< indices into SceneGeometry::glazings, not empty
  double closed_transmittance = 0.0;   ///< fraction of the group's light passed with blinds closed, [0, 1]
};

/// What the annual run computes and how (the transfer and sky basis come from StudySettings).
struct AnnualSettings {
  /// Each hour's Dv/Lz: 0 (default) = the fine sky patches' own quadrature, computed with the projection
  /// (SkyBasisProjector::make_sky; on the Chicago year within 1e-6 relative of the adaptive integral at
  /// ~1/20 of its cost); else the relative tolerance of the adaptive integral (SkySpec::integration_tolerance),
  /// [1e-14, 1e-2] (1e-4 gives Dv/Lz within 7e-7, sky.hpp).
  double sky_integration_tolerance = 0.0;
  SunBounceMethod sun_bounce = SunBounceMethod::Patches;
  double da_threshold_lx = 300.0;   ///< DA, cDA and sDA threshold X [lx], (0, 1e5]
  double sda_min_da_pct = 50.0;     ///< sDA: area with DA ≥ this [%], [0, 100]
  double ase_threshold_lx = 1000.0; ///< direct sun "≥ 1000 lx" [lx], (0, 1e5]
  double ase_hours = 250.0;         ///< ASE: more than this many hours, [0, 8784]
  UdiBands udi;                     ///< 100, 300, 3000 lx
  std::size_t en17037_hours = 4380; ///< EN 17037 daylight hours (half the year)
  /// LM-83 blinds without aperture groups: set = the openings' blinds close by the hourly rule and pass
  /// this fraction of the light, [0, 1]. Ignored when aperture_groups is not empty.
  std::optional<double> blinds_transmittance;
  /// LM-83 blinds per aperture group (at most 64; a glazing in at most one group).
  std::vector<ApertureGroup> aperture_groups;
  BlindsRule blinds_rule;           ///< ≥ 1000 lx on more than 2 % of the points
  /// Keep the hourly illuminance with the blinds as operated (AnnualResult::illuminance_blinds_lx).
  bool keep_blinds_matrix = false;
  bool blinds() const { return blinds_transmittance.has_value() || !aperture_groups.empty(); }
  void validate() const;            ///< InvalidArgument naming the program option
};

struct AnnualInput {
  SceneGeometry geometry;
  std::vector<SamplePoint> points;
  std::vector<double> point_weights;  ///< area weights of the points, empty = equal (regular grid)
  Location location;
  Atmosphere atmosphere;
  SunAlgorithm sun_algorithm = SunAlgorithm::Spa;
  double ground_reflectance = 0.2;    ///< ρ_g of the uniform ground below the horizon, [0, 1]
  std::vector<AnnualHour> hours;      ///< the year, in order (rows of the result matrix)
  StudySettings settings;             ///< transfer and sky basis, as the study
  AnnualSettings annual;
};

/// Per hour: what the sky and the sun were, and what the blinds did.
struct AnnualHourInfo {
  bool daylit = false;                 ///< I_b + I_d above the dark threshold: sky (and sun) computed
  double sun_altitude_rad = 0.0;       ///< apparent, at the hour's instant
  double sun_azimuth_rad = 0.0;
  double diffuse_horizontal_lx = 0.0;  ///< D_v of the hour's Perez sky (0 when dark)
  double sun_normal_lx = 0.0;          ///< E_vn (0 without a sun)
  int clearness_bin = 0;               ///< Perez bin 1…8 (0 when dark)
  bool perez_guarded = false;          ///< a Perez distribution guard fired (perez.hpp)
  SkyBasis basis = SkyBasis::Patches;
  bool blinds_closed = false;          ///< LM-83 blinds closed this hour (some group)
  std::uint64_t blinds_closed_groups = 0;  ///< bit g: aperture group g closed (bit 0 without groups)
  bool blinds_comply = true;           ///< ≤ 2 % of the points above 1000 lx after closing
  float median_lx = 0.0f;              ///< median illuminance over the points (equal weights)
};

/// Per-point metrics over the occupied hours.
struct AnnualPointMetrics {
  std::vector<double> da_pct;                  ///< DA_X
  std::vector<double> cda_pct;                 ///< cDA_X
  std::vector<UdiPct> udi;                     ///< UDI bins
  std::vector<std::size_t> direct_sun_hours;   ///< hours with direct sun alone ≥ ase_threshold_lx
  std::vector<double> mean_lx;                 ///< mean illuminance over the occupied hours
  std::vector<double> da_blinds_pct;           ///< DA_X with the LM-83 blinds (empty without blinds)
};

struct AnnualAreaMetrics {
  std::size_t occupied_hours = 0;
  double sda_pct = 0.0;                       ///< sDA_X/Y, the scene as given (no blinds)
  std::optional<double> sda_blinds_pct;       ///< with the LM-83 blinds schedule
  std::size_t blinds_closed_hours = 0;        ///< occupied hours with blinds closed
  std::size_t blinds_noncompliant_hours = 0;  ///< occupied hours still above 2 % with blinds closed
  std::vector<std::size_t> group_closed_hours;  ///< per aperture group: occupied hours closed
  std::vector<std::uint8_t> group_simulated;    ///< per aperture group: its black-pane transfer was computed
  double ase_pct = 0.0;                       ///< ASE_X,Y (direct sun alone, blinds open)
  int leed_v41_points = 0;                    ///< from the sDA LM-83 asks for (with blinds when given)
  int leed_v4_points = 0;
  std::vector<std::uint8_t> en17037_daylight_mask;  ///< the 4380 daylight hours
  double en17037_median_diffuse_lx = 0.0;     ///< E_v,d,med: median D_v of the daylight hours
  std::vector<En17037ClimateResult> en17037;  ///< per level (minimum, medium, high)
};

/// CPU seconds per part of the work (summed over threads) and wall seconds.
struct AnnualTimings {
  double transfer_wall_s = 0.0, transfer_cpu_s = 0.0;
  double sky_cpu_s = 0.0;         ///< the hours' dl::Sky with the adaptive Dv/Lz (0 with the default quadrature)
  double projection_cpu_s = 0.0;  ///< SkyBasisProjector::make_sky (sky + projection), or ::project
  double sun_cpu_s = 0.0;         ///< solar positions + direct-sun visibility rays
  double sun_bounce_cpu_s = 0.0;  ///< the sun's interreflection (Gather; ~0 for Patches)
  double product_cpu_s = 0.0;     ///< the dot products (sparse × dense per hour block) and assembly
  double metrics_cpu_s = 0.0;     ///< DA … EN 17037 and the medians
  double blinds_cpu_s = 0.0;      ///< the blinds' decisions (sun by group) and the black-pane transfers
  double hourly_wall_s = 0.0;     ///< everything after the transfer
  double total_wall_s = 0.0, total_cpu_s = 0.0;
};

struct AnnualResult {
  std::size_t hours = 0, points = 0;
  std::vector<float> illuminance_lx;     ///< hours × points, row-major, total (sky + ground + sun +
                                         ///< interreflected), the scene as given (no blinds)
  std::vector<float> illuminance_blinds_lx;  ///< the same with the LM-83 blinds as operated
                                             ///< (AnnualSettings::keep_blinds_matrix; else empty)
  std::vector<AnnualHourInfo> hour_info; ///< per hour
  AnnualPointMetrics point_metrics;
  AnnualAreaMetrics area_metrics;
  std::size_t daylit_hours = 0, sun_hours = 0, perez_guarded_hours = 0;
  std::string transfer_summary;
  TransferStats transfer_direct_stats, transfer_bounce_stats;  ///< rays, points, stored gathers of the two passes
  bool patch_transfer = false;
  std::size_t scene_triangles = 0, bounce_triangles = 0;
  std::uint64_t sun_rays = 0;
  AnnualTimings timings;
  HourlyValues matrix() const { return {illuminance_lx, hours, points}; }
};

/// Hours per block of the hourly product (columns of the dense sky-coefficient block).
inline constexpr std::size_t kHourBlock = 32;

/// Runs the annual simulation. Throws InvalidArgument for invalid settings or input (no points, no hours,
/// an invalid Perez input naming its hour) before any ray is traced; Cancelled when progress returns false.
AnnualResult run_annual(const AnnualInput& input, const std::function<bool(double)>& progress = {});

// ---- Parts shared with tests and benchmarks -----------------------------------------------------------

/// The sun's share of the interreflected light's sky patches: adds E_vn spread over the (up to) 4 patch
/// centres nearest the unit sun direction, weights w ∝ 1/(1.002 − cos θ) normalised to 1, each divided by
/// its patch's solid angle [cd/m²] (gendaymtx.c AddDirect). patch_luminance_cd_m2.size() == patches.count().
void add_sun_to_patches(const SkyPatches& patches, const Vec3& unit_sun_direction, double E_vn_lx,
                        std::span<double> patch_luminance_cd_m2);

/// The hours a year of weather gives the default analysis schedule: occupied when the hour's instant
/// (local standard time = UT + utc_offset_min) falls in [from_h, to_h) of its day — 08:00–18:00 by default
/// (LM-83's 10 h × 365 = 3650 h; an EPW record at (N − 0.5) h counts for N = 9…18).
bool occupied_by_clock(const Instant& instant, int utc_offset_min, double from_h = 8.0, double to_h = 18.0);

/// The Perez sky run_annual builds for hour `hour` of the input (its solar position computed the same way).
Sky annual_hour_sky(const AnnualInput& input, std::size_t hour);


/// Hours for a validation against the brute-force tracer, stratified and deterministic: `per_stratum`
/// hours each of overcast skies (Perez bin 1, sun ≥ 15°), clear skies (bin ≥ 6, sun ≥ 15°, E_vn > 0) and
/// low suns (0 < sun < 15°, E_vn > 0), hour k of a stratum of m hours being its ⌊(k + ½) m / per_stratum⌋-th
/// (spread over the year). Fewer when a stratum has fewer hours. In increasing hour order.
std::vector<std::size_t> stratified_validation_hours(std::span<const AnnualHourInfo> hours, std::size_t per_stratum);

}  // namespace dl
