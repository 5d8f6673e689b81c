// Unit tests of daylight::transfer: unshadowed transfer, what is simulated, determinism, sun visibility.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "../support/transfer_test_scenes.hpp"
#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/transfer_data.hpp"

namespace {

using dl::Vec3;
using namespace transfer_test;

constexpr double kQuadratureTolerance = 1e-12;  // dimensionless transfer coefficients

TEST(UnshadowedTransfer, ZenithNormalEqualsClampedCosine) {
  // For n = +z the horizon clip coincides with the cosine clip: T = (Â_l/π) Y(z) [Ramamoorthi2001].
  const int bands = 8;
  std::vector<double> t(64), ref(64);
  double tg = -1.0;
  dl::unshadowed_transfer(bands, {0, 0, 1}, t, tg);
  dl::sh::clamped_cosine_transfer(bands, {0, 0, 1}, ref);
  for (int i = 0; i < 64; ++i) EXPECT_NEAR(t[static_cast<std::size_t>(i)], ref[static_cast<std::size_t>(i)], kQuadratureTolerance) << i;
  EXPECT_EQ(tg, 0.0);
}

TEST(UnshadowedTransfer, DcTermIsTheSkyViewFactor) {
  // T_0 = Y_0 (1 + n_z)/2 and T_g = (1 − n_z)/2 (configuration factors of a tilted plane to the upper and
  // lower hemispheres); together they sum to Y_0·1 + ... i.e. T_0/Y_0 + T_g = 1.
  const double y0 = 1.0 / std::sqrt(4.0 * dl::kPi);
  for (const Vec3 n : {Vec3{1, 0, 0}, Vec3{0, -0.6, 0.8}, Vec3{0.3, 0.4, -0.866}, Vec3{0, 0, -1}}) {
    const Vec3 u = glm::normalize(n);
    std::vector<double> t(9);
    double tg = 0.0;
    dl::unshadowed_transfer(3, u, t, tg);
    EXPECT_NEAR(t[0], y0 * 0.5 * (1.0 + u.z), kQuadratureTolerance);
    EXPECT_NEAR(tg, 0.5 * (1.0 - u.z), kQuadratureTolerance);
  }
}

TEST(UnshadowedTransfer, MatchesBruteQuadratureForTiltedNormal) {
  // Independent check: a fine Gauss–Legendre × uniform-φ grid over the whole sphere (sh::Quadrature) of
  // Y_i H max(n·ω, 0)/π converges slowly (the integrand has kinks) — 1e-4 at this size.
  const Vec3 n = glm::normalize(Vec3{0.5, -0.2, 0.3});
  const int bands = 4;
  std::vector<double> t(16);
  double tg = 0.0;
  dl::unshadowed_transfer(bands, n, t, tg);
  dl::sh::Quadrature q(bands, 400, 800);
  std::vector<double> f(static_cast<std::size_t>(q.size()));
  for (int k = 0; k < q.size(); ++k) {
    const Vec3 d = q.directions()[static_cast<std::size_t>(k)];
    f[static_cast<std::size_t>(k)] = d.z > 0.0 ? std::max(0.0, glm::dot(n, d)) / dl::kPi : 0.0;
  }
  std::vector<double> c(16);
  q.project(f, c);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(t[static_cast<std::size_t>(i)], c[static_cast<std::size_t>(i)], 1e-4) << i;
}

TEST(Transfer, EmptySceneIsAnalyticWithoutRays) {
  dl::SceneGeometry g;
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}, {{1, 2, 3}, {1, 0, 0}}};
  dl::TransferSettings s;
  s.bands = 3;
  const auto r = dl::compute_transfer(scene, pts, s);
  EXPECT_EQ(r.stats.occlusion_rays + r.stats.closest_hit_rays, 0u);
  EXPECT_EQ(r.stats.points_without_rays, 2u);
  std::vector<double> t(9);
  double tg;
  dl::unshadowed_transfer(3, {1, 0, 0}, t, tg);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(r.sensors.sky_row(1)[i], t[i]);
  EXPECT_EQ(r.sensors.ground[1], tg);
}

