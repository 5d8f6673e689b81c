#pragma once
// A tabulated sky: an HDR environment map of luminance (cd/m²) as a sky (SkyModelKind::Tabulated), with
// the sun separated from it into the direct-sun term (DESIGN.md §4: the sun is not in the SH). The
// library reads no files: the programs read the image (apps::read_exr) and hand over a float luminance
// grid with its projection (SkyMapImage). Units: luminance cd/m², illuminance lx, angles rad, ENU frame,
// azimuth A clockwise from north (conventions.hpp).
//
// Projections (pixel (x, y), row 0 at the top, pixel centres at x + ½, y + ½; N = north_rad):
//  - LatLong (equirectangular; exactly the map `daylight sky --exr` writes with N = 0): column → image
//    angle φ = 2π (x + ½)/w, azimuth A = φ − N (A grows to the right, north at φ = N); row → altitude
//    h = π/2 − π (y + ½)/height. Exact pixel solid angle Δφ·(sin h_top − sin h_bottom), Δφ = 2π/w: the
//    zenith and nadir rows are small (sin-weighted), never singular. Rows whose centre lies below the
//    horizon are ignored (below the horizon the project's ground is uniform, L_g = ρ_g·E_h/π, DESIGN.md §4).
//  - Fisheye: the angular (equidistant) fisheye of a sky camera looking up, 180° field of view, the circle
//    inscribed in a square image (w = height, radius R = w/2, centre (w/2, w/2)): with (dx, dy) =
//    ((x + ½ − w/2)/R, (y + ½ − w/2)/R), ρ = √(dx² + dy²) ≤ 1, the zenith angle is θ = ρ·π/2 [the
//    equidistant projection r = f·θ, KannalaBrandt2006, eq. 3] and the image angle
//    ψ = atan2(−dx, −dy) (from the image top, counter-clockwise: a camera looking up sees east to the left
//    of north), A = ψ − N. Pixel solid angle: dω = sin θ dθ dψ = (π/2)·sin(πρ/2)/ρ · dA/R², integrated
//    over the pixel by 4×4 Gauss–Legendre points (16×16 midpoints, clipped at ρ = 1, for pixels on the
//    rim); the integrand is smooth at the centre (→ π²/4 as ρ → 0). Pixels whose centre lies outside the
//    circle are not sky; they are filled from their neighbours (two dilation passes) only so that the
//    interpolation stays defined up to the rim.
//
// Evaluation: bilinear in the pixel centres of the (sun-free) map. LatLong: periodic in x; between the
// top row's centres and the zenith, linear toward the pole value = mean of the top row (so the map is
// continuous at the zenith, where the azimuth is undefined); between the lowest sky row's centres and the
// horizon, constant. Below the horizon (only for SH projection, as the analytic skies) the mirror
// extension L(x, y, −z) = L(x, y, z), continuous at the horizon.
//
// Sun separation (one documented rule): P = the solid-angle-weighted kSunPercentile (99.9 %) quantile of
// the sky pixels' luminance (the luminance exceeded on 0.1 % of the hemisphere, a cap of ~2.6° radius,
// independent of the resolution); the sun region is the 8-connected set of sky pixels with
// L > kSunThresholdFactor (50) · P around the brightest pixel (wrapping in azimuth). A CIE clear sky's
// circumsolar peak is ~1.1–1.5 × P, the sun's disc (1.6e9 cd/m² for E_vn = 1e5 lx) ≥ 1e3 × P: a map whose
// brightest pixel is ≤ 50 P has no sun (has_sun() false). The region is replaced by the harmonic fill of
// its surroundings (Gauss–Seidel on the 4-neighbour Laplacian, boundary = the pixels around it), and its
// excess becomes the sun: E_vn = Σ (L_i − F_i)·ω_i (the exact pixel solid angles ω_i; the fill F stays in
// the sky, so energy is conserved), direction = the (L − F)·ω-weighted centroid of the pixel directions,
// its solid angle Σ ω_i recorded. A sun clipped by the camera (a few × P) cannot be recovered: give
// its E_vn (SkySpec::sun_normal_illuminance_lx) instead.
//
// Cost (tests/bench/sky_bench.cpp, shared 2-core machine, CPU time): building from a 1024×512 lat-long map
// 75 ms (pixel directions and solid angles, the quantile's sort of the sky pixels, Dv from the row means);
// a Sky of it 7 µs; an SH projection at 5 bands 62 µs; illuminance_lx 46 ms (2 M interpolant evaluations;
// ~0.2 s for a 768² fisheye, whose Dv is integrated the same way). Luminance evaluation: two atan2 and
// a bilinear lookup.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daylight/conventions.hpp"

