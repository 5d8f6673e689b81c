// EPW and CSV weather input (see weather.hpp).

#include "apps/weather.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "daylight/error.hpp"

namespace apps {

using dl::InvalidArgument;

namespace {

constexpr std::size_t kEpwFields = 35;
constexpr int kEpwHeaderLines = 8;

// EPW missing-value codes [EnergyPlusWeather; Radiance loadEPW.c]: a value at or above the code is missing.
constexpr double kCodeDewPoint = 99.9;
constexpr double kCodeRadiation = 9999.0;
constexpr double kCodeIlluminance = 999900.0;
constexpr double kCodeZenithLuminance = 9999.0;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_commas(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = line.find(',', start);
    out.push_back(trim(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start)));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
  return out;
}

std::string at_line(std::string_view source, std::size_t line) {
  return std::string(source) + ":" + std::to_string(line);
}

[[noreturn]] void fail_field(std::string_view source, std::size_t line, std::string_view field, std::string_view value,
                             std::string_view problem) {
  throw InvalidArgument(at_line(source, line) + ": " + std::string(field) + " = '" + std::string(value) + "' " +
                        std::string(problem));
}

// A number, or nullopt for an empty field; anything else that is not a finite number is an error.
std::optional<double> number_or_empty(std::string_view source, std::size_t line, std::string_view field,
                                      const std::string& text) {
  if (text.empty()) return std::nullopt;
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (*b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc{} || p != e || b == e || !std::isfinite(v)) fail_field(source, line, field, text, "is not a number");
  return v;
}

int integer(std::string_view source, std::size_t line, std::string_view field, const std::string& text, int lo, int hi) {
  int v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc{} || p != e || b == e) fail_field(source, line, field, text, "is not an integer");
  if (v < lo || v > hi)
    fail_field(source, line, field, text, "is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

void require_range(std::string_view source, std::size_t line, std::string_view field, const std::string& text, double v,
                   double lo, double hi, std::string_view unit, std::string_view note = {}) {
  if (v >= lo && v <= hi) return;
  std::string problem = "is out of range [" + dl::format_value(lo) + ", " + dl::format_value(hi) + "] " +
                        std::string(unit);
  if (!note.empty()) problem += " (" + std::string(note) + ")";
  fail_field(source, line, field, text, problem);
}

int day_of_year(int year, int month, int day) {
  int n = day;
  for (int m = 1; m < month; ++m) n += dl::days_in_month(year, m);
  return n;
}

// Fields and their missing-value handling, in the order of WeatherMissing's bits.
struct MissingField {
  std::uint32_t bit;
  const char* name;
  const char* replacement;
};
constexpr std::array<MissingField, 8> kMissingFields{{
    {kMissingDewPoint, "field 8 (dew point temperature)", "the last valid dew point (11 degC if none)"},
    {kMissingGlobalIrradiance, "field 14 (global horizontal radiation)", "nothing (not used)"},
    {kMissingDirectIrradiance, "field 15 (direct normal radiation)", "0 W/m2 (no direct light that hour)"},
    {kMissingDiffuseIrradiance, "field 16 (diffuse horizontal radiation)", "0 W/m2 (no diffuse light that hour)"},
    {kMissingGlobalIlluminance, "field 17 (global horizontal illuminance)", "nothing (check only)"},
    {kMissingDirectIlluminance, "field 18 (direct normal illuminance)", "nothing (check only)"},
    {kMissingDiffuseIlluminance, "field 19 (diffuse horizontal illuminance)", "nothing (check only)"},
    {kMissingZenithLuminance, "field 20 (zenith luminance)", "nothing (check only)"},
}};

// Dew point persistence for missing values (weather.hpp), then the per-field summary.
void finish(WeatherData& d, const char* const* names = nullptr) {
  std::optional<double> last;
  std::vector<std::size_t> leading;
  for (std::size_t k = 0; k < d.records.size(); ++k) {
    WeatherRecord& r = d.records[k];
    if (r.missing & kMissingDewPoint) {
      if (last) r.dew_point_c = *last;
      else leading.push_back(k);
    } else {
      if (!last)
        for (std::size_t j : leading) d.records[j].dew_point_c = r.dew_point_c;
      last = r.dew_point_c;
    }
  }
  if (!last)
    for (std::size_t j : leading) d.records[j].dew_point_c = dl::kPerezDefaultDewPointC;
  for (std::size_t f = 0; f < kMissingFields.size(); ++f) {
    MissingSummary s;
    s.field = names != nullptr && names[f] != nullptr ? names[f] : kMissingFields[f].name;
    s.replacement = kMissingFields[f].replacement;
    for (const auto& r : d.records)
      if (r.missing & kMissingFields[f].bit) {
        if (s.count++ == 0) s.first_line = r.line;
      }
    if (s.count > 0) d.missing.push_back(std::move(s));
  }
}

bool starts_with_ci(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(s[i])) != std::toupper(static_cast<unsigned char>(prefix[i]))) return false;
  return true;
}