TEST(Transfer, NothingAboveTheHorizonMeansNoRays) {
  // A ground quad below a sensor facing up: the box of the scene is behind the sensor's plane.
  dl::SceneGeometry g;
  add_quad(g, {-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}, 0.2);
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{0, 0, 1}, {0, 0, 1}}};
  const auto r = dl::compute_transfer(scene, pts, {});
  EXPECT_EQ(r.stats.points_without_rays, 1u);  // the sensor; no gather reaches the quad's vertices:
  EXPECT_EQ(r.stats.vertex_points, 0u);         // their sides are not computed
  EXPECT_EQ(r.stats.occlusion_rays + r.stats.closest_hit_rays, 0u);
}

TEST(Transfer, RaysThatCannotMeetTheSceneAreNotTraced) {
  dl::SceneGeometry g;
  add_box_outward(g, {2, -0.5, 0}, {3, 0.5, 1}, 0.0);
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{0, 0, 0.01}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.rays = 512;
  s.bounces = 0;
  const auto r = dl::compute_transfer(scene, pts, s);
  EXPECT_GT(r.stats.rays_skipped_outside_bounds, 400u);
  EXPECT_EQ(r.stats.occlusion_rays + r.stats.rays_skipped_outside_bounds, 512u);
}

TEST(Transfer, ZeroReflectanceSkipsTheBouncePass) {
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1, 0.0);
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{1, 1, 0.5}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.bounces = 3;
  const auto r = dl::compute_transfer(scene, pts, s);
  EXPECT_TRUE(r.stats.bounce_skipped_zero_reflectance);
  EXPECT_EQ(r.stats.closest_hit_rays, 0u);
  EXPECT_EQ(r.stats.vertex_points, 0u);
  EXPECT_EQ(r.sensors.sky, r.sensors_direct.sky);
}

dl::SceneGeometry small_room() {
  dl::SceneGeometry g;
  add_open_box_inward(g, 3, 4, 2.5, 0.5);
  add_quad(g, {0, 0, 2.5}, {0, 4, 2.5}, {2, 4, 2.5}, {2, 0, 2.5}, 0.7);  // partial ceiling, facing down
  return dl::refine_geometry(g, 0.5);
}

TEST(Transfer, ClosedZeroThicknessBoxDoesNotLeak) {
  // Six inward quads of zero thickness meeting at edges and corners: no light gets in, at sensors or at the
  // vertices (which sit on the corners), for large and tiny boxes (scale-aware ε).
  for (const double size : {1e-2, 3.0, 2000.0}) {
    dl::SceneGeometry g;
    add_open_box_inward(g, size, size, size, 0.5);
    add_quad(g, {0, 0, size}, {0, size, size}, {size, size, size}, {size, 0, size}, 0.5);  // lid, facing down
    const dl::RayScene scene(g);
    std::vector<dl::SamplePoint> pts{{{0.5 * size, 0.5 * size, 0.0}, {0, 0, 1}},      // on the floor
                                     {{1e-3 * size, 1e-3 * size, 1e-3 * size}, {1, 1, 1}}};  // in a corner
    dl::TransferSettings s;
    s.rays = 2048;
    s.bounces = 1;
    s.vertex_output = true;
    const auto r = dl::compute_transfer(scene, pts, s);
    for (std::size_t p = 0; p < pts.size(); ++p) {
      for (double t : r.sensors.sky_row(p)) EXPECT_EQ(t, 0.0) << size;
      EXPECT_EQ(r.sensors.ground[p], 0.0) << size;
    }
    for (double t : r.vertices.sky) EXPECT_EQ(t, 0.0) << size;
    for (double t : r.vertices.ground) EXPECT_EQ(t, 0.0) << size;
  }
}

