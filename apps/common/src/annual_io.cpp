#include "apps/annual_io.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "daylight/error.hpp"
#include "daylight/pipeline/annual.hpp"

namespace apps {

namespace {

constexpr std::size_t kHeaderAlign = 64;

bool ends_with_ci(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

// "HH:MM" → hours; false when malformed.
bool parse_clock(const std::string& t, double& h) {
  if (t.size() != 5 || t[2] != ':' || !std::isdigit(static_cast<unsigned char>(t[0])) ||
      !std::isdigit(static_cast<unsigned char>(t[1])) || !std::isdigit(static_cast<unsigned char>(t[3])) ||
      !std::isdigit(static_cast<unsigned char>(t[4])))
    return false;
  const int hh = (t[0] - '0') * 10 + (t[1] - '0'), mm = (t[3] - '0') * 10 + (t[4] - '0');
  if (hh > 24 || mm > 59 || (hh == 24 && mm != 0)) return false;
  h = hh + mm / 60.0;
  return true;
}

}  // namespace

OccupancySchedule occupancy_schedule(const std::string& spec, const WeatherData& weather) {
  OccupancySchedule s;
  const std::size_t n = weather.records.size();
  if (ends_with_ci(spec, ".csv")) {
    const CsvTable t = read_csv_file(spec);
    const std::size_t c = t.require_column("occupied", spec);
    if (t.rows.size() != n)
      throw dl::InvalidArgument(spec + ": " + std::to_string(t.rows.size()) + " schedule rows for " + std::to_string(n) +
                                " weather records (one row per record, in the weather file's order)");
    s.occupied.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::string& v = t.rows[k][c];
      if (v != "0" && v != "1")
        throw dl::InvalidArgument(spec + ":" + std::to_string(k + 2) + ": occupied = '" + v + "' is not 0 or 1");
      s.occupied[k] = v == "1" ? 1 : 0;
    }
    s.description = spec;
    return s;
  }
  const auto dash = spec.find('-');
  double from = 0.0, to = 0.0;
  if (dash == std::string::npos || !parse_clock(spec.substr(0, dash), from) || !parse_clock(spec.substr(dash + 1), to))
    throw dl::InvalidArgument("--occupancy = '" + spec + "' is not HH:MM-HH:MM (e.g. 08:00-18:00) or a .csv schedule file");
  if (!(to > from))
    throw dl::InvalidArgument("--occupancy = '" + spec + "': the end must be after the start (within one day, 00:00-24:00)");
  s.occupied.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& r = weather.records[k];
    s.occupied[k] = dl::occupied_by_clock(dl::Instant::from_jd_ut(r.jd_ut), r.time.utc_offset_min, from, to) ? 1 : 0;
  }
  s.description = spec + " local standard time, every day";
  return s;
}

void write_hourly_matrix(const std::filesystem::path& path, std::span<const float> values, std::size_t rows,
                         std::size_t columns, nlohmann::ordered_json header) {
  if (values.size() != rows * columns)
    throw dl::InvalidArgument("hourly matrix: " + std::to_string(values.size()) + " values for " + std::to_string(rows) +
                              " x " + std::to_string(columns));
  nlohmann::ordered_json h;
  h["format"] = "daylight hourly matrix";
  h["format_version"] = 1;
  h["header_bytes"] = 0;
  h["dtype"] = "<f4";
  h["order"] = "C";
  h["shape"] = {rows, columns};
  for (auto it = header.begin(); it != header.end(); ++it) h[it.key()] = it.value();
  std::string text;
  for (int pass = 0; pass < 3; ++pass) {  // header_bytes is part of the header: settle its width
    text = h.dump();
    const std::size_t total = (text.size() + 1 + kHeaderAlign - 1) / kHeaderAlign * kHeaderAlign;
    h["header_bytes"] = total;
  }
  text = h.dump();
  const std::size_t total = h["header_bytes"].get<std::size_t>();
  if (text.size() + 1 > total) throw std::logic_error("hourly matrix header does not fit its own size");
  text.append(total - 1 - text.size(), ' ');
  text.push_back('\n');
  write_file_atomically(path, [&](std::ostream& f) {
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    if constexpr (std::endian::native == std::endian::little) {
      f.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(float)));
    } else {
      std::vector<char> buf(values.size() * sizeof(float));
      for (std::size_t k = 0; k < values.size(); ++k) {
        char b[sizeof(float)];
        std::memcpy(b, &values[k], sizeof(float));
        for (std::size_t j = 0; j < sizeof(float); ++j) buf[k * sizeof(float) + j] = b[sizeof(float) - 1 - j];
      }
      f.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    }
  });
}

HourlyMatrixFile read_hourly_matrix(const std::filesystem::path& path) {
  const std::string raw = read_file(path);
  const auto nl = raw.find('\n');
  if (nl == std::string::npos) throw dl::InvalidArgument(path.string() + ": no header line");
  HourlyMatrixFile m;
  try {
    m.header = nlohmann::json::parse(raw.substr(0, nl));
  } catch (const std::exception& e) {
    throw dl::InvalidArgument(path.string() + ": header is not JSON (" + e.what() + ")");
  }
  if (m.header.value("dtype", "") != "<f4") throw dl::InvalidArgument(path.string() + ": dtype is not <f4");
  const std::size_t off = m.header.at("header_bytes").get<std::size_t>();
  m.rows = m.header.at("shape").at(0).get<std::size_t>();
  m.columns = m.header.at("shape").at(1).get<std::size_t>();
  if (off != nl + 1 || raw.size() != off + m.rows * m.columns * sizeof(float))
    throw dl::InvalidArgument(path.string() + ": " + std::to_string(raw.size()) + " bytes do not match the header's shape");
  m.values.resize(m.rows * m.columns);
  std::memcpy(m.values.data(), raw.data() + off, m.values.size() * sizeof(float));
  if constexpr (std::endian::native != std::endian::little)
    for (float& v : m.values) {
      char b[sizeof(float)];
      std::memcpy(b, &v, sizeof(float));
      std::reverse(b, b + sizeof(float));
      std::memcpy(&v, b, sizeof(float));
    }
  return m;
}

}  // namespace apps
