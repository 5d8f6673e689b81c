#pragma once
// Sky patches: the study's converging sky representation (DESIGN.md §4, "SH is the display
// representation; numbers must converge"). A point's direct sky light is a sum over patches of daylight
// coefficients (the cosine-weighted visible part of each patch, from the transfer's rays) times each
// patch's *mean* luminance, integrated exactly from the sky function — not its centre value, so the only
// discretisation error is the covariance of luminance and visibility inside a patch, which goes to 0 with
// the patch size for any sky (circumsolar peak, horizon brightening, low sun).
//
// Subdivision [Reinhart2001; Radiance reinhart.cal and genskyvec, Ward 2009]: multiplication factor
// MF = m ≥ 1, row height α = 90° / (7m + ½). Rows r = 0 … 7m − 1 span the altitudes [rα, (r + 1)α] and hold
// m · N_T(⌊r/m⌋) patches of equal azimuth width, N_T = (30, 30, 24, 24, 18, 12, 6) the Tregenza row counts
// [Tregenza1987]; the polar cap [90° − α/2, 90°] is one patch. 144 m² + 1 patches: 145 (m = 1, Tregenza's),
// 577 (2), 2305 (4), 5185 (6). Column 0 of every row is centred on north (azimuth 0); columns run clockwise
// (towards east), as azimuth does in this project (conventions.hpp). Patch k here is Radiance's bin k + 1
// (Radiance's bin 0 is the ground). Only the upper hemisphere is divided: the ground below the horizon
// stays the transfer's scalar T_g with a uniform luminance L_g (DESIGN.md §4).
//
// Units: solid angles sr, luminance cd/m², daylight coefficients dimensionless:
//   E_sky = π Σ_p c_p L̄_p [lx],  c_p = (1/π) ∫_p V(ω) max(n·ω, 0) dω,  L̄_p = (1/Ω_p) ∫_p L dω.
// For an open plane of normal n, c_p = U_p(n), the unshadowed coefficients, and Σ_p U_p(n) = (1 + n_z)/2.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "daylight/conventions.hpp"

namespace dl {

class Sky;
class RelativeSkyModel;

class SkyPatches {
 public:
  static constexpr int kMaxSubdivision = 32;  ///< 147 457 patches
  /// subdivision = Reinhart MF in [1, kMaxSubdivision]; InvalidArgument otherwise. group g > 1: the patches
  /// are the unions of g × g patches of that subdivision (g consecutive rows × g consecutive columns; g must
  /// divide MF; the polar cap stays as it is): 144 (MF/g)² + 1 patches nested exactly in the fine ones, e.g.
  /// (4, 4) gives a Tregenza-like 145 whose means are Ω-weighted sums of the MF 4 means.
  explicit SkyPatches(int subdivision, int group = 1);

  struct Patch {
    double z0, z1;    ///< sin of the lower and upper altitude
    double a0, a1;    ///< azimuth range [rad], clockwise from north; a0 < a1, a0 may be negative (row column 0)
    double solid_angle_sr;
    int row;
  };

  int subdivision() const { return m_mf; }
  int group() const { return m_group; }
  int count() const { return static_cast<int>(m_patches.size()); }
  int rows() const { return static_cast<int>(m_row_offset.size()) - 1; }
  double row_height_rad() const { return m_alpha_rad; }
  const Patch& patch(int k) const { return m_patches[static_cast<std::size_t>(k)]; }
  const std::vector<Patch>& patches() const { return m_patches; }
  /// Unit direction of a patch's centre (mid altitude, mid azimuth; the zenith for the cap).
  Vec3 centre(int k) const;

