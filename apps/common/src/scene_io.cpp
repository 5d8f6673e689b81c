#include "apps/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "daylight/error.hpp"
#include "scene_readers.hpp"

namespace apps {

namespace fs = std::filesystem;
using dl::Vec3;

double photopic_reflectance(double r, double g, double b) {
  // ITU-R BT.709 luminance coefficients (photopic Y of linear RGB); they sum to 1, so a grey is itself.
  return std::clamp(scene_detail::luminance_factor(r, g, b), 0.0, 1.0);
}

const Material* Mesh::material_of(std::size_t t) const {
  const int m = t < triangle_material.size() ? triangle_material[t] : -1;
  return m >= 0 && static_cast<std::size_t>(m) < materials.size() ? &materials[static_cast<std::size_t>(m)] : nullptr;
}

std::vector<double> Mesh::triangle_reflectances() const {
  std::vector<double> rho(triangles.size(), 0.0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (const Material* m = material_of(t)) rho[t] = m->reflectance;
  return rho;
}

std::vector<double> Mesh::triangle_transmittances() const {
  std::vector<double> tau(triangles.size(), 0.0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (const Material* m = material_of(t)) tau[t] = m->transmittance;
  return tau;
}

std::vector<TriangleOptics> Mesh::triangle_optics() const {
  std::vector<TriangleOptics> out(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (const Material* m = material_of(t)) out[t] = {m->kind, m->reflectance, m->transmittance, m->ior, m->double_sided};
  return out;
}

SurfaceSides parse_surface_sides(std::string_view text) {
  if (text == "two") return SurfaceSides::Two;
  if (text == "file") return SurfaceSides::File;
  if (text == "one") return SurfaceSides::One;
  throw dl::InvalidArgument("--sides = '" + std::string(text) + "' (valid: two, file, one)");
}

dl::SceneGeometry Mesh::geometry() const {
  dl::SceneGeometry g{positions, normals, triangles, triangle_reflectances(), {}, {}, {}, {}};
  if (sides == SurfaceSides::One) g.triangle_one_sided.assign(triangles.size(), 1);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (const Material* m = material_of(t); m && m->kind == MaterialKind::Translucent && m->transmittance > 0.0) {
      if (g.triangle_diffuse_transmittance.empty()) g.triangle_diffuse_transmittance.assign(triangles.size(), 0.0);
      g.triangle_diffuse_transmittance[t] = m->transmittance;
    }
  if (sides == SurfaceSides::File) {
    g.triangle_one_sided.assign(triangles.size(), 0);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (const Material* m = material_of(t)) g.triangle_one_sided[t] = m->double_sided ? 0 : 1;
  }
  std::vector<std::int32_t> pane_of(materials.size(), -1);
  for (std::size_t m = 0; m < materials.size(); ++m)
    if (materials[m].kind == MaterialKind::Glass) {
      pane_of[m] = static_cast<std::int32_t>(g.glazings.size());
      g.glazings.push_back({glass_model, materials[m].transmittance, materials[m].ior});
    }
  if (g.glazings.empty()) return g;
  g.triangle_glazing.assign(triangles.size(), -1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const int m = t < triangle_material.size() ? triangle_material[t] : -1;
    if (m >= 0 && static_cast<std::size_t>(m) < materials.size()) g.triangle_glazing[t] = pane_of[static_cast<std::size_t>(m)];
  }
  return g;
}

std::vector<std::size_t> Mesh::material_use() const {
  std::vector<std::size_t> use(materials.size(), 0);
  for (int m : triangle_material)
    if (m >= 0 && static_cast<std::size_t>(m) < use.size()) ++use[static_cast<std::size_t>(m)];
  return use;
}

Bounds Mesh::bounds() const {
  Bounds b;
  for (const Vec3& p : positions) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  return b;
}

std::string describe_bounds(const Bounds& b) {
  if (b.empty()) return "empty";
  std::ostringstream s;
  s.precision(7);
  const Vec3 d = b.size();
  s << "x [" << b.lo.x << ", " << b.hi.x << "] y [" << b.lo.y << ", " << b.hi.y << "] z [" << b.lo.z << ", " << b.hi.z
    << "] m (" << d.x << " × " << d.y << " × " << d.z << " m)";
  return s.str();
}

double length_unit_m(std::string_view unit, std::string_view option) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "in") return 0.0254;  // international inch (1959)
  if (unit == "ft") return 0.3048;  // international foot
  throw dl::InvalidArgument(std::string(option) + " = '" + std::string(unit) + "' (valid: m, cm, mm, in, ft)");
}

std::optional<SceneFormat> scene_format_of(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return SceneFormat::Obj;
  if (ext == ".gltf") return SceneFormat::Gltf;
  if (ext == ".glb") return SceneFormat::Glb;
  return std::nullopt;
}

dl::UpAxis conventional_up_axis(SceneFormat format) {
  return format == SceneFormat::Obj ? dl::UpAxis::PosZ : dl::UpAxis::PosY;
}

namespace {

// |v| without overflow or underflow of |v|² (components up to 1e308).
double length_of(const Vec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 1e-150 && m < 1e150)) return m > 0.0 && std::isfinite(m) ? m * glm::length(v / m) : m;
  return glm::length(v);
}

// n / |n| without overflow or underflow for any finite non-zero n (1e200 or 1e-200 components); a zero
// vector for a zero or non-finite one.
Vec3 unit_or_zero(const Vec3& n) {
  const double m = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
  if (!(m > 0.0) || !std::isfinite(m)) return Vec3(0.0);
  if (m > 1e-150 && m < 1e150) return n / glm::length(n);  // the common case, as plain normalisation
  const Vec3 s = n / m;
  return s / glm::length(s);
}

}  // namespace

