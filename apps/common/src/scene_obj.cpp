// Wavefront OBJ + MTL reader (the subset that carries surfaces: v, vn, vt, f, o, g, usemtl, mtllib; MTL
// newmtl, Kd, Tf, d, Tr, Ni, illum). One pass over the text with exact line numbers; every number is
// read as a double (tinyobjloader read float, which at 5e5 m, a georeferenced model, resolves only 3 cm)
// and checked; indices (1-based, negative = relative to the vertices read so far) are checked against the
// elements that exist. Polygons: quads split along the shorter diagonal unless that folds the quad, larger
// polygons by ear clipping in their plane. Free-form geometry, lines and points are not surfaces: ignored
// with one warning. Speed: ~0.1 µs per byte on one core (a 50 MB file in about 2–3 s with finish_mesh).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <unordered_map>

#include "daylight/error.hpp"
#include "scene_readers.hpp"

namespace apps::scene_detail {

namespace {

using dl::Vec3;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// A value as it appears in a message: at most 40 characters, bytes outside printable ASCII as \xNN.
std::string shown(std::string_view t) {
  std::string s;
  for (std::size_t i = 0; i < t.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  if (t.size() > 40) s += "...";
  return s;
}

enum class Number { Ok, NotANumber, NotFinite };

// A whole token as a double. Overflow is NotFinite; underflow gives the rounded value (0 or subnormal).
Number parse_number(std::string_view t, double& v) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b < e && *b == '+') ++b;
  if (b == e) return Number::NotANumber;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (ptr != e) return Number::NotANumber;
  if (ec == std::errc::result_out_of_range) {
    const std::string s(b, e);
    v = std::strtod(s.c_str(), nullptr);
  } else if (ec != std::errc{}) {
    return Number::NotANumber;
  }
  return std::isfinite(v) ? Number::Ok : Number::NotFinite;
}

// The statement's words: whitespace-separated; a word starting with '#' ends the statement.
struct Words {
  const char* p;
  const char* e;
  std::string_view next() {
    while (p < e && is_space(*p)) ++p;
    if (p == e || *p == '#') {
      p = e;
      return {};
    }
    const char* b = p;
    while (p < e && !is_space(*p)) ++p;
    return {b, static_cast<std::size_t>(p - b)};
  }
  /// The rest of the statement, trimmed (names may hold spaces and '#').
  std::string_view rest() {
    while (p < e && is_space(*p)) ++p;
    const char* q = e;
    while (q > p && is_space(q[-1])) --q;
    return {p, static_cast<std::size_t>(q - p)};
  }
};

// Lines of a text, with continuation lines (a backslash before the line end) joined, and 1-based numbers.
class Lines {
 public:
  explicit Lines(std::string_view text) : m_p(text.data()), m_e(text.data() + text.size()) {}
  /// The next statement and the number of its first line; false at the end.
  bool next(std::string_view& line, std::size_t& number) {
    if (m_p >= m_e) return false;
    number = ++m_line;
    const char* nl = static_cast<const char*>(std::memchr(m_p, '\n', static_cast<std::size_t>(m_e - m_p)));
    const char* end = nl ? nl : m_e;
    line = {m_p, static_cast<std::size_t>(end - m_p)};
    m_p = nl ? nl + 1 : m_e;
    if (!continues(line)) return true;
    m_joined.clear();
    for (;;) {
      m_joined.append(trim_continuation(line));
      m_joined += ' ';
      if (m_p >= m_e) break;
      ++m_line;
      nl = static_cast<const char*>(std::memchr(m_p, '\n', static_cast<std::size_t>(m_e - m_p)));
      end = nl ? nl : m_e;
      line = {m_p, static_cast<std::size_t>(end - m_p)};
      m_p = nl ? nl + 1 : m_e;
      if (!continues(line)) {
        m_joined.append(line);
        break;
      }
    }
    line = m_joined;
    return true;
  }

