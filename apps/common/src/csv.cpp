#include "apps/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "daylight/error.hpp"

namespace apps {

using dl::InvalidArgument;

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::require_column(std::string_view name, std::string_view source) const {
  if (auto c = column(name)) return *c;
  std::string present;
  for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
  throw InvalidArgument(std::string(source) + ": missing required column '" + std::string(name) +
                        "' (columns present: " + present + ")");
}

namespace {

// Reads one record; returns false at end of input. Sets `line` to the number of the record's last line.
bool read_record(std::istream& in, std::vector<std::string>& fields, std::size_t& line,
                 std::string_view source) {
  fields.clear();
  std::string field;
  bool in_quotes = false, any = false, was_quoted = false;
  int ch;
  while ((ch = in.get()) != EOF) {
    any = true;
    const char c = static_cast<char>(ch);
    if (in_quotes) {
      if (c == '"') {
        if (in.peek() == '"') { field += '"'; in.get(); }
        else in_quotes = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"' && field.empty() && !was_quoted) {
      in_quotes = was_quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
      was_quoted = false;
    } else if (c == '\n') {
      ++line;
      break;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (in_quotes)
    throw InvalidArgument(std::string(source) + ":" + std::to_string(line + 1) + ": unterminated quoted field");
  if (!any) return false;
  fields.push_back(std::move(field));
  return true;
}

bool blank(const std::vector<std::string>& f) { return f.size() == 1 && f[0].find_first_not_of(" \t") == std::string::npos; }

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

}  // namespace

CsvTable parse_csv(std::istream& in, std::string_view source) {
  CsvTable t;
  std::vector<std::string> fields;
  std::size_t line = 0;
  for (;;) {
    const std::size_t first_line = line + 1;
    if (!read_record(in, fields, line, source)) break;
    if (blank(fields)) continue;
    for (auto& f : fields) f = trim(std::move(f));
    if (t.header.empty()) {
      if (!fields.empty() && fields[0].rfind("\xEF\xBB\xBF", 0) == 0) fields[0].erase(0, 3);  // UTF-8 BOM
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size())
      throw InvalidArgument(std::string(source) + ":" + std::to_string(first_line) + ": " +
                            std::to_string(fields.size()) + " fields, the header has " +
                            std::to_string(t.header.size()));
    t.rows.push_back(std::move(fields));
    t.row_lines.push_back(first_line);
  }
  if (t.header.empty()) throw InvalidArgument(std::string(source) + ": empty CSV (no header row)");
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidArgument("cannot open '" + path + "' for reading");
  return parse_csv(f, path);
}

std::string csv_escape(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void write_csv_row(std::ostream& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out << ',';
    out << csv_escape(fields[i]);
  }
  out << '\n';
}

double parse_double(std::string_view text, std::string_view what) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && (*b == ' ' || *b == '\t')) ++b;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) --e;
  if (b < e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc{} || p != e || b == e || !std::isfinite(v))
    throw InvalidArgument(std::string(what) + " = '" + std::string(text) + "' is not a finite number");
  return v;
}

}  // namespace apps