TEST(Transfer, PointOnASurfaceDoesNotShadowItself) {
  // A sensor exactly on a big floor quad, and the quad's own vertices: nothing above them, so the
  // transfer is the open sky's (a self-hit would remove light).
  dl::SceneGeometry g;
  add_quad(g, {-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}, 0.3);
  add_box_outward(g, {10, 10, 0}, {11, 11, 1}, 0.3);  // something in the scene, far away
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{0.123, -0.456, 0.0}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.rays = 1024;
  s.bounces = 0;
  const auto r = dl::compute_transfer(scene, pts, s);
  std::vector<double> t(9);
  double tg;
  dl::unshadowed_transfer(3, {0, 0, 1}, t, tg);
  // The box hides a little of the sky: T_0 stays within its solid angle of the open value, never drops more.
  EXPECT_NEAR(r.sensors.sky_row(0)[0], t[0], 1e-3 * t[0]);
  EXPECT_LE(r.sensors.sky_row(0)[0], t[0]);
  EXPECT_GT(r.stats.occlusion_rays, 0u);
}

TEST(Transfer, IdenticalForOneAndTwoThreads) {
  const dl::RayScene scene(small_room());
  std::vector<dl::SamplePoint> pts;
  for (int i = 0; i < 20; ++i) pts.push_back({{0.2 + 0.13 * i, 0.3 + 0.17 * i, 0.8}, {0, 0, 1}});
  for (auto mode : {dl::DirectionMode::PerPoint, dl::DirectionMode::SharedPerNormal}) {
    dl::TransferSettings s;
    s.bands = 4;
    s.rays = 64;
    s.bounces = 2;
    s.vertex_output = true;
    s.direction_mode = mode;
    s.threads = 1;
    const auto a = dl::compute_transfer(scene, pts, s);
    s.threads = 2;
    const auto b = dl::compute_transfer(scene, pts, s);
    EXPECT_EQ(a.sensors.sky, b.sensors.sky);
    EXPECT_EQ(a.sensors.ground, b.sensors.ground);
    EXPECT_EQ(a.vertices.sky, b.vertices.sky);
    EXPECT_GT(a.stats.closest_hit_rays, 0u);
  }
}

TEST(Transfer, BouncesAddLightMonotonically) {
  const dl::RayScene scene(small_room());
  std::vector<dl::SamplePoint> pts{{{1.5, 2, 0.8}, {0, 0, 1}}};
  const auto sky = uniform_sky_coefficients(1000.0, 3);
  double prev = -1.0;
  for (int k = 0; k <= 3; ++k) {
    dl::TransferSettings s;
    s.rays = 128;
    s.bounces = k;
    const auto r = dl::compute_transfer(scene, pts, s);
    const double e = dl::illuminance_lx(r.sensors, 0, sky, 1000.0);
    EXPECT_GT(e, prev) << k;
    prev = e;
    EXPECT_EQ(r.stats.vertex_bounce_passes, k > 0 ? k - 1 : 0);
  }
}

// The small room beside an outward box on a ground: the outer faces of the walls, the box and the ground
// are reached through the roof opening with little importance.
dl::SceneGeometry room_with_neighbour() {
  dl::SceneGeometry g;
  add_open_box_inward(g, 3, 4, 2.5, 0.5);
  add_quad(g, {0, 0, 2.5}, {0, 4, 2.5}, {2, 4, 2.5}, {2, 0, 2.5}, 0.7);
  add_quad(g, {-10, -10, -0.01}, {13, -10, -0.01}, {13, 14, -0.01}, {-10, 14, -0.01}, 0.2);  // ground
  add_box_outward(g, {5, 0, 0}, {7, 4, 6}, 0.4, false);
  return dl::refine_geometry(g, 0.5);
}

std::vector<dl::SamplePoint> room_sensors() {
  std::vector<dl::SamplePoint> pts;
  for (int i = 0; i < 12; ++i) pts.push_back({{0.3 + 0.2 * i, 0.4 + 0.27 * i, 0.8}, {0, 0, 1}});
  return pts;
}