// "m/d" or "m/d/yyyy" with optional spaces (EPW DATA PERIODS).
std::pair<int, int> month_day(std::string_view source, std::size_t line, std::string_view field, const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) fail_field(source, line, field, text, "is not a month/day date");
  const std::string m = trim(std::string_view(text).substr(0, slash));
  std::string rest = text.substr(slash + 1);
  const auto slash2 = rest.find('/');
  const std::string d = trim(std::string_view(rest).substr(0, slash2));
  const int month = integer(source, line, field, m, 1, 12);
  const int day = integer(source, line, field, d, 1, month == 2 ? 29 : dl::days_in_month(2001, month));
  return {month, day};
}

// The calendar successor of (month, day): after Feb 28 both Feb 29 and Mar 1 are accepted.
bool follows(int pm, int pd, int m, int d) {
  if (pm == 2 && pd == 28) return (m == 2 && d == 29) || (m == 3 && d == 1);
  const int last = pm == 2 ? 29 : dl::days_in_month(2001, pm);
  if (pd < last) return m == pm && d == pd + 1;
  return pm == 12 ? (m == 1 && d == 1) : (m == pm + 1 && d == 1);
}

}  // namespace

dl::PerezInput WeatherRecord::perez_input() const {
  dl::PerezInput in;
  in.direct_normal_irradiance_W_m2 = direct_normal_irradiance_W_m2;
  in.diffuse_horizontal_irradiance_W_m2 = diffuse_horizontal_irradiance_W_m2;
  in.dew_point_c = dew_point_c;
  in.day_of_year = day_of_year;
  return in;
}

std::vector<std::string> WeatherData::warnings() const {
  std::vector<std::string> out;
  for (const auto& m : missing)
    out.push_back(source + ": " + std::to_string(m.count) + " missing value" + (m.count == 1 ? "" : "s") + " of " +
                  m.field + " (first at line " + std::to_string(m.first_line) + "), replaced by " + m.replacement);
  return out;
}

