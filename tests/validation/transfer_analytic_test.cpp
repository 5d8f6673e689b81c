// Transfer and the brute-force reference against analytic illuminance (issue 4 §7).
// Sources: E_h = π L (uniform sky) and E_h = (7π/9) L_z, E_v = (π/6 + 4/9) L_z (CIE overcast sky
// [Moon & Spencer 1942; CIE S 011/E:2003 type 1], integrated in closed form); sky factor (1 + cos α)/2 in
// front of an infinitely long obstruction of elevation α [e.g. Tregenza & Wilson 2011, "Daylighting",
// §"sky component"]; configuration factor of a plane element to a parallel rectangle with the normal
// through a corner [Howell, "A catalog of radiation heat transfer configuration factors", B-3]; the white
// furnace (every point at L when everything reflects and everything is lit at L).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "../support/transfer_test_scenes.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/error.hpp"
#include "daylight/sky_patches.hpp"
#include "daylight/transfer_data.hpp"

namespace {

using dl::kPi;
using dl::Vec3;
using namespace transfer_test;

constexpr double kExactRelTolerance = 1e-12;     // analytic transfer, no rays
constexpr double kRayRelTolerance = 3e-3;        // 4096 stratified rays, smooth visibility
constexpr double kReferenceRelTolerance = 0.01;  // brute force, 3σ-dominated

constexpr double kLz = 8000.0;  // zenith luminance [cd/m²]
double overcast_sky(const Vec3& d) { return kLz * (1.0 + 2.0 * d.z) / 3.0; }

TEST(TransferAnalytic, UnobstructedHorizontalAndVertical) {
  const double Lg = 1234.0;
  // A ground quad below the sensors makes the vertical sensor trace rays (its front sees the quad).
  dl::SceneGeometry g;
  add_quad(g, {-1000, -1000, 0}, {1000, -1000, 0}, {1000, 1000, 0}, {-1000, 1000, 0}, 0.0);
  for (const bool with_scene : {false, true}) {
    const dl::RayScene scene(with_scene ? g : dl::SceneGeometry{});
    std::vector<dl::SamplePoint> pts{{{0, 0, 1}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}}};
    dl::TransferSettings s;
    s.bands = 3;
    s.rays = 1024;
    s.bounces = 0;
    const auto r = dl::compute_transfer(scene, pts, s);
    const auto uni = uniform_sky_coefficients(1000.0, 3);
    const auto ovc = overcast_sky_coefficients(kLz, 3);
    EXPECT_NEAR(dl::illuminance_lx(r.sensors, 0, uni, 0.0), kPi * 1000.0, kExactRelTolerance * 1e4);
    EXPECT_NEAR(dl::illuminance_lx(r.sensors, 0, ovc, 0.0), 7.0 * kPi / 9.0 * kLz, kExactRelTolerance * 1e5);
    EXPECT_NEAR(dl::illuminance_lx(r.sensors, 0, ovc, Lg), 7.0 * kPi / 9.0 * kLz, kExactRelTolerance * 1e5);
    EXPECT_NEAR(dl::illuminance_lx(r.sensors, 1, ovc, 0.0), (kPi / 6.0 + 4.0 / 9.0) * kLz, kExactRelTolerance * 1e5);
    // Ground seen by the vertical sensor: π L_g / 2 in the open, 0 when the (black) quad hides it.
    const double ground = dl::illuminance_lx(r.sensors, 1, ovc, Lg) - dl::illuminance_lx(r.sensors, 1, ovc, 0.0);
    if (!with_scene) EXPECT_NEAR(ground, kPi * Lg / 2.0, 1e-9);
    else EXPECT_LT(ground, 0.005 * kPi * Lg / 2.0);  // the 2 km quad hides all but ~0.1 % of the ground
  }
}

TEST(TransferAnalytic, BruteForceUnobstructedAndSun) {
  const dl::RayScene scene(dl::SceneGeometry{});
  std::vector<dl::SamplePoint> pts{{{0, 0, 1}, {0, 0, 1}}};
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = overcast_sky;
  sky.ground_luminance_cd_m2 = 2000.0;
  sky.has_sun = true;
  sky.sun_direction = dl::direction_from_horizontal(dl::deg_to_rad(30.0), dl::deg_to_rad(180.0));
  sky.sun_E_vn_lx = 80000.0;
  dl::ReferenceSettings rs;
  rs.paths = 200000;
  const auto r = dl::reference_illuminance(scene, pts, sky, rs);
  const double expected_sky = 7.0 * kPi / 9.0 * kLz;
  EXPECT_NEAR(r.parts[0].sky_lx, expected_sky, kReferenceRelTolerance * expected_sky);
  EXPECT_EQ(r.parts[0].ground_lx, 0.0);
  EXPECT_NEAR(r.parts[0].sun_lx, 80000.0 * 0.5, 1e-6);  // E_vn sin h, the disc entirely visible
  EXPECT_EQ(r.rays, 0u);                                 // empty scene: nothing traced
}

TEST(TransferAnalytic, LongWallSkyFactor) {
  // Wall 2000 m long, 10 m high, its face 10 m from the sensor: α = atan(h/d), sky factor (1 + cos α)/2.
  dl::SceneGeometry g;
  add_box_outward(g, {-1000, 10, 0}, {1000, 11, 10}, 0.0);
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.bands = 2;
  s.rays = 4096;
  s.bounces = 0;
  const auto r = dl::compute_transfer(scene, pts, s);
  const double h_eff = 10.0 - scene.ray_epsilon_m();  // the origin sits ε above the ground
  const double alpha = std::atan(h_eff / 10.0);
  const double expected = 0.5 * (1.0 + std::cos(alpha));
  const double factor = dl::illuminance_lx(r.sensors, 0, uniform_sky_coefficients(1.0, 2), 0.0) / kPi;
  EXPECT_NEAR(factor, expected, kRayRelTolerance * expected);
}

double corner_rectangle_factor(double X, double Y) {
  // [Howell, B-3]: F = (1/2π)[X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))], X = a/c, Y = b/c.
  const double sx = std::sqrt(1.0 + X * X), sy = std::sqrt(1.0 + Y * Y);
  return (X / sx * std::atan(Y / sx) + Y / sy * std::atan(X / sy)) / (2.0 * kPi);
}

TEST(TransferAnalytic, SquareCourtyardFloorCentre) {
  const double a = 4.0, h = 3.0;
  dl::SceneGeometry g;
  add_open_box_inward(g, a, a, h, 0.0);
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{a / 2, a / 2, 0}, {0, 0, 1}}};
  dl::TransferSettings s;
  s.bands = 2;
  s.rays = 4096;
  s.bounces = 0;
  const auto r = dl::compute_transfer(scene, pts, s);
  const double c = h - scene.ray_epsilon_m();
  const double expected = 4.0 * corner_rectangle_factor(a / 2 / c, a / 2 / c);
  const double factor = dl::illuminance_lx(r.sensors, 0, uniform_sky_coefficients(1.0, 2), 0.0) / kPi;
  EXPECT_NEAR(factor, expected, kRayRelTolerance * expected);
  // The brute force agrees too.
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = [](const Vec3&) { return 1.0; };
  dl::ReferenceSettings rs;
  rs.paths = 100000;
  rs.bounces = 0;
  const auto ref = dl::reference_illuminance(scene, pts, sky, rs);
  EXPECT_NEAR(ref.parts[0].total_lx() / kPi, expected, 4.0 * ref.standard_error_lx[0] / kPi + 1e-3);
}