  /// The patch containing a unit direction, or −1 below the horizon (z < 0). z = 0 belongs to row 0, the
  /// zenith to the cap; azimuths on a column boundary go to the clockwise neighbour.
  /// A fine patch's centre lies in exactly one group: grouped.index(fine.centre(k)) maps fine to group.
  int index(const Vec3& unit_dir) const;
  /// The same from z = sin(altitude) ∈ [0, 1] and azimuth [rad] (any real; clockwise from north), without
  /// trigonometry (row by binary search of the rows' z bounds); −1 for z outside [0, 1].
  int index_za(double z, double azimuth_rad) const;

  /// U_p(n) = (1/π) ∫_p max(n·ω, 0) dω for every patch, into out (size count()): exact in azimuth (closed
  /// form of ∫ max(q + s cos u, 0) du), Gauss–Legendre in z = sin(altitude) on pieces split where n's
  /// horizon crosses the patch's meridians or turns (so no kink lies inside a piece): ~1e-12 absolute.
  void unshadowed_coefficients(const Vec3& unit_normal, std::span<double> out) const;

 private:
  int m_mf;
  int m_group = 1;
  double m_alpha_rad;         // row height (of the groups)
  double m_cap_altitude_rad;  // lower edge of the polar cap
  std::vector<Patch> m_patches;
  std::vector<int> m_row_offset;    // first patch of each row, plus the total
  std::vector<double> m_row_width;  // azimuth width of a row's patches [rad]
  std::vector<double> m_row_start;  // azimuth where column 0 of a row starts [rad] (negative: it straddles north)
  std::vector<double> m_row_z0;     // z = sin of each row's lower altitude (the cap last)
};

/// Patch-mean luminance of a sky, L̄_p = (1/Ω_p) ∫_p L dω [cd/m²] (the sky without its sun disc: the sun
/// is the study's own exact term). Tensor Gauss–Legendre rules per patch in (altitude h, azimuth A), where
/// dω = cos h dh dA (the cap in u = √(1 − sin h), smooth at the pole), at most `node_spacing_rad` apart
/// and at least 2 per axis; the horizon rows get as many altitude nodes as the steepest gradation
/// exp(b / sin h) needs (constructor). For the separable models the sky is evaluated as
/// Lz·F(cos χ)·Φ(z) with Φ shared along each row (RelativeSkyModel::separable). Near the sky function's cusp (the circumsolar peak exp(dχ) is a
/// cone at the model sun) a refined rule: patches within `refine_radius` row heights of the model sun are
/// split at the sun's altitude and azimuth and integrated with `refined_nodes`² nodes per part, graded
/// towards the sun (x = s²) so the cone is resolved; likewise around the antisolar point, where every
/// indicatrix f(χ) has a cone too (its slope at χ = π is not 0). Measured (tests/unit/sky_patches_test.cpp): with
/// the defaults every patch mean of the 21 models × suns 0…90° is within 2e-5 relative of a converged
/// rule, and Σ_p Ω_p L̄_p within 1e-6 of the adaptive integral of the sky.
/// Cost: one sky evaluation per node (MF 4: ~12 300 nodes incl. the horizon rows, + ~1 500 refined;
/// ~0.3–0.4 ms per sky on this machine).
class SkyPatchProjector {
 public:
  static constexpr double kDefaultNodeSpacing_rad = 0.028;  ///< 1.6°
  explicit SkyPatchProjector(const SkyPatches& patches, double node_spacing_rad = kDefaultNodeSpacing_rad,
                             double refine_radius = 2.5, int refined_nodes = 8);
  const SkyPatches& patches() const { return m_patches; }