namespace dl {

enum class SkyMapProjection { LatLong, Fisheye };

/// "latlong", "fisheye".
std::string to_string(SkyMapProjection p);
/// Parses "latlong" or "fisheye"; throws InvalidArgument naming `what` and the value otherwise.
SkyMapProjection parse_sky_map_projection(std::string_view text, std::string_view what = "projection");

/// What the programs hand over: a luminance grid and its projection.
struct SkyMapImage {
  int width = 0, height = 0;            ///< pixels; LatLong: width ≥ 8, height ≥ 4; Fisheye: width = height ≥ 8
  std::vector<float> luminance_cd_m2;   ///< width × height values, row-major, row 0 at the top; finite, ≥ 0
  SkyMapProjection projection = SkyMapProjection::LatLong;
  double north_rad = 0.0;               ///< image angle of north (see the header comment), [−2π, 2π]
  std::string name = "sky map";         ///< for error messages (the file name)
  /// The sun's exact direction when the image's producer recorded it (`daylight sky --exr` metadata);
  /// kept for the caller (SkyMap::recorded_sun), not used by the separation.
  std::optional<HorizontalAngles> recorded_sun;
};

/// The sun separated from a map.
struct SkyMapSun {
  bool found = false;
  Vec3 direction{0.0, 0.0, 1.0};        ///< unit ENU vector, the weighted centroid
  HorizontalAngles angles{kHalfPi, 0.0};
  double normal_illuminance_lx = 0.0;   ///< E_vn = Σ (L − F) ω over the region [lx]
  double solid_angle_sr = 0.0;          ///< of the removed region
  int pixels = 0;                       ///< in the region
  double quantile_cd_m2 = 0.0;          ///< P (the kSunPercentile quantile)
  double threshold_cd_m2 = 0.0;         ///< kSunThresholdFactor · P
  double peak_cd_m2 = 0.0;              ///< the brightest sky pixel
};

class SkyMap {
 public:
  static constexpr double kSunPercentile = 0.999;
  static constexpr double kSunThresholdFactor = 50.0;

  /// Validates the image (sizes, finite and non-negative pixels, a non-black sky with a positive zenith),
  /// separates the sun and tabulates the rest. Throws InvalidArgument naming image.name and the value.
  explicit SkyMap(SkyMapImage image);

  /// The sun-free map at a unit direction: the map above the horizon, its mirror below (header comment).
  double luminance_cd_m2(const Vec3& unit_dir) const;
  /// The map at the zenith (the pole value) [cd/m²], > 0.
  double zenith_luminance_cd_m2() const { return m_zenith_cd_m2; }
  /// Dv = ∫_{z≥0} L cos Z dω of the sun-free map [lx] (integral of the interpolant, header comment).
  double horizontal_illuminance_lx() const { return m_Dv_lx; }
  /// ∫_{z≥0} L max(n·ω, 0) dω of the sun-free map for a unit normal n [lx] (quadrature on the map's grid,
  /// tens of ms, see Cost; Dv itself for n = zenith).
  double illuminance_lx(const Vec3& unit_normal) const;
  const SkyMapSun& sun() const { return m_sun; }

  int width() const { return m_width; }
  int height() const { return m_height; }
  SkyMapProjection projection() const { return m_projection; }
  double north_rad() const { return m_north_rad; }
  const std::string& name() const { return m_name; }
  const std::optional<HorizontalAngles>& recorded_sun() const { return m_recorded_sun; }
  /// Σ of the sky pixels' exact solid angles [sr]: 2π up to the pixels that straddle the horizon / rim.
  double sky_solid_angle_sr() const { return m_sky_solid_angle_sr; }

 private:
  double lookup(double fx, double fy) const;           // bilinear in pixel-centre coordinates
  double evaluate_upper(const Vec3& u) const;          // u.z ≥ 0
  template <class Weight> double integrate(const Weight& w) const;

  int m_width = 0, m_height = 0;
  SkyMapProjection m_projection = SkyMapProjection::LatLong;
  double m_north_rad = 0.0;
  std::string m_name;
  std::optional<HorizontalAngles> m_recorded_sun;
  std::vector<double> m_L;  // sun-free (and, fisheye, padded) luminance, row-major
  int m_last_sky_row = 0;   // LatLong: the lowest row whose centre is at or above the horizon
  double m_pole_cd_m2 = 0.0;
  double m_zenith_cd_m2 = 0.0;
  double m_Dv_lx = 0.0;
  double m_sky_solid_angle_sr = 0.0;
  SkyMapSun m_sun;
};

/// Shared, immutable: a SkySpec holds one (SkySpec::map) and every Sky built from it shares it.
using SkyMapPtr = std::shared_ptr<const SkyMap>;

}  // namespace dl