// The centre of the floor of a cylindrical well of radius R and depth H under a uniform sky: the sky
// factor is the configuration factor of a differential area to a coaxial parallel disc,
// F = R² / (R² + H²) [Howell, A Catalog of Radiation Heat Transfer Configuration Factors: plane element
// to a parallel coaxial disc; also Modest, Radiative Heat Transfer, App. D].
// The well is a regular N-gon of zero-thickness wall quads (inward normals, ρ = 0); its inscribed
// radius R cos(π/N) bounds the opening from below: F(R cos(π/N)) ≤ F_polygon ≤ F(R).
TEST(TransferAnalytic, CylindricalWellFloorCentre) {
  const int N = 128;
  for (const double H : {1.0, 2.5}) {
    const double R = 1.0;
    dl::SceneGeometry g;
    for (int k = 0; k < N; ++k) {
      const double p0 = 2.0 * kPi * k / N, p1 = 2.0 * kPi * (k + 1) / N;
      const Vec3 a{R * std::cos(p0), R * std::sin(p0), 0.0}, b{R * std::cos(p1), R * std::sin(p1), 0.0};
      add_quad(g, a, a + Vec3{0, 0, H}, b + Vec3{0, 0, H}, b, 0.0);  // counter-clockwise seen from the axis
    }
    const dl::RayScene scene(g);
    std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}};
    dl::TransferSettings s;
    s.bands = 1;
    s.rays = 65536;
    s.bounces = 0;
    const auto r = dl::compute_transfer(scene, pts, s);
    const double factor = dl::illuminance_lx(r.sensors, 0, uniform_sky_coefficients(1.0, 1), 0.0) / kPi;
    auto disc = [&](double radius) {
      const double h = H - scene.ray_epsilon_m();  // the ray origin sits ε above the floor
      return radius * radius / (radius * radius + h * h);
    };
    const double lo = disc(R * std::cos(kPi / N)), hi = disc(R);
    EXPECT_GE(factor, lo * (1.0 - kRayRelTolerance)) << "H = " << H;
    EXPECT_LE(factor, hi * (1.0 + kRayRelTolerance)) << "H = " << H;
    EXPECT_NEAR(factor, 0.5 * (lo + hi), 0.5 * (hi - lo) + kRayRelTolerance * hi) << "H = " << H;
  }
}

TEST(TransferAnalytic, WhiteFurnaceDeficitShrinksGeometrically) {
  // Open box, reflectance 1, uniform sky L and ground L: every surface tends to L_o = L.
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1, 1.0);
  const dl::RayScene scene(dl::refine_geometry(g, 0.34));
  std::vector<dl::SamplePoint> pts{{{1, 1, 0.5}, {0, 0, 1}}, {{0.3, 1.2, 0.2}, {1, 0, 0}}};
  const auto sky = uniform_sky_coefficients(1.0, 2);
  std::vector<double> deficit;
  for (const int k : {1, 2, 4, 8, 16}) {
    dl::TransferSettings s;
    s.bands = 2;
    s.rays = 256;
    s.bounces = k;
    s.vertex_output = true;
    const auto r = dl::compute_transfer(scene, pts, s);
    double mean = 0.0;
    for (std::size_t v = 0; v < r.vertices.points; ++v) mean += dl::exitant_luminance_cd_m2(r.vertices, v, sky, 1.0, 1.0);
    mean /= static_cast<double>(r.vertices.points);
    deficit.push_back(1.0 - mean);
    for (std::size_t p = 0; p < pts.size(); ++p) EXPECT_LE(dl::illuminance_lx(r.sensors, p, sky, 1.0) / kPi, 1.0 + 2e-3);
    if (k == 16) {
      for (std::size_t p = 0; p < pts.size(); ++p) EXPECT_NEAR(dl::illuminance_lx(r.sensors, p, sky, 1.0) / kPi, 1.0, 0.01);
    }
  }
  for (std::size_t i = 1; i < deficit.size(); ++i) EXPECT_LT(deficit[i], deficit[i - 1]);
  EXPECT_LT(deficit.back(), 0.01);
  // Geometric: from k = 4 to 8 and 8 to 16 the deficit falls by at least the (4 → 8) factor squared-ish.
  const double q = std::pow(deficit[3] / deficit[2], 1.0 / 4.0);  // per-bounce ratio between k = 4 and 8
  EXPECT_LT(q, 0.9);
  EXPECT_NEAR(deficit[4] / deficit[3], std::pow(q, 8.0), 0.5 * std::pow(q, 8.0) + 2e-3);
}

TEST(TransferAnalytic, HalfReflectanceBoxAgainstBruteForce) {
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1, 0.5);
  const dl::RayScene scene(dl::refine_geometry(g, 0.25));
  std::vector<dl::SamplePoint> pts{{{1, 1, 0.3}, {0, 0, 1}}, {{0.5, 1.5, 0.5}, {0, -1, 0}}, {{1.8, 0.4, 0.7}, {-1, 0, 0}}};
  dl::TransferSettings s;
  s.bands = 3;
  s.rays = 1024;
  s.bounces = 6;
  const auto r = dl::compute_transfer(scene, pts, s);
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = overcast_sky;
  sky.ground_luminance_cd_m2 = 1500.0;
  dl::ReferenceSettings rs;
  rs.paths = 40000;
  rs.bounces = 6;
  const auto ref = dl::reference_illuminance(scene, pts, sky, rs);
  const auto ovc = overcast_sky_coefficients(kLz, 3);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const double e = dl::illuminance_lx(r.sensors, p, ovc, 1500.0), eref = ref.parts[p].total_lx();
    EXPECT_NEAR(e, eref, 0.03 * eref + 3.0 * ref.standard_error_lx[p]) << p;
  }
}

// The path tracer with the sky and the ground switched off: the sun alone, 40000 paths of 12 bounces.
dl::ReferenceResult sun_only_reference(const dl::RayScene& scene, const std::vector<dl::SamplePoint>& pts, const Vec3& sun,
                                       double E_vn) {
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = [](const Vec3&) { return 0.0; };
  sky.has_sun = true;
  sky.sun_direction = sun;
  sky.sun_E_vn_lx = E_vn;
  dl::ReferenceSettings rs;
  rs.paths = 40000;
  rs.bounces = 12;
  return dl::reference_illuminance(scene, pts, sky, rs);
}