void finish_mesh(Mesh& mesh, const std::vector<Vec3>& file_normals_per_corner, const SceneLoadOptions& options,
                 SceneLoadReport* report) {
  dl::require_in_range("smoothing angle [deg]", options.smoothing_angle_deg, 0.0, 180.0, "deg");
  const std::size_t nt = mesh.triangles.size();
  const std::size_t nv = mesh.positions.size();
  if (mesh.triangle_material.size() != nt) mesh.triangle_material.resize(nt, -1);
  if (mesh.triangle_object.size() != nt) mesh.triangle_object.resize(nt, -1);
  const Bounds bounds = mesh.bounds();
  const double diag2 = bounds.empty() ? 0.0 : glm::dot(bounds.size(), bounds.size());
  const double min_area = 1e-12 * diag2;
  // 1. Drop degenerate triangles; face normals (unit) and areas of the rest.
  std::vector<std::size_t> kept;
  std::vector<Vec3> face_normal;
  std::vector<double> area;
  kept.reserve(nt);
  face_normal.reserve(nt);
  area.reserve(nt);
  std::size_t skipped = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    bool ok = tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2];
    for (int k = 0; k < 3 && ok; ++k) ok = tri[static_cast<std::size_t>(k)] < nv;
    double a = 0.0;
    Vec3 c(0.0);
    if (ok) {
      c = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]], mesh.positions[tri[2]] - mesh.positions[tri[0]]);
      a = 0.5 * length_of(c);
      ok = std::isfinite(a) && a > min_area;
    }
    if (!ok) {
      ++skipped;
      continue;
    }
    kept.push_back(t);
    face_normal.push_back(a < 1e150 ? c / (2.0 * a) : unit_or_zero(c));
    area.push_back(a);
  }
  if (report) {
    report->degenerate_triangles_skipped += skipped;
    if (skipped > 0)
      report->warnings.push_back(std::to_string(skipped) + " degenerate or zero-area triangle(s) skipped");
  }
  const bool use_file = options.use_file_normals && file_normals_per_corner.size() == nt * 3 &&
                        std::all_of(file_normals_per_corner.begin(), file_normals_per_corner.end(),
                                    [](const Vec3& n) { return unit_or_zero(n) != Vec3(0.0); });
  // Area weights; relative to the largest triangle where absolute ones could overflow when summed.
  const double max_area = area.empty() ? 1.0 : *std::max_element(area.begin(), area.end());
  const double weight_scale = max_area > 1e100 ? 1.0 / max_area : 1.0;
  // 2. Triangles around each vertex (compressed rows: incident[first[v] .. first[v + 1])).
  std::vector<std::size_t> first(nv + 1, 0), incident(3 * kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (std::uint32_t v : mesh.triangles[kept[k]]) ++first[v + 1];
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t k = 0; k < kept.size(); ++k)
      for (std::uint32_t v : mesh.triangles[kept[k]]) incident[fill[v]++] = k;
  }
  const double cos_smooth = std::cos(dl::deg_to_rad(options.smoothing_angle_deg));
  // 3. New vertices keyed by (old vertex, exact normal): a chain of the new vertices of each old one.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> head(nv, kNone), next;
  std::vector<Vec3> positions, normals;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<int> materials, objects;
  triangles.reserve(kept.size());
  materials.reserve(kept.size());
  objects.reserve(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const std::size_t t = kept[k];
    std::array<std::uint32_t, 3> out{};
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = mesh.triangles[t][static_cast<std::size_t>(c)];
      Vec3 n(0.0);
      if (use_file) {
        n = unit_or_zero(file_normals_per_corner[t * 3 + static_cast<std::size_t>(c)]);
      } else {
        for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
          const std::size_t j = incident[i];
          if (j == k || glm::dot(face_normal[j], face_normal[k]) >= cos_smooth) n += (area[j] * weight_scale) * face_normal[j];
        }
        n = unit_or_zero(n);
        if (n == Vec3(0.0)) n = face_normal[k];
      }
      std::uint32_t found = kNone;
      for (std::uint32_t j = head[v]; j != kNone; j = next[j])
        if (normals[j] == n) {
          found = j;
          break;
        }
      if (found == kNone) {
        found = static_cast<std::uint32_t>(positions.size());
        positions.push_back(mesh.positions[v]);
        normals.push_back(n);
        next.push_back(head[v]);
        head[v] = found;
      }
      out[static_cast<std::size_t>(c)] = found;
    }
    triangles.push_back(out);
    materials.push_back(mesh.triangle_material[t]);
    objects.push_back(mesh.triangle_object[t]);
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.triangles = std::move(triangles);
  mesh.triangle_material = std::move(materials);
  mesh.triangle_object = std::move(objects);
}

