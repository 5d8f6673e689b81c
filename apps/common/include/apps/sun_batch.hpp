#pragma once
// The CSV batch mode of `daylight sun` (--input FILE): one output row per input row, its columns carried
// through and the sun's position, rise/noon/set and an error column appended; a bad row is reported in its
// error column (and counted), never skipped. Here rather than in cmd_sun.cpp so the fuzzer drives the
// same code. Also the small option helpers `daylight sun` shares with it.

#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "daylight/sun.hpp"

namespace apps {

/// printf "%.*f" of v, with −0 written as 0.
std::string fixed_decimals(double v, int decimals);
/// ΔT [s] from text ("" = the model: nullopt); in [−8000, 8000] s, else InvalidArgument naming `what`.
std::optional<double> parse_delta_t_s(const std::string& text, const std::string& what);
/// Pressure [0, 1200] hPa and temperature [−100, 100] °C, else InvalidArgument naming the option.
dl::Atmosphere make_atmosphere(double pressure_hpa, double temperature_c, const std::string& p_name,
                               const std::string& t_name);
/// ISO 8601 of a Julian day (UT) at an offset, "" without one.
std::string optional_iso8601(const std::optional<double>& jd, int offset_min);

struct SunBatchResult {
  std::size_t rows = 0;      ///< data rows read
  std::size_t failed = 0;    ///< rows with an error (their error column says why)
  std::string first_error;   ///< "source:line: ..." of the first failed row
};

/// Reads the batch CSV (columns utc, lat_deg, lon_deg, optional elev_m, delta_t_s, pressure_hpa,
/// temperature_c, utc_offset; others carried through) and writes the output CSV to `out`. Throws
/// dl::InvalidArgument for a bad file (no header, a missing column, a row of the wrong width).
SunBatchResult run_sun_batch(std::istream& in, const std::string& source, dl::SunAlgorithm algorithm, std::ostream& out);

}  // namespace apps
