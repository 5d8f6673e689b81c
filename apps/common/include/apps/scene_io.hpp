#pragma once
// Scene loading (OBJ + MTL by our own reader, glTF 2.0 / GLB via tinygltf) into one triangle mesh in the
// ENU world frame (DESIGN.md §3), metres.
//
// Input is hostile: a non-finite coordinate or normal, an index out of range (OBJ indices, negative ones
// resolved against the vertices read so far; glTF accessor elements), a file that is not the format its
// extension says, a bad material value, a glTF node hierarchy that is not a tree, or a scene with no
// triangle left after degenerate removal is a dl::InvalidArgument with one line naming the file, the OBJ
// line (file:line) or the glTF object (accessor/mesh/primitive/node index) and the value.
//
// Frame and units: a file coordinate p becomes world_from_scene(unit_m · p, up, north) (glTF: after its
// node transforms, matrix or TRS through the hierarchy of every node of the default scene). glTF is
// metres by specification; `unit_m` still scales it (for exporters that write centimetres).
//
// Materials (apps/materials.hpp has the rules): reflectance ρ from MTL Kd / glTF baseColorFactor by the
// photopic weighting Y = 0.2126 R + 0.7152 G + 0.0722 B [ITU-R BT.709], transmittance, kind, index of
// refraction and sidedness, each with its source; overridden by name from a materials table.
// Vertex normals come from the file when every corner has one, otherwise they are computed: area-weighted
// face normals averaged over the triangles around a vertex whose normals lie within the smoothing angle of
// each other, so creases sharper than that angle split the vertex. Degenerate triangles (repeated or
// collinear corners, area below 1e-12 × bounding-box diagonal²) are counted and skipped.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/materials.hpp"
#include "daylight/conventions.hpp"
#include "daylight/transfer/transfer.hpp"

namespace apps {

/// Axis-aligned bounds [m]; empty when lo > hi.
struct Bounds {
  dl::Vec3 lo{std::numeric_limits<double>::infinity()};
  dl::Vec3 hi{-std::numeric_limits<double>::infinity()};
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  dl::Vec3 size() const { return empty() ? dl::Vec3(0.0) : hi - lo; }
};

/// Which faces of opaque surfaces reflect in the simulation (--sides): both (Radiance's convention, the
/// default: exported models have inconsistent normals), as each material's double_sided says (glTF
/// doubleSided; OBJ has no sidedness: both), or only the front (the side of the normal / the winding).
enum class SurfaceSides { Two, File, One };
SurfaceSides parse_surface_sides(std::string_view text);  ///< "two", "file", "one"; InvalidArgument otherwise

/// The optical data of one triangle, for the physics (see apps/materials.hpp for the meaning).
struct TriangleOptics {
  MaterialKind kind = MaterialKind::Opaque;
  double reflectance = 0.0;    ///< ρ [0, 1]
  double transmittance = 0.0;  ///< τ_n (glass) or diffuse τ (translucent) [0, 1]
  double ior = kDefaultIor;    ///< n [1, 5]
  bool double_sided = true;
};

/// A triangle mesh in the ENU world frame [m]. normals has one unit vector per position (vertices are
/// split where the normal differs). After load_scene every triangle has a valid material index.
struct Mesh {
  std::vector<dl::Vec3> positions;
  std::vector<dl::Vec3> normals;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<int> triangle_material;  ///< index into materials, per triangle
  std::vector<Material> materials;
  std::vector<int> triangle_object;    ///< index into objects (OBJ `o`/`g` name, glTF node/mesh name)
  std::vector<std::string> objects;
  /// The angular transmittance of the glass materials (SceneLoadOptions::glass_model).
  dl::GlazingModel glass_model = dl::GlazingModel::Fresnel;
  /// Which faces reflect (SceneLoadOptions::sides).
  SurfaceSides sides = SurfaceSides::Two;