TEST(TransferAnalytic, SunInterreflectionAgainstBruteForce) {
  // Open box lit by a high sun: direct sun visibility and the sun's interreflected light (SunBounceGather,
  // 8 bounces) against the path tracer with the sky and ground switched off.
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1.5, 0.6);
  const dl::RayScene scene(dl::refine_geometry(g, 0.25));
  std::vector<dl::SamplePoint> pts{{{1, 1, 1.0}, {0, 0, -1}}, {{0.2, 1, 0.5}, {1, 0, 0}}, {{1.5, 0.5, 0.2}, {0, 0, 1}}};
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(60.0), dl::deg_to_rad(120.0));
  const double E_vn = 90000.0;
  const dl::SunBounceGather gather(scene, pts, 512, 7, 0, 8);
  std::vector<double> ir(pts.size()), vis(pts.size());
  gather.evaluate(sun, E_vn, 0.00465, {}, ir);
  dl::sun_visibility(scene, pts, sun, 0.00465, {}, vis);
  const auto ref = sun_only_reference(scene, pts, sun, E_vn);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_GT(ref.parts[p].interreflected_lx, 0.02 * E_vn) << p;  // a substantial interreflected part
    EXPECT_NEAR(dl::direct_sun_illuminance_lx(vis[p], E_vn, glm::dot(pts[p].normal, sun)), ref.parts[p].sun_lx,
                0.01 * E_vn) << p;
    EXPECT_NEAR(ir[p], ref.parts[p].interreflected_lx, 0.05 * ref.parts[p].interreflected_lx + 3.0 * ref.standard_error_lx[p])
        << p;
  }
}

// Configuration factor from a point at height h above a plane, facing it, to the rectangle
// [x1, x2] × [y1, y2] of that plane (coordinates relative to the point's foot): the signed corner
// factors [Howell, B-3] superposed, G(x, y) = sgn x sgn y F_corner(|x|/h, |y|/h).
double parallel_rectangle_factor(double h, double x1, double x2, double y1, double y2) {
  auto G = [h](double x, double y) {
    return (x < 0 ? -1.0 : 1.0) * (y < 0 ? -1.0 : 1.0) * corner_rectangle_factor(std::abs(x) / h, std::abs(y) / h);
  };
  return G(x2, y2) - G(x1, y2) - G(x2, y1) + G(x1, y1);
}

// CIE 171's roof-light room: 4 × 4 × 3 m, the 1 × 1 m opening centred in the ceiling (zero-thickness
// surfaces facing into the room), the floor of reflectance rho_floor, walls and ceiling rho_rest.
dl::SceneGeometry roof_light_room(double rho_floor, double rho_rest) {
  dl::SceneGeometry g;
  add_open_box_inward(g, 4, 4, 3, rho_rest);
  for (std::size_t t = 0; t < 2; ++t) g.triangle_reflectance[t] = rho_floor;  // the floor: the first quad
  auto ceiling = [&](double x0, double x1, double y0, double y1) {  // facing down
    add_quad(g, {x0, y0, 3}, {x0, y1, 3}, {x1, y1, 3}, {x1, y0, 3}, rho_rest);
  };
  ceiling(0, 4, 0, 1.5);
  ceiling(0, 4, 2.5, 4);
  ceiling(0, 1.5, 1.5, 2.5);
  ceiling(2.5, 4, 1.5, 2.5);
  return g;
}

TEST(TransferAnalytic, LitSamplesGatherASmallSunPatchInClosedForm) {
  // CIE 171's roof-light room (4 × 4 × 3 m, 1 × 1 m opening centred in the ceiling) under a zenith sun:
  // the sun lights exactly the floor square under the opening (E_d = E_vn; the walls are parallel to the
  // sun, everything else is in shade). With one bounce, a point facing the floor at height h receives
  // E = ρ E_vn F (F: configuration factor to the lit square, closed form). The patch covers 1–4 % of the
  // points' projected hemispheres: 64 cosine rays see it 1–3 times (a single seed's error 46 % RMS); with
  // 1024 lit samples combined with them by MIS (SunSettings::lit_area_samples) it is a few % (the area
  // technique's own noise: f/p_A follows cos cos / r² over the patch, a pool shared by all points cannot), the
  // mean of 16 seeds within 3 %, and many of both within 0.5 %.
  const dl::RayScene scene(dl::refine_geometry(roof_light_room(0.5, 0.0), 0.25));  // the walls and ceiling black
  const std::vector<dl::SamplePoint> pts{{{2.0, 2.0, 2.0}, {0, 0, -1}}, {{0.5, 0.5, 2.9}, {0, 0, -1}},
                                         {{3.5, 2.2, 1.2}, {0, 0, -1}}, {{1.0, 3.6, 2.5}, {0, 0, -1}},
                                         {{2.4, 0.3, 0.6}, {0, 0, -1}}};
  const Vec3 sun{0.0, 0.0, 1.0};
  const double E_vn = 100000.0, rho = 0.5;
  auto relative_errors = [&](int rays, int lit_samples, std::uint64_t seed = 7) {
    const dl::SunBounceGather gather(scene, pts, rays, seed, 0, /*bounces=*/1);
    dl::SunSettings ss;
    ss.lit_area_samples = lit_samples;
    std::vector<double> ir(pts.size());
    gather.evaluate(sun, E_vn, 0.00465, ss, ir);
    std::vector<double> err;
    for (std::size_t p = 0; p < pts.size(); ++p) {
      const Vec3& x = pts[p].position;
      const double expected = rho * E_vn * parallel_rectangle_factor(x.z, 1.5 - x.x, 2.5 - x.x, 1.5 - x.y, 2.5 - x.y);
      err.push_back((ir[p] - expected) / expected);
    }
    return err;
  };
  constexpr int kSeeds = 16;
  std::vector<double> mean(pts.size(), 0.0);
  double mis_rms = 0.0, cosine_rms = 0.0;  // single seeds' errors, over seeds and points
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto mis = relative_errors(64, 1024, static_cast<std::uint64_t>(seed));
    const auto cosine = relative_errors(64, 0, static_cast<std::uint64_t>(seed));
    for (std::size_t p = 0; p < pts.size(); ++p) {
      mean[p] += mis[p] / kSeeds;
      mis_rms += mis[p] * mis[p];
      cosine_rms += cosine[p] * cosine[p];
    }
  }
  const auto many = relative_errors(65536, 4096);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_LT(std::abs(mean[p]), 0.03) << p;
    EXPECT_LT(std::abs(many[p]), 0.005) << p;
  }
  EXPECT_GT(cosine_rms, 16.0 * mis_rms);  // a single seed's MIS estimate at least 4 × closer (RMS; measured 8.7 ×)

  // Out of range: InvalidArgument.
  const dl::SunBounceGather gather(scene, pts, 64, 7, 0, 1);
  dl::SunSettings bad;
  bad.lit_area_samples = -1;
  std::vector<double> ir(pts.size());
  EXPECT_THROW(gather.evaluate(sun, E_vn, 0.00465, bad, ir), dl::InvalidArgument);
  bad.lit_area_samples = 65537;
  EXPECT_THROW(gather.evaluate(sun, E_vn, 0.00465, bad, ir), dl::InvalidArgument);
}

