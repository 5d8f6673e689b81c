#pragma once
// The scene and sensor options shared by every program that loads a scene (study, transfer, render, view,
// animate) — one vocabulary, one default each:
//   SCENE (positional; --scene FILE is the same option)  --up auto|y|z  --north DEG  --units m|cm|mm|in|ft
//   --materials FILE.csv  --glass-model fresnel|tregenza-sharples  --sides two|file|one
//   --sensors FILE.csv | --grid-surface NAME | --grid-rect X0,Y0,X1,Y1   [--grid-height M] [--grid-spacing M]

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/conventions.hpp"

namespace apps {

struct SceneFrameOptions {
  std::string scene;          ///< the scene file (positional SCENE, or --scene FILE)
  std::string up = "auto";    ///< "auto" (glTF/GLB: y, OBJ: z), "y" or "z"
  double north_deg = 0.0;     ///< [−360, 360]
  std::string units = "m";    ///< length unit of the scene file: m, cm, mm, in, ft
  std::string materials;      ///< materials table CSV (empty = none)
  std::string glass_model = "fresnel";  ///< angular transmittance of glass materials (dl::GlazingModel)
  std::string sides = "two";            ///< which faces reflect: two, file, one (apps::SurfaceSides)
  void add_to(CLI::App& app);
  /// Throws dl::InvalidArgument naming the option, the value and the valid values/range (and when no
  /// scene is given).
  void validate() const;
  /// The up axis for this scene file (--up auto resolved by its extension, apps::conventional_up_axis).
  dl::UpAxis up_axis() const;
  /// "y" or "z": the resolved up axis, for outputs.
  std::string up_name() const;
  double north_rad() const { return dl::deg_to_rad(north_deg); }
  /// Length of one scene-file unit [m].
  double unit_m() const { return length_unit_m(units); }
  /// Validates, reads the materials table and loads the scene (prints nothing).
  Mesh load(SceneLoadReport* report = nullptr) const;
  /// Unless `quiet`: the load's warnings and one line with the triangle count, frame, units and bounding
  /// box (metres, world frame) on stderr. Call it once every input is read, so that bad input still gives
  /// exactly one line on stderr.
  void print_summary(const Mesh& mesh, const SceneLoadReport& report, bool quiet) const;
  /// {"file", "up", "up_option", "north_deg", "units", "materials_table", "glass_model", "sides", "bounding_box_m": {"min", "max", "size"}}.
  nlohmann::ordered_json summary_json(const Mesh& mesh) const;

 private:
  std::string m_program = "daylight";  ///< "daylight <subcommand>", for stderr lines
};

struct SensorOptions {
  std::string csv;
  std::string grid_surface;
  std::vector<double> grid_rect;  ///< X0,Y0,X1,Y1, world metres (with --north 0)
  double grid_height_m = 0.85;
  double grid_spacing_m = 0.5;
  void add_to(CLI::App& app);
  /// Number of sources given (0 or 1 after validate()).
  int sources() const;
  /// Throws unless at most one source is given (exactly one when `required`) and its values are valid.
  void validate(const SceneFrameOptions& frame, bool required) const;
  /// The sensors in the world frame (empty when no source is given); `mesh` is needed for --grid-surface.
  std::vector<Sensor> resolve(const Mesh& mesh, const SceneFrameOptions& frame) const;
  /// A one-line description of the source, for outputs.
  std::string description() const;
};

}  // namespace apps
