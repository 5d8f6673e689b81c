#pragma once
// The sky and sun options every program shares (`daylight sky`, `transfer`, `study`, `render`,
// `animate`), so that one spelling, one default and one valid range hold everywhere.
//
//   --sky NAME                 cie:N (N = 1…15), cie-overcast, cie-clear, cie-clear-turbid, intermediate,
//                              partly-overcast, uniform, perez, hdr:FILE.exr
//   --dni W_M2 --dhi W_M2 [--dew-point C]   the hour's irradiances for --sky perez (required there, refused
//                              for the other skies); level and sun from the Perez 1990 efficacies
//   --zenith-luminance CD_M2   | --zenith-model igawa --clear-sky-index K | krochmann | karayel --turbidity T
//                              | --diffuse-illuminance LX        (absolute level; default as gensky)
//   --sun-illuminance LX       direct normal illuminance E_vn instead of the Linke-turbidity model
//   --ground-reflectance R
//   --lat DEG --lon DEG [--elevation M] --time ISO8601 [--delta-t S] [--pressure HPA] [--temperature C]
//   [--algorithm spa|fast]     or   --sun-altitude DEG --sun-azimuth DEG
//
// HDR environment map as the sky (--sky hdr:FILE.exr; dl::SkyMap, daylight/sky_map.hpp, has the formulas):
//   --hdr-projection latlong|fisheye   latlong (default): equirectangular, exactly the map `daylight sky
//                              --exr` writes (x → azimuth, north at the left edge, y → altitude +90° at the
//                              top to −90°; the lower half is ignored: the ground is uniform, L_g = ρ_g·E_h/π).
//                              fisheye: the angular (equidistant, r ∝ θ) fisheye of a sky camera looking up,
//                              180° circle inscribed in a square image, east to the left of north.
//   --hdr-north-deg DEG        the image direction of north, [−360, 360], default 0: latlong, the image
//                              azimuth (360° × x/width from the left edge) where north is; fisheye, the angle
//                              of north from the image top, counter-clockwise (toward east, i.e. the left).
//   Pixel values: cd/m² — channel Y when the file has one (as daylight writes), else the luminance of linear
//   Rec. 709/sRGB primaries Y = 0.2126 R + 0.7152 G + 0.0722 B [ITU-R-BT709, item 3.3; IEC 61966-2-1].
//   Calibration (at most one; the whole map, sky and separated sun, scaled by one factor):
//     --diffuse-illuminance LX           so that the sky's unobstructed horizontal Dv = LX (sun excluded)
//     --hdr-horizontal-illuminance LX    so that the global horizontal Dv + E_vn·sin h = LX, [0, 2.5e5]
//     --zenith-luminance CD_M2           so that the zenith luminance = CD_M2
//   --sun-illuminance LX replaces the separated sun's E_vn (e.g. a camera-clipped sun). --zenith-model,
//   --clear-sky-index, --turbidity and the Perez options are refused with hdr:.
//   The sun: separated from the map (SkyMap: pixels above 50 × the 99.9 % solid-angle quantile). Its
//   direction: the sun options' when given (the map quantises the sun to its pixels; a warning when the
//   found sun is more than kHdrSunWarningDeg = 2° away), else the one the file's metadata records
//   (daylight.sun_altitude_deg/azimuth_deg) when within 2° of the found sun, else the found centroid.
//   A map with no sun region gives a sky without sun (unless --sun-illuminance and the sun options).
//   Size: at most 8192 pixels per side and 2^24 in all (5760 × 2880 lat-long, 4096 × 4096 fisheye).
//   Metadata used: daylight.quantity (refused unless luminance), daylight.projection (latitude-longitude
//   refuses --hdr-projection fisheye), the recorded sun angles. Bad files fail with one line naming them.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/image_io.hpp"

#include "daylight/location.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"
#include "daylight/time.hpp"

namespace apps {

struct SkyOptions {
  std::string sky = "cie-overcast";
  std::string zenith_model;  ///< empty = automatic (or user/diffuse when those values are given)
  std::optional<double> zenith_luminance_cd_m2;
  std::optional<double> clear_sky_index;
  std::optional<double> turbidity;
  std::optional<double> diffuse_illuminance_lx;
  std::optional<double> sun_illuminance_lx;
  double ground_reflectance = 0.2;
  std::optional<double> dni_W_m2;      ///< --dni, Perez only
  std::optional<double> dhi_W_m2;      ///< --dhi, Perez only
  std::optional<double> dew_point_c;   ///< --dew-point, Perez only (default dl::kPerezDefaultDewPointC)
  std::string hdr_projection;          ///< --hdr-projection, hdr: only (empty = latlong)
  std::optional<double> hdr_north_deg; ///< --hdr-north-deg, hdr: only
  std::optional<double> hdr_horizontal_illuminance_lx;  ///< --hdr-horizontal-illuminance, hdr: only