TEST(TransferAnalytic, LitSamplesAtTheVerticesKeepTheCosineGathersExpectation) {
  // The vertex sides' lit samples (exact_vertex_hits): the same roof-light room under a zenith sun, every
  // surface ρ = 0.5, a coarse 0.5 m mesh, two bounces. Points on the floor facing up see only the ceiling and
  // walls, which the sun does not reach: their light is the vertices' once-reflected sun E_1 alone,
  // interpolated at their hits. The vertices' gathers start over their supports (ray_scene_impl.hpp), so the
  // lit samples must estimate that support average too: 64 rays + 64 lit samples per vertex, averaged over
  // 16 seeds, against 32768 rays alone (the same model without the lit samples), within 3 % (measured: −1.6 …
  // +0.6 %, the mean's own noise ~0.5 %, the reference's ~0.5 %; a lost or doubled part is tens of %), and a
  // single seed's error well below 64 rays' (RMS 1.9 % against 8.5 %).
  const dl::RayScene scene(dl::refine_geometry(roof_light_room(0.5, 0.5), 0.5));
  const std::vector<dl::SamplePoint> pts{{{0.3, 0.3, 0.001}, {0, 0, 1}}, {{3.6, 0.5, 0.001}, {0, 0, 1}},
                                         {{0.5, 3.5, 0.001}, {0, 0, 1}}, {{3.7, 3.7, 0.001}, {0, 0, 1}},
                                         {{2.0, 0.4, 0.001}, {0, 0, 1}}};
  const Vec3 sun{0.0, 0.0, 1.0};
  auto run = [&](int vertex_rays, int lit_samples, std::uint64_t seed) {
    const dl::SunBounceGather gather(scene, pts, 4096, seed, 0, /*bounces=*/2, vertex_rays);
    dl::SunSettings ss;
    ss.lit_area_samples = lit_samples;
    std::vector<double> ir(pts.size());
    gather.evaluate(sun, 100000.0, 0.00465, ss, ir);
    return ir;
  };
  const auto reference = run(32768, 0, 99);
  std::vector<double> mean(pts.size(), 0.0);
  double rms_mis = 0.0, rms_rays = 0.0;  // single seeds' relative deviations from the reference
  constexpr int kSeeds = 16;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto mis = run(64, 64, static_cast<std::uint64_t>(seed)), rays = run(64, 0, static_cast<std::uint64_t>(seed));
    for (std::size_t p = 0; p < pts.size(); ++p) {
      mean[p] += mis[p] / kSeeds;
      rms_mis += std::pow(mis[p] / reference[p] - 1.0, 2);
      rms_rays += std::pow(rays[p] / reference[p] - 1.0, 2);
    }
  }
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_GT(reference[p], 10.0) << p;  // lit by the vertices alone
    EXPECT_NEAR(mean[p], reference[p], 0.03 * reference[p]) << p;
  }
  // The point of the lit samples: a single seed's error (RMS over seeds and points) well below the rays'.
  EXPECT_LT(std::sqrt(rms_mis), 0.6 * std::sqrt(rms_rays));
}

// g with coincident vertices merged and their normals averaged (unnormalized sum, then unit): the edges
// between the floor and the walls become creases whose shared vertices have normals between the faces.
dl::SceneGeometry welded(dl::SceneGeometry g) {
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<Vec3> positions, normals;
  std::vector<std::uint32_t> remap(g.positions.size());
  for (std::size_t i = 0; i < g.positions.size(); ++i) {
    const Vec3& x = g.positions[i];
    const auto [it, inserted] = index.emplace(std::array<double, 3>{x.x, x.y, x.z}, static_cast<std::uint32_t>(positions.size()));
    if (inserted) {
      positions.push_back(x);
      normals.push_back(Vec3(0.0));
    }
    remap[i] = it->second;
    normals[it->second] += g.normals[i];
  }
  for (Vec3& n : normals) n = glm::normalize(n);
  for (auto& t : g.triangles)
    for (auto& v : t) v = remap[v];
  g.positions = std::move(positions);
  g.normals = std::move(normals);
  return g;
}

TEST(TransferAnalytic, LitSamplesAtCreaseVerticesKeepTheCosineGathersExpectation) {
  // As above with the room's floor, walls and ceiling welded into one mesh (crease vertices with averaged
  // normals, whose cosine rays also meet their own faces) and a sun 60° high in the south: the patch under
  // the opening runs onto the foot of the north wall, lighting crease vertices' faces. The lit samples leave
  // the planes through a vertex to its cosine rays (sun.cpp, b ≤ ε). 48 seeds of 64 vertex rays + 64 lit
  // samples (4096 point rays) against 16384 vertex rays alone (65536 point rays: the points see the wall
  // patch themselves), within 3 % (measured −1.0 … +0.4 %; the rays alone over the same seeds −1.2 … +1.3 %).
  const dl::RayScene scene(dl::refine_geometry(welded(roof_light_room(0.5, 0.5)), 0.5));
  const std::vector<dl::SamplePoint> pts{{{0.3, 0.3, 0.001}, {0, 0, 1}}, {{3.6, 0.5, 0.001}, {0, 0, 1}},
                                         {{0.5, 3.5, 0.001}, {0, 0, 1}}, {{2.0, 0.4, 0.001}, {0, 0, 1}},
                                         {{3.8, 2.0, 1.5}, {-1, 0, 0}}};
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(60.0), dl::deg_to_rad(180.0));
  auto run = [&](int point_rays, int vertex_rays, int lit_samples, std::uint64_t seed) {
    const dl::SunBounceGather gather(scene, pts, point_rays, seed, 0, /*bounces=*/2, vertex_rays);
    dl::SunSettings ss;
    ss.lit_area_samples = lit_samples;
    std::vector<double> ir(pts.size());
    gather.evaluate(sun, 100000.0, 0.00465, ss, ir);
    return ir;
  };
  const auto reference = run(65536, 16384, 0, 99);
  std::vector<double> mean(pts.size(), 0.0);
  constexpr int kSeeds = 48;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto mis = run(4096, 64, 64, static_cast<std::uint64_t>(seed));
    for (std::size_t p = 0; p < pts.size(); ++p) mean[p] += mis[p] / kSeeds;
  }
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_GT(reference[p], 10.0) << p;
    EXPECT_NEAR(mean[p], reference[p], 0.03 * reference[p]) << p;
  }
}

