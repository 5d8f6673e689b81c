#pragma once
// The absolute sky (DESIGN.md §4): a relative distribution L/Lz (sky_models.hpp) × a zenith luminance Lz
// (zenith_luminance.hpp, a user value, or Lz from a given diffuse horizontal illuminance Dv) × a direct
// sun term E_vn (direct_sun.hpp or a user value) × a uniform ground of luminance L_g = ρ_g·E_h/π
// below the horizon [as Radiance gensky, RadianceGensky]. Units: luminance cd/m², illuminance lx, angles rad.
//
// Twilight and night (sun centre at or below the horizon): no sun term (E_vn = 0, has_sun() false); the
// relative distribution uses the sun on the horizon (sky_models.hpp); Lz comes from the zenith model,
// which is 0 (Igawa), max(0, ·) (Krochmann–Seidl, Karayel) or the value given. All values stay finite.
//
// Perez all-weather sky (SkyModelKind::Perez, perez.hpp): the hour's irradiances, dew point and day
// (SkySpec::perez) give ε, Δ and the Perez 1993 distribution for the sun's zenith angle; by default the
// sky is scaled so that its unobstructed Dv equals the Perez 1990 diffuse illuminance K_d·I_d (the
// FromDiffuseIlluminance path, Lz = Dv / (Dv/Lz)), and the sun's E_vn is the Perez 1990 direct
// illuminance K_b·I_b (as SunIlluminanceModel::User would give it). Sky::perez() reports the conditions.
//
// Tabulated sky (SkyModelKind::Tabulated, sky_map.hpp): an HDR map with its sun separated. L/Lz is the
// map over its zenith value; the zenith luminance is the map's (ZenithLuminanceModel::Automatic, pixel
// values taken as cd/m²), a user value (User: the map scaled to it) or from a given Dv
// (FromDiffuseIlluminance); Igawa, Krochmann–Seidl and Karayel are refused. The sun: E_vn the map's
// separated sun (SkyMapSun; 0 when it has none) unless SunIlluminanceModel::User; its direction the map's
// (SkySpec::sun_direction_from_map, default) or the sun angles given to the Sky (the map quantises the
// sun to its pixels; a caller with the exact sun gives it). Dv/Lz and illuminance(n) come from the map's
// own quadrature (sky_map.hpp), not the adaptive integration.
//
// Cost: the constructor integrates Dv/Lz once (adaptive, see SkySpec::integration_tolerance; ~0.3 ms for a
// Perez sky) unless the caller gives it (a table, or SkyBasisProjector::make_sky's patch quadrature);
// luminance evaluation is a few exp/atan2 calls; SkyProjector::project is one evaluation per quadrature
// node plus one matrix–vector product.

#include <algorithm>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "daylight/conventions.hpp"
#include "daylight/illuminance.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky_models.hpp"
#include "daylight/sun.hpp"