  struct Result {
    double patch_error_bound_lx = 0.0;  ///< ½ ∫ |L − L̄_p(ω)| dω: bounds |ΔE| of the patch representation
    /// ∫_{z≥0} L cos Z dω by the same rules (each patch's normalised by its Ω_p, as its mean is): the
    /// unobstructed horizontal sky illuminance [lx]; of L/Lz (scale 1), Dv/Lz [sr]. Measured against the
    /// adaptive integral: tests/unit/sky_patches_test.cpp, bench_perez_bench.
    double horizontal_illuminance_lx = 0.0;
  };
  /// Mean luminance of every patch into out (size patches().count()) [cd/m²].
  Result project(const Sky& sky, std::span<double> out_cd_m2) const;
  /// The sky's luminance at the base nodes (node_count() values) [cd/m²] — for the separable models
  /// (RelativeSkyModel::separable) as Lz·F(cos χ)·Φ(z) with Φ shared by the nodes of equal altitude — and
  /// the two steps that use them, so one evaluation serves both the SH bound and the patch means.
  std::size_t node_count() const { return m_dir.size(); }
  void node_luminance(const Sky& sky, std::span<double> values_cd_m2) const;
  Result project_from_nodes(const Sky& sky, std::span<const double> values_cd_m2, std::span<double> out_cd_m2) const;
  /// The same for a relative model alone: L/Lz at the base nodes, and the patch means of scale·L/Lz from
  /// node values of scale·L/Lz (the refined patches evaluate the model themselves and scale it). Scale 1
  /// gives relative means and Result::horizontal_illuminance_lx = Dv/Lz [sr], before any Lz is known.
  void node_relative_luminance(const RelativeSkyModel& model, std::span<double> values) const;
  Result project_from_nodes(const RelativeSkyModel& model, double scale, std::span<const double> values,
                            std::span<double> out) const;
  /// With stop_above_lx: the scan ends once the partial sum exceeds it (then the result is only a lower
  /// bound of B_SH, above stop_above_lx: enough to decide "SH misses the target").
  double sh_error_bound_from_nodes(std::span<const double> values_cd_m2, std::span<const double> coefficients_cd_m2,
                                   double stop_above_lx = std::numeric_limits<double>::infinity()) const;

  /// ∫_{z≥0} |L(ω) − L_SH(ω)| dω [lx]: bounds the error of an SH expansion of the sky (coefficients,
  /// bands² of them, cd/m²) on any point's direct sky illuminance, whatever its normal and visibility
  /// (|∫ (L − L_SH) V max(n·ω, 0) dω| ≤ ∫ |L − L_SH| dω). Evaluated on the base nodes, with the SH basis
  /// from the table of tabulate_sh() when it has these bands (else evaluated per node).
  double sh_error_bound_lx(const Sky& sky, std::span<const double> coefficients_cd_m2) const;
  /// Tabulates the SH basis of `bands` bands at the base nodes (count × bands² doubles) for sh_error_bound_lx.
  void tabulate_sh(int bands);

 private:
  struct RefinedScratch;
  struct RefinedSums {
    double integral = 0.0;         // ∫_p scale·L/Lz dω
    double cos_integral = 0.0;     // ∫_p scale·(L/Lz) cos Z dω
    double abs_dev = 0.0;          // ∫_p |L − mean| dω (estimate)
  };
  RefinedSums refined_patch(const RelativeSkyModel& model, double scale, int k, const Vec3& singular,
                            RefinedScratch& scratch) const;

  SkyPatches m_patches;
  double m_refine_radius;
  int m_refined_nodes;
  std::vector<Vec3> m_dir;       // base nodes, patch-major
  std::vector<double> m_weight;  // solid-angle weights [sr]
  std::vector<std::size_t> m_offset;  // first node of each patch, plus the total
  std::vector<Vec3> m_centre;            // patch centres
  std::vector<double> m_cos_reach;       // cos of (half diagonal + refinement reach) per patch
  std::vector<double> m_node_z;          // distinct node z values
  std::vector<std::uint32_t> m_node_zi;  // per node, its slot in m_node_z
  std::vector<std::pair<int, int>> m_base_nodes;  // base rule per patch: altitude (or u) × azimuth nodes
  int m_sh_bands = 0;
  std::vector<double> m_sh_table;  // base nodes × bands²
  std::vector<std::pair<std::vector<double>, std::vector<double>>> m_rules;  // n-point rules on [0, 1], n < 65
};

}  // namespace dl