TEST(TransferAnalytic, SunInterreflectionRetracedBeyondTheMemoryLimitIsIdentical) {
  // Over its memory limit the gather traces the points' rays again every frame instead of storing their
  // hits: the same seeds, the same hits, bit-identical numbers (and with culling of unlit triangles off).
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1.5, 0.6);
  const dl::RayScene scene(dl::refine_geometry(g, 0.5));
  std::vector<dl::SamplePoint> pts{{{1, 1, 1.0}, {0, 0, -1}}, {{0.2, 1, 0.5}, {1, 0, 0}}, {{1.5, 0.5, 0.2}, {0, 0, 1}}};
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(40.0), dl::deg_to_rad(200.0));
  const dl::SunBounceGather stored(scene, pts, 256, 7, 0, 4, 64);
  const dl::SunBounceGather retraced(scene, pts, 256, 7, 0, 4, 64, /*point_hit_memory_limit_bytes=*/1.0);
  EXPECT_TRUE(stored.stores_point_hits());
  EXPECT_FALSE(retraced.stores_point_hits());
  std::vector<std::vector<double>> by_cull, by_cull_mis;
  for (bool cull : {true, false})
    for (int lit_samples : {0, 64}) {
      dl::SunSettings ss;
      ss.cull_unlit_triangles = cull;
      ss.lit_area_samples = lit_samples;
      std::vector<double> a(pts.size()), b(pts.size());
      stored.evaluate(sun, 80000.0, 0.00465, ss, a);
      retraced.evaluate(sun, 80000.0, 0.00465, ss, b);
      EXPECT_EQ(a, b);
      for (double v : a) EXPECT_GT(v, 0.0);
      (lit_samples == 0 ? by_cull : by_cull_mis).push_back(a);
    }
  // Culling skips shadow rays only on triangles that cannot be lit: the same sums for the cosine gather
  // (the sun spot here spans many vertices, the case the culling is exact for; transfer.hpp). The lit
  // samples' density follows the culling test, so with them the sums agree within their noise.
  EXPECT_EQ(by_cull[0], by_cull[1]);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_NEAR(by_cull_mis[0][p], by_cull_mis[1][p], 0.05 * by_cull_mis[1][p]) << p;
    EXPECT_NEAR(by_cull_mis[0][p], by_cull[0][p], 0.15 * by_cull[0][p]) << p;
  }
}

TEST(TransferAnalytic, SunInterreflectionFromTheTransfersGathersAgainstBruteForce) {
  // The study's path: the bounce pass keeps its gathers (keep_gather_hits) and the sun gather takes them
  // instead of tracing its own vertex sides and half of its point rays. The same open box and sun as above,
  // against the path tracer with the same tolerance. The transfer's 128 rays per side differ from the
  // gather's own 512 (each row keeps its own N), its 256 per sensor are half of the gather's 512.
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1.5, 0.6);
  std::vector<dl::SamplePoint> pts{{{1, 1, 1.0}, {0, 0, -1}}, {{0.2, 1, 0.5}, {1, 0, 0}}, {{1.5, 0.5, 0.2}, {0, 0, 1}}};
  dl::SensorTransferSettings s;
  s.direct_rays = 256;
  s.bounce_rays = 128;
  s.sensor_bounce_rays = 256;
  s.bounces = 8;
  s.max_edge_m = 0.25;
  s.keep_gather_hits = true;
  auto t = dl::compute_sensor_transfer(g, pts, s);
  ASSERT_EQ(t.gathers.sides.point.size(), t.bounce_stats.vertex_points);
  ASSERT_EQ(t.gathers.sensors.point.size(), pts.size());
  EXPECT_EQ(t.gathers.sensors.rays, std::vector<std::uint32_t>(pts.size(), 256u));
  // Each side's merged row is its hits' ρ × barycentrics / N (ρ = 0.6 everywhere; the box is opaque).
  const dl::GatherHits& sides = t.gathers.sides;
  for (std::size_t r = 0; r < sides.point.size(); ++r) {
    double merged = 0.0;
    for (std::size_t i = sides.merged_offsets[r]; i < sides.merged_offsets[r + 1]; ++i) merged += static_cast<double>(sides.merged_weight[i]);
    const double hits = static_cast<double>(sides.offsets[r + 1] - sides.offsets[r]);
    ASSERT_NEAR(merged, 0.6 * hits / sides.rays[r], 1e-5) << r;
  }
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(60.0), dl::deg_to_rad(120.0));
  const double E_vn = 90000.0;
  dl::TracedGathers unmerged = t.gathers;  // the same hits, rows merged by the gather itself
  unmerged.sides.merged_offsets = {0};
  unmerged.sides.merged_side.clear();
  unmerged.sides.merged_weight.clear();
  const dl::TracedGathers copy = t.gathers;
  constexpr double kStoreAll = dl::SunBounceGather::kPointHitMemoryLimitBytes;
  const dl::SunBounceGather gather(*t.scene, pts, 512, 7, 0, 8, 512, kStoreAll, std::move(t.gathers));
  const dl::SunBounceGather own_rows(*t.scene, pts, 512, 7, 0, 8, 512, kStoreAll, std::move(unmerged));
  const dl::SunBounceGather one_thread(*t.scene, pts, 512, 7, 1, 8, 512, kStoreAll, copy);
  const dl::SunBounceGather retraced(*t.scene, pts, 512, 7, 0, 8, 512, /*point_hit_memory_limit_bytes=*/1.0, copy);
  EXPECT_EQ(gather.reused_sides(), gather.vertex_sides());
  EXPECT_GT(gather.vertex_sides(), 0u);
  EXPECT_EQ(gather.reused_points(), pts.size());
  EXPECT_FALSE(retraced.stores_point_hits());
  std::vector<double> ir(pts.size()), ir_own_rows(pts.size()), ir_one(pts.size()), ir_retraced(pts.size());
  gather.evaluate(sun, E_vn, 0.00465, {}, ir);
  own_rows.evaluate(sun, E_vn, 0.00465, {}, ir_own_rows);
  one_thread.evaluate(sun, E_vn, 0.00465, {}, ir_one);
  retraced.evaluate(sun, E_vn, 0.00465, {}, ir_retraced);
  EXPECT_EQ(ir_one, ir);       // thread-independent
  EXPECT_EQ(ir_retraced, ir);  // the transfer's hits kept, the own rays traced again: the same numbers
  const auto ref = sun_only_reference(*t.scene, pts, sun, E_vn);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_NEAR(ir[p], ref.parts[p].interreflected_lx, 0.05 * ref.parts[p].interreflected_lx + 3.0 * ref.standard_error_lx[p])
        << p;
    EXPECT_NEAR(ir_own_rows[p], ir[p], 1e-5 * ir[p]) << p;  // float merged weights: equal to ~1e-7
  }
}