 private:
  static bool continues(std::string_view l) {
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.remove_suffix(1);
    return !l.empty() && l.back() == '\\';
  }
  static std::string_view trim_continuation(std::string_view l) {
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.remove_suffix(1);
    l.remove_suffix(1);  // the backslash
    return l;
  }
  const char* m_p;
  const char* m_e;
  std::size_t m_line = 0;
  std::string m_joined;
};

bool identifier(std::string_view w) {
  if (w.empty() || !(std::isalpha(static_cast<unsigned char>(w[0])) || w[0] == '_')) return false;
  return std::all_of(w.begin(), w.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Rejects a file that is not text: binary data (a NUL byte), or a GLB or JSON file named .obj/.mtl.
void require_text(std::string_view text, const std::string& name, const char* format) {
  if (text.size() >= 4 && text.substr(0, 4) == "glTF")
    throw dl::InvalidArgument("'" + name + "' is not an " + format + " file: it starts with the GLB magic 'glTF' (a binary glTF: name it .glb)");
  if (const void* nul = std::memchr(text.data(), '\0', text.size())) {
    const auto at = static_cast<std::size_t>(static_cast<const char*>(nul) - text.data());
    const auto line = 1 + static_cast<std::size_t>(std::count(text.data(), text.data() + at, '\n'));
    throw dl::InvalidArgument("'" + name + "' is not an " + format + " text file: byte " + std::to_string(at) +
                              " (line " + std::to_string(line) + ") is binary (NUL)");
  }
}

std::string_view without_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// ---- MTL ---------------------------------------------------------------------------------------------

struct MtlColour {
  double y = 0.0;          // luminance factor Y
  std::string where;       // "file:line"
  std::string statement;   // "Kd", "Kd xyz"
};

struct MtlMaterial {
  std::string name;
  std::string where;                          // of newmtl
  std::optional<MtlColour> kd, tf;
  std::string kd_unusable;                    // why Kd cannot be used (spectral), when given
  std::optional<std::pair<double, std::string>> d, tr, ni;  // value, where
  std::optional<std::pair<int, std::string>> illum;
};

class MtlReader {
 public:
  MtlReader(std::string_view text, const std::string& name, std::vector<std::string>& warnings)
      : m_text(text), m_name(name), m_warnings(warnings) {}

  std::vector<MtlMaterial> read() {
    require_text(m_text, m_name, "MTL");
    std::vector<MtlMaterial> out;
    Lines lines(without_bom(m_text));
    std::string_view line;
    std::size_t orphans = 0, orphan_line = 0;
    while (lines.next(line, m_line)) {
      Words w{line.data(), line.data() + line.size()};
      const std::string_view key = w.next();
      if (key.empty()) continue;
      if (key == "newmtl") {
        MtlMaterial m;
        m.name = std::string(w.rest());
        if (m.name.empty()) fail("newmtl without a name");
        m.where = where();
        out.push_back(std::move(m));
        continue;
      }
      const bool used = key == "Kd" || key == "Tf" || key == "d" || key == "Tr" || key == "Ni" || key == "illum";
      if (!identifier(key)) fail("'" + shown(key) + "' is not an MTL statement");
      if (!used) continue;  // Ka, Ks, Ns, map_*, ...: not needed for daylight
      if (out.empty()) {
        if (orphans++ == 0) orphan_line = m_line;
        continue;
      }
      MtlMaterial& m = out.back();
      if (key == "Kd" || key == "Tf") {
        const auto c = colour(w, std::string(key));
        if (key == "Kd") {
          if (c) m.kd = c;
          else m.kd_unusable = "Kd spectral at " + where() + " is not supported";
        } else if (c) {
          m.tf = c;
        }
      } else if (key == "d") {
        std::string_view t = w.next();
        if (t == "-halo") t = w.next();
        m.d = {fraction(t, "d"), where()};
        end(w, "d");
      } else if (key == "Tr") {
        m.tr = {fraction(w.next(), "Tr"), where()};
        end(w, "Tr");
      } else if (key == "Ni") {
        const std::string_view t = w.next();
        double v = 0.0;
        if (parse_number(t, v) != Number::Ok) fail("Ni = '" + shown(t) + "' is not a finite number");
        m.ni = {v, where()};
        end(w, "Ni");
      } else if (key == "illum") {
        const std::string_view t = w.next();
        int v = -1;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (t.empty() || ec != std::errc{} || ptr != t.data() + t.size() || v < 0 || v > 10)
          fail("illum = '" + shown(t) + "' is not an illumination model 0 … 10");
        m.illum = {v, where()};
        end(w, "illum");
      }
    }
    if (orphans > 0)
      m_warnings.push_back(m_name + ":" + std::to_string(orphan_line) + ": " + std::to_string(orphans) +
                           " material statement(s) before any newmtl ignored");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw dl::InvalidArgument(m_name + ":" + std::to_string(m_line) + ": " + what);
  }
  std::string where() const { return m_name + ":" + std::to_string(m_line); }

  void end(Words& w, const std::string& key) {
    const std::string_view extra = w.next();
    if (!extra.empty()) fail(key + " has an extra value '" + shown(extra) + "'");
  }

  double fraction(std::string_view t, const std::string& key) {
    double v = 0.0;
    const Number n = parse_number(t, v);
    if (t.empty()) fail(key + " without a value (valid: [0, 1])");
    if (n != Number::Ok) fail(key + " = '" + shown(t) + "' is not a finite number (valid: [0, 1])");
    if (!(v >= 0.0 && v <= 1.0)) fail(key + " = " + shown(t) + " is out of range [0, 1]");
    return v;
  }

  // "Kd r [g b]" (g = b = r when only r), "Kd xyz X [Y Z]" (Y is the luminance factor), "Kd spectral ..."
  // (nullopt: not supported).
  std::optional<MtlColour> colour(Words& w, const std::string& key) {
    std::string_view t = w.next();
    std::string statement = key;
    bool xyz = false;
    if (t == "spectral") return std::nullopt;
    if (t == "xyz") {
      xyz = true;
      statement += " xyz";
      t = w.next();
    }
    double c[3] = {0, 0, 0};
    int n = 0;
    for (; !t.empty(); t = w.next()) {
      if (n == 3) fail(statement + " has more than 3 values ('" + shown(t) + "')");
      c[n++] = fraction(t, statement);
    }
    if (n == 0) fail(statement + " without a value (valid: 1 or 3 numbers in [0, 1])");
    if (n == 2) fail(statement + " has 2 values (valid: 1 or 3 numbers in [0, 1])");
    if (n == 1) c[1] = c[2] = c[0];
    return MtlColour{xyz ? c[1] : luminance_factor(c[0], c[1], c[2]), where(), statement};
  }

  std::string_view m_text;
  std::string m_name;
  std::vector<std::string>& m_warnings;
  std::size_t m_line = 0;
};

// The MTL rule of apps/materials.hpp.
Material material_from_mtl(const MtlMaterial& mtl, std::vector<std::string>& warnings) {
  using O = ValueSource::Origin;
  Material m;
  m.name = mtl.name;
  double a = 0.0;  // transmitted fraction
  std::string a_src;
  if (mtl.d) {
    a = 1.0 - mtl.d->first;
    a_src = "MTL d " + dl::format_value(mtl.d->first) + " at " + mtl.d->second;
    if (mtl.tr && std::abs(mtl.d->first + mtl.tr->first - 1.0) > 1e-6)
      warnings.push_back("material '" + mtl.name + "': d " + dl::format_value(mtl.d->first) + " (" + mtl.d->second + ") and Tr " +
                         dl::format_value(mtl.tr->first) + " (" + mtl.tr->second + ") disagree (Tr should be 1 − d): d used");
  } else if (mtl.tr) {
    a = mtl.tr->first;
    a_src = "MTL Tr " + dl::format_value(a) + " at " + mtl.tr->second;
  }
  if (mtl.kd) {
    m.reflectance = (1.0 - a) * mtl.kd->y;
    m.source.reflectance = {O::File, "MTL " + mtl.kd->statement + " at " + mtl.kd->where + (a > 0.0 ? " × " + a_src : "")};
  } else {
    m.reflectance = (1.0 - a) * kDefaultReflectance;
    m.source.reflectance = {O::Default, mtl.kd_unusable.empty() ? "no Kd in " + mtl.where : mtl.kd_unusable};
  }
  const double tint = mtl.tf ? mtl.tf->y : 1.0;
  m.transmittance = a * tint;
  if (a > 0.0) {
    m.source.transmittance = {O::File, a_src + (mtl.tf ? " × MTL " + mtl.tf->statement + " at " + mtl.tf->where : "")};
  } else {
    m.source.transmittance = {O::FormatDefault, "MTL without d or Tr: opaque"};
  }
  const bool diffuse = mtl.illum && mtl.illum->first <= 1;
  if (m.transmittance > 0.0) {
    m.kind = diffuse ? MaterialKind::Translucent : MaterialKind::Glass;
    m.source.kind = {O::File, "transmittance > 0" + (diffuse ? ", illum " + std::to_string(mtl.illum->first) + " at " + mtl.illum->second + " (no specular)" : std::string(", not marked diffuse (illum 0/1)"))};
  } else {
    m.kind = MaterialKind::Opaque;
    m.source.kind = {a > 0.0 ? O::File : O::FormatDefault, a > 0.0 ? "transmittance 0 (MTL Tf black)" : "MTL without d or Tr: opaque"};
  }
  if (mtl.ni && mtl.ni->first >= 1.0 && mtl.ni->first <= 5.0) {
    m.ior = mtl.ni->first;
    m.source.ior = {O::File, "MTL Ni at " + mtl.ni->second};
  } else {
    m.ior = kDefaultIor;
    m.source.ior = {O::Default, mtl.ni ? "MTL Ni " + dl::format_value(mtl.ni->first) + " at " + mtl.ni->second + " is outside [1, 5]"
                                       : "no Ni in " + mtl.where};
  }
  m.double_sided = true;
  m.source.double_sided = {O::FormatDefault, "OBJ/MTL has no sidedness: two-sided"};
  return m;
}

// ---- OBJ ---------------------------------------------------------------------------------------------

struct Corner {
  std::uint32_t v;  // 0-based position index
  std::int32_t n;   // 0-based normal index, −1 = none
};

struct Face {
  std::uint32_t first, count;  // corners
  int material, object;
  std::size_t line;
};

struct Pending {  // a positive index beyond the elements read so far (checked at the end)
  std::size_t line;
  long long index;
  char kind;  // 'v', 't', 'n'
};

class ObjReader {
 public:
  ObjReader(std::string_view text, const std::string& name, const Frame& frame, const SceneFileResolver& resolver,
            std::vector<std::string>& warnings)
      : m_text(text), m_name(name), m_frame(frame), m_resolver(resolver), m_warnings(warnings) {}

  RawMesh read() {
    require_text(m_text, m_name, "OBJ");
    const std::string_view head = m_text.substr(0, std::min<std::size_t>(m_text.size(), 64));
    const auto first = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    if (first != std::string_view::npos && (head[first] == '{' || head[first] == '['))
      throw dl::InvalidArgument("'" + m_name + "' is not an OBJ file: it starts with '" + std::string(1, head[first]) +
                                "' (JSON; a glTF file is named .gltf)");
    m_positions.reserve(m_text.size() / 40);
    m_faces.reserve(m_text.size() / 40);
    m_corners.reserve(m_text.size() / 12);
    Lines lines(without_bom(m_text));
    std::string_view line;
    while (lines.next(line, m_line)) statement(line);
    finish_pending();
    if (m_ignored > 0)
      m_warnings.push_back(m_name + ": " + std::to_string(m_ignored) + " line, point or free-form statement(s) ignored (first at line " +
                           std::to_string(m_ignored_line) + "; only faces are surfaces)");
    if (m_unknown > 0)
      m_warnings.push_back(m_name + ":" + std::to_string(m_unknown_line) + ": " + std::to_string(m_unknown) +
                           " unknown statement(s) ignored (first: '" + m_unknown_word + "')");
    return build();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw dl::InvalidArgument(m_name + ":" + std::to_string(m_line) + ": " + what);
  }

  void statement(std::string_view line) {
    Words w{line.data(), line.data() + line.size()};
    const std::string_view key = w.next();
    if (key.empty()) return;
    if (key == "v") return vertex(w);
    if (key == "f" || key == "fo") return face(w);
    if (key == "vn") return normal(w);
    if (key == "vt") return texcoord(w);
    if (key == "o" || key == "g") {
      std::string name(w.rest());
      if (name.empty()) name = "(unnamed)";
      auto [it, added] = m_object_ids.emplace(name, static_cast<int>(m_objects.size()));
      if (added) m_objects.push_back(name);
      m_object = it->second;
      return;
    }
    if (key == "usemtl") {
      const std::string name(w.rest());
      if (name.empty()) {
        m_material = -1;
        return;
      }
      auto [it, added] = m_material_ids.emplace(name, static_cast<int>(m_material_names.size()));
      if (added) {
        m_material_names.push_back(name);
        m_material_first_use.push_back(m_name + ":" + std::to_string(m_line));
      }
      m_material = it->second;
      return;
    }
    if (key == "mtllib") return mtllib(w);
    if (key == "s" || key == "mg" || key == "lod" || key == "shadow_obj" || key == "trace_obj" || key == "usemap" ||
        key == "maplib" || key == "ctech" || key == "stech" || key == "bevel" || key == "c_interp" || key == "d_interp")
      return;
    if (key == "l" || key == "p" || key == "vp" || key == "cstype" || key == "deg" || key == "bmat" || key == "step" ||
        key == "curv" || key == "curv2" || key == "surf" || key == "parm" || key == "trim" || key == "hole" ||
        key == "scrv" || key == "sp" || key == "end" || key == "con") {
      if (m_ignored++ == 0) m_ignored_line = m_line;
      return;
    }
    if (!identifier(key)) fail("'" + shown(key) + "' is not an OBJ statement");
    if (m_unknown++ == 0) {
      m_unknown_line = m_line;
      m_unknown_word = shown(key);
    }
  }

  // Numbers of a v/vn/vt statement into c; returns how many.
  int numbers(Words& w, const char* key, double* c, int max) {
    int n = 0;
    for (std::string_view t = w.next(); !t.empty(); t = w.next()) {
      if (n == max) fail(std::string(key) + " has more than " + std::to_string(max) + " numbers ('" + shown(t) + "')");
      const Number r = parse_number(t, c[n]);
      if (r == Number::NotANumber) fail(std::string(key) + " value " + std::to_string(n + 1) + " = '" + shown(t) + "' is not a number");
      if (r == Number::NotFinite) fail(std::string(key) + " value " + std::to_string(n + 1) + " = '" + shown(t) + "' is not finite");
      ++n;
    }
    return n;
  }

  void vertex(Words& w) {
    double c[7];
    const int n = numbers(w, "v", c, 7);  // x y z [w] [r g b]
    if (n < 3) fail("v has " + std::to_string(n) + " coordinate(s) (valid: x y z [w] [r g b])");
    const Vec3 p = m_frame.point({c[0], c[1], c[2]});
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail("v (" + dl::format_value(c[0]) + ", " + dl::format_value(c[1]) + ", " + dl::format_value(c[2]) +
           ") overflows in metres");
    if (m_positions.size() >= 0xfffffff0u) fail("more than 4e9 vertices");
    m_positions.push_back(p);
  }

  void normal(Words& w) {
    double c[3];
    const int n = numbers(w, "vn", c, 3);
    if (n != 3) fail("vn has " + std::to_string(n) + " component(s) (valid: 3)");
    m_normals.push_back(m_frame.direction({c[0], c[1], c[2]}));
  }

  void texcoord(Words& w) {
    double c[3];
    const int n = numbers(w, "vt", c, 3);
    if (n < 1) fail("vt without a coordinate (valid: u [v [w]])");
    ++m_texcoords;
  }

  // One index of a face corner: 1-based, or negative relative to the `count` elements read so far.
  // Returns the 0-based index (possibly ≥ count for a forward reference, then checked at the end).
  std::int64_t index(std::string_view t, std::size_t count, char kind, std::string_view corner) {
    const char* what = kind == 'v' ? "vertex" : kind == 't' ? "texture-coordinate" : "normal";
    const char* b = t.data();
    const char* e = b + t.size();
    if (b < e && *b == '+') ++b;
    long long i = 0;
    const auto [ptr, ec] = std::from_chars(b, e, i);
    if (b == e || ptr != e || ec != std::errc{})
      fail("face corner '" + shown(corner) + "': " + what + " index '" + shown(t) + "' is not an integer");
    const auto n = static_cast<long long>(count);
    if (i == 0) fail("face corner '" + shown(corner) + "': " + what + " index 0 (OBJ indices start at 1; valid: 1 … " +
                     std::to_string(n) + " or −1 … −" + std::to_string(n) + ")");
    if (i < 0) {
      if (-i > n)
        fail("face corner '" + shown(corner) + "': relative " + what + " index " + std::to_string(i) + " reaches before the first " +
             what + " (" + std::to_string(n) + " read so far; valid: −1 … −" + std::to_string(n) + ")");
      return n + i;
    }
    if (i > n) m_pending.push_back({m_line, i, kind});
    return i - 1;
  }

  void face(Words& w) {
    const auto first = static_cast<std::uint32_t>(m_corners.size());
    if (m_corners.size() >= 0xfffffff0u) fail("more than 4e9 face corners");
    std::uint32_t count = 0;
    int normals = 0;
    for (std::string_view t = w.next(); !t.empty(); t = w.next()) {
      const std::size_t s1 = t.find('/');
      const std::string_view tv = t.substr(0, s1);
      std::string_view tt, tn;
      if (s1 != std::string_view::npos) {
        const std::size_t s2 = t.find('/', s1 + 1);
        tt = t.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
        if (s2 != std::string_view::npos) {
          tn = t.substr(s2 + 1);
          if (tn.empty() || tn.find('/') != std::string_view::npos)
            fail("face corner '" + shown(t) + "' is not v, v/vt, v//vn or v/vt/vn");
        }
      }
      Corner c{};
      c.v = static_cast<std::uint32_t>(index(tv, m_positions.size(), 'v', t));
      if (!tt.empty()) (void)index(tt, m_texcoords, 't', t);
      c.n = tn.empty() ? -1 : static_cast<std::int32_t>(index(tn, m_normals.size(), 'n', t));
      normals += c.n >= 0;
      m_corners.push_back(c);
      ++count;
    }
    if (count < 3) fail("face with " + std::to_string(count) + " corner(s) (a face needs at least 3)");
    if (normals != 0 && normals != static_cast<int>(count)) fail("face gives normals for only some corners");
    m_faces.push_back({first, count, m_material, m_object, m_line});
  }

  void mtllib(Words& w) {
    const std::string all(w.rest());
    if (all.empty()) fail("mtllib without a file name");
    const std::string where = m_name + ":" + std::to_string(m_line);
    // A name with spaces first, then the words as separate files.
    std::vector<std::string> names;
    if (m_resolver && m_resolver(all)) {
      names.push_back(all);
    } else {
      for (std::string_view t = w.next(); !t.empty(); t = w.next()) names.emplace_back(t);
      if (names.empty()) names.push_back(all);
    }
    for (const std::string& n : names) {
      const std::optional<std::string> text = m_resolver ? m_resolver(n) : std::nullopt;
      if (!text) {
        m_warnings.push_back(where + ": material library '" + n + "' not found: its materials get defaults");
        continue;
      }
      for (MtlMaterial& m : MtlReader(*text, n, m_warnings).read()) {
        if (m_mtl.count(m.name)) {
          m_warnings.push_back("material '" + m.name + "' defined again at " + m.where + ": the first definition (" +
                               m_mtl[m.name].where + ") is used");
          continue;
        }
        m_mtl_order.push_back(m.name);
        m_mtl.emplace(m.name, std::move(m));
      }
    }
  }

  void finish_pending() {
    for (const Pending& p : m_pending) {
      const std::size_t n = p.kind == 'v' ? m_positions.size() : p.kind == 't' ? m_texcoords : m_normals.size();
      if (static_cast<unsigned long long>(p.index) > n) {
        const char* what = p.kind == 'v' ? "vertex" : p.kind == 't' ? "texture-coordinate" : "normal";
        const char* whats = p.kind == 'v' ? "vertices" : p.kind == 't' ? "texture coordinates" : "normals";
        throw dl::InvalidArgument(m_name + ":" + std::to_string(p.line) + ": " + what + " index " + std::to_string(p.index) +
                                  " is out of range (the file has " + std::to_string(n) + " " + whats + "; valid: 1 … " +
                                  std::to_string(n) + ")");
      }
    }
  }

  void triangle(const Face& f, const Corner& a, const Corner& b, const Corner& c, RawMesh& out, bool with_normals) {
    out.mesh.triangles.push_back({a.v, b.v, c.v});
    out.mesh.triangle_material.push_back(f.material);
    out.mesh.triangle_object.push_back(f.object);
    if (with_normals)
      for (const Corner* k : {&a, &b, &c})
        out.corner_normals.push_back(k->n >= 0 ? m_normals[static_cast<std::size_t>(k->n)] : Vec3(0.0));
  }

  // Ear clipping of a polygon in its plane (Newell normal); a fan where the polygon is degenerate, too
  // large (> 256 corners: ear clipping is O(n³) at worst) or no ear is found (self-intersecting).
  void polygon(const Face& f, RawMesh& out, bool with_normals) {
    const Corner* c = &m_corners[f.first];
    const std::size_t n = f.count;
    Vec3 N(0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = m_positions[c[i].v];
      const Vec3& q = m_positions[c[(i + 1) % n].v];
      N += Vec3{(p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y)};
    }
    if (n == 4) {
      // The shorter diagonal (as tinyobjloader), unless it folds the quad (concave): then the other.
      const Vec3 &p0 = m_positions[c[0].v], &p1 = m_positions[c[1].v], &p2 = m_positions[c[2].v], &p3 = m_positions[c[3].v];
      const bool d02_ok = glm::dot(glm::cross(p1 - p0, p2 - p0), N) > 0.0 && glm::dot(glm::cross(p2 - p0, p3 - p0), N) > 0.0;
      const bool d13_ok = glm::dot(glm::cross(p1 - p0, p3 - p0), N) > 0.0 && glm::dot(glm::cross(p2 - p1, p3 - p1), N) > 0.0;
      const Vec3 e02 = p2 - p0, e13 = p3 - p1;
      bool use02 = glm::dot(e02, e02) < glm::dot(e13, e13);
      if (use02 && !d02_ok && d13_ok) use02 = false;
      if (!use02 && !d13_ok && d02_ok) use02 = true;
      if (use02) {
        triangle(f, c[0], c[1], c[2], out, with_normals);
        triangle(f, c[0], c[2], c[3], out, with_normals);
      } else {
        triangle(f, c[0], c[1], c[3], out, with_normals);
        triangle(f, c[1], c[2], c[3], out, with_normals);
      }
      return;
    }
    const double an[3] = {std::abs(N.x), std::abs(N.y), std::abs(N.z)};
    const int axis = an[0] >= an[1] && an[0] >= an[2] ? 0 : (an[1] >= an[2] ? 1 : 2);
    const bool degenerate = !(an[axis] > 0.0) || !std::isfinite(an[axis]);
    if (degenerate || n > 256) {
      if (n > 256 && !degenerate && m_large_polygons++ == 0)
        m_warnings.push_back(m_name + ":" + std::to_string(f.line) + ": a face with " + std::to_string(n) +
                             " corners is triangulated as a fan (correct only if it is convex)");
      for (std::size_t i = 1; i + 1 < n; ++i) triangle(f, c[0], c[i], c[i + 1], out, with_normals);
      return;
    }
    // 2D coordinates with the polygon counter-clockwise.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double sign = N[axis] > 0.0 ? 1.0 : -1.0;
    std::vector<std::array<double, 2>> q(n);
    for (std::size_t i = 0; i < n; ++i) q[i] = {m_positions[c[i].v][u], sign * m_positions[c[i].v][v]};
    auto cross = [&](std::size_t a, std::size_t b, std::size_t d) {
      return (q[b][0] - q[a][0]) * (q[d][1] - q[a][1]) - (q[b][1] - q[a][1]) * (q[d][0] - q[a][0]);
    };
    std::vector<std::size_t> ring(n);
    for (std::size_t i = 0; i < n; ++i) ring[i] = i;
    std::size_t guard = 0;
    std::size_t i = 0;
    while (ring.size() > 3 && guard < ring.size()) {
      const std::size_t m = ring.size();
      const std::size_t a = ring[(i + m - 1) % m], b = ring[i % m], d = ring[(i + 1) % m];
      bool ear = cross(a, b, d) > 0.0;
      for (std::size_t k = 0; ear && k < m; ++k) {
        const std::size_t p = ring[k];
        if (p == a || p == b || p == d) continue;
        ear = !(cross(a, b, p) >= 0.0 && cross(b, d, p) >= 0.0 && cross(d, a, p) >= 0.0);
      }
      if (ear) {
        triangle(f, c[a], c[b], c[d], out, with_normals);
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
        guard = 0;
        if (i >= ring.size()) i = 0;
      } else {
        ++guard;
        i = (i + 1) % m;
      }
    }
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) triangle(f, c[ring[0]], c[ring[k]], c[ring[k + 1]], out, with_normals);
  }

  RawMesh build() {
    RawMesh out;
    bool with_normals = !m_faces.empty();
    for (const Face& f : m_faces)
      if (m_corners[f.first].n < 0) {
        with_normals = false;
        break;
      }
    std::size_t triangles = 0;
    for (const Face& f : m_faces) triangles += f.count - 2;
    out.mesh.triangles.reserve(triangles);
    out.mesh.triangle_material.reserve(triangles);
    out.mesh.triangle_object.reserve(triangles);
    if (with_normals) out.corner_normals.reserve(3 * triangles);
    for (const Face& f : m_faces) {
      if (f.count == 3) triangle(f, m_corners[f.first], m_corners[f.first + 1], m_corners[f.first + 2], out, with_normals);
      else polygon(f, out, with_normals);
    }
    out.mesh.positions = std::move(m_positions);
    out.mesh.objects = std::move(m_objects);
    // Materials: those named by usemtl (in order of first use), then the libraries' others.
    for (std::size_t i = 0; i < m_material_names.size(); ++i) {
      const std::string& name = m_material_names[i];
      auto it = m_mtl.find(name);
      if (it != m_mtl.end()) {
        out.mesh.materials.push_back(material_from_mtl(it->second, m_warnings));
      } else {
        Material m;
        m.name = name;
        const ValueSource none{ValueSource::Origin::Default, "usemtl '" + name + "' at " + m_material_first_use[i] +
                                                                 " is defined in no material library"};
        m.source = {none, none, none, none, none};
        out.mesh.materials.push_back(std::move(m));
      }
    }
    for (const std::string& name : m_mtl_order)
      if (!m_material_ids.count(name)) out.mesh.materials.push_back(material_from_mtl(m_mtl.at(name), m_warnings));
    return out;
  }

  std::string_view m_text;
  std::string m_name;
  Frame m_frame;
  const SceneFileResolver& m_resolver;
  std::vector<std::string>& m_warnings;
  std::size_t m_line = 0;

  std::vector<Vec3> m_positions, m_normals;
  std::size_t m_texcoords = 0;
  std::vector<Corner> m_corners;
  std::vector<Face> m_faces;
  std::vector<Pending> m_pending;
  int m_material = -1, m_object = -1;
  std::unordered_map<std::string, int> m_material_ids, m_object_ids;
  std::vector<std::string> m_material_names, m_material_first_use, m_objects;
  std::map<std::string, MtlMaterial> m_mtl;
  std::vector<std::string> m_mtl_order;
  std::size_t m_ignored = 0, m_ignored_line = 0, m_unknown = 0, m_unknown_line = 0, m_large_polygons = 0;
  std::string m_unknown_word;
};

}  // namespace

RawMesh read_obj(std::string_view text, const std::string& name, const Frame& frame, const SceneFileResolver& resolver,
                 std::vector<std::string>& warnings) {
  return ObjReader(text, name, frame, resolver, warnings).read();
}

}  // namespace apps::scene_detail