  /// Adds the options to `app`; `default_sky` is the --sky default shown in --help.
  void add_to(CLI::App& app, const std::string& default_sky = "cie-overcast");
  /// The validated sky specification; throws dl::InvalidArgument naming the option, value and range.
  /// For hdr:FILE it reads the file and builds the map (SkySpec::map; tens of ms for 1024 × 512).
  dl::SkySpec spec() const;
  /// The file of --sky hdr:FILE, empty for the analytic skies.
  std::string hdr_file() const;
};

/// Reads an HDR sky map (OpenEXR: Y, or R,G,B → Rec. 709 luminance) and builds the dl::SkyMap. Throws
/// dl::InvalidArgument naming the file (missing, not an EXR, no usable channels, bad pixels, …).
dl::SkyMapPtr load_sky_map(const std::string& path, dl::SkyMapProjection projection, double north_rad,
                           bool projection_given = false);

/// A found sun farther than this from the sun of the options (or the file's record) gives a warning.
inline constexpr double kHdrSunWarningDeg = 2.0;

/// Where the sun is: computed from a place and a time, or given as angles.
struct SunOptions {
  std::string latitude;   ///< decimal degrees or DMS
  std::string longitude;
  double elevation_m = 0.0;
  std::string time;       ///< ISO 8601 with Z or ±hh:mm
  std::optional<double> delta_t_s;
  double pressure_hpa = 1013.25;
  double temperature_c = 15.0;
  std::string algorithm = "spa";
  std::optional<double> sun_altitude_deg;
  std::optional<double> sun_azimuth_deg;

  /// Adds the location, atmosphere and algorithm options; with `with_time` also --time, and with
  /// `with_angles` --sun-altitude/--sun-azimuth.
  void add_to(CLI::App& app, bool with_time = true, bool with_angles = true);

  bool has_location() const { return !latitude.empty() || !longitude.empty(); }
  bool has_angles() const { return sun_altitude_deg || sun_azimuth_deg; }
  /// The location; throws if --lat/--lon are missing or invalid.
  dl::Location location() const;
  dl::Atmosphere atmosphere() const;
  dl::SunAlgorithm sun_algorithm() const;
  /// The instant of `text` (ISO 8601), ΔT from --delta-t or the model.
  dl::Instant instant(const std::string& text) const;
};

/// A resolved sun: the angles a Sky is built with, and (when computed) the full solar position.
struct ResolvedSun {
  dl::HorizontalAngles angles;  ///< apparent (refracted) altitude, azimuth
  double earth_sun_distance_au = 1.0;
  double angular_radius_rad = dl::Sky::kSunRadiusFromDistance;
  std::optional<dl::SolarPosition> position;  ///< set when computed from place and time
  std::optional<dl::Instant> instant;
  int utc_offset_min = 0;  ///< of the --time text, for printing local times
};

/// The sun of the options: angles when --sun-altitude/--sun-azimuth are given (then --lat/--lon/--time
/// must not be), else the solar position at --lat/--lon/--time. Throws dl::InvalidArgument otherwise.
ResolvedSun resolve_sun(const SunOptions& o);
/// The sun of a sky spec and the options. Analytic skies: resolve_sun(o). A tabulated (hdr:) spec: the
/// sun options are optional; the direction as the header comment says (spec.sun_direction_from_map is
/// set false and the direction returned), warnings on stderr. Throws dl::InvalidArgument.
/// The calibration (--hdr-horizontal-illuminance's E_vn·sin h) is redone for the sun returned.
ResolvedSun resolve_sky_sun(dl::SkySpec& spec, const SkyOptions& sky, const SunOptions& o);
/// For a program whose sun comes from its own times (study, animate): a warning when a tabulated spec's
/// found sun is more than kHdrSunWarningDeg from `sun`; sets spec.sun_direction_from_map false and
/// calibrates for `sun` (the first time's). No-op for the analytic skies.
void check_hdr_sun(dl::SkySpec& spec, const SkyOptions& sky, const dl::HorizontalAngles& sun, const std::string& what);
/// The calibration of a tabulated spec (header comment: one factor for map and sun) for a sun of
/// altitude h (sin h; only --hdr-horizontal-illuminance uses it). Throws dl::InvalidArgument.
void calibrate_hdr(dl::SkySpec& spec, const SkyOptions& sky, double sin_sun_altitude);
/// The solar position at `instant` for the options' place (for time series).
ResolvedSun resolve_sun_at(const SunOptions& o, const dl::Instant& instant, int utc_offset_min);

/// The metadata of an image lit by `sky` with `sun` (render, sky --exr): sun angles, sky model, zenith
/// luminance, quantity luminance, and the time and place of `o` when the sun was computed from them; the
/// caller adds the command line.
RenderMetadata sky_image_metadata(const dl::Sky& sky, const ResolvedSun& sun, const SunOptions& o);

/// Parses a duration: a number with a unit suffix s, min (or m), h, d — e.g. "15min", "1h", "0.5h" —
/// into seconds; range (0, 366 d]. Throws dl::InvalidArgument naming `what`.
double parse_duration_s(const std::string& text, const std::string& what = "--step");

/// Times of a study or animation: a comma-separated list of ISO 8601 times, or from/to/step inclusive
/// of both ends when the step divides the span. At most `max_count` instants.
std::vector<std::string> time_series(const std::string& from, const std::string& to, const std::string& step,
                                     std::size_t max_count = 100000);

}  // namespace apps