TEST(TransferAnalytic, SunGatherRefusesMalformedTracedGathers) {
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 1.5, 0.6);
  const std::vector<dl::SamplePoint> pts{{{1, 1, 1.0}, {0, 0, -1}}};
  dl::SensorTransferSettings s;
  s.direct_rays = 64;
  s.bounce_rays = 32;
  s.bounces = 2;
  s.max_edge_m = 0.5;
  s.keep_gather_hits = true;
  const auto t = dl::compute_sensor_transfer(g, pts, s);
  ASSERT_FALSE(t.gathers.sides.empty());
  auto expect_refused = [&](const dl::TracedGathers& traced, const char* why) {
    try {
      dl::SunBounceGather(*t.scene, pts, 64, 7, 0, 2, 32, dl::SunBounceGather::kPointHitMemoryLimitBytes, traced);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const dl::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  dl::TracedGathers bad = t.gathers;
  bad.sensors.point[0] = 5;  // one sensor only
  expect_refused(bad, "sensor 5");
  bad = t.gathers;
  bad.sides.hits.front().triangle = 1u << 30;
  expect_refused(bad, "hit triangle");
  bad = t.gathers;
  bad.sides.offsets.pop_back();
  expect_refused(bad, "do not match");
  bad = t.gathers;
  bad.sides.tau.assign(bad.sides.hits.size(), 1.0f);  // τ in a scene without panes
  expect_refused(bad, "τ");
  bad = t.gathers;
  bad.sides.rays[0] = 0;
  expect_refused(bad, "rays ≥ 1");
  bad = t.gathers;
  ASSERT_GE(bad.sides.merged_offsets.size(), 3u);
  bad.sides.merged_offsets[1] = bad.sides.merged_side.size() + 100;  // decreasing after it
  expect_refused(bad, "decreasing offsets");
  bad = t.gathers;
  bad.sides.merged_side.front() = 1u << 30;
  expect_refused(bad, "merge onto vertex side");
}

TEST(TransferAnalytic, ConvergenceIsAtLeastInverseSquareRoot) {
  // A sensor looking at a window-like opening: visibility has edges. RMS error over 12 seeds at N and 16N.
  dl::SceneGeometry g;
  add_open_box_inward(g, 2, 2, 2, 0.0);
  add_quad(g, {0, 0, 2}, {0, 2, 2}, {1.3, 2, 2}, {1.3, 0, 2}, 0.0);  // partial roof (facing down)
  const dl::RayScene scene(g);
  std::vector<dl::SamplePoint> pts{{{1.2, 0.9, 0.1}, {0, 0, 1}}};
  const auto ovc = overcast_sky_coefficients(kLz, 2);
  auto estimate = [&](int rays, std::uint64_t seed) {
    dl::TransferSettings s;
    s.bands = 2;
    s.rays = rays;
    s.bounces = 0;
    s.seed = seed;
    return dl::illuminance_lx(dl::compute_transfer(scene, pts, s).sensors, 0, ovc, 0.0);
  };
  const double truth = estimate(1 << 18, 99);
  auto rms = [&](int rays) {
    double sum = 0.0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) sum += std::pow(estimate(rays, seed) - truth, 2);
    return std::sqrt(sum / 12.0);
  };
  const double e64 = rms(64), e1024 = rms(1024);
  EXPECT_GT(e64, 0.0);
  // 1/√N predicts a factor 4; stratification does better. At least 3 (−0.4 slope) is required.
  EXPECT_GT(e64 / e1024, 3.0) << e64 << " " << e1024;
}

}  // namespace

// ---- Glazing (SceneGeometry::glazings): closed forms and invariances -------------------------------------

namespace {

// Marks triangles [first, end) of g as panes of `pane`.
void glaze(dl::SceneGeometry& g, std::size_t first, const dl::Glazing& pane) {
  g.glazings.push_back(pane);
  g.triangle_glazing.resize(g.triangles.size(), -1);
  for (std::size_t t = first; t < g.triangles.size(); ++t) g.triangle_glazing[t] = static_cast<std::int32_t>(g.glazings.size() - 1);
}

// A horizontal square pane of half-size a [m] at height z, facing down.
void add_horizontal_pane(dl::SceneGeometry& g, double a, double z, const dl::Glazing& pane) {
  const std::size_t first = g.triangles.size();
  add_quad(g, {-a, -a, z}, {-a, a, z}, {a, a, z}, {a, -a, z}, 0.0);
  glaze(g, first, pane);
}

}  // namespace

TEST(TransferGlazing, APaneOfUnitNeutralTransmittanceChangesNothing) {
  // The open box with and without an ideal pane (τ = 1 at every angle) over its top: the same transfer,
  // sky patches, sun visibility and sun bounce (the pane only multiplies by 1).
  dl::SceneGeometry open;
  add_open_box_inward(open, 2, 2, 1.5, 0.5);
  dl::SceneGeometry glazed = open;
  const std::size_t first = glazed.triangles.size();
  add_quad(glazed, {0, 0, 1.5}, {0, 2, 1.5}, {2, 2, 1.5}, {2, 0, 1.5}, 0.0);
  glaze(glazed, first, {dl::GlazingModel::Neutral, 1.0, 1.52});
  std::vector<dl::SamplePoint> pts{{{1, 1, 0.0}, {0, 0, 1}}, {{0.5, 1.5, 0.5}, {0, -1, 0}}, {{1.8, 0.4, 0.7}, {-1, 0, 0}}};
  dl::SensorTransferSettings s;
  s.direct_rays = 512;
  s.bounce_rays = 64;
  s.bounces = 3;
  s.sky_patches = 2;
  s.bounce_sky_patches = 1;
  const auto a = dl::compute_sensor_transfer(open, pts, s);
  const auto b = dl::compute_sensor_transfer(glazed, pts, s);
  EXPECT_TRUE(b.scene->any_glazing());
  EXPECT_FALSE(a.scene->any_glazing());
  for (std::size_t i = 0; i < a.sensors.sky.size(); ++i) EXPECT_NEAR(a.sensors.sky[i], b.sensors.sky[i], 1e-12) << i;
  EXPECT_EQ(a.sky.direct_patches.value, b.sky.direct_patches.value);
  EXPECT_EQ(a.sky.interreflected_patches.value, b.sky.interreflected_patches.value);
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(65.0), dl::deg_to_rad(150.0));
  std::vector<double> va(pts.size()), vb(pts.size()), ia(pts.size()), ib(pts.size());
  dl::sun_visibility(*a.scene, pts, sun, 0.00465, {}, va);
  dl::sun_visibility(*b.scene, pts, sun, 0.00465, {}, vb);
  EXPECT_EQ(va, vb);
  dl::SunBounceGather(*a.scene, pts, 256, 7, 0, 4, 64).evaluate(sun, 80000.0, 0.00465, {}, ia);
  dl::SunBounceGather(*b.scene, pts, 256, 7, 0, 4, 64).evaluate(sun, 80000.0, 0.00465, {}, ib);
  EXPECT_EQ(ia, ib);
  // From the transfers' gathers: the glazed one carries τ = 1 per hit, the same numbers.
  s.keep_gather_hits = true;
  auto ta = dl::compute_sensor_transfer(open, pts, s);
  auto tb = dl::compute_sensor_transfer(glazed, pts, s);
  EXPECT_TRUE(ta.gathers.sides.tau.empty());
  ASSERT_EQ(tb.gathers.sides.tau.size(), tb.gathers.sides.hits.size());
  ASSERT_EQ(tb.gathers.sensors.tau.size(), tb.gathers.sensors.hits.size());
  EXPECT_EQ(ta.gathers.sides.hits.size(), tb.gathers.sides.hits.size());
  constexpr double kLimit = dl::SunBounceGather::kPointHitMemoryLimitBytes;
  std::vector<double> ja(pts.size()), jb(pts.size());
  dl::SunBounceGather(*ta.scene, pts, 256, 7, 0, 4, 64, kLimit, std::move(ta.gathers)).evaluate(sun, 80000.0, 0.00465, {}, ja);
  dl::SunBounceGather(*tb.scene, pts, 256, 7, 0, 4, 64, kLimit, std::move(tb.gathers)).evaluate(sun, 80000.0, 0.00465, {}, jb);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    EXPECT_GT(ja[p], 0.0) << p;
    EXPECT_NEAR(ja[p], jb[p], 1e-9 * ja[p]) << p;
  }
}