TEST(Transfer, SideImportanceBudgetLeavesOutOnlyWhatItMeasures) {
  // A budget leaves out the least important vertex sides: fewer sides, less light at every sensor (the
  // same rays; a left-out side counts as black), and the sensors' mean loss within the first-order
  // figure Σ_left-out I(s) E_s ≤ dropped_importance × max E_s, with E_s/π ≤ 1 in a furnace of radiance 1
  // (sky and ground; ρ < 1).
  const dl::RayScene scene(room_with_neighbour());
  const auto pts = room_sensors();
  dl::TransferSettings s;
  s.rays = 64;
  s.sensor_rays = 512;
  s.bounces = 4;
  const auto all = dl::compute_transfer(scene, pts, s);
  EXPECT_EQ(all.stats.sides_below_importance, 0u);
  EXPECT_EQ(all.stats.dropped_importance, 0.0);
  s.side_importance = 1e-3;
  const auto some = dl::compute_transfer(scene, pts, s);
  EXPECT_LT(some.stats.vertex_points, all.stats.vertex_points);
  EXPECT_GT(some.stats.sides_below_importance, 0u);
  EXPECT_GT(some.stats.dropped_importance, 0.0);
  EXPECT_LE(some.stats.dropped_importance, s.side_importance);
  // E/π under radiance 1 everywhere: 2√π T_0 + T_g.
  auto e = [](const dl::TransferField& f, std::size_t p) { return 2.0 * std::sqrt(dl::kPi) * f.sky_row(p)[0] + f.ground[p]; };
  double loss = 0.0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_LE(e(some.sensors, p), e(all.sensors, p) + kQuadratureTolerance) << p;
    loss += (e(all.sensors, p) - e(some.sensors, p)) / static_cast<double>(pts.size());
  }
  EXPECT_GT(loss, 0.0);
  EXPECT_LE(loss, some.stats.dropped_importance);
  // Thread-independent.
  s.threads = 1;
  const auto one = dl::compute_transfer(scene, pts, s);
  s.threads = 2;
  const auto two = dl::compute_transfer(scene, pts, s);
  EXPECT_EQ(one.sensors.sky, two.sensors.sky);
  EXPECT_EQ(one.stats.vertex_points, two.stats.vertex_points);
}

TEST(Transfer, ActivationSensorsMakeAShardTheWholesPart) {
  // A shard (sensors [4, 8) of 12) that activates the vertex sides from all the sensors computes the same
  // sides and numbers as the whole for its sensors, bit for bit, also with a side importance budget.
  const dl::RayScene scene(room_with_neighbour());
  const auto all = room_sensors();
  dl::TransferSettings s;
  s.rays = 64;
  s.sensor_rays = 256;
  s.bounces = 3;
  s.side_importance = 1e-3;
  const auto whole = dl::compute_transfer(scene, all, s);
  const std::vector<dl::SamplePoint> part(all.begin() + 4, all.begin() + 8);
  s.point_index_offset = 4;
  s.activation_sensors = all;
  const auto shard = dl::compute_transfer(scene, part, s);
  EXPECT_EQ(shard.stats.vertex_points, whole.stats.vertex_points);
  for (std::size_t p = 0; p < part.size(); ++p) {
    for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(shard.sensors.sky_row(p)[i], whole.sensors.sky_row(p + 4)[i]) << p;
    EXPECT_EQ(shard.sensors.ground[p], whole.sensors.ground[p + 4]) << p;
  }
  s.point_index_offset = 10;  // [10, 14) is not within the 12
  EXPECT_THROW(dl::compute_transfer(scene, part, s), dl::InvalidArgument);
}

TEST(Transfer, ProgressReachesOneAndCancelThrows) {
  const dl::RayScene scene(small_room());
  std::vector<dl::SamplePoint> pts(50, dl::SamplePoint{{1, 1, 1}, {0, 0, 1}});
  double last = 0.0;
  dl::TransferSettings s;
  s.rays = 16;
  dl::compute_transfer(scene, pts, s, [&](double f) { last = f; return true; });
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_THROW(dl::compute_transfer(scene, pts, s, [](double) { return false; }), dl::Cancelled);
}

