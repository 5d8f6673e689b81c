#pragma once
// Precomputed radiance transfer data (DESIGN.md §4) and its evaluation — plain arrays, no Embree (the
// computation lives in daylight::transfer; the renderer and the study consume these arrays).
//
// Definition (DESIGN.md §4). For a point with unit normal n:
//   T_i = (1/π) ∫_{S²} Y_i(ω) H(ω) V(ω) max(n·ω, 0) dω     (sky, i = 0 … bands²−1)
//   T_g = (1/π) ∫_{S²} (1 − H(ω)) V(ω) max(n·ω, 0) dω      (uniform ground below the horizon)
// with H(ω) = 1 above the horizon (ω_z > 0), 0 below, and V the scene visibility. Interreflected transfer
// adds the light of k bounces gathered from the scene's surfaces, so the same vectors give
//   irradiance / illuminance   E   = π (Σ_i L_i T_i + L_g T_g) + E_sun              [lx]
//   exitant luminance          L_o = ρ (Σ_i L_i T_i + L_g T_g) + ρ E_sun / π        [cd/m²]
// where L_i are the SH coefficients of the smoothly extended sky luminance [cd/m²], L_g the ground
// luminance [cd/m²] and E_sun the sun's contribution (direct: V_sun E_vn max(n·s, 0); plus its
// interreflected part) [lx]. Sensors have no reflectance and use E only.
//
// Units: T_i carries sr^½ per sr (dimensionless with the SH convention of sh.hpp); T_g is dimensionless
// (a configuration factor: 1 for a point facing straight down in the open, 0 facing up).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "daylight/conventions.hpp"
#include "daylight/illuminance.hpp"

namespace dl {

/// Per-point transfer: bands² sky coefficients (row = point, contiguous) and one ground scalar.
/// Memory: points × (bands² + 1) doubles — 1M points × 25 coefficients is 208 MB, held once.
struct TransferField {
  int bands = 0;
  std::size_t points = 0;
  std::vector<double> sky;     ///< points × bands², row-major (row p = point p)
  std::vector<double> ground;  ///< points

  TransferField() = default;
  /// Zero-filled field. bands in [1, 64] (InvalidArgument otherwise).
  TransferField(int bands, std::size_t points);