TEST(TransferGlazing, TwoPanesGiveTauSquaredAtNormalIncidence) {
  // Two clear panes (Fresnel, τ_n = 0.88) 12 mm apart above an upward point, the sun at the zenith: sun
  // visibility τ_n² (the disc's 0.27° changes τ by < 1e-6); one pane: τ_n; the reference tracer agrees.
  const dl::Glazing clear{dl::GlazingModel::Fresnel, 0.88, 1.52};
  for (int panes : {1, 2}) {
    dl::SceneGeometry g;
    add_horizontal_pane(g, 50.0, 2.0, clear);
    if (panes == 2) add_horizontal_pane(g, 50.0, 2.012, clear);
    const dl::RayScene scene(g);
    const std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}};
    std::vector<double> vis(1);
    dl::SunSettings ss;
    ss.disc_samples = 16;
    dl::sun_visibility(scene, pts, {0, 0, 1}, 0.00465, ss, vis);
    EXPECT_NEAR(vis[0], std::pow(0.88, panes), 1e-6) << panes;
    dl::ReferenceSky sky;
    sky.sky_luminance_cd_m2 = [](const Vec3&) { return 0.0; };
    sky.has_sun = true;
    sky.sun_direction = {0, 0, 1};
    sky.sun_E_vn_lx = 100000.0;
    dl::ReferenceSettings rs;
    rs.paths = 64;
    rs.bounces = 0;
    EXPECT_NEAR(dl::reference_illuminance(scene, pts, sky, rs).parts[0].sun_lx, 100000.0 * std::pow(0.88, panes), 0.1);
  }
}

TEST(TransferGlazing, SunThroughEachApertureGroupIsItsPanesShare) {
  // Two panes of different glazings side by side 2 m up (x < 0: τ 0.8, group bit 0; x > 0: τ 0.5, group
  // bit 1) and a third pane stacked 10 mm above the second (τ 0.9, also group 1): a zenith sun reaches a
  // point under the first through group 0 alone (0.8), under the second through group 1 alone
  // (0.5 × 0.9), and a point beyond both panes through no group (1). Per group the split equals the
  // total for its points and 0 elsewhere; without groups sun_visibility_by_group is sun_visibility.
  dl::SceneGeometry g;
  {
    std::size_t first = g.triangles.size();
    add_quad(g, {-2, -1, 2}, {-2, 1, 2}, {0, 1, 2}, {0, -1, 2}, 0.0);
    glaze(g, first, {dl::GlazingModel::Neutral, 0.8, 1.52});
    first = g.triangles.size();
    add_quad(g, {0, -1, 2}, {0, 1, 2}, {2, 1, 2}, {2, -1, 2}, 0.0);
    glaze(g, first, {dl::GlazingModel::Neutral, 0.5, 1.52});
    first = g.triangles.size();
    add_quad(g, {0, -1, 2.01}, {0, 1, 2.01}, {2, 1, 2.01}, {2, -1, 2.01}, 0.0);
    glaze(g, first, {dl::GlazingModel::Neutral, 0.9, 1.52});
  }
  add_quad(g, {-9, -9, -1}, {9, -9, -1}, {9, 9, -1}, {-9, 9, -1}, 0.3);  // something opaque, below
  g.triangle_glazing.resize(g.triangles.size(), -1);
  const dl::RayScene scene(g);
  const std::vector<dl::SamplePoint> pts{{{-1, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{5, 0, 0}, {0, 0, 1}}};
  const std::vector<std::uint64_t> bits{1, 2, 2};
  dl::SunSettings ss;
  ss.disc_samples = 4;
  std::vector<double> vis(3), plain(3), through(2 * 3);
  dl::sun_visibility_by_group(scene, pts, {0, 0, 1}, 0.00465, ss, bits, vis, through);
  dl::sun_visibility(scene, pts, {0, 0, 1}, 0.00465, ss, plain);
  EXPECT_EQ(vis, plain);
  EXPECT_NEAR(vis[0], 0.8, 1e-12);
  EXPECT_NEAR(vis[1], 0.45, 1e-12);
  EXPECT_NEAR(vis[2], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(through[0], vis[0]);
  EXPECT_EQ(through[1], 0.0);
  EXPECT_EQ(through[2], 0.0);
  EXPECT_EQ(through[3 + 0], 0.0);
  EXPECT_DOUBLE_EQ(through[3 + 1], vis[1]);
  EXPECT_EQ(through[3 + 2], 0.0);
  std::vector<double> none(3);
  dl::sun_visibility_by_group(scene, pts, {0, 0, 1}, 0.00465, ss, {}, none, {});
  EXPECT_EQ(none, plain);
  std::vector<double> short_out(3);
  EXPECT_THROW(dl::sun_visibility_by_group(scene, pts, {0, 0, 1}, 0.00465, ss, bits, vis, short_out), dl::InvalidArgument);
  EXPECT_THROW(dl::sun_visibility_by_group(scene, pts, {0, 0, 1}, 0.00465, ss, std::vector<std::uint64_t>{1}, vis, through),
               dl::InvalidArgument);
}

TEST(TransferGlazing, ViewRaysFindTheFirstOpaqueHitAndThePanesBeforeIt) {
  // A neutral pane (τ 0.6) at z = 2 over a floor at z = 0 (counter-clockwise: normal +z): a ray down from
  // z = 5 crosses the pane and meets the floor's front at 5 m; a ray up from below meets its back (the
  // normal returned faces the ray); a ray up from above the pane leaves through it (τ 0.6, no triangle);
  // a zero direction is refused.
  dl::SceneGeometry g;
  add_quad(g, {-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}, 0.4);
  const std::size_t first = g.triangles.size();
  add_quad(g, {-5, -5, 2}, {5, -5, 2}, {5, 5, 2}, {-5, 5, 2}, 0.0);
  glaze(g, first, {dl::GlazingModel::Neutral, 0.6, 1.52});
  const dl::RayScene scene(g);
  const std::vector<Vec3> o{{0.5, 0.5, 5}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
  const std::vector<Vec3> d{{0, 0, -2}, {0, 0, 1}, {0, 0, 1}};
  const auto h = dl::trace_view_rays(scene, o, d);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_GE(h[0].triangle, 0);
  EXPECT_LT(h[0].triangle, 2);
  EXPECT_FALSE(h[0].back_face);
  EXPECT_NEAR(h[0].distance_m, 5.0, 1e-5);
  EXPECT_NEAR(h[0].position.z, 0.0, 1e-12);
  EXPECT_EQ(h[0].normal, (Vec3{0, 0, 1}));
  EXPECT_NEAR(h[0].pane_transmittance, 0.6, 1e-12);
  EXPECT_TRUE(h[1].back_face);
  EXPECT_EQ(h[1].normal, (Vec3{0, 0, -1}));
  EXPECT_NEAR(h[1].pane_transmittance, 1.0, 1e-12);  // stops at the floor, below the pane
  EXPECT_EQ(h[2].triangle, -1);
  EXPECT_NEAR(h[2].pane_transmittance, 0.6, 1e-12);
  EXPECT_THROW(dl::trace_view_rays(scene, o, std::vector<Vec3>{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}}), dl::InvalidArgument);
  EXPECT_THROW(dl::trace_view_rays(scene, o, std::vector<Vec3>{{0, 0, 1}}), dl::InvalidArgument);
}

TEST(TransferGlazing, UniformSkyThroughAHorizontalPaneIsItsDiffuseTransmittance) {
  // A point under a 2 km pane 1 m up, uniform sky: E = π L τ_d, τ_d = 2∫τ(c)c dc (the sliver beyond
  // 89.94° passes < 1e-7). Every estimator: the SH ray set, the sky-patch quadrature, the path tracer.
  for (const dl::Glazing& pane : {dl::Glazing{dl::GlazingModel::Fresnel, 0.88, 1.52},
                                  dl::Glazing{dl::GlazingModel::TregenzaSharples, 0.8788, 1.52}}) {
    dl::SceneGeometry g;
    add_horizontal_pane(g, 1000.0, 1.0, pane);
    const dl::RayScene scene(g);
    const std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}};
    const double L = 1000.0, expected = kPi * L * pane.diffuse_transmittance();
    dl::TransferSettings s;
    s.rays = 4096;
    s.bounces = 0;
    s.sky_patches = 4;
    const auto r = dl::compute_transfer(scene, pts, s);
    EXPECT_NEAR(dl::illuminance_lx(r.sensors, 0, uniform_sky_coefficients(L, 3), 0.0), expected, kRayRelTolerance * expected)
        << dl::to_string(pane.model);
    const std::vector<double> patch_L(static_cast<std::size_t>(dl::SkyPatches(4).count()), L);
    EXPECT_NEAR(kPi * r.sensors_direct_patches.transferred_luminance_cd_m2(0, patch_L), expected, 2e-3 * expected);
    dl::ReferenceSky sky;
    sky.sky_luminance_cd_m2 = [L](const Vec3&) { return L; };
    dl::ReferenceSettings rs;
    rs.paths = 100000;
    const auto ref = dl::reference_illuminance(scene, pts, sky, rs);
    EXPECT_NEAR(ref.parts[0].sky_lx, expected, 4.0 * ref.standard_error_lx[0] + 1e-3 * expected);
  }
}