Mesh load_scene_from_memory(std::string_view bytes, SceneFormat format, const std::string& name, dl::UpAxis up,
                            double north_rad, const SceneLoadOptions& options, SceneLoadReport* report,
                            const SceneFileResolver& resolver) {
  dl::require_finite("north angle [rad]", north_rad);
  dl::require_in_range("default reflectance", options.default_reflectance, 0.0, 1.0);
  dl::require_in_range("scene length unit", options.unit_m, 1e-6, 1e3, "m");
  SceneLoadReport local;
  SceneLoadReport& rep = report ? *report : local;
  const scene_detail::Frame frame{up, north_rad, options.unit_m};
  scene_detail::RawMesh raw = format == SceneFormat::Obj
                                  ? scene_detail::read_obj(bytes, name, frame, resolver, rep.warnings)
                                  : scene_detail::read_gltf(bytes, format == SceneFormat::Glb, name, frame, resolver, rep.warnings);
  Mesh& mesh = raw.mesh;
  const std::size_t read = mesh.triangles.size();
  rep.triangles_read += read;

  // Materials: a default one for triangles without, then reflectance overrides, then the table.
  bool any_missing = false;
  for (int& m : mesh.triangle_material)
    if (m < 0 || static_cast<std::size_t>(m) >= mesh.materials.size()) {
      any_missing = true;
      m = static_cast<int>(mesh.materials.size());
    }
  if (any_missing) {
    Material d;
    d.name = "(default)";
    d.reflectance = options.default_reflectance;
    const ValueSource none{ValueSource::Origin::Default, "triangles without a material"};
    d.source = {none, none, none, none, none};
    mesh.materials.push_back(std::move(d));
  }
  for (const auto& [mat, rho] : options.reflectance_overrides) {
    dl::require_in_range("reflectance of material '" + mat + "'", rho, 0.0, 1.0);
    bool found = false;
    for (Material& m : mesh.materials)
      if (m.name == mat) {
        m.reflectance = rho;
        m.source.reflectance = {ValueSource::Origin::Table, "reflectance override"};
        found = true;
      }
    if (!found) rep.warnings.push_back("reflectance override for unknown material '" + mat + "'");
  }
  if (options.material_table) apply_material_table(mesh.materials, *options.material_table, &rep.warnings);

  if (!raw.corner_normals.empty() && options.use_file_normals) {
    const auto bad = std::count_if(raw.corner_normals.begin(), raw.corner_normals.end(),
                                   [](const Vec3& n) { return n == Vec3(0.0); });
    if (bad > 0)
      rep.warnings.push_back(name + ": " + std::to_string(bad) + " face corner(s) have a zero normal: all normals computed from the faces");
  }
  finish_mesh(mesh, raw.corner_normals, options, &rep);
  if (mesh.triangles.empty())
    throw dl::InvalidArgument("scene '" + name + "' has no triangles" +
                              (read > 0 ? " left: all " + std::to_string(read) + " are degenerate (zero area)" : std::string{}));
  warn_defaulted_materials(mesh.materials, mesh.material_use(), &rep.warnings);
  mesh.glass_model = options.glass_model;
  mesh.sides = options.sides;
  const auto use = mesh.material_use();
  for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
    Material& m = mesh.materials[i];
    if (use[i] == 0) continue;
    if (m.kind != MaterialKind::Glass) continue;
    // A Fresnel pane reflects at its two surfaces even without absorption: τ_n ≤ (1 − r)/(1 + r).
    const double hi = options.glass_model == dl::GlazingModel::Fresnel ? dl::fresnel_max_transmittance(m.ior) : 1.0;
    if (m.transmittance > hi) {
      rep.warnings.push_back("material '" + m.name + "': glass transmittance " + dl::format_value(m.transmittance) +
                             " exceeds " + dl::format_value(hi) + ", the most a " + dl::to_string(options.glass_model) +
                             " pane of index " + dl::format_value(m.ior) + " transmits (its two surfaces reflect): using " +
                             dl::format_value(hi));
      m.transmittance = hi;
      m.source.transmittance.detail += " (limited to the lossless pane's " + dl::format_value(hi) + ")";
    }
  }
  // Embree traces in single precision: far from the origin a model loses detail (float steps 6 cm at 5e5 m).
  const Bounds b = mesh.bounds();
  const double far = std::max({std::abs(b.lo.x), std::abs(b.lo.y), std::abs(b.lo.z), std::abs(b.hi.x), std::abs(b.hi.y), std::abs(b.hi.z)});
  if (far > 1e5)
    rep.warnings.push_back("scene '" + name + "' reaches " + dl::format_value(far) + " m from the origin: single-precision rays resolve only " +
                           dl::format_value(far * 1.2e-7) + " m there; move the model near the origin");
  return mesh;
}

