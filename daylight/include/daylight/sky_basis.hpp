#pragma once
// The sky in the basis a study's transfer is evaluated in (DESIGN.md §4: "SH is the display
// representation; numbers must converge"), chosen per sky by its measured error:
//   - spherical harmonics: exact for band-limited skies (the CIE overcast sky (1 + 2 cos Z)/3 needs 2 bands,
//     the uniform sky 1), a dot product of bands² coefficients per point;
//   - sky patches (sky_patches.hpp): daylight coefficients on a Reinhart subdivision × the patches' exact
//     mean luminances, converging for any sky (circumsolar peak, horizon brightening, low suns); the direct
//     light on a fine subdivision, the interreflected light on a coarse one.
// The ground below the horizon (uniform L_g) and the sun are exact terms in both.
//
// Choice (SkyBasisMode::Automatic): the SH expansion is used when its error bound
//   B_SH = ∫_{z≥0} |L − L_SH| dω  ≥  |ΔE| of any point, any normal, any visibility
// is at most `sh_error_target` × D_v (the unobstructed horizontal sky illuminance), i.e. when SH cannot
// be off by more than that fraction of D_v anywhere (a daylight-factor error of 100 × target %DF). The
// patch representation's own bound is B_P = ½ ∫ |L − L̄_p(ω)| dω (sky_patches.hpp); both are reported.
// Default target 1e-4: only skies that are band-limited at the chosen bands pass (measured: the CIE overcast
// and uniform skies give B_SH ~ 1e-13 D_v; the most uniform sunny-model sky, CIE type 1, 3e-3 D_v at 3 bands).

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "daylight/illuminance.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_patches.hpp"
#include "daylight/transfer_data.hpp"

namespace dl {

enum class SkyBasis { SphericalHarmonics, Patches };
enum class SkyBasisMode { Automatic, SphericalHarmonics, Patches };

std::string to_string(SkyBasis b);      ///< "sh", "patches"
std::string to_string(SkyBasisMode m);  ///< "auto", "sh", "patches"
/// "auto", "sh", "patches"; InvalidArgument naming the value and the valid names otherwise.
SkyBasisMode parse_sky_basis_mode(std::string_view text);

/// A study's sensor transfer in both bases (any part may be empty when it was not simulated).
struct SensorSkyTransfer {
  TransferField direct;          ///< SH + ground, direct light
  TransferField interreflected;  ///< SH + ground, interreflected light; empty without bounces
  PatchField direct_patches;     ///< fine sky patches, direct light; empty when not computed
  PatchField interreflected_patches;  ///< coarse sky patches, interreflected; empty when not computed
  std::size_t points() const { return direct.points; }
  bool has_patches() const { return !direct_patches.empty(); }
};

/// The sky of one instant in the chosen basis, with both error bounds [lx].
struct SkyCoefficients {
  SkyBasis basis = SkyBasis::SphericalHarmonics;
  std::vector<double> sh_cd_m2;              ///< bands² SH coefficients of the extended sky (always)
  std::vector<double> direct_patches_cd_m2;  ///< mean luminance per fine patch (basis == Patches)
  std::vector<double> interreflected_patches_cd_m2;  ///< per coarse patch (basis == Patches, bounces)
  double ground_luminance_cd_m2 = 0.0;
  double diffuse_horizontal_lx = 0.0;        ///< D_v of the sky, the scale of the target
  double sh_error_bound_lx = 0.0;            ///< B_SH
  double patch_error_bound_lx = 0.0;         ///< B_P of the fine patches (0 unless computed)
};

struct SkyBasisSettings {
  int bands = 3;                  ///< SH bands, [1, 16]
  int direct_patches = 4;         ///< Reinhart MF of the direct light's patches, [1, 32]
  /// Reinhart MF of the interreflected light's patches, [0, 32], dividing direct_patches: its patches are
  /// groups of the direct ones, so their means are Ω-weighted sums of the direct means (no more sky
  /// evaluations); 0 = the interreflected light in SH.
  int interreflected_patches = 1;
  SkyBasisMode mode = SkyBasisMode::Automatic;
  double sh_error_target = 1e-4;  ///< B_SH / D_v at or below which SH is used (Automatic), [0, 1]
  void validate() const;          ///< InvalidArgument naming the field, value and range
};

/// Projects skies into the basis of a study (thread-safe after construction; a few hundred µs per sky).
class SkyBasisProjector {
 public:
  explicit SkyBasisProjector(const SkyBasisSettings& settings);
  const SkyBasisSettings& settings() const { return m_settings; }
  /// Which basis a sky calls for under the settings' mode (SH bound for Automatic) and its coefficients.
  SkyCoefficients project(const Sky& sky) const;
  /// The sky of `spec` for this sun (arguments as Sky's constructor) and its coefficients in one pass: Dv/Lz
  /// from the fine patches' own quadrature of L/Lz (SkyPatchProjector::Result::horizontal_illuminance_lx)
  /// instead of Sky's adaptive integral, and one evaluation of the relative sky at the nodes for Dv/Lz,
  /// the SH bound and the patch means (the patch means always computed, as Dv/Lz needs them). Measured on
  /// the 4 703 daylit hours of the Chicago TMY3 year at the default settings: Dv/Lz within 1e-6 relative
  /// of the adaptive integral (bench_perez_bench; tests/unit/sky_patches_test.cpp guards it).
  /// Its sh_error_bound_lx is exact only up to the target: where SH misses it, the partial sum at which the
  /// scan stopped (≥ the target; with mode Patches or SphericalHarmonics, wherever it stopped at once).
  struct SkyAndCoefficients {
    Sky sky;
    SkyCoefficients coefficients;
  };
  SkyAndCoefficients make_sky(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au = 1.0,
                              double sun_angular_radius_rad = Sky::kSunRadiusFromDistance) const;
  /// The SH bound alone, B_SH [lx], and whether SH meets the target (the choice project() makes).
  bool sh_meets_target(const Sky& sky, double* sh_error_bound_lx = nullptr) const;

 private:
  void group_patches(SkyCoefficients& r) const;  // interreflected patch means from the direct ones
  /// Patches when forced, or (auto) when the SH bound exceeds sh_error_target × D_v; else SH.
  SkyBasis choose_basis(const SkyCoefficients& r) const;

  SkyBasisSettings m_settings;
  SkyProjector m_sh;
  SkyPatchProjector m_direct;
  std::optional<SkyPatches> m_interreflected;       // the groups
  std::vector<int> m_group_of;                       // direct patch → its group
  std::vector<double> m_direct_omega, m_group_omega; // solid angles [sr]
};

/// A sensor's illuminance split by source [lx]: sky and ground = direct light of the sky and of the ground
/// below the horizon; sun = sun_direct_lx; interreflected = everything the scene reflects (sky, ground) +
/// sun_interreflected_lx. In the sky's basis: SH rows of the transfer for SphericalHarmonics; the patch
/// fields for Patches (InvalidArgument when the transfer has none), the interreflected part in SH when
/// the transfer has no interreflected patches. The ground term is the same in both.
IlluminanceParts illuminance_parts(const SensorSkyTransfer& transfer, std::size_t point, const SkyCoefficients& sky,
                                   double sun_direct_lx, double sun_interreflected_lx);

}  // namespace dl
