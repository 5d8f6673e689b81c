#pragma once
// Surface materials of a scene: the optical data the daylight physics needs per surface, and for every
// value where it came from. Read from the scene file (MTL, glTF) by scene_io, overridden by name from a
// materials table (`--materials FILE`), listed in outputs (study's summary.json "materials").
//
// Kinds (the physics of glazing is not here; this is the data it takes):
//   opaque       reflects only: ρ (Lambertian photopic reflectance), τ = 0.
//   glass        specular transmission: τ = τ_n, the normal-incidence visible transmittance (EN 410 τ_v),
//                n = index of refraction (for the angular dependence and the Fresnel reflectance);
//                ρ is the file's diffuse part only (clear glass: usually ≈ 0).
//   translucent  diffuse transmission (frosted glass, fabric, membranes): τ = diffuse transmittance.
//
// From MTL (the rule, exactly):
//   ρ = (1 − a)·Y(Kd),  τ = a·Y(Tf),  with a = 1 − d when `d` is given, else `Tr` when given, else 0;
//   Tf absent = white (1 1 1). Y(r, g, b) = 0.2126 r + 0.7152 g + 0.0722 b [ITU-R BT.709]; `Kd xyz X Y Z`
//   gives Y directly. When both d and Tr are given and d + Tr ≠ 1 (some exporters write Tr as opacity),
//   d wins and a warning says so. So ρ + τ ≤ 1, and d = 1 (the default) leaves ρ = Y(Kd), τ = 0.
//   Kind: glass when τ > 0 and the material is not marked diffuse, translucent when τ > 0 and marked
//   diffuse (`illum 0` or `illum 1`: Wavefront's models without a specular highlight), else opaque.
//   n = Ni when Ni ∈ [1, 5]; another Ni is not used (exporters write Ni 0 on opaque materials): a glass
//   material without a usable Ni gets the default n and the warning below. A non-finite or unparsable
//   value, or a colour/fraction outside [0, 1], is an error naming file:line. MTL has no sidedness:
//   every MTL/OBJ material is two-sided.
// From glTF 2.0:
//   t = KHR_materials_transmission.transmissionFactor; without that extension and with alphaMode BLEND,
//   t = 1 − alpha (baseColorFactor[3]) as a fallback; ρ = (1 − t)·Y(baseColorFactor), τ = t·Y(baseColorFactor)
//   (glTF tints transmission by the base colour); KHR_materials_diffuse_transmission gives a translucent
//   material with τ = diffuseTransmissionFactor·Y(diffuseTransmissionColorFactor). Kind: glass when τ > 0
//   (translucent with the diffuse-transmission extension). n = KHR_materials_ior.ior (glTF default 1.5).
//   Two-sided = doubleSided (glTF default false). Textures are not read: a missing baseColorFactor is no
//   usable reflectance (glTF's default 1 is a multiplier of the texture, not a reflectance).
// A material used by triangles and lacking a value the physics needs (ρ; for glass also n) gets the
// program default and exactly one warning naming it and the defaults used.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace apps {

enum class MaterialKind { Opaque, Glass, Translucent };
std::string to_string(MaterialKind kind);
/// "opaque" | "glass" | "translucent" → kind; nullopt otherwise.
std::optional<MaterialKind> parse_material_kind(std::string_view text);

inline constexpr double kDefaultReflectance = 0.5;  ///< ρ of a material without a usable value
inline constexpr double kDefaultIor = 1.5;          ///< n: glTF's default; soda-lime float glass is 1.52

/// Where one material value came from.
struct ValueSource {
  enum class Origin {
    Default,        ///< this program's default (the value was missing or unusable)
    FormatDefault,  ///< the file format's value for an absent field (glTF ior 1.5, MTL d = 1, ...)
    File,           ///< a field of the scene file
    Table,          ///< the materials table (--materials) or a reflectance override
  };
  Origin origin = Origin::Default;
  std::string detail;  ///< which field and where: "MTL Kd, room.mtl:4", "glTF materials[2].doubleSided", ...
};
std::string to_string(ValueSource::Origin origin);

struct MaterialSources {
  ValueSource kind, reflectance, transmittance, ior, double_sided;
};

/// A surface material. The first two members stay name and ρ (aggregate initialisation {"grey", 0.5}).
struct Material {
  std::string name;
  double reflectance = kDefaultReflectance;  ///< ρ, Lambertian photopic reflectance, [0, 1]
  MaterialKind kind = MaterialKind::Opaque;
  double transmittance = 0.0;  ///< glass: τ_n at normal incidence; translucent: diffuse τ; [0, 1], 0 if opaque
  double ior = kDefaultIor;    ///< index of refraction n, [1, 5]
  bool double_sided = true;    ///< both faces are the surface (false: only the side the normal points to)
  MaterialSources source{};
};

/// One row of a materials table.
struct MaterialTableRow {
  std::string name;
  MaterialKind kind = MaterialKind::Opaque;
  double reflectance = 0.0;
  double transmittance = 0.0;
  std::optional<double> ior;
  std::optional<bool> double_sided;
  std::string where;  ///< "file:line"
};

struct MaterialTable {
  std::string source;  ///< the file name
  std::vector<MaterialTableRow> rows;
};

/// Reads a materials table: a CSV with a header row and columns name, kind (opaque | glass | translucent),
/// reflectance [0, 1], transmittance [0, 1] (0 for opaque, > 0 otherwise; ρ + τ ≤ 1), optional ior
/// [1, 5] and double_sided (true | false); an empty optional cell keeps the file's value. Throws
/// dl::InvalidArgument naming the file, line, field, value and valid range of the first bad cell.
MaterialTable read_material_table(const std::filesystem::path& path);
/// The same from text (`source` names it in messages).
MaterialTable parse_material_table(std::string_view text, const std::string& source);

/// Overrides the materials of that name by the table's rows; a row naming no material gives a warning.
void apply_material_table(std::vector<Material>& materials, const MaterialTable& table,
                          std::vector<std::string>* warnings);

/// One warning per used material (used[m] > 0 triangles) whose needed values (ρ; n for glass) are
/// program defaults (origin Default), naming it and the defaults used.
void warn_defaulted_materials(const std::vector<Material>& materials, const std::vector<std::size_t>& used,
                              std::vector<std::string>* warnings);

/// Every material with its values and their sources, for summaries (names and details made valid UTF-8,
/// a byte that is not becoming U+FFFD):
/// [{"name", "triangles", "kind", "reflectance", "transmittance", "ior", "double_sided",
///   "sources": {"kind": {"origin", "detail"}, ...}}, ...]. `used` as above (may be empty).
nlohmann::ordered_json materials_listing(const std::vector<Material>& materials, const std::vector<std::size_t>& used);

}  // namespace apps