TEST(TransferGlazing, BadGlazingIsRejected) {
  dl::SceneGeometry g;
  add_horizontal_pane(g, 1.0, 1.0, {dl::GlazingModel::Fresnel, 0.88, 1.52});
  dl::SceneGeometry bad_index = g;
  bad_index.triangle_glazing[0] = 3;
  EXPECT_THROW(dl::RayScene scene(bad_index), dl::InvalidArgument);
  dl::SceneGeometry bad_size = g;
  bad_size.triangle_glazing.pop_back();
  EXPECT_THROW(dl::RayScene scene(bad_size), dl::InvalidArgument);
  dl::SceneGeometry bad_tau = g;
  bad_tau.glazings[0].normal_transmittance = 0.99;  // beyond a lossless n = 1.52 pane
  EXPECT_THROW(dl::RayScene scene(bad_tau), dl::InvalidArgument);
  // Panes alone: nothing blocks, the scene is not empty, panes are not refined.
  const dl::RayScene panes_only(g);
  EXPECT_FALSE(panes_only.empty());
  EXPECT_EQ(dl::refine_geometry(g, 0.1).triangles.size(), g.triangles.size());
}

TEST(TransferGlazing, TranslucentPanePassesItsDiffuseTransmittanceOfTheSkyAndTheSun) {
  // A 2 km translucent horizontal pane (ρ 0.1, τ_d 0.5) 1 m above an upward point, uniform sky L, no ground:
  // the pane's top side receives π L, its underside sends τ_d L (nothing lights it from below), so the point
  // receives E = π τ_d L (the sliver beyond 89.94° sends < 1e-6). A zenith sun of E_vn: E = τ_d E_vn by the
  // sun's bounce. The pane is two triangles: its uniform light is exact at its vertices.
  dl::SceneGeometry g;
  add_quad(g, {-1000, -1000, 1}, {-1000, 1000, 1}, {1000, 1000, 1}, {1000, -1000, 1}, 0.1);
  g.triangle_diffuse_transmittance.assign(g.triangles.size(), 0.5);
  const dl::RayScene scene(g);
  const std::vector<dl::SamplePoint> pts{{{0, 0, 0}, {0, 0, 1}}};
  const double L = 1000.0, expected = kPi * 0.5 * L;
  dl::TransferSettings s;
  s.rays = 1024;
  s.bounces = 2;
  const auto r = dl::compute_transfer(scene, pts, s);
  EXPECT_NEAR(dl::illuminance_lx(r.sensors, 0, uniform_sky_coefficients(L, 3), 0.0), expected, 2e-3 * expected);
  EXPECT_NEAR(dl::illuminance_lx(r.sensors_direct, 0, uniform_sky_coefficients(L, 3), 0.0), 0.0, 1e-9);  // it blocks
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = [L](const Vec3&) { return L; };
  dl::ReferenceSettings rs;
  rs.paths = 100000;
  rs.bounces = 2;
  const auto ref = dl::reference_illuminance(scene, pts, sky, rs);
  EXPECT_NEAR(ref.parts[0].total_lx(), expected, 4.0 * ref.standard_error_lx[0] + 1e-3 * expected);
  const dl::SunBounceGather gather(scene, pts, 1024, 7, 0, 2, 64);
  std::vector<double> ir(1);
  gather.evaluate({0, 0, 1}, 100000.0, 0.00465, {}, ir);
  EXPECT_NEAR(ir[0], 0.5 * 100000.0, 1e-3 * 0.5 * 100000.0);
  // The same from the transfer's gathers: its sensor's hits on the pane's underside pass on τ_d of the
  // sunlit other face.
  dl::TransferSettings keep = s;
  keep.keep_gather_hits = true;
  dl::TracedGathers traced = dl::compute_transfer(scene, pts, keep).gathers;
  ASSERT_EQ(traced.sensors.point.size(), 1u);
  ASSERT_GT(traced.sensors.hits.size(), 0u);
  const dl::SunBounceGather from_transfer(scene, pts, 1024, 7, 0, 2, 64, dl::SunBounceGather::kPointHitMemoryLimitBytes,
                                          std::move(traced));
  EXPECT_EQ(from_transfer.reused_points(), 1u);
  from_transfer.evaluate({0, 0, 1}, 100000.0, 0.00465, {}, ir);
  EXPECT_NEAR(ir[0], 0.5 * 100000.0, 1e-3 * 0.5 * 100000.0);
  dl::SceneGeometry bad = g;
  bad.triangle_diffuse_transmittance[0] = 0.95;  // ρ + τ_d > 1
  EXPECT_THROW(dl::RayScene scene_bad(bad), dl::InvalidArgument);
}
