#pragma once
// Internal to apps::common: the format readers behind load_scene (scene_io.cpp). Each returns the mesh in
// the world frame with its materials (sources filled) and per-corner file normals; finish_mesh, the
// materials table and the checks common to all formats are applied by load_scene_from_memory.

#include <string>
#include <string_view>
#include <vector>

#include "apps/scene_io.hpp"

namespace apps::scene_detail {

/// File coordinates → world: p ↦ world_from_scene(unit_m · p, up, north).
struct Frame {
  dl::UpAxis up = dl::UpAxis::PosZ;
  double north_rad = 0.0;
  double unit_m = 1.0;
  dl::Vec3 point(const dl::Vec3& p) const { return dl::world_from_scene(unit_m * p, up, north_rad); }
  dl::Vec3 direction(const dl::Vec3& d) const { return dl::world_from_scene(d, up, north_rad); }
};

struct RawMesh {
  Mesh mesh;                          ///< positions (world), triangles, materials, objects
  std::vector<dl::Vec3> corner_normals;  ///< 3 per triangle (world), or empty when some corner has none
};

RawMesh read_obj(std::string_view text, const std::string& name, const Frame& frame, const SceneFileResolver& resolver,
                 std::vector<std::string>& warnings);

RawMesh read_gltf(std::string_view bytes, bool binary, const std::string& name, const Frame& frame,
                  const SceneFileResolver& resolver, std::vector<std::string>& warnings);

/// Y of linear RGB (ITU-R BT.709 weights), no clamping (inputs are validated in [0, 1]).
inline double luminance_factor(double r, double g, double b) {
  if (r == g && g == b) return r;  // a grey is itself (the weights sum to 1 only to rounding)
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

}  // namespace apps::scene_detail
