// Guards the unit-normal invariant the fuzz targets check (tests/fuzz/fuzz_targets.hpp): a file normal
// `vn 1e200 1e200 0` overflowed |n|² to infinity and normalised to (0, 0, 0); area weights of triangles at
// 1e150 m summed to infinity and normalised to NaN. Normalisation now rescales first, and the weights
// are relative where absolute ones could overflow. Inputs: tests/regression/inputs/obj/.

#include <gtest/gtest.h>

#include "apps/scene_io.hpp"
#include "daylight/error.hpp"

namespace {

apps::Mesh load(const std::string& obj) {
  return apps::load_scene_from_memory(obj, apps::SceneFormat::Obj, "t.obj", dl::UpAxis::PosZ, 0.0);
}

TEST(SceneNormalsExtremeMagnitudes, HugeAndTinyFileNormalsAreUnit) {
  for (const char* vn : {"vn 1e200 1e200 0", "vn 1e-200 0 1e-200", "vn 0 0 1e-320"}) {
    const auto m = load(std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + vn + "\nf 1//1 2//1 3//1\n");
    for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0, 1e-12) << vn;
  }
}

TEST(SceneNormalsExtremeMagnitudes, HugeTrianglesGetUnitNormalsOrAreDegenerate) {
  // Area ~1e300: finite, so kept; its smoothed normal must be a unit vector, not NaN.
  const auto m = load("v 0 0 0\nv 1e150 0 0\nv 0 1e150 0\nv 1e150 1e150 1e149\nf 1 2 3\nf 2 4 3\n");
  ASSERT_EQ(m.triangles.size(), 2u);
  for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
  // Area overflows (~1e600): degenerate, so the scene has no triangle left — an error, not NaN.
  EXPECT_THROW(load("v 1e300 0 0\nv -1e300 0 0\nv 0 1e300 0\nf 1 2 3\n"), dl::InvalidArgument);
}

}  // namespace
