#include "apps/materials.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "daylight/error.hpp"

namespace apps {

std::string to_string(MaterialKind kind) {
  switch (kind) {
    case MaterialKind::Opaque: return "opaque";
    case MaterialKind::Glass: return "glass";
    case MaterialKind::Translucent: return "translucent";
  }
  return "?";
}

std::optional<MaterialKind> parse_material_kind(std::string_view text) {
  if (text == "opaque") return MaterialKind::Opaque;
  if (text == "glass") return MaterialKind::Glass;
  if (text == "translucent") return MaterialKind::Translucent;
  return std::nullopt;
}

std::string to_string(ValueSource::Origin origin) {
  switch (origin) {
    case ValueSource::Origin::Default: return "default";
    case ValueSource::Origin::FormatDefault: return "format-default";
    case ValueSource::Origin::File: return "file";
    case ValueSource::Origin::Table: return "table";
  }
  return "?";
}

namespace {

constexpr double kIorMin = 1.0, kIorMax = 5.0;

// Names come from files in any encoding (Windows-1252 exports are common); JSON must be UTF-8: every
// byte that is not part of a well-formed UTF-8 sequence becomes U+FFFD.
std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    if (ok && n > 1) {  // no overlong forms, surrogates or code points above U+10FFFF
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(n == 2 && c < 0xC2) && !(n == 3 && c == 0xE0 && c1 < 0xA0) && !(n == 3 && c == 0xED && c1 >= 0xA0) &&
           !(n == 4 && c == 0xF0 && c1 < 0x90) && !(n == 4 && (c > 0xF4 || (c == 0xF4 && c1 >= 0x90)));
    }
    if (ok) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

// "file:line: field = 'text' ..." messages of the table.
[[noreturn]] void bad_cell(const std::string& where, const std::string& field, const std::string& text,
                           const std::string& why) {
  throw dl::InvalidArgument(where + ": " + field + " = '" + text + "' " + why);
}

double table_number(const std::string& where, const std::string& field, const std::string& text, double lo,
                    double hi) {
  double v = 0.0;
  try {
    v = parse_double(text, field);
  } catch (const dl::InvalidArgument&) {
    bad_cell(where, field, text, "is not a finite number (valid: [" + dl::format_value(lo) + ", " + dl::format_value(hi) + "])");
  }
  if (!(v >= lo && v <= hi))
    bad_cell(where, field, text, "is out of range [" + dl::format_value(lo) + ", " + dl::format_value(hi) + "]");
  return v;
}

}  // namespace

MaterialTable parse_material_table(std::string_view text, const std::string& source) {
  std::istringstream in{std::string(text)};
  const CsvTable csv = parse_csv(in, source);
  static const std::vector<std::string> kColumns{"name", "kind", "reflectance", "transmittance", "ior", "double_sided"};
  for (const auto& h : csv.header)
    if (std::find(kColumns.begin(), kColumns.end(), h) == kColumns.end())
      throw dl::InvalidArgument(source + ":1: unknown column '" + h +
                                "' (valid: name, kind, reflectance, transmittance, ior, double_sided)");
  const std::size_t c_name = csv.require_column("name", source), c_kind = csv.require_column("kind", source),
                    c_rho = csv.require_column("reflectance", source),
                    c_tau = csv.require_column("transmittance", source);
  const auto c_ior = csv.column("ior");
  const auto c_two = csv.column("double_sided");
  MaterialTable table;
  table.source = source;
  std::map<std::string, std::string> seen;  // name → where
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& row = csv.rows[r];
    MaterialTableRow m;
    m.where = source + ":" + std::to_string(csv.row_lines[r]);
    m.name = row[c_name];
    if (m.name.empty()) bad_cell(m.where, "name", m.name, "is empty (give the material's name as in the scene file)");
    if (auto [it, added] = seen.emplace(m.name, m.where); !added)
      bad_cell(m.where, "name", m.name, "is given twice (first at " + it->second + ")");
    const auto kind = parse_material_kind(row[c_kind]);
    if (!kind) bad_cell(m.where, "kind", row[c_kind], "is not one of opaque, glass, translucent");
    m.kind = *kind;
    m.reflectance = table_number(m.where, "reflectance", row[c_rho], 0.0, 1.0);
    m.transmittance = table_number(m.where, "transmittance", row[c_tau], 0.0, 1.0);
    if (m.kind == MaterialKind::Opaque && m.transmittance != 0.0)
      bad_cell(m.where, "transmittance", row[c_tau], "must be 0 for an opaque material (kind glass or translucent transmits)");
    if (m.kind != MaterialKind::Opaque && !(m.transmittance > 0.0))
      bad_cell(m.where, "transmittance", row[c_tau], "is out of range (0, 1] for a " + to_string(m.kind) + " material");
    if (m.reflectance + m.transmittance > 1.0 + 1e-12)
      bad_cell(m.where, "reflectance + transmittance", dl::format_value(m.reflectance + m.transmittance),
               "exceeds 1 (energy conservation: ρ + τ ≤ 1)");
    if (c_ior && !row[*c_ior].empty()) m.ior = table_number(m.where, "ior", row[*c_ior], kIorMin, kIorMax);
    if (c_two && !row[*c_two].empty()) {
      const std::string& t = row[*c_two];
      if (t == "true" || t == "1" || t == "yes") m.double_sided = true;
      else if (t == "false" || t == "0" || t == "no") m.double_sided = false;
      else bad_cell(m.where, "double_sided", t, "is not one of true, false");
    }
    table.rows.push_back(std::move(m));
  }
  return table;
}