namespace dl {

enum class ZenithLuminanceModel {
  Automatic,               ///< Krochmann–Seidl for skies without a sun, Karayel for skies with one (as gensky);
                           ///< Perez: Dv = Perez 1990 diffuse efficacy × I_d (then as FromDiffuseIlluminance)
  User,                    ///< SkySpec::zenith_luminance_cd_m2
  Igawa,                   ///< SkySpec::clear_sky_index
  KrochmannSeidl,          ///< overcast formula
  Karayel,                 ///< clear-sky formula, SkySpec::turbidity
  FromDiffuseIlluminance,  ///< Lz = Dv / (Dv/Lz) with SkySpec::diffuse_horizontal_illuminance_lx
};

enum class SunIlluminanceModel {
  LinkeTurbidity,  ///< direct_normal_illuminance_lx(h, SkySpec::turbidity, r); for the Perez sky, whose
                   ///< DNI is given, the Perez 1990 direct efficacy × I_b instead
  User,            ///< SkySpec::sun_normal_illuminance_lx
};

std::string to_string(ZenithLuminanceModel m);
/// "auto", "user", "igawa", "krochmann", "karayel", "diffuse"; throws InvalidArgument otherwise.
ZenithLuminanceModel parse_zenith_luminance_model(std::string_view text);

struct SkySpec {
  SkyModelKind model = SkyModelKind::CieGeneral;
  int cie_type = 12;  ///< 1…15, for CieGeneral only
  ZenithLuminanceModel zenith_model = ZenithLuminanceModel::Automatic;
  double zenith_luminance_cd_m2 = 0.0;             ///< User: [0, 1e6] cd/m²
  double clear_sky_index = 1.0;                    ///< Igawa Kc: [0, 1.2]
  double turbidity = 2.45;                         ///< Linke turbidity T (Karayel and sun extinction): [1, 10]
  double diffuse_horizontal_illuminance_lx = 0.0;  ///< FromDiffuseIlluminance: [0, 2e5] lx
  SunIlluminanceModel sun_model = SunIlluminanceModel::LinkeTurbidity;
  double sun_normal_illuminance_lx = 0.0;          ///< User: [0, 1.5e5] lx (only for skies with a sun)
  double ground_reflectance = 0.2;                 ///< ρ_g: [0, 1] (gensky default 0.2)
  /// Perez only: I_b, I_d [0, 1500] W/m², dew point [−90, 40] °C, day of year [0, 366] (perez.hpp).
  PerezInput perez;
  /// Tabulated only: the map (shared, immutable; required there, ignored otherwise).
  SkyMapPtr map;
  /// Tabulated only: the sun's direction is the map's separated sun (true) or the angles given to the Sky.
  bool sun_direction_from_map = true;
  /// Relative tolerance of the adaptive Dv/Lz integral ([1e-14, 1e-2]; the vertical and tilted planes
  /// use 1/100 of it). On the (pessimistic) estimate: the default 1e-7 gives Dv/Lz within 2e-10 of a
  /// 1e-12 reference for all 21 models and sun altitudes 0…90°, at 0.65 ms CPU per Sky on average (up to
  /// ~4 ms for low suns; references/sky_accuracy.md); vertical planes within 5e-13. Cheaper: 1e-4 gives
  /// 7e-7 at 0.27 ms mean, 1e-5 gives 2e-8 at 0.35 ms.
  double integration_tolerance = 1e-7;
  /// Throws InvalidArgument naming the field, the value and the valid range.
  void validate() const;
};

/// Whether skies of this spec can have a direct sun: sky_model_has_sun, and for a Tabulated spec whether
/// its map has a separated sun or the spec gives E_vn (SunIlluminanceModel::User, > 0).
bool sky_spec_has_sun(const SkySpec& spec);

// Unobstructed illuminance on a plane, by source: dl::IlluminanceParts (illuminance.hpp; its
// interreflected_lx is 0 for an unobstructed plane).

class Sky {
 public:
  /// Sun angular radius from the Earth–sun distance (direct_sun.hpp) when this value is given.
  static constexpr double kSunRadiusFromDistance = -1.0;

  /// sun: true sun angles (altitude in [−π/2, π/2], azimuth clockwise from north); earth_sun_distance_au
  /// in [0.9, 1.1]; sun_angular_radius_rad in (0, 0.1] or kSunRadiusFromDistance.
  /// Throws InvalidArgument for an invalid spec or angles.
  Sky(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au = 1.0,
      double sun_angular_radius_rad = kSunRadiusFromDistance);
  /// As above with Dv/Lz [sr] given instead of integrated adaptively: the caller's own value of
  /// ∫_{z≥0} (L/Lz) cos Z dω for relative_sky_model(spec, sun, earth_sun_distance_au) — a table
  /// (SkySeries) or a quadrature it evaluates anyway (SkyBasisProjector::make_sky). dv_over_lz_sr > 0 and
  /// finite; InvalidArgument otherwise. Its accuracy is the caller's to state.
  Sky(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au, double sun_angular_radius_rad,
      double dv_over_lz_sr);

  /// Luminance seen in direction unit_dir: the sky above the horizon (z ≥ 0), the uniform ground L_g
  /// below. The sun disc is not included (see sun_disc_luminance_cd_m2).
  double luminance_cd_m2(const Vec3& unit_dir) const;
  /// Lz × the smooth extension of the relative distribution on the whole sphere (for SH projection).
  double extended_sky_luminance_cd_m2(const Vec3& unit_dir) const;
  /// Batch form: out[k] = extended_sky_luminance_cd_m2(dirs[k]); out.size() ≥ dirs.size().
  void extended_sky_luminance_cd_m2(std::span<const Vec3> dirs, std::span<double> out) const;
  /// L/Lz above the horizon; 0 below (no sky there).
  double relative_luminance(const Vec3& unit_dir) const;

