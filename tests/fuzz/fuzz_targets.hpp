#pragma once
// The fuzzed readers, one function per target: each feeds the bytes to a reader the way a file would
// reach it, accepts dl::InvalidArgument (the only way bad input may fail) and checks the invariants of
// what it returns (aborting when one fails, so the fuzzer reports it). Shared by the libFuzzer targets
// (tests/fuzz/*_fuzz.cpp) and by the regression test that replays the seed corpora and the crash inputs
// in every build (tests/regression/fuzz_corpus_replay_test.cpp).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "apps/materials.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/sun_batch.hpp"
#include "apps/transfer_cache.hpp"
#include "daylight/error.hpp"

namespace fuzz {

inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline bool finite(const dl::Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What load_scene promises: triangles, finite positions, unit normals, valid indices and materials.
inline void check_mesh(const apps::Mesh& m) {
  require(!m.triangles.empty(), "a loaded scene has triangles");
  require(m.normals.size() == m.positions.size(), "one normal per position");
  require(m.triangle_material.size() == m.triangles.size(), "one material index per triangle");
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    require(finite(m.positions[i]), "finite positions");
    require(std::abs(glm::length(m.normals[i]) - 1.0) < 1e-6, "unit normals");
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    for (auto v : m.triangles[t]) require(v < m.positions.size(), "triangle indices in range");
    require(m.material_of(t) != nullptr, "every triangle has a material");
  }
  for (const auto& mat : m.materials) {
    require(mat.reflectance >= 0.0 && mat.reflectance <= 1.0, "reflectance in [0, 1]");
    require(mat.transmittance >= 0.0 && mat.transmittance <= 1.0, "transmittance in [0, 1]");
    require(mat.reflectance + mat.transmittance <= 1.0 + 1e-9, "reflectance + transmittance <= 1");
    require(mat.ior >= 1.0 && mat.ior <= 5.0, "ior in [1, 5]");
    require((mat.kind == apps::MaterialKind::Opaque) == (mat.transmittance == 0.0), "opaque exactly when tau = 0");
  }
  (void)m.geometry();
  (void)apps::materials_listing(m.materials, m.material_use()).dump();
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// OBJ text, optionally followed by "\n#MTL\n" and the text every `mtllib` gets.
inline void obj(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = text(data, size);
  const auto sep = all.find("\n#MTL\n");
  const std::string_view obj = all.substr(0, sep);
  const std::optional<std::string> mtl =
      sep == std::string_view::npos ? std::nullopt : std::optional<std::string>(std::string(all.substr(sep + 6)));
  const apps::SceneFileResolver resolver = [&](const std::string&) { return mtl; };
  try {
    check_mesh(apps::load_scene_from_memory(obj, apps::SceneFormat::Obj, "fuzz.obj", dl::UpAxis::PosZ, 0.3, {}, nullptr, resolver));
  } catch (const dl::InvalidArgument&) {
  }
}

// A .glb when the bytes start with its magic, else a .gltf; optionally followed by "\n#BIN\n" and the
// bytes every external file (buffer, image) gets.
inline void gltf(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = text(data, size);
  const auto sep = all.find("\n#BIN\n");
  const std::string_view file = all.substr(0, sep);
  const std::optional<std::string> external =
      sep == std::string_view::npos ? std::nullopt : std::optional<std::string>(std::string(all.substr(sep + 6)));
  const apps::SceneFileResolver resolver = [&](const std::string&) { return external; };
  const bool glb = file.substr(0, 4) == "glTF";
  apps::SceneLoadOptions options;
  options.unit_m = 0.01;
  try {
    check_mesh(apps::load_scene_from_memory(file, glb ? apps::SceneFormat::Glb : apps::SceneFormat::Gltf,
                                            glb ? "fuzz.glb" : "fuzz.gltf", dl::UpAxis::PosY, -0.5, options, nullptr, resolver));
  } catch (const dl::InvalidArgument&) {
  }
}

inline void sensors_csv(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(text(data, size))};
  try {
    for (const auto& s : apps::read_sensors_csv(in, "fuzz.csv", dl::UpAxis::PosY, 0.7)) {
      require(finite(s.position), "finite sensor positions");
      require(std::abs(glm::length(s.normal) - 1.0) < 1e-9, "unit sensor normals");
    }
  } catch (const dl::InvalidArgument&) {
  }
}

inline void sun_batch(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(text(data, size))};
  std::ostringstream out;
  try {
    const auto algorithm = size % 2 ? dl::SunAlgorithm::Fast : dl::SunAlgorithm::Spa;  // both tiers
    const auto r = apps::run_sun_batch(in, "fuzz.csv", algorithm, out);
    require(r.failed <= r.rows, "failed rows <= rows");
  } catch (const dl::InvalidArgument&) {
  }
}

inline void transfer_cache(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(text(data, size))};
  const auto r = apps::read_transfer_stream(in, size, "fuzz.dltransfer", 0);
  if (r.status != apps::CacheStatus::Valid) {
    require(!r.message.empty(), "an invalid file says why");
    return;
  }
  for (const auto& [name, field] : r.file.fields) require(field.consistent(), "fields of a valid file are consistent");
  try {
    (void)apps::merge_transfer_shards({r.file});
  } catch (const dl::InvalidArgument&) {
  }
}

inline void materials_table(const std::uint8_t* data, std::size_t size) {
  try {
    const auto t = apps::parse_material_table(text(data, size), "fuzz.csv");
    std::vector<apps::Material> mats(2);
    mats[0].name = "a";
    mats[1].name = "glass";
    apps::apply_material_table(mats, t, nullptr);
    for (const auto& row : t.rows) {
      require(row.reflectance >= 0.0 && row.reflectance <= 1.0 && row.transmittance >= 0.0 && row.transmittance <= 1.0,
              "table values in range");
      require(!row.ior || (*row.ior >= 1.0 && *row.ior <= 5.0), "table ior in range");
    }
  } catch (const dl::InvalidArgument&) {
  }
}

}  // namespace fuzz