  int coefficients() const { return bands * bands; }
  std::span<double> sky_row(std::size_t point) {
    return {sky.data() + point * static_cast<std::size_t>(coefficients()),
            static_cast<std::size_t>(coefficients())};
  }
  std::span<const double> sky_row(std::size_t point) const {
    return {sky.data() + point * static_cast<std::size_t>(coefficients()),
            static_cast<std::size_t>(coefficients())};
  }
  /// True when the array sizes agree with bands and points.
  bool consistent() const;
};

/// Σ_i L_i T_i + L_g T_g for one point [cd/m²]: the "transferred luminance", π × it is the sky+ground
/// illuminance. The first min(bands_sky, bands_field)² coefficients are used (an expansion with fewer
/// bands is exact truncation of the same orthonormal basis); sky_coefficients.size() must be a square
/// number (InvalidArgument otherwise).
double transferred_luminance_cd_m2(const TransferField& field, std::size_t point,
                                   std::span<const double> sky_coefficients_cd_m2,
                                   double ground_luminance_cd_m2);

/// E = π (Σ L_i T_i + L_g T_g) + sun_lx [lx] for one point. sun_lx is the sun's total contribution at the
/// point (direct + interreflected), 0 without sun.
double illuminance_lx(const TransferField& field, std::size_t point,
                      std::span<const double> sky_coefficients_cd_m2, double ground_luminance_cd_m2,
                      double sun_lx = 0.0);

/// L_o = ρ (Σ L_i T_i + L_g T_g) + ρ sun_lx / π [cd/m²] for one Lambertian point of reflectance ρ ∈ [0, 1].
double exitant_luminance_cd_m2(const TransferField& field, std::size_t point,
                               std::span<const double> sky_coefficients_cd_m2,
                               double ground_luminance_cd_m2, double reflectance, double sun_lx = 0.0);

/// Illuminance at every point into out (size = points) [lx]; sun_lx empty or of size points.
void illuminance_all_lx(const TransferField& field, std::span<const double> sky_coefficients_cd_m2,
                        double ground_luminance_cd_m2, std::span<const double> sun_lx,
                        std::span<double> out_lx);

/// Direct sun illuminance V · E_vn · max(n·s, 0) [lx]: visibility V ∈ [0, 1] (fraction of the disc seen),
/// E_vn direct normal illuminance [lx], cos_incidence = n·s (any value; clamped at 0).
double direct_sun_illuminance_lx(double visibility, double E_vn_lx, double cos_incidence);

/// One sensor's illuminance split into its parts [lx] (the CSV of `daylight transfer --sensors`):
/// sky and ground = direct (unreflected) light of the sky and of the ground below the horizon;
/// sun = direct sun; interreflected = everything reflected by the scene (sky, ground and sun light).
// (dl::IlluminanceParts is defined in illuminance.hpp, shared with sky.hpp.)

/// Splits a point's illuminance given its direct-only transfer and its total (direct + interreflected)
/// transfer (same bands and points), and the sun's direct and interreflected illuminance [lx].
IlluminanceParts illuminance_parts(const TransferField& direct, const TransferField& total,
                                   std::size_t point, std::span<const double> sky_coefficients_cd_m2,
                                   double ground_luminance_cd_m2, double sun_direct_lx,
                                   double sun_interreflected_lx);

/// The exact unshadowed transfer of an open point (no scene; horizon-clipped, DESIGN.md §4):
///   T_i = (1/π) ∫_{ω_z>0} Y_i(ω) max(n·ω, 0) dω,   T_g = (1/π) ∫_{ω_z<0} max(n·ω, 0) dω = (1 − n_z)/2
/// (T_g: configuration factor of a plane to the lower hemisphere). T_i is integrated by Gauss–Legendre
/// quadrature in (ψ, χ) over the lune {n·ω > 0, ω_z > 0}, parameterised about the lune's edge axis
/// a = z × n: ω = cos ψ a + sin ψ (cos χ z + sin χ e), χ ∈ (β − π/2, π/2), ψ ∈ (0, π), where cos β = n_z
/// and e the unit horizontal direction of n; dω = sin ψ dψ dχ. The integrand is a trigonometric polynomial
/// of degree ≤ bands + 1 in each angle, so (bands + 12)² nodes give ~1e-15. n = +z gives (Â_l/π) Y_i(z)
/// (sh::clamped_cosine_transfer); n = −z gives T = 0, T_g = 1. sky_out.size() ≥ bands², bands in [1, 64].
void unshadowed_transfer(int bands, const Vec3& unit_normal, std::span<double> sky_out, double& ground_out);

/// Appends `other`'s points after `field`'s (same bands; InvalidArgument otherwise) — the `merge` of
/// sharded computations.
void append_points(TransferField& field, const TransferField& other);

// ---- Sky-patch daylight coefficients (the converging representation, sky_patches.hpp) ------------------

/// Per-point daylight coefficients on the sky patches of one Reinhart subdivision: for direct light
/// c_p = (1/π) ∫_p V(ω) max(n·ω, 0) dω, for interreflected light the patch's share of what the scene
/// reflects to the point (same unit: π Σ_p c_p L̄_p is an illuminance [lx] for patch-mean luminances L̄_p
/// [cd/m²]). Rows are sparse (patches with c_p = 0 are not stored), in increasing patch order.
/// Memory: 12 bytes per stored coefficient (a sensor under a window stores the patches it sees).
struct PatchField {
  int subdivision = 0;  ///< Reinhart MF (sky_patches.hpp), ≥ 1; 0 = empty field
  int group = 1;        ///< patches are groups of group × group patches of the subdivision (SkyPatches)
  std::size_t points = 0;
  std::vector<std::uint64_t> offsets;  ///< points + 1 entries; row p is [offsets[p], offsets[p+1])
  std::vector<std::uint32_t> patch;    ///< patch index per stored coefficient
  std::vector<double> value;           ///< c_p per stored coefficient

  bool empty() const { return points == 0; }
  std::size_t stored() const { return value.size(); }
  /// Σ_p c_p L̄_p of one point [cd/m²]; patch_luminance_cd_m2 has one value per patch of the subdivision.
  double transferred_luminance_cd_m2(std::size_t point, std::span<const double> patch_luminance_cd_m2) const;
  /// True when the offsets, indices and values agree with points and the patch count of the subdivision.
  bool consistent() const;
};

/// Appends `other`'s points after `field`'s (same subdivision and group; InvalidArgument otherwise). An empty field
/// takes `other`'s subdivision.
void append_points(PatchField& field, const PatchField& other);

}  // namespace dl
