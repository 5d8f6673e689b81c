// The annual pipeline (daylight/pipeline/annual.hpp): the default schedule's 3650 hours, the sun put into
// sky patches conserves its illuminance, an open sensor gets the sky's D_v and the sun's E_vn sin h, the
// blocked product equals the study's per-point evaluation (illuminance_parts) hour by hour, results do not
// depend on the thread count, dark hours cost nothing and are 0, the LM-83 blinds only ever remove light,
// and bad input is refused before any ray is traced.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "apps/study.hpp"
#include "daylight/error.hpp"
#include "daylight/pipeline/annual.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_patches.hpp"
#include "daylight/time.hpp"

namespace {

const std::string kScenes = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes";
constexpr double kChicagoLat = 41.98, kChicagoLon = -87.92;
constexpr int kChicagoOffsetMin = -360;
constexpr double kFloatRel = 2e-6;  // float32 storage of the hourly values

dl::Instant local_instant(int month, int day, double hour) {
  dl::CivilTime t;
  t.year = 2026;
  t.month = month;
  t.day = day;
  t.hour = static_cast<int>(hour);
  t.minute = static_cast<int>(std::lround((hour - t.hour) * 60.0));
  t.utc_offset_min = kChicagoOffsetMin;
  return dl::Instant::from_civil(t);
}

// A handful of hours: a clear summer noon, an overcast morning, a low winter sun, a night hour.
std::vector<dl::AnnualHour> few_hours() {
  std::vector<dl::AnnualHour> h(4);
  h[0].instant = local_instant(6, 21, 12.5);
  h[0].perez = {800.0, 120.0, 15.0, 172};
  h[1].instant = local_instant(3, 10, 9.5);
  h[1].perez = {0.0, 150.0, 2.0, 69};
  h[2].instant = local_instant(12, 21, 15.5);
  h[2].perez = {600.0, 40.0, -5.0, 355};
  h[3].instant = local_instant(12, 21, 2.5);
  h[3].perez = {0.0, 0.0, -5.0, 355};
  for (auto& x : h) x.occupied = true;
  return h;
}

dl::AnnualInput base_input() {
  dl::AnnualInput in;
  in.location = {kChicagoLat, kChicagoLon, 0.0};
  in.hours = few_hours();
  return in;
}

dl::AnnualInput room_input() {
  dl::AnnualInput in = base_input();
  const apps::Mesh mesh = apps::load_scene(kScenes + "/sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  in.geometry = mesh.geometry();
  const auto sensors = apps::read_sensors_csv(kScenes + "/sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  for (std::size_t i = 0; i < sensors.size(); i += 6) in.points.push_back({sensors[i].position, sensors[i].normal});
  // Light settings: this test checks the arithmetic, not the convergence.
  in.settings.sky_patch_rays = 256;
  in.settings.bounce_rays = 64;
  in.settings.bounces = 2;
  in.settings.max_edge_m = 1.0;
  in.settings.sky_patch_depth = 2;
  return in;
}

}  // namespace

TEST(AnnualPipeline, DefaultScheduleCountsTenHoursEveryDay) {
  // EPW-style mid-hour instants of a common year at UTC−6: 8:30 … 17:30 are in, 7:30 and 18:30 out.
  EXPECT_TRUE(dl::occupied_by_clock(local_instant(1, 1, 8.5), kChicagoOffsetMin));
  EXPECT_TRUE(dl::occupied_by_clock(local_instant(1, 1, 17.5), kChicagoOffsetMin));
  EXPECT_FALSE(dl::occupied_by_clock(local_instant(1, 1, 7.5), kChicagoOffsetMin));
  EXPECT_FALSE(dl::occupied_by_clock(local_instant(1, 1, 18.5), kChicagoOffsetMin));
  const double jd0 = local_instant(1, 1, 0.5).jd_ut;
  int count = 0;
  for (int k = 0; k < 8760; ++k)
    count += dl::occupied_by_clock(dl::Instant::from_jd_ut(jd0 + k / 24.0), kChicagoOffsetMin) ? 1 : 0;
  EXPECT_EQ(count, 3650);  // IES LM-83: 10 h × 365
}

TEST(AnnualPipeline, SunInSkyPatchesKeepsItsIlluminance) {
  // Σ_p Ω_p L_p = E_vn: the sun's normal illuminance spread over 4 patches, none lost.
  const dl::SkyPatches patches(1);
  for (double alt_deg : {5.0, 33.0, 71.0, 89.0}) {
    const dl::Vec3 s = dl::direction_from_horizontal({dl::deg_to_rad(alt_deg), dl::deg_to_rad(157.0)});
    std::vector<double> L(static_cast<std::size_t>(patches.count()), 0.0);
    dl::add_sun_to_patches(patches, s, 90000.0, L);
    double sum = 0.0;
    int touched = 0;
    for (int k = 0; k < patches.count(); ++k) {
      sum += L[static_cast<std::size_t>(k)] * patches.patch(k).solid_angle_sr;
      touched += L[static_cast<std::size_t>(k)] > 0.0 ? 1 : 0;
    }
    EXPECT_NEAR(sum, 90000.0, 1e-9 * 90000.0) << alt_deg;
    EXPECT_EQ(touched, 4) << alt_deg;
    // The patch holding the sun gets the largest share.
    const int own = patches.index(s);
    EXPECT_EQ(std::max_element(L.begin(), L.end()) - L.begin(), own) << alt_deg;
  }
}

TEST(AnnualPipeline, OpenSensorGetsTheSkyAndTheSun) {
  // One triangle far below: an upward sensor sees the whole sky, no ground, the sun unshadowed. Its
  // illuminance is D_v (patch quadrature of the exact unshadowed coefficients) + E_vn sin h.
  dl::AnnualInput in = base_input();
  in.geometry.positions = {{-1, -1, -50}, {1, -1, -50}, {0, 1, -50}};
  in.geometry.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  in.geometry.triangles = {{0, 1, 2}};
  in.geometry.triangle_reflectance = {0.0};
  in.points = {{{0, 0, 0}, {0, 0, 1}}, {{3, 2, 0}, {0, 0, 1}}};
  in.settings.threads = 1;
  const auto r = dl::run_annual(in);
  ASSERT_EQ(r.hours, 4u);
  EXPECT_EQ(r.daylit_hours, 3u);
  for (std::size_t h = 0; h < 3; ++h) {
    const auto& hi = r.hour_info[h];
    ASSERT_TRUE(hi.daylit);
    const dl::Sky sky([&] {
      dl::SkySpec s;
      s.model = dl::SkyModelKind::Perez;
      s.perez = in.hours[h].perez;
      return s;
    }(), {hi.sun_altitude_rad, hi.sun_azimuth_rad});
    const double expected = hi.diffuse_horizontal_lx + hi.sun_normal_lx * std::max(0.0, std::sin(hi.sun_altitude_rad));
    for (std::size_t i = 0; i < 2; ++i)
      EXPECT_NEAR(r.matrix().at(h, i), expected, 2e-3 * expected) << "hour " << h;  // patch quadrature of D_v
    EXPECT_NEAR(hi.diffuse_horizontal_lx, sky.horizontal_sky_illuminance_lx(), 1e-6 * hi.diffuse_horizontal_lx);
  }
  EXPECT_GT(r.hour_info[0].sun_normal_lx, 50000.0);  // a clear summer noon
  EXPECT_EQ(r.hour_info[1].sun_normal_lx, 0.0);      // overcast: no sun
  EXPECT_FALSE(r.hour_info[3].daylit);
  EXPECT_EQ(r.matrix().at(3, 0), 0.0f);
  // 2 of the 3 light hours have a sun: 2 × 2 visibility rays.
  EXPECT_EQ(r.sun_hours, 2u);
  EXPECT_EQ(r.sun_rays, 4u);
}

TEST(AnnualPipeline, BlockedProductEqualsThePerPointEvaluation) {
  // The same transfer evaluated hour by hour with dl::illuminance_parts (the study's path).
  dl::AnnualInput in = room_input();
  in.annual.sun_bounce = dl::SunBounceMethod::None;
  in.settings.threads = 1;
  const auto r = dl::run_annual(in);
  const auto transfer = dl::compute_sensor_transfer(in.geometry, in.points, in.settings.transfer_settings(true));
  const dl::SkyBasisProjector basis(in.settings.basis_settings());
  dl::SunSettings ss;
  for (std::size_t h = 0; h < in.hours.size(); ++h) {
    const auto& hi = r.hour_info[h];
    if (!hi.daylit) continue;
    const auto pos = dl::solar_position(in.hours[h].instant, in.location);
    dl::SkySpec spec;
    spec.model = dl::SkyModelKind::Perez;
    spec.perez = in.hours[h].perez;
    const auto made = basis.make_sky(spec, pos.apparent(), pos.earth_sun_distance_au, pos.angular_radius_rad);
    const dl::Sky& sky = made.sky;
    const auto& c = made.coefficients;
    std::vector<double> vis(in.points.size(), 0.0);
    if (sky.has_sun()) dl::sun_visibility(*transfer.scene, in.points, sky.sun_direction(), sky.sun_angular_radius_rad(), ss, vis);
    for (std::size_t i = 0; i < in.points.size(); ++i) {
      const double direct = sky.has_sun() ? dl::direct_sun_illuminance_lx(vis[i], sky.sun_normal_illuminance_lx(),
                                                                          glm::dot(in.points[i].normal, sky.sun_direction()))
                                          : 0.0;
      const double e = dl::illuminance_parts(transfer.sky, i, c, direct, 0.0).total_lx();
      EXPECT_NEAR(r.matrix().at(h, i), e, kFloatRel * e + 1e-3) << "hour " << h << " sensor " << i;
    }
  }
}

TEST(AnnualPipeline, ResultsDoNotDependOnTheThreadCount) {
  dl::AnnualInput in = room_input();
  in.settings.threads = 1;
  const auto a = dl::run_annual(in);
  in.settings.threads = 2;
  const auto b = dl::run_annual(in);
  EXPECT_EQ(a.illuminance_lx, b.illuminance_lx);
  EXPECT_EQ(a.point_metrics.direct_sun_hours, b.point_metrics.direct_sun_hours);
}

TEST(AnnualPipeline, SunInterreflectionMethodsAgreeRoughlyAndNoneIsLess) {
  // The sun's interreflection in sky patches against the per-hour gather (the study's method): the same
  // light to within the patch smearing; without it every value is lower or equal.
  dl::AnnualInput in = room_input();
  in.settings.bounce_rays = 128;
  in.settings.sun_bounce_rays = 128;
  const auto patches = dl::run_annual(in);
  in.annual.sun_bounce = dl::SunBounceMethod::Gather;
  const auto gather = dl::run_annual(in);
  in.annual.sun_bounce = dl::SunBounceMethod::None;
  const auto none = dl::run_annual(in);
  double sp = 0.0, sg = 0.0;
  for (std::size_t k = 0; k < patches.illuminance_lx.size(); ++k) {
    const double p = patches.illuminance_lx[k], g = gather.illuminance_lx[k], z = none.illuminance_lx[k];
    EXPECT_LE(z, p * (1 + kFloatRel) + 1e-3);
    sp += p - z;
    sg += g - z;
  }
  EXPECT_GT(sg, 0.0);
  EXPECT_NEAR(sp / sg, 1.0, 0.25);  // measured in tests/bench/annual_bench.cpp
}

TEST(AnnualPipeline, BlindsOnlyRemoveLightAndCloseForLowSun) {
  dl::AnnualInput in = room_input();
  in.annual.blinds_transmittance = 0.05;
  const auto r = dl::run_annual(in);
  ASSERT_TRUE(r.area_metrics.sda_blinds_pct.has_value());
  EXPECT_LE(*r.area_metrics.sda_blinds_pct, r.area_metrics.sda_pct);
  for (std::size_t i = 0; i < r.points; ++i) EXPECT_LE(r.point_metrics.da_blinds_pct[i], r.point_metrics.da_pct[i]);
  // The low December sun at 15:30 shines deep into the south-facing room: blinds closed.
  EXPECT_TRUE(r.hour_info[2].blinds_closed);
  EXPECT_FALSE(r.hour_info[1].blinds_closed);  // overcast
}

namespace {

// The corner room (a south and an east window, glazings 0 = glass_south and 1 = glass_east in MTL order)
// with neutral panes (τ(θ) = τ_n: dimming a pane is then exactly a factor on its light), every third
// sensor, the few hours plus a June morning whose sun (azimuth ~75°) enters by the east window only.
dl::AnnualInput corner_input() {
  dl::AnnualInput in = room_input();
  const apps::Mesh mesh = apps::load_scene(kScenes + "/corner_room_two_windows.obj", dl::UpAxis::PosZ, 0.0);
  in.geometry = mesh.geometry();
  for (auto& g : in.geometry.glazings) g.model = dl::GlazingModel::Neutral;
  const auto sensors = apps::read_sensors_csv(kScenes + "/sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  in.points.clear();
  for (std::size_t i = 0; i < sensors.size(); i += 3) in.points.push_back({sensors[i].position, sensors[i].normal});
  dl::AnnualHour morning;
  morning.instant = local_instant(6, 21, 7.5);
  morning.perez = {650.0, 90.0, 15.0, 172};
  morning.occupied = true;
  in.hours.push_back(morning);
  return in;
}

}  // namespace

TEST(AnnualPipeline, ApertureGroupsEqualTheRunWithTheirPanesDimmed) {
  // Any direct sun on any point closes groups (threshold 1 lx, 0 % of the points), largest offender first.
  // Each hour's illuminance with the blinds as operated must equal an independent run, without blinds, of
  // the scene whose closed groups' panes pass τ_closed × τ_n: E_g⁰ keeps the panes (τ = 0), so the same
  // rays see the same geometry and τ enters linearly — equal to float precision, not just to the noise.
  // τ_closed = 0.25: closing the sunny window leaves a quarter of its sun, so the rule closes the other
  // window too (every group is closed in every sunny hour, the sum over groups is tested); τ_closed = 0:
  // each hour closes only the window its sun comes through. Hours with every group open: identical to the
  // scene as given.
  for (const double closed_tau : {0.25, 0.0}) {
    dl::AnnualInput in = corner_input();
    in.annual.aperture_groups = {{"south", {0}, closed_tau}, {"east", {1}, closed_tau}};
    in.annual.blinds_rule.direct_threshold_lx = 1.0;
    in.annual.blinds_rule.max_fraction = 0.0;
    in.annual.keep_blinds_matrix = true;
    const auto r = dl::run_annual(in);
    ASSERT_EQ(r.illuminance_blinds_lx.size(), r.illuminance_lx.size());
    const bool all = closed_tau > 0.0;
    EXPECT_EQ(r.hour_info[0].blinds_closed_groups, all ? 3u : 1u) << closed_tau;  // June 12:30: south window
    EXPECT_EQ(r.hour_info[1].blinds_closed_groups, 0u) << closed_tau;             // overcast
    EXPECT_EQ(r.hour_info[2].blinds_closed_groups, all ? 3u : 1u) << closed_tau;  // December 15:30, sun south-west
    EXPECT_EQ(r.hour_info[3].blinds_closed_groups, 0u) << closed_tau;             // night
    EXPECT_EQ(r.hour_info[4].blinds_closed_groups, all ? 3u : 2u) << closed_tau;  // June 07:30: east window
    EXPECT_EQ(r.area_metrics.group_closed_hours, (std::vector<std::size_t>{all ? 3u : 2u, all ? 3u : 1u}));
    EXPECT_EQ(r.area_metrics.group_simulated, (std::vector<std::uint8_t>{1, 1}));
    const std::size_t n = r.points;
    for (std::size_t h = 0; h < r.hours; ++h) {
      const std::uint64_t shut = r.hour_info[h].blinds_closed_groups;
      if (shut == 0) {
        for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(r.illuminance_blinds_lx[h * n + i], r.illuminance_lx[h * n + i]);
        continue;
      }
      dl::AnnualInput dim = in;
      dim.annual.aperture_groups.clear();
      for (std::size_t g = 0; g < 2; ++g)
        if ((shut >> g) & 1u) dim.geometry.glazings[g].normal_transmittance *= closed_tau;
      const auto d = dl::run_annual(dim);
      double sum_b = 0.0, sum_open = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double b = r.illuminance_blinds_lx[h * n + i], e = d.illuminance_lx[h * n + i];
        // [lx]: float storage of the hourly values (kFloatRel) plus 1 mlx for values near 0.
        EXPECT_NEAR(b, e, 5.0 * kFloatRel * e + 1e-3) << "τ " << closed_tau << " hour " << h << " sensor " << i;
        sum_b += b;
        sum_open += static_cast<double>(r.illuminance_lx[h * n + i]);
      }
      EXPECT_LT(sum_b, 0.9 * sum_open) << "hour " << h;  // closing took light away
    }
  }
}

TEST(AnnualPipeline, ApertureGroupsThatNeverCloseAreNotSimulated) {
  dl::AnnualInput in = corner_input();
  in.hours.pop_back();  // no east sun left
  // Closed blinds that pass no light: closing the south window alone brings every sunny hour within the
  // 2 % rule, so the east window never closes and its closed state is never simulated.
  in.annual.aperture_groups = {{"south", {0}, 0.0}, {"east", {1}, 0.0}};
  const auto r = dl::run_annual(in);
  EXPECT_EQ(r.area_metrics.group_simulated, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(r.area_metrics.group_closed_hours[1], 0u);
  EXPECT_GT(r.area_metrics.group_closed_hours[0], 0u);
  ASSERT_TRUE(r.area_metrics.sda_blinds_pct.has_value());
  for (std::size_t i = 0; i < r.points; ++i) EXPECT_LE(r.point_metrics.da_blinds_pct[i], r.point_metrics.da_pct[i]);
  // Bad groups: out of range, a glazing in two groups, an empty group, a transmittance outside [0, 1].
  for (const auto& groups : {std::vector<dl::ApertureGroup>{{"x", {2}, 0.1}},
                             std::vector<dl::ApertureGroup>{{"a", {0}, 0.1}, {"b", {0, 1}, 0.1}},
                             std::vector<dl::ApertureGroup>{{"e", {}, 0.1}},
                             std::vector<dl::ApertureGroup>{{"t", {1}, 1.5}}}) {
    in.annual.aperture_groups = groups;
    EXPECT_THROW(dl::run_annual(in), dl::InvalidArgument) << groups[0].name;
  }
}

TEST(AnnualPipeline, BadInputIsRefusedBeforeAnyRay) {
  dl::AnnualInput in = base_input();
  EXPECT_THROW(dl::run_annual(in), dl::InvalidArgument);  // no sensors
  in.points = {{{0, 0, 0}, {0, 0, 1}}};
  in.hours[1].perez.direct_normal_irradiance_W_m2 = 2000.0;
  try {
    dl::run_annual(in);
    FAIL() << "no exception";
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("weather hour 1"), std::string::npos) << e.what();
  }
  in = base_input();
  in.points = {{{0, 0, 0}, {0, 0, 1}}};
  in.annual.blinds_transmittance = 1.5;
  EXPECT_THROW(dl::run_annual(in), dl::InvalidArgument);
  EXPECT_THROW(dl::parse_sun_bounce_method("sometimes"), dl::InvalidArgument);
}
