#include "apps/sensor_options.hpp"

#include <algorithm>
#include <iostream>

#include "daylight/error.hpp"

namespace apps {

void SceneFrameOptions::add_to(CLI::App& app) {
  m_program = "daylight " + app.get_name();
  app.add_option("scene,--scene", scene, "Scene file: .obj (+ .mtl) or .gltf/.glb (positional SCENE or --scene FILE)");
  app.add_option("--up", up,
                 "Up axis of the scene file: auto, y or z. auto = y for glTF/GLB (fixed by the glTF 2.0 spec) and z for "
                 "OBJ (architectural CAD exports and the bundled scenes; OBJ has no convention)")
      ->capture_default_str();
  app.add_option("--north", north_deg, "Rotation of project north from true north, degrees clockwise [−360, 360]")
      ->capture_default_str();
  app.add_option("--units", units,
                 "Length unit of the scene file's coordinates: m, cm, mm, in, ft (glTF is metres by its spec; another unit "
                 "scales it, for exporters that ignore that). Sensor files and every other length option are metres")
      ->capture_default_str();
  app.add_option("--materials", materials,
                 "Materials table CSV (columns name, kind opaque|glass|translucent, reflectance, transmittance, optional "
                 "ior, double_sided): overrides the scene file's materials by name");
  app.add_option("--glass-model", glass_model,
                 "Angular transmittance of glass materials: fresnel (a clear pane of the material's index with the absorption "
                 "that gives its normal-incidence transmittance, as Radiance's glass) or tregenza-sharples (the clear-glass "
                 "polynomial of CIE 171:2006, scaled to it)")
      ->capture_default_str();
  app.add_option("--sides", sides,
                 "Which faces of opaque surfaces reflect: two (both, Radiance's convention: exported models have "
                 "inconsistent normals), file (each material's double_sided: glTF doubleSided, OBJ both), one (the front)")
      ->capture_default_str();
}

void SceneFrameOptions::validate() const {
  if (scene.empty()) throw dl::InvalidArgument("the scene file is required: SCENE (positional) or --scene FILE");
  if (up != "auto" && up != "y" && up != "z") throw dl::InvalidArgument("--up = '" + up + "' (valid: auto, y, z)");
  dl::require_in_range("--north", north_deg, -360.0, 360.0, "°");
  (void)length_unit_m(units, "--units");
  if (glass_model != "fresnel" && glass_model != "tregenza-sharples")
    throw dl::InvalidArgument("--glass-model = '" + glass_model + "' (valid: fresnel, tregenza-sharples)");
  (void)parse_surface_sides(sides);
}

dl::UpAxis SceneFrameOptions::up_axis() const {
  if (up == "y") return dl::UpAxis::PosY;
  if (up == "z") return dl::UpAxis::PosZ;
  const auto format = scene_format_of(scene);
  return format ? conventional_up_axis(*format) : dl::UpAxis::PosZ;
}

std::string SceneFrameOptions::up_name() const { return up_axis() == dl::UpAxis::PosY ? "y" : "z"; }

Mesh SceneFrameOptions::load(SceneLoadReport* report) const {
  validate();
  SceneLoadOptions options;
  options.unit_m = unit_m();
  options.glass_model = dl::parse_glazing_model(glass_model);
  options.sides = parse_surface_sides(sides);
  if (!materials.empty()) options.material_table = read_material_table(materials);
  return load_scene(scene, up_axis(), north_rad(), options, report);
}

void SceneFrameOptions::print_summary(const Mesh& mesh, const SceneLoadReport& report, bool quiet) const {
  if (quiet) return;
  for (const auto& w : report.warnings) std::cerr << m_program << ": warning: " << w << "\n";
  std::cerr << m_program << ": scene " << scene << ": " << mesh.triangles.size() << " triangles, " << mesh.materials.size()
            << " materials; up " << up_name() << (up == "auto" ? " (auto)" : "") << ", units " << units << ", north "
            << dl::format_value(north_deg) << "°; bounding box " << describe_bounds(mesh.bounds()) << "\n";
}

nlohmann::ordered_json SceneFrameOptions::summary_json(const Mesh& mesh) const {
  const Bounds b = mesh.bounds();
  const dl::Vec3 d = b.size();
  nlohmann::ordered_json j;
  j["file"] = scene;
  j["up"] = up_name();
  j["up_option"] = up;
  j["north_deg"] = north_deg;
  j["units"] = units;
  j["materials_table"] = materials.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(materials);
  j["glass_model"] = glass_model;
  j["sides"] = sides;
  j["bounding_box_m"] = {{"frame", "world ENU (x east, y north, z up)"},
                         {"min", {b.lo.x, b.lo.y, b.lo.z}},
                         {"max", {b.hi.x, b.hi.y, b.hi.z}},
                         {"size", {d.x, d.y, d.z}}};
  return j;
}

void SensorOptions::add_to(CLI::App& app) {
  app.add_option("--sensors", csv, "Sensor CSV with columns x,y,z,nx,ny,nz (scene frame, metres)");
  app.add_option("--grid-surface", grid_surface, "Generate a work-plane grid over the upward faces of this object or material name");
  app.add_option("--grid-rect", grid_rect, "Generate a grid over the rectangle X0,Y0,X1,Y1 (world metres, facing up)")->delimiter(',');
  app.add_option("--grid-height", grid_height_m, "Height of the generated grid above the surface (or z of --grid-rect), m [−1000, 1000]")
      ->capture_default_str();
  app.add_option("--grid-spacing", grid_spacing_m, "Spacing of the generated grid, m [0.01, 100]")->capture_default_str();
}

int SensorOptions::sources() const {
  return (csv.empty() ? 0 : 1) + (grid_surface.empty() ? 0 : 1) + (grid_rect.empty() ? 0 : 1);
}

void SensorOptions::validate(const SceneFrameOptions& frame, bool required) const {
  const int n = sources();
  if (n > 1 || (required && n == 0))
    throw dl::InvalidArgument(std::string("give ") + (required ? "exactly" : "at most") +
                              " one of --sensors FILE, --grid-surface NAME, --grid-rect X0,Y0,X1,Y1");
  if (!grid_rect.empty() && grid_rect.size() != 4)
    throw dl::InvalidArgument("--grid-rect needs 4 numbers X0,Y0,X1,Y1 (metres), got " + std::to_string(grid_rect.size()));
  if (!grid_rect.empty() && frame.north_deg != 0.0)
    throw dl::InvalidArgument("--grid-rect is axis-aligned in the world frame: use it with --north 0, or --sensors");
  dl::require_in_range("--grid-height", grid_height_m, -1000.0, 1000.0, "m");
  dl::require_in_range("--grid-spacing", grid_spacing_m, 0.01, 100.0, "m");
}

std::vector<Sensor> SensorOptions::resolve(const Mesh& mesh, const SceneFrameOptions& frame) const {
  if (!csv.empty()) return read_sensors_csv(csv, frame.up_axis(), frame.north_rad());
  if (!grid_surface.empty()) return grid_on_surface(mesh, grid_surface, grid_height_m, grid_spacing_m);
  if (!grid_rect.empty())
    return grid_on_rectangle(std::min(grid_rect[0], grid_rect[2]), std::min(grid_rect[1], grid_rect[3]),
                             std::max(grid_rect[0], grid_rect[2]), std::max(grid_rect[1], grid_rect[3]),
                             grid_height_m, grid_spacing_m);
  return {};
}

std::string SensorOptions::description() const {
  if (!csv.empty()) return csv;
  if (!grid_surface.empty()) return "grid on " + grid_surface;
  if (!grid_rect.empty()) return "grid on a rectangle";
  return "none";
}

}  // namespace apps