  /// ρ of every triangle (materials[triangle_material[t]].reflectance; 0 without a material).
  std::vector<double> triangle_reflectances() const;
  /// τ of every triangle (0 without a material).
  std::vector<double> triangle_transmittances() const;
  /// Kind, ρ, τ, n and sidedness of every triangle, in the order of `triangles` (and of geometry()).
  std::vector<TriangleOptics> triangle_optics() const;
  /// The material of triangle t; nullptr when it has none (only for meshes not made by load_scene).
  const Material* material_of(std::size_t t) const;
  /// Triangles using each material (size materials.size()).
  std::vector<std::size_t> material_use() const;
  /// Bounding box of the positions [m, world frame].
  Bounds bounds() const;
  /// The ray-tracing view of this mesh for daylight::transfer: positions, normals, triangles, per-triangle
  /// ρ, and one pane (dl::Glazing: glass_model, τ_n = transmittance, n = ior) per glass material used.
  /// Translucent materials: triangle_diffuse_transmittance (they block rays and pass τ of one side's light on
  /// to the other, diffusely). Sidedness (triangle_one_sided) as `sides` says.
  dl::SceneGeometry geometry() const;
};

/// Length of one unit of a scene file in metres: "m" 1, "cm" 0.01, "mm" 0.001, "in" 0.0254, "ft" 0.3048
/// (international inch and foot). Throws dl::InvalidArgument naming `option` and the valid units.
double length_unit_m(std::string_view unit, std::string_view option = "--units");

struct SceneLoadOptions {
  /// Creases sharper than this split vertex normals [deg], [0, 180]. 0 = flat shading.
  double smoothing_angle_deg = 30.0;
  /// Use the file's normals when present (otherwise always compute).
  bool use_file_normals = true;
  /// Length of one file unit [m], [1e-6, 1e3] (length_unit_m of --units).
  double unit_m = 1.0;
  /// Materials table (--materials): overrides the file's materials by name, after reflectance_overrides.
  std::optional<MaterialTable> material_table;
  /// Reflectance overrides by material name (each ρ ∈ [0, 1]).
  std::map<std::string, double> reflectance_overrides;
  /// Reflectance of triangles without a material.
  double default_reflectance = kDefaultReflectance;
  /// Angular transmittance model of every glass material (--glass-model).
  dl::GlazingModel glass_model = dl::GlazingModel::Fresnel;
  SurfaceSides sides = SurfaceSides::Two;  ///< --sides
};

struct SceneLoadReport {
  std::size_t triangles_read = 0;
  std::size_t degenerate_triangles_skipped = 0;
  std::vector<std::string> warnings;  ///< e.g. loader warnings, unused overrides, defaulted materials
};

enum class SceneFormat { Obj, Gltf, Glb };
/// The format of a file name by its extension (.obj, .gltf, .glb; any case); nullopt for others.
std::optional<SceneFormat> scene_format_of(const std::filesystem::path& path);
/// The up axis a format's files have by convention: glTF/GLB +Y (fixed by the glTF 2.0 specification);
/// OBJ has none, and this project's OBJ scenes (references/scenes) are +Z up like the world frame.
dl::UpAxis conventional_up_axis(SceneFormat format);

/// Reads a file a scene refers to (an MTL library, a glTF external buffer) by its name as written in the
/// scene; nullopt when there is none.
using SceneFileResolver = std::function<std::optional<std::string>(const std::string& name)>;

/// Loads an .obj (with its .mtl files) or a .gltf/.glb file, converts it with units and
/// dl::world_from_scene(up, north). Throws dl::InvalidArgument with one clear message naming the file
/// (and line or glTF object, and the value) when it cannot be read, is not what its extension says, holds
/// a bad value or no triangle, or an option is out of range.
Mesh load_scene(const std::filesystem::path& path, dl::UpAxis up, double north_rad,
                const SceneLoadOptions& options = {}, SceneLoadReport* report = nullptr);

/// The same from the file's bytes; `name` stands for the file in messages; files the scene refers to
/// come from `resolver` (none when it is empty). Used by load_scene and by the fuzzers.
Mesh load_scene_from_memory(std::string_view bytes, SceneFormat format, const std::string& name, dl::UpAxis up,
                            double north_rad, const SceneLoadOptions& options = {}, SceneLoadReport* report = nullptr,
                            const SceneFileResolver& resolver = {});

/// Builds the normals, drops degenerate triangles and compacts vertices of a mesh given by positions and
/// triangles (normals ignored unless file_normals has one per corner, triangles.size() × 3).
/// Used by the loaders and by tests that build meshes in code.
void finish_mesh(Mesh& mesh, const std::vector<dl::Vec3>& file_normals_per_corner,
                 const SceneLoadOptions& options, SceneLoadReport* report);

/// Photopic luminance factor of a linear RGB triple: 0.2126 R + 0.7152 G + 0.0722 B, clamped to [0, 1].
double photopic_reflectance(double r, double g, double b);

/// "x [0, 4] y [0, 6] z [0, 3] m (4 × 6 × 3 m)": a mesh's bounds for messages.
std::string describe_bounds(const Bounds& b);

}  // namespace apps