  double zenith_luminance_cd_m2() const { return m_Lz_cd_m2; }
  double ground_luminance_cd_m2() const { return m_Lg_cd_m2; }  ///< L_g = ρ_g (E_h,sky + E_h,sun) / π
  double ground_reflectance() const { return m_spec.ground_reflectance; }
  HorizontalAngles sun() const { return m_sun; }               ///< true sun angles as given
  Vec3 sun_direction() const { return m_sun_dir; }             ///< unit ENU vector of the true sun
  bool has_sun() const { return m_E_vn_lx > 0.0; }             ///< model with a sun, sun above the horizon, E_vn > 0
  double sun_normal_illuminance_lx() const { return m_E_vn_lx; }  ///< E_vn, 0 without sun
  double sun_angular_radius_rad() const { return m_sun_radius_rad; }
  double sun_solid_angle_sr() const;                           ///< 2π(1 − cos r)
  /// Mean luminance of the disc, E_vn / solid angle (uniform disc, no limb darkening); 0 without sun.
  double sun_disc_luminance_cd_m2() const;
  double earth_sun_distance_au() const { return m_distance_au; }

  double horizontal_sky_illuminance_lx() const { return m_Dv_lx; }  ///< Dv, unobstructed, sky only
  double diffuse_to_zenith_ratio_sr() const { return m_Dv_over_Lz_sr; }  ///< Dv / Lz
  double horizontal_sun_illuminance_lx() const { return m_E_vn_lx * std::max(0.0, m_sun_dir.z); }
  /// Unobstructed horizontal illuminance: sky, ground (0 for an upward plane), sun.
  IlluminanceParts horizontal_illuminance() const;
  /// Unobstructed illuminance on a plane of unit normal n (any tilt), by source: the sky part integrated
  /// adaptively (a few ms), ground L_g·π(1 − n_z)/2, sun E_vn·max(n·s, 0).
  IlluminanceParts illuminance(const Vec3& unit_normal) const;
  /// Vertical plane facing azimuth A (clockwise from north).
  IlluminanceParts vertical_illuminance(double facing_azimuth_rad) const;

  const SkySpec& spec() const { return m_spec; }
  const RelativeSkyModel& relative_model() const { return m_model; }
  /// The Perez conditions of this sky (ε, Δ, bin, efficacies, illuminances, distribution guards) for a
  /// Perez spec, else nullptr.
  const PerezConditions* perez() const { return m_perez ? &*m_perez : nullptr; }
  /// sky_model_name; "hdr:" + the map's name for a tabulated sky.
  std::string model_name() const;

 private:
  void init(double dv_over_lz_sr);

  SkySpec m_spec;
  HorizontalAngles m_sun;
  Vec3 m_sun_dir;
  RelativeSkyModel m_model;
  double m_distance_au = 1.0;
  double m_sun_radius_rad = 0.0;
  double m_Dv_over_Lz_sr = 0.0;
  double m_Lz_cd_m2 = 0.0;
  double m_Dv_lx = 0.0;
  double m_E_vn_lx = 0.0;
  double m_Lg_cd_m2 = 0.0;
  std::optional<PerezConditions> m_perez;
};

/// Skies of one specification for many sun positions (animation frames, study time series, the viewer):
/// Dv/Lz depends only on the sun's altitude, so it is tabulated once at construction — at altitudes 0,
/// step, 2·step, … 90° (adaptive integration each, ~0.7 ms) — and interpolated per Sky by a cubic
/// Catmull–Rom spline, instead of integrated per Sky. With the default 0.5° step the interpolation error
/// is < 1e-6 relative (tests/unit/sky_models_test.cpp); a Sky then costs a few µs. Below the horizon the
/// relative models use the sun on the horizon, so Dv/Lz(h < 0) = Dv/Lz(0).
/// Perez: not tabulated. Its distribution depends on the sun through ε, Δ and the clearness bin, which
/// jumps with the altitude; each Sky integrates its own Dv/Lz (at() = the Sky constructor, ~1 ms).
/// Tabulated: not tabulated either (the map's Dv/Lz is one stored value).
class SkySeries {
 public:
  /// step_deg in [0.05, 5]. Throws InvalidArgument for an invalid spec or step.
  explicit SkySeries(const SkySpec& spec, double step_deg = 0.5);
  const SkySpec& spec() const { return m_spec; }
  /// The Sky for this sun (as Sky's public constructor, same validation).
  Sky at(HorizontalAngles sun, double earth_sun_distance_au = 1.0,
         double sun_angular_radius_rad = Sky::kSunRadiusFromDistance) const;
  /// Interpolated Dv/Lz [sr] at a sun altitude [rad] (Perez: integrated, sun azimuth 0, r = 1 AU).
  double diffuse_to_zenith_ratio_sr(double sun_altitude_rad) const;

