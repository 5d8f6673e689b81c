// Transfer vs the brute-force reference on the side-lit room (references/scenes/sidelit_room.obj, the
// reference scene of ../shared/references/scenes.md) under the CIE overcast sky: daylight factors of the
// study's default settings within a few percent of the path tracer.

#include <gtest/gtest.h>

#include <cmath>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/transfer_data.hpp"

namespace {

using dl::Vec3;

constexpr double kLz = 10000.0;                    // [cd/m²], any level (DF is relative)
constexpr double kMeanRelTolerance = 0.03;         // mean |ΔDF|/DF over the sensors
constexpr double kSensorRelTolerance = 0.08;       // any one sensor, plus 3 σ of the reference

TEST(TransferRoom, DefaultsAgainstBruteForce) {
  const std::string dir = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/";
  const auto mesh = apps::load_scene(dir + "sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto all = apps::read_sensors_csv(dir + "sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  std::vector<dl::SamplePoint> pts;
  for (std::size_t i = 0; i < all.size(); i += 8) pts.push_back({all[i].position, all[i].normal});
  const dl::SceneGeometry g = mesh.geometry();
  const auto t = dl::compute_sensor_transfer(g, pts, {});
  const double E_h = 7.0 * dl::kPi / 9.0 * kLz, Lg = 0.2 * E_h / dl::kPi;
  std::vector<double> c(9, 0.0);
  c[0] = kLz * std::sqrt(4.0 * dl::kPi) / 3.0;
  c[2] = 2.0 * kLz / 3.0 * std::sqrt(4.0 * dl::kPi / 3.0);
  const dl::RayScene scene(g);
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = [](const Vec3& d) { return kLz * (1.0 + 2.0 * d.z) / 3.0; };
  sky.ground_luminance_cd_m2 = Lg;
  dl::ReferenceSettings rs;
  rs.paths = 60000;
  rs.bounces = 12;
  const auto ref = dl::reference_illuminance(scene, pts, sky, rs);
  double mean = 0.0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const double e = dl::illuminance_lx(t.sensors, p, c, Lg), er = ref.parts[p].total_lx();
    EXPECT_NEAR(e, er, kSensorRelTolerance * er + 3.0 * ref.standard_error_lx[p]) << p;
    mean += std::abs(e - er) / er / static_cast<double>(pts.size());
  }
  EXPECT_LT(mean, kMeanRelTolerance);
}

}  // namespace
