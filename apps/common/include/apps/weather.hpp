#pragma once
// Hourly weather input for climate-based daylight: EnergyPlus EPW files and a plain CSV
// [EnergyPlusWeather; references/perez.md; format facts in references/weather/README.md].
//
// EPW  8 header lines (LOCATION gives latitude +N, longitude +E, time zone in hours from UTC +E,
//      elevation m), then records of 35 comma-separated fields. Used: 1–5 year, month, day, hour, minute;
//      8 dew point °C; 14–16 global horizontal, direct normal, diffuse horizontal radiation (Wh/m² over the
//      hour = mean W/m²); 17–19 global horizontal, direct normal, diffuse horizontal illuminance lx; 20
//      zenith luminance cd/m². Hour N covers (N−1):00–N:00 local STANDARD time (no daylight saving in EPW
//      files); the record's instant is the middle of its hour, (N − 0.5) h, as Radiance loadEPW.c and
//      epw2wea place the sun. The calendar date is the record's own (TMY files mix years by month); a
//      Feb 29 record must be a leap-year date. Only hourly files with one data period (records per hour =
//      1): the records must run hour by hour from the period's first day to its last (8760 records, or
//      8784 with Feb 29).
// CSV  a header row with `time` (ISO 8601 with a UTC offset: the instant the values stand for, e.g. the
//      middle of an hourly mean), `dni_w_m2`, `dhi_w_m2` and optionally `dew_point_c`; one row per time,
//      times increasing. Other columns are ignored.
//
// Missing values (EPW codes: dew point ≥ 99.9, radiation ≥ 9999, illuminance ≥ 999900, zenith luminance
// = 9999 exactly — TMY3 files hold real zenith luminances above 9999, which Radiance's ≥ 9999 would drop —
// or an empty field; CSV: an empty dew point) are counted per field, flagged on the record and
// replaced so that every record stays usable, never silently:
//   - direct normal / diffuse horizontal irradiance → 0 W/m² (the hour contributes no daylight; an annual
//     run should exclude or report flagged hours);
//   - dew point → the last valid dew point before it (the first valid one for a leading gap; 11 °C,
//     dl::kPerezDefaultDewPointC, if the file has none);
//   - the check-only fields (global irradiance, the illuminances, zenith luminance) → empty (nullopt).
// WeatherData::warnings() gives one line per field with missing values (count, first line, replacement).
//
// Malformed input (wrong field count, non-numeric or out-of-range value, a record out of sequence, bad
// header) throws dl::InvalidArgument with one line naming the file, the line, the field and the value,
// and the valid range where there is one.

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daylight/location.hpp"
#include "daylight/perez.hpp"
#include "daylight/time.hpp"

namespace apps {

/// The EPW LOCATION line.
struct WeatherLocation {
  std::string city, state, country, source, wmo;
  double latitude_deg = 0.0;   ///< [−90, 90], north-positive
  double longitude_deg = 0.0;  ///< [−180, 180], east-positive
  double time_zone_h = 0.0;    ///< hours from UTC, east-positive, [−12, 14]
  double elevation_m = 0.0;    ///< [−1000, 9999.9] m (Radiance loadEPW.c's range)
  dl::Location location() const { return {latitude_deg, longitude_deg, elevation_m}; }
};

/// Bits of WeatherRecord::missing: which fields were missing (and replaced, see the header comment).
enum WeatherMissing : std::uint32_t {
  kMissingDewPoint = 1u << 0,
  kMissingGlobalIrradiance = 1u << 1,
  kMissingDirectIrradiance = 1u << 2,
  kMissingDiffuseIrradiance = 1u << 3,
  kMissingGlobalIlluminance = 1u << 4,
  kMissingDirectIlluminance = 1u << 5,
  kMissingDiffuseIlluminance = 1u << 6,
  kMissingZenithLuminance = 1u << 7,
};

struct WeatherRecord {
  std::size_t line = 0;       ///< line of the file (1-based)
  dl::CivilTime time;         ///< the record's instant in local standard time (EPW: mid-hour)
  std::string time_iso8601;   ///< the same, ISO 8601 with its UTC offset (e.g. 1986-01-01T11:30:00-06:00)
  double jd_ut = 0.0;         ///< Julian Day (UT) of the instant
  int day_of_year = 1;        ///< 1…366, of the instant's local date in its own year
  int epw_hour = 0;           ///< EPW hour field 1…24 (hour-ending); 0 for CSV input
  double direct_normal_irradiance_W_m2 = 0.0;       ///< I_b (EPW field 15)
  double diffuse_horizontal_irradiance_W_m2 = 0.0;  ///< I_d (EPW field 16)
  double dew_point_c = dl::kPerezDefaultDewPointC;  ///< T_d (EPW field 8)
  std::optional<double> global_horizontal_irradiance_W_m2;  ///< EPW field 14
  std::optional<double> global_horizontal_illuminance_lx;   ///< EPW field 17
  std::optional<double> direct_normal_illuminance_lx;       ///< EPW field 18
  std::optional<double> diffuse_horizontal_illuminance_lx;  ///< EPW field 19
  std::optional<double> zenith_luminance_cd_m2;             ///< EPW field 20
  std::uint32_t missing = 0;  ///< WeatherMissing bits
  /// The Perez sky input of this hour (irradiances, dew point, day of year for Spencer's E0).
  dl::PerezInput perez_input() const;
};

/// Missing values of one field over a file.
struct MissingSummary {
  std::string field;        ///< e.g. "field 15 (direct normal radiation)"
  std::size_t count = 0;
  std::size_t first_line = 0;
  std::string replacement;  ///< what the reader put in their place
};

struct WeatherData {
  std::string source;                       ///< the file name as given
  std::string format;                       ///< "epw" or "csv"
  std::optional<WeatherLocation> location;  ///< EPW only
  int utc_offset_min = 0;                   ///< EPW: the time zone; CSV: the first record's offset
  bool leap_year_observed = false;          ///< EPW header line 5 says "Yes"
  bool has_february_29 = false;             ///< some record is dated Feb 29 (8784-record years)
  std::vector<WeatherRecord> records;
  std::vector<MissingSummary> missing;      ///< one entry per field with missing values, in field order
  /// One line per field with missing values: "<file>: <n> missing values of <field> (first at line <l>),
  /// replaced by <replacement>". Empty when nothing was missing.
  std::vector<std::string> warnings() const;
};

/// Reads an EPW file (see the header comment). Throws dl::InvalidArgument for a file that cannot be
/// opened or is malformed.
WeatherData read_epw(const std::string& path);
/// Parses EPW text; `source` names it in messages.
WeatherData parse_epw(std::istream& in, std::string_view source);

/// Reads the plain CSV weather format (see the header comment). Throws dl::InvalidArgument.
WeatherData read_weather_csv(const std::string& path);
WeatherData parse_weather_csv(std::istream& in, std::string_view source);

/// read_epw for a name ending in .epw (any case), read_weather_csv for .csv; throws otherwise.
WeatherData read_weather(const std::string& path);

}  // namespace apps