Mesh load_scene(const fs::path& path, dl::UpAxis up, double north_rad, const SceneLoadOptions& options,
                SceneLoadReport* report) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw dl::InvalidArgument("cannot read scene '" + path.string() + "': no such file");
  const auto format = scene_format_of(path);
  if (!format)
    throw dl::InvalidArgument("scene file '" + path.string() + "' has extension '" + path.extension().string() +
                              "'; valid: .obj, .gltf, .glb");
  auto read_whole = [](const fs::path& p) -> std::optional<std::string> {
    std::error_code e;
    if (!fs::is_regular_file(p, e)) return std::nullopt;
    std::ifstream in(p, std::ios::binary);
    if (!in) return std::nullopt;
    std::string s(static_cast<std::size_t>(fs::file_size(p, e)), '\0');
    if (e) return std::nullopt;
    in.read(s.data(), static_cast<std::streamsize>(s.size()));
    s.resize(static_cast<std::size_t>(in.gcount()));
    return s;
  };
  const auto bytes = read_whole(path);
  if (!bytes) throw dl::InvalidArgument("cannot read scene '" + path.string() + "'");
  const fs::path dir = path.parent_path();
  const SceneFileResolver resolver = [dir, read_whole](const std::string& name) -> std::optional<std::string> {
    const fs::path p(name);
    return read_whole(p.is_absolute() ? p : dir / p);
  };
  return load_scene_from_memory(*bytes, *format, path.string(), up, north_rad, options, report, resolver);
}

}  // namespace apps
