#include "apps/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "daylight/error.hpp"

namespace apps {

using dl::Vec3;

std::vector<Sensor> read_sensors_csv(const std::filesystem::path& path, dl::UpAxis up, double north_rad) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw dl::InvalidArgument("cannot open sensor file '" + path.string() + "' for reading");
  return read_sensors_csv(in, path.string(), up, north_rad);
}

std::vector<Sensor> read_sensors_csv(std::istream& in, const std::string& src, dl::UpAxis up, double north_rad) {
  dl::require_finite("north angle [rad]", north_rad);
  const CsvTable table = parse_csv(in, src);
  const std::size_t cx = table.require_column("x", src), cy = table.require_column("y", src),
                    cz = table.require_column("z", src), cnx = table.require_column("nx", src),
                    cny = table.require_column("ny", src), cnz = table.require_column("nz", src);
  if (table.rows.empty()) throw dl::InvalidArgument(src + ": no sensors (a header row and no data rows)");
  std::vector<Sensor> out;
  out.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const std::string what = src + ":" + std::to_string(table.row_lines[r]);
    const Vec3 p{parse_double(row[cx], what + " x"), parse_double(row[cy], what + " y"), parse_double(row[cz], what + " z")};
    const Vec3 n{parse_double(row[cnx], what + " nx"), parse_double(row[cny], what + " ny"),
                 parse_double(row[cnz], what + " nz")};
    const double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len))
      throw dl::InvalidArgument(what + ": sensor normal (" + dl::format_value(n.x) + ", " + dl::format_value(n.y) +
                                ", " + dl::format_value(n.z) + ") must be a non-zero finite vector");
    out.push_back({dl::world_from_scene(p, up, north_rad), glm::normalize(dl::world_from_scene(n / len, up, north_rad))});
  }
  return out;
}

void write_sensors_csv(const std::filesystem::path& path, const std::vector<Sensor>& sensors, dl::UpAxis up,
                       double north_rad) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.precision(17);
    out << "x,y,z,nx,ny,nz\n";
    for (const Sensor& s : sensors) {
      const Vec3 p = dl::scene_from_world(s.position, up, north_rad), n = dl::scene_from_world(s.normal, up, north_rad);
      out << p.x << ',' << p.y << ',' << p.z << ',' << n.x << ',' << n.y << ',' << n.z << '\n';
    }
  });
}

std::vector<Sensor> grid_on_rectangle(double x0_m, double y0_m, double x1_m, double y1_m, double z_m,
                                      double spacing_m) {
  dl::require_in_range("grid spacing [m]", spacing_m, 1e-6, 1e6, "m");
  dl::require_finite("grid height z [m]", z_m);
  if (!(x1_m > x0_m) || !(y1_m > y0_m))
    throw dl::InvalidArgument("grid rectangle [" + dl::format_value(x0_m) + ", " + dl::format_value(x1_m) + "] × [" +
                              dl::format_value(y0_m) + ", " + dl::format_value(y1_m) + "] m must have x1 > x0 and y1 > y0");
  const auto count = [&](double a, double b) {
    return static_cast<std::size_t>(std::floor((b - a) / spacing_m + 1e-9));
  };
  const std::size_t nx = std::max<std::size_t>(1, count(x0_m, x1_m)), ny = std::max<std::size_t>(1, count(y0_m, y1_m));
  if (nx * ny > 100'000'000) throw dl::InvalidArgument("grid of " + std::to_string(nx * ny) + " sensors exceeds 1e8");
  std::vector<Sensor> out;
  out.reserve(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      out.push_back({{x0_m + (static_cast<double>(i) + 0.5) * spacing_m, y0_m + (static_cast<double>(j) + 0.5) * spacing_m, z_m},
                     {0.0, 0.0, 1.0}});
  return out;
}

std::vector<Sensor> grid_on_surface(const Mesh& mesh, const std::string& surface, double height_m, double spacing_m) {
  dl::require_in_range("grid spacing [m]", spacing_m, 1e-6, 1e6, "m");
  dl::require_finite("grid height above the surface [m]", height_m);
  std::vector<std::size_t> tris;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int o = t < mesh.triangle_object.size() ? mesh.triangle_object[t] : -1;
    const int m = t < mesh.triangle_material.size() ? mesh.triangle_material[t] : -1;
    const bool named = (o >= 0 && static_cast<std::size_t>(o) < mesh.objects.size() && mesh.objects[static_cast<std::size_t>(o)] == surface) ||
                       (m >= 0 && static_cast<std::size_t>(m) < mesh.materials.size() &&
                        mesh.materials[static_cast<std::size_t>(m)].name == surface);
    if (named) tris.push_back(t);
  }
  if (tris.empty()) {
    std::string names;
    for (const auto& o : mesh.objects) names += (names.empty() ? "" : ", ") + o;
    for (const auto& m : mesh.materials) names += (names.empty() ? "" : ", ") + m.name;
    throw dl::InvalidArgument("grid surface '" + surface + "' names no object or material; valid: " + names);
  }
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t t : tris)
    for (auto v : mesh.triangles[t]) {
      const Vec3& p = mesh.positions[v];
      x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
    }
  std::vector<Sensor> out;
  if (!(x1 > x0) || !(y1 > y0)) throw dl::InvalidArgument("grid surface '" + surface + "' has no horizontal extent");
  for (const Sensor& cell : grid_on_rectangle(x0, y0, x1, y1, 0.0, spacing_m)) {
    double best_z = -std::numeric_limits<double>::infinity();
    for (std::size_t t : tris) {
      const Vec3 a = mesh.positions[mesh.triangles[t][0]], b = mesh.positions[mesh.triangles[t][1]],
                 c = mesh.positions[mesh.triangles[t][2]];
      const Vec3 n = glm::cross(b - a, c - a);
      if (n.z <= 0.5 * glm::length(n)) continue;  // faces up (normal within 60° of the zenith)
      // Barycentric coordinates of the vertical projection.
      const double d = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
      const double u = ((b.y - c.y) * (cell.position.x - c.x) + (c.x - b.x) * (cell.position.y - c.y)) / d;
      const double v = ((c.y - a.y) * (cell.position.x - c.x) + (a.x - c.x) * (cell.position.y - c.y)) / d;
      const double w = 1.0 - u - v;
      if (u < -1e-12 || v < -1e-12 || w < -1e-12) continue;
      best_z = std::max(best_z, u * a.z + v * b.z + w * c.z);
    }
    if (std::isfinite(best_z)) out.push_back({{cell.position.x, cell.position.y, best_z + height_m}, {0.0, 0.0, 1.0}});
  }
  if (out.empty()) throw dl::InvalidArgument("grid on surface '" + surface + "' at spacing " + dl::format_value(spacing_m) +
                                             " m holds no sensor (no upward-facing triangle under any cell)");
  return out;
}

}  // namespace apps