WeatherData parse_epw(std::istream& in, std::string_view source) {
  WeatherData d;
  d.source = std::string(source);
  d.format = "epw";
  static constexpr std::array<const char*, kEpwHeaderLines> kHeader{
      "LOCATION,", "DESIGN CONDITIONS,", "TYPICAL/EXTREME PERIODS,", "GROUND TEMPERATURES,",
      "HOLIDAYS/DAYLIGHT SAVINGS,", "COMMENTS 1,", "COMMENTS 2,", "DATA PERIODS,"};
  std::string text;
  std::size_t line = 0;
  std::pair<int, int> first_date{1, 1}, last_date{12, 31};
  for (int h = 0; h < kEpwHeaderLines; ++h) {
    if (!std::getline(in, text))
      throw InvalidArgument(at_line(source, line) + ": the file ends inside the 8-line EPW header (line " +
                            std::to_string(h + 1) + " '" + std::string(kHeader[static_cast<std::size_t>(h)]) +
                            "' missing)");
    ++line;
    if (h == 0 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // UTF-8 BOM
    if (!starts_with_ci(text, kHeader[static_cast<std::size_t>(h)]))
      throw InvalidArgument(at_line(source, line) + ": EPW header line " + std::to_string(h + 1) + " must start with '" +
                            kHeader[static_cast<std::size_t>(h)] + "' (found '" + trim(text.substr(0, 40)) + "')");
    const auto f = split_commas(text);
    if (h == 0) {
      if (f.size() < 10)
        throw InvalidArgument(at_line(source, line) + ": LOCATION has " + std::to_string(f.size()) +
                              " fields, it needs 10 (city, state, country, source, WMO, latitude, longitude, "
                              "time zone, elevation)");
      WeatherLocation loc;
      loc.city = f[1]; loc.state = f[2]; loc.country = f[3]; loc.source = f[4]; loc.wmo = f[5];
      const auto num = [&](std::size_t i, const char* name, double lo, double hi, const char* unit) {
        const auto v = number_or_empty(source, line, name, f[i]);
        if (!v) fail_field(source, line, name, f[i], "is empty");
        require_range(source, line, name, f[i], *v, lo, hi, unit);
        return *v;
      };
      loc.latitude_deg = num(6, "LOCATION latitude", -90.0, 90.0, "deg");
      loc.longitude_deg = num(7, "LOCATION longitude", -180.0, 180.0, "deg");
      loc.time_zone_h = num(8, "LOCATION time zone", -12.0, 14.0, "h");
      loc.elevation_m = num(9, "LOCATION elevation", -1000.0, 9999.9, "m");
      d.utc_offset_min = static_cast<int>(std::lround(loc.time_zone_h * 60.0));
      d.location = loc;
    } else if (h == 4) {
      d.leap_year_observed = f.size() > 1 && starts_with_ci(f[1], "yes");
    } else if (h == 7) {
      if (f.size() < 7)
        throw InvalidArgument(at_line(source, line) + ": DATA PERIODS has " + std::to_string(f.size()) +
                              " fields, it needs 7 (count, records per hour, name, start weekday, start, end)");
      integer(source, line, "DATA PERIODS number of periods", f[1], 1, 1);
      if (f[2] != "1")
        fail_field(source, line, "DATA PERIODS records per hour", f[2],
                   "is not supported: only hourly EPW files (1 record per hour)");
      first_date = month_day(source, line, "DATA PERIODS start date", f[5]);
      last_date = month_day(source, line, "DATA PERIODS end date", f[6]);
    }
  }

  int pm = 0, pd = 0, ph = 0;
  while (std::getline(in, text)) {
    ++line;
    if (trim(text).empty()) continue;  // trailing blank lines
    const auto f = split_commas(text);
    if (f.size() != kEpwFields)
      throw InvalidArgument(at_line(source, line) + ": " + std::to_string(f.size()) +
                            " fields, an EPW data record has 35");
    WeatherRecord r;
    r.line = line;
    const int year = integer(source, line, "field 1 (year)", f[0], 1, 9999);
    const int month = integer(source, line, "field 2 (month)", f[1], 1, 12);
    const int day = integer(source, line, "field 3 (day)", f[2], 1, 31);
    if (day > dl::days_in_month(year, month))
      fail_field(source, line, "field 3 (day)", f[2],
                 "is not a day of " + std::to_string(year) + "-" + (month < 10 ? "0" : "") + std::to_string(month) +
                     " (1…" + std::to_string(dl::days_in_month(year, month)) + ")");
    const int hour = integer(source, line, "field 4 (hour)", f[3], 1, 24);
    integer(source, line, "field 5 (minute)", f[4], 0, 60);  // 0 (TMY3) or 60 (TMY2/IWEC): ignored for hourly files
    // Sequence: hour by hour from the DATA PERIODS start.
    const bool first = d.records.empty();
    const bool ok = first ? (month == first_date.first && day == first_date.second && hour == 1)
                          : (month == pm && day == pd) ? hour == ph + 1 : (ph == 24 && hour == 1 && follows(pm, pd, month, day));
    if (!ok) {
      const std::string expected =
          first ? "the DATA PERIODS start " + std::to_string(first_date.first) + "/" + std::to_string(first_date.second) +
                      " hour 1"
                : "the hour after " + std::to_string(pm) + "/" + std::to_string(pd) + " hour " + std::to_string(ph);
      throw InvalidArgument(at_line(source, line) + ": record for " + std::to_string(month) + "/" + std::to_string(day) +
                            " hour " + std::to_string(hour) + " is out of sequence (expected " + expected + ")");
    }
    pm = month; pd = day; ph = hour;
    if (month == 2 && day == 29) d.has_february_29 = true;
    r.epw_hour = hour;
    // The middle of hour N: (N − 0.5) h local standard time.
    r.time = dl::CivilTime{year, month, day, hour - 1, 30, 0.0, d.utc_offset_min};
    r.jd_ut = dl::julian_day_ut(r.time);
    r.time_iso8601 = dl::format_iso8601(r.time, 0);
    r.day_of_year = day_of_year(year, month, day);

    const auto value = [&](std::size_t field, const char* name) { return number_or_empty(source, line, name, f[field - 1]); };
    // Field 8: dew point.
    if (const auto v = value(8, "field 8 (dew point temperature)"); v && *v < kCodeDewPoint) {
      require_range(source, line, "field 8 (dew point temperature)", f[7], *v, dl::kPerezMinDewPointC,
                    dl::kPerezMaxDewPointC, "degC", "99.9 = missing");
      r.dew_point_c = *v;
    } else {
      r.missing |= kMissingDewPoint;
    }
    // Fields 14–16: radiation, Wh/m² over the hour = mean W/m².
    const auto radiation = [&](std::size_t field, const char* name, std::uint32_t bit) -> std::optional<double> {
      const auto v = value(field, name);
      if (!v || *v >= kCodeRadiation) {
        r.missing |= bit;
        return std::nullopt;
      }
      require_range(source, line, name, f[field - 1], *v, 0.0, dl::kPerezMaxIrradiance_W_m2, "Wh/m2", "9999 = missing");
      return v;
    };
    r.global_horizontal_irradiance_W_m2 = radiation(14, "field 14 (global horizontal radiation)", kMissingGlobalIrradiance);
    r.direct_normal_irradiance_W_m2 = radiation(15, "field 15 (direct normal radiation)", kMissingDirectIrradiance).value_or(0.0);
    r.diffuse_horizontal_irradiance_W_m2 =
        radiation(16, "field 16 (diffuse horizontal radiation)", kMissingDiffuseIrradiance).value_or(0.0);
    // Fields 17–20: illuminances and zenith luminance, checks only.
    // Illuminance: ≥ 999900 is missing. Zenith luminance: exactly 9999 is missing — TMY3 files hold real
    // values above it (Chicago: 661 hours, up to 28050 cd/m²), which Radiance loadEPW.c (≥ 9999) drops.
    const auto photometric = [&](std::size_t field, const char* name, bool exact_code, double code, const char* unit,
                                 std::uint32_t bit) -> std::optional<double> {
      const auto v = value(field, name);
      if (!v || (exact_code ? *v == code : *v >= code)) {
        r.missing |= bit;
        return std::nullopt;
      }
      require_range(source, line, name, f[field - 1], *v, 0.0, kCodeIlluminance, unit,
                    exact_code ? "9999 = missing" : "999900 = missing");
      return v;
    };
    r.global_horizontal_illuminance_lx =
        photometric(17, "field 17 (global horizontal illuminance)", false, kCodeIlluminance, "lx", kMissingGlobalIlluminance);
    r.direct_normal_illuminance_lx =
        photometric(18, "field 18 (direct normal illuminance)", false, kCodeIlluminance, "lx", kMissingDirectIlluminance);
    r.diffuse_horizontal_illuminance_lx =
        photometric(19, "field 19 (diffuse horizontal illuminance)", false, kCodeIlluminance, "lx", kMissingDiffuseIlluminance);
    r.zenith_luminance_cd_m2 =
        photometric(20, "field 20 (zenith luminance)", true, kCodeZenithLuminance, "cd/m2", kMissingZenithLuminance);
    d.records.push_back(std::move(r));
  }
  if (d.records.empty()) throw InvalidArgument(at_line(source, line) + ": no data records after the EPW header");
  if (pm != last_date.first || pd != last_date.second || ph != 24)
    throw InvalidArgument(at_line(source, line) + ": the records end at " + std::to_string(pm) + "/" + std::to_string(pd) +
                          " hour " + std::to_string(ph) + ", DATA PERIODS says they end at " +
                          std::to_string(last_date.first) + "/" + std::to_string(last_date.second) + " hour 24 (" +
                          std::to_string(d.records.size()) + " records read)");
  finish(d);
  return d;
}

WeatherData read_epw(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidArgument("cannot open weather file '" + path + "' for reading");
  return parse_epw(f, path);
}

WeatherData parse_weather_csv(std::istream& in, std::string_view source) {
  WeatherData d;
  d.source = std::string(source);
  d.format = "csv";
  std::string text;
  std::size_t line = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, text)) {
    ++line;
    if (line == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
    if (!trim(text).empty() && trim(text)[0] != '#') header = split_commas(text);
  }
  if (header.empty()) throw InvalidArgument(std::string(source) + ": empty weather CSV (no header row)");
  const auto column = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return std::nullopt;
  };
  const auto need = [&](std::string_view name) {
    if (const auto c = column(name)) return *c;
    std::string present;
    for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
    throw InvalidArgument(at_line(source, line) + ": missing required column '" + std::string(name) +
                          "' (columns present: " + present + "; needed: time, dni_w_m2, dhi_w_m2[, dew_point_c])");
  };
  const std::size_t ct = need("time"), cb = need("dni_w_m2"), cd = need("dhi_w_m2");
  const auto cdp = column("dew_point_c");
  const std::string dew_name = cdp ? "column 'dew_point_c'" : "column 'dew_point_c' (absent)";
  while (std::getline(in, text)) {
    ++line;
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    const auto f = split_commas(text);
    if (f.size() != header.size())
      throw InvalidArgument(at_line(source, line) + ": " + std::to_string(f.size()) + " fields, the header has " +
                            std::to_string(header.size()));
    WeatherRecord r;
    r.line = line;
    try {
      r.time = dl::parse_iso8601(f[ct], std::nullopt, "column 'time'");
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(at_line(source, line) + ": " + e.what());
    }
    r.jd_ut = dl::julian_day_ut(r.time);
    if (!d.records.empty() && !(r.jd_ut > d.records.back().jd_ut))
      fail_field(source, line, "column 'time'", f[ct], "is not after the previous row's time (times must increase)");
    if (d.records.empty()) d.utc_offset_min = r.time.utc_offset_min;
    r.time_iso8601 = dl::format_iso8601(r.time, 0);
    r.day_of_year = day_of_year(r.time.year, r.time.month, r.time.day);
    const auto irradiance = [&](std::size_t c, const char* name) {
      const auto v = number_or_empty(source, line, name, f[c]);
      if (!v) fail_field(source, line, name, f[c], "is empty (a value in [0, 1500] W/m2 is required)");
      require_range(source, line, name, f[c], *v, 0.0, dl::kPerezMaxIrradiance_W_m2, "W/m2");
      return *v;
    };
    r.direct_normal_irradiance_W_m2 = irradiance(cb, "column 'dni_w_m2'");
    r.diffuse_horizontal_irradiance_W_m2 = irradiance(cd, "column 'dhi_w_m2'");
    std::optional<double> dew;
    if (cdp) {
      dew = number_or_empty(source, line, "column 'dew_point_c'", f[*cdp]);
      if (dew)
        require_range(source, line, "column 'dew_point_c'", f[*cdp], *dew, dl::kPerezMinDewPointC,
                      dl::kPerezMaxDewPointC, "degC");
    }
    if (dew) r.dew_point_c = *dew;
    else r.missing |= kMissingDewPoint;
    // The check-only fields do not exist in this format: not "missing".
    d.records.push_back(std::move(r));
  }
  if (d.records.empty()) throw InvalidArgument(at_line(source, line) + ": no data rows after the header");
  const char* names[8] = {dew_name.c_str(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  finish(d, names);
  return d;
}

WeatherData read_weather_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidArgument("cannot open weather file '" + path + "' for reading");
  return parse_weather_csv(f, path);
}

WeatherData read_weather(const std::string& path) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string{};
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".epw") return read_epw(path);
  if (ext == ".csv") return read_weather_csv(path);
  throw InvalidArgument("weather file '" + path + "': unknown format (the name must end in .epw or .csv)");
}

}  // namespace apps
