#pragma once
// Files of the annual run (`daylight annual`): the occupancy schedule it reads and the hourly matrix it
// writes.
//
// Occupancy: "HH:MM-HH:MM" — occupied when a weather record's instant, in the file's local standard time,
// falls in [from, to) of its day, every day (default 08:00-18:00: IES LM-83's 10 h × 365 = 3650 h; an EPW
// record at (N − 0.5) h counts for hours N = 9…18) — or a CSV file with a column `occupied` (0 or 1), one
// row per weather record in the file's order (other columns are ignored).
//
// Hourly matrix (illuminance.bin): one file, a JSON header line then the values. The first line is a JSON
// object (padded with spaces to a multiple of 64 bytes, ending in '\n') naming "header_bytes" (where the
// data starts), "dtype" ("<f4": little-endian float32), "order" ("C": row-major), "shape" ([hours,
// sensors]), "units" and what the rows and columns are; the data follow, hours × sensors values. NumPy:
//   raw = open("illuminance.bin", "rb").read(); h = json.loads(raw[:raw.index(b"\n")])
//   E = np.frombuffer(raw, dtype=h["dtype"], offset=h["header_bytes"]).reshape(h["shape"])

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/weather.hpp"

namespace apps {

struct OccupancySchedule {
  std::string description;             ///< "08:00-18:00 local standard time, every day" or the file
  std::vector<std::uint8_t> occupied;  ///< per weather record, 1 = occupied
};

/// The schedule of `spec` (a time range or a .csv path) for the weather's records. Throws dl::InvalidArgument
/// naming the option or the file, line, field and value.
OccupancySchedule occupancy_schedule(const std::string& spec, const WeatherData& weather);

/// Writes the matrix atomically: `header` (the caller's fields) gains format, header_bytes, dtype, order and
/// shape. values.size() == rows × columns.
void write_hourly_matrix(const std::filesystem::path& path, std::span<const float> values, std::size_t rows,
                         std::size_t columns, nlohmann::ordered_json header);

struct HourlyMatrixFile {
  nlohmann::json header;
  std::size_t rows = 0, columns = 0;
  std::vector<float> values;
};
/// Reads a file written by write_hourly_matrix (tests, tools). Throws dl::InvalidArgument on a malformed file.
HourlyMatrixFile read_hourly_matrix(const std::filesystem::path& path);

}  // namespace apps