MaterialTable read_material_table(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception&) {
    throw dl::InvalidArgument("cannot read materials table '" + path.string() + "'");
  }
  return parse_material_table(text, path.string());
}

void apply_material_table(std::vector<Material>& materials, const MaterialTable& table,
                          std::vector<std::string>* warnings) {
  for (const MaterialTableRow& row : table.rows) {
    bool found = false;
    for (Material& m : materials) {
      if (m.name != row.name) continue;
      found = true;
      const ValueSource src{ValueSource::Origin::Table, "materials table " + row.where};
      m.kind = row.kind;
      m.reflectance = row.reflectance;
      m.transmittance = row.transmittance;
      m.source.kind = m.source.reflectance = m.source.transmittance = src;
      if (row.ior) {
        m.ior = *row.ior;
        m.source.ior = src;
      }
      if (row.double_sided) {
        m.double_sided = *row.double_sided;
        m.source.double_sided = src;
      }
    }
    if (!found && warnings) {
      std::string names;
      for (const Material& m : materials) names += (names.empty() ? "" : ", ") + m.name;
      warnings->push_back("materials table " + row.where + ": no material named '" + row.name +
                          "' in the scene (materials: " + (names.empty() ? "none" : names) + ")");
    }
  }
}

void warn_defaulted_materials(const std::vector<Material>& materials, const std::vector<std::size_t>& used,
                              std::vector<std::string>* warnings) {
  if (!warnings) return;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (i >= used.size() || used[i] == 0) continue;
    const Material& m = materials[i];
    std::string what, values;
    auto add = [&](const char* name, double value, const ValueSource& s) {
      what += (what.empty() ? "" : ", ") + std::string(name) + (s.detail.empty() ? "" : " (" + s.detail + ")");
      values += (values.empty() ? "" : ", ") + std::string(name) + " " + dl::format_value(value);
    };
    if (m.source.reflectance.origin == ValueSource::Origin::Default) add("reflectance", m.reflectance, m.source.reflectance);
    if (m.kind == MaterialKind::Glass && m.source.ior.origin == ValueSource::Origin::Default)
      add("index of refraction", m.ior, m.source.ior);
    if (what.empty()) continue;
    warnings->push_back("material '" + m.name + "' (" + std::to_string(used[i]) + " triangles) has no usable " + what +
                        ": using the default " + values + " (set it with --materials FILE)");
  }
}

nlohmann::ordered_json materials_listing(const std::vector<Material>& materials, const std::vector<std::size_t>& used) {
  auto source = [](const ValueSource& s) {
    return nlohmann::ordered_json{{"origin", to_string(s.origin)}, {"detail", valid_utf8(s.detail)}};
  };
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const Material& m = materials[i];
    nlohmann::ordered_json j;
    j["name"] = valid_utf8(m.name);
    if (!used.empty()) j["triangles"] = i < used.size() ? used[i] : 0;
    j["kind"] = to_string(m.kind);
    j["reflectance"] = m.reflectance;
    j["transmittance"] = m.transmittance;
    j["ior"] = m.ior;
    j["double_sided"] = m.double_sided;
    j["sources"] = {{"kind", source(m.source.kind)},
                    {"reflectance", source(m.source.reflectance)},
                    {"transmittance", source(m.source.transmittance)},
                    {"ior", source(m.source.ior)},
                    {"double_sided", source(m.source.double_sided)}};
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace apps