TEST(Transfer, BadSettingsAreRejected) {
  const dl::RayScene scene(small_room());
  std::vector<dl::SamplePoint> pts{{{1, 1, 1}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.bands = 0;
  EXPECT_THROW(dl::compute_transfer(scene, pts, s), dl::InvalidArgument);
  s.bands = 3;
  s.rays = 0;
  EXPECT_THROW(dl::compute_transfer(scene, pts, s), dl::InvalidArgument);
  s.side_importance = 1.5;
  EXPECT_THROW(dl::compute_transfer(scene, pts, s), dl::InvalidArgument);
  s.side_importance = 0.0;
  std::vector<dl::SamplePoint> bad{{{1, 1, 1}, {0, 0, 0}}};
  EXPECT_THROW(dl::compute_transfer(scene, bad, {}), dl::InvalidArgument);
}

TEST(RefineGeometry, KeepsAreaAndBoundsEdges) {
  dl::SceneGeometry g;
  add_quad(g, {0, 0, 0}, {4, 0, 0}, {4, 6, 0}, {0, 6, 0}, 0.2);
  const auto r = dl::refine_geometry(g, 0.5);
  double area = 0.0, longest = 0.0;
  for (const auto& t : r.triangles) {
    const Vec3 a = r.positions[t[0]], b = r.positions[t[1]], c = r.positions[t[2]];
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
    longest = std::max({longest, glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    EXPECT_GT(glm::cross(b - a, c - a).z, 0.0);  // winding kept
  }
  EXPECT_NEAR(area, 24.0, 1e-9);
  EXPECT_LE(longest, 0.5 + 1e-12);
  EXPECT_EQ(r.triangles.size(), r.triangle_reflectance.size());
  EXPECT_LT(r.positions.size(), 2 * r.triangles.size());  // shared vertices are merged
}

TEST(SunVisibility, OpenShadowedAndPenumbra) {
  dl::SceneGeometry g;
  add_quad(g, {-1, -1, 2}, {-1, 1, 2}, {1, 1, 2}, {1, -1, 2}, 0.5);  // roof facing down at z = 2, x ∈ [−1, 1]
  const dl::RayScene scene(g);
  const Vec3 sun = glm::normalize(Vec3{0.0, 0.0, 1.0});
  std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}, {{5, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}},
                                   {{0, 0, 0}, {0, 0, -1}}};
  std::vector<double> v(4);
  dl::SunSettings ss;
  ss.disc_samples = 256;
  dl::sun_visibility(scene, pts, sun, 0.1, ss, v);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 1.0);
  EXPECT_NEAR(v[2], 0.5, 0.05);  // under the roof's edge: half the disc
  EXPECT_EQ(v[3], 0.0);          // facing away
}

TEST(TransferData, IlluminanceAndPartsAreConsistent) {
  dl::TransferField direct(2, 1), total(2, 1);
  direct.sky = {0.2, 0.0, 0.1, 0.0};
  direct.ground[0] = 0.1;
  total.sky = {0.3, 0.0, 0.15, 0.0};
  total.ground[0] = 0.2;
  const std::vector<double> L{100.0, 0.0, 50.0, 0.0};
  const auto parts = dl::illuminance_parts(direct, total, 0, L, 10.0, 500.0, 20.0);
  EXPECT_NEAR(parts.total_lx(), dl::illuminance_lx(total, 0, L, 10.0, 520.0), 1e-9);
  EXPECT_NEAR(parts.sky_lx, dl::kPi * (0.2 * 100 + 0.1 * 50), 1e-12);
  EXPECT_NEAR(dl::exitant_luminance_cd_m2(total, 0, L, 10.0, 0.5, 520.0),
              0.5 * dl::illuminance_lx(total, 0, L, 10.0, 520.0) / dl::kPi, 1e-12);
  EXPECT_THROW(dl::illuminance_lx(total, 0, std::vector<double>(3, 0.0), 0.0), dl::InvalidArgument);
}

}  // namespace