 private:
  SkySpec m_spec;
  double m_step_rad;
  std::vector<double> m_ratio_sr;  // at altitudes k·step, k = 0 … n
};

/// The sky at an instant and place: the apparent (refracted) sun of solar_position (sun.hpp, NREL SPA by
/// default), with its Earth–sun distance and angular radius. Throws as solar_position and Sky do.
Sky make_sky(const SkySpec& spec, const Instant& instant, const Location& where, const Atmosphere& air = {},
             SunAlgorithm algorithm = SunAlgorithm::Spa);

/// The relative distribution of a spec for a sun: RelativeSkyModel(kind, type, sun), or for Perez the
/// distribution of perez_conditions(spec.perez, altitude, E0) with E0 from day_of_year or the Earth–sun
/// distance (perez.hpp). Validates the spec (throws InvalidArgument).
RelativeSkyModel relative_sky_model(const SkySpec& spec, HorizontalAngles sun, double earth_sun_distance_au = 1.0);

/// ∫_{z ≥ 0} (L/Lz) cos Z dω of a relative distribution (sr), by integrate_polar about the model sun
/// (spherical_integration.hpp), using the mirror symmetry about the sun's vertical; relative_tolerance
/// on its (pessimistic) error estimate (1e-7 → ~2e-10 actual).
double diffuse_to_zenith_ratio_sr(const RelativeSkyModel& model, double relative_tolerance = 1e-7);
/// ∫_{z ≥ 0, n·ω ≥ 0} (L/Lz) (n·ω) dω for any unit normal n (sr).
double relative_illuminance_sr(const RelativeSkyModel& model, const Vec3& unit_normal,
                               double relative_tolerance = 1e-9);

/// Unoccluded transfer with the horizon in it (DESIGN.md §4) for a plane of unit normal n:
/// sky_transfer[i] = (1/π) ∫ Y_i(ω) H(ω) max(n·ω, 0) dω (bands² values), computed by adaptive
/// integration of each basis function (~1e-12); returns the ground transfer
/// T_g = (1/π) ∫_{z<0} max(n·ω, 0) dω = (1 − n_z)/2. Then E = π (Σ L_i T_i + L_g T_g) + sun.
double horizon_clipped_cosine_transfer(int bands, const Vec3& unit_normal, std::span<double> sky_transfer);

/// Projection of the (smoothly extended, sky_models.hpp) sky luminance into SH: the quadrature and its
/// basis table are built once; a frame costs one evaluation of the sky per node and one matrix–vector
/// product. The ground is not in the projection: it enters through the transfer's T_g (DESIGN.md §4).
class SkyProjector {
 public:
  /// bands in [1, sh::kMaxBands]; n_theta × n_phi Gauss–Legendre × uniform nodes (0 = this class's
  /// default: n_theta = max(2·bands, 24), n_phi = 2·n_theta, which resolves the circumsolar region far
  /// better than the exactness minimum); window applied after projection.
  explicit SkyProjector(int bands, int n_theta = 0, int n_phi = 0, sh::Window window = sh::Window::None);
  int bands() const { return m_quadrature.bands(); }
  sh::Window window() const { return m_window; }
  const sh::Quadrature& quadrature() const { return m_quadrature; }
  std::size_t scratch_size() const { return static_cast<std::size_t>(m_quadrature.size()); }
  /// coefficients (≥ bands², cd/m²) of the extended sky luminance; scratch ≥ scratch_size() doubles.
  /// No allocation; thread-safe for distinct scratch buffers.
  void project(const Sky& sky, std::span<double> coefficients, std::span<double> scratch) const;
  /// Convenience form that allocates its scratch.
  void project(const Sky& sky, std::span<double> coefficients) const;

 private:
  sh::Quadrature m_quadrature;
  sh::Window m_window;
};

}  // namespace dl
