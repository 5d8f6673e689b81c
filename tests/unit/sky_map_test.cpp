// dl::SkyMap and the tabulated sky (SkyModelKind::Tabulated): analytic CIE skies sampled into a
// latitude-longitude map (the mapping of `daylight sky --exr`, written out here independently) and into a
// north-rotated angular fisheye, with the sun painted as E_vn / pixel solid angle into the pixel holding
// its centre; read back, the sky's illuminances, the sun's direction and E_vn must match the analytic sky.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_map.hpp"

namespace {

using dl::Vec3;

// Tolerances (relative): the acceptance bound; the maps below resolve the CIE skies far better.
constexpr double kIlluminanceTolerance = 0.005;
constexpr double kSunIlluminanceTolerance = 0.01;

dl::Sky cie_sky(int type, double alt_deg, double az_deg) {
  dl::SkySpec spec;
  if (type == 0) spec.model = dl::SkyModelKind::CieOvercast;
  else spec.cie_type = type;
  return dl::Sky(spec, {dl::deg_to_rad(alt_deg), dl::deg_to_rad(az_deg)});
}

// Latitude–longitude map of `sky` (x → azimuth from north at the left edge, y → altitude +90° … −90°).
dl::SkyMapImage latlong(const dl::Sky& sky, int w, double north_deg = 0.0) {
  const int h = w / 2;
  dl::SkyMapImage m;
  m.width = w;
  m.height = h;
  m.north_rad = dl::deg_to_rad(north_deg);
  m.name = "latlong test map";
  m.luminance_cd_m2.resize(static_cast<std::size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double alt = dl::kHalfPi - dl::kPi * (y + 0.5) / h;
      const double az = dl::kTwoPi * (x + 0.5) / w - m.north_rad;
      m.luminance_cd_m2[static_cast<std::size_t>(y * w + x)] =
          static_cast<float>(sky.luminance_cd_m2(dl::direction_from_horizontal(alt, az)));
    }
  if (sky.has_sun()) {
    const dl::HorizontalAngles s = sky.sun();
    const int y = static_cast<int>((dl::kHalfPi - s.altitude_rad) / dl::kPi * h);
    const int x = static_cast<int>(dl::wrap_two_pi(s.azimuth_rad + m.north_rad) / dl::kTwoPi * w) % w;
    const double omega = dl::kTwoPi / w * (std::sin(dl::kHalfPi - dl::kPi * y / h) - std::sin(dl::kHalfPi - dl::kPi * (y + 1) / h));
    m.luminance_cd_m2[static_cast<std::size_t>(y * w + x)] += static_cast<float>(sky.sun_normal_illuminance_lx() / omega);
  }
  return m;
}

// Angular fisheye looking up (north at image angle `north_deg` from the top, counter-clockwise; east to the
// left of north), 180° circle inscribed in n × n pixels; black outside the circle.
dl::SkyMapImage fisheye(const dl::Sky& sky, int n, double north_deg) {
  dl::SkyMapImage m;
  m.width = m.height = n;
  m.projection = dl::SkyMapProjection::Fisheye;
  m.north_rad = dl::deg_to_rad(north_deg);
  m.name = "fisheye test map";
  m.luminance_cd_m2.assign(static_cast<std::size_t>(n * n), 0.0f);
  const double R = 0.5 * n;
  auto direction = [&](double px, double py) {  // image position (pixels) → direction
    const double dx = (px - R) / R, dy = (py - R) / R;
    const double theta = dl::kHalfPi * std::hypot(dx, dy), A = std::atan2(-dx, -dy) - m.north_rad;
    return Vec3{std::sin(theta) * std::sin(A), std::sin(theta) * std::cos(A), std::cos(theta)};
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (std::hypot(x + 0.5 - R, y + 0.5 - R) <= R)
        m.luminance_cd_m2[static_cast<std::size_t>(y * n + x)] =
            static_cast<float>(sky.luminance_cd_m2(direction(x + 0.5, y + 0.5)));
  if (sky.has_sun()) {
    const dl::HorizontalAngles s = sky.sun();
    const double rho = (dl::kHalfPi - s.altitude_rad) / dl::kHalfPi, psi = s.azimuth_rad + m.north_rad;
    const int x = static_cast<int>(R - rho * std::sin(psi) * R), y = static_cast<int>(R - rho * std::cos(psi) * R);
    // The pixel's solid angle by brute force: 64 × 64 midpoints of the projection's Jacobian
    // dω/dA = (π/2) sin(πρ/2)/ρ / R² (written out here independently of the library).
    double omega = 0.0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j) {
        const double r = std::hypot(x + (i + 0.5) / 64 - R, y + (j + 0.5) / 64 - R) / R;
        omega += dl::kHalfPi * std::sin(dl::kHalfPi * r) / r / (R * R) / (64.0 * 64.0);
      }
    m.luminance_cd_m2[static_cast<std::size_t>(y * n + x)] += static_cast<float>(sky.sun_normal_illuminance_lx() / omega);
  }
  return m;
}

dl::Sky tabulated(const dl::SkyMapPtr& map) {
  dl::SkySpec spec;
  spec.model = dl::SkyModelKind::Tabulated;
  spec.map = map;
  return dl::Sky(spec, {dl::kHalfPi, 0.0});
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

void expect_same_illuminances(const dl::Sky& map_sky, const dl::Sky& truth, const std::string& what) {
  double worst = rel(map_sky.horizontal_sky_illuminance_lx(), truth.horizontal_sky_illuminance_lx());
  for (double az : {0.0, 90.0, 180.0, 270.0})
    worst = std::max(worst, rel(map_sky.vertical_illuminance(dl::deg_to_rad(az)).sky_lx,
                                truth.vertical_illuminance(dl::deg_to_rad(az)).sky_lx));
  std::printf("%s: Dv error %.5f %%, worst sky error (Dv, vertical N/E/S/W) %.5f %%\n", what.c_str(),
              100.0 * rel(map_sky.horizontal_sky_illuminance_lx(), truth.horizontal_sky_illuminance_lx()), 100.0 * worst);
  EXPECT_LT(rel(map_sky.horizontal_sky_illuminance_lx(), truth.horizontal_sky_illuminance_lx()), kIlluminanceTolerance)
      << what << ": Dv " << map_sky.horizontal_sky_illuminance_lx() << " vs " << truth.horizontal_sky_illuminance_lx();
  for (double az : {0.0, 90.0, 180.0, 270.0}) {
    const dl::IlluminanceParts a = map_sky.vertical_illuminance(dl::deg_to_rad(az));
    const dl::IlluminanceParts b = truth.vertical_illuminance(dl::deg_to_rad(az));
    EXPECT_LT(rel(a.sky_lx, b.sky_lx), kIlluminanceTolerance) << what << ": vertical sky, facing " << az;
    EXPECT_LT(rel(a.sky_lx + a.ground_lx, b.sky_lx + b.ground_lx), kIlluminanceTolerance) << what << ": with ground " << az;
    // The sun part where it is not grazing (cos > 0.2): the found sun is quantised to its pixel.
    if (b.sun_lx > 0.2 * truth.sun_normal_illuminance_lx()) {
      EXPECT_LT(rel(a.sun_lx, b.sun_lx), 2.0 * kSunIlluminanceTolerance) << what << ": sun " << az;
    }
  }
}

}  // namespace

TEST(SkyMap, LatLongClearSkyRoundTrip) {
  const dl::Sky truth = cie_sky(12, 35.0, 160.0);
  ASSERT_TRUE(truth.has_sun());
  const int w = 1024;
  const auto map = std::make_shared<const dl::SkyMap>(latlong(truth, w));
  ASSERT_TRUE(map->sun().found);
  EXPECT_EQ(map->sun().pixels, 1);
  const double pixel_deg = 360.0 / w;
  const double apart_deg = dl::rad_to_deg(dl::angle_between_rad(map->sun().direction, truth.sun_direction()));
  EXPECT_LT(apart_deg, pixel_deg * 0.75) << "found sun " << apart_deg << "° from the true one";
  EXPECT_LT(rel(map->sun().normal_illuminance_lx, truth.sun_normal_illuminance_lx()), kSunIlluminanceTolerance);
  std::printf("cie:12 latlong %d: sun %.4f° off (pixel %.4f°), E_vn error %.5f %%\n", w, apart_deg, pixel_deg,
              100.0 * rel(map->sun().normal_illuminance_lx, truth.sun_normal_illuminance_lx()));
  EXPECT_NEAR(map->sky_solid_angle_sr(), dl::kTwoPi, 1e-9);
  const dl::Sky sky = tabulated(map);
  EXPECT_TRUE(sky.has_sun());
  EXPECT_EQ(sky.model_name(), "hdr:latlong test map");
  EXPECT_NEAR(sky.zenith_luminance_cd_m2(), truth.zenith_luminance_cd_m2(), 1e-3 * truth.zenith_luminance_cd_m2());
  expect_same_illuminances(sky, truth, "cie:12 latlong");
  EXPECT_LT(rel(sky.ground_luminance_cd_m2(), truth.ground_luminance_cd_m2()), kIlluminanceTolerance);
  // The map's sun quantised to its pixel; the exact sun given instead (sun_direction_from_map = false).
  dl::SkySpec spec = sky.spec();
  spec.sun_direction_from_map = false;
  const dl::Sky exact(spec, truth.sun());
  EXPECT_NEAR(dl::angle_between_rad(exact.sun_direction(), truth.sun_direction()), 0.0, 1e-12);
}

TEST(SkyMap, LatLongNorthRotation) {
  // North at image azimuth 90° (a quarter of the width from the left edge): read with --hdr-north-deg 90
  // it is the same sky; read with north 0 the sun (and the facades it lights) move by 90°.
  const dl::Sky truth = cie_sky(12, 30.0, 100.0);
  const dl::Sky sky = tabulated(std::make_shared<const dl::SkyMap>(latlong(truth, 512, 90.0)));
  expect_same_illuminances(sky, truth, "cie:12 latlong 512 north 90");
  EXPECT_LT(dl::rad_to_deg(dl::angle_between_rad(sky.sun_direction(), truth.sun_direction())), 0.75 * 360.0 / 512);
  dl::SkyMapImage img = latlong(truth, 512, 90.0);
  img.north_rad = 0.0;
  const dl::SkyMap misread(std::move(img));
  EXPECT_NEAR(dl::rad_to_deg(misread.sun().angles.azimuth_rad), 190.0, 0.75 * 360.0 / 512);
}

TEST(SkyMap, LatLongOvercastHasNoSunAndExactLevel) {
  const dl::Sky truth = cie_sky(0, 40.0, 180.0);
  const auto map = std::make_shared<const dl::SkyMap>(latlong(truth, 512));
  EXPECT_FALSE(map->sun().found);
  const dl::Sky sky = tabulated(map);
  EXPECT_FALSE(sky.has_sun());
  EXPECT_FALSE(dl::sky_spec_has_sun(sky.spec()));
  expect_same_illuminances(sky, truth, "cie-overcast latlong");
  // SH: the map's extension below the horizon is its mirror image, (1 + 2|cos Z|)/3 Lz here, not the
  // analytic sky's band-limited polynomial: L00 = Y00 · 2 ∫_{z≥0} L dω = Y00 · 2 · (4π/3) Lz.
  const dl::SkyProjector projector(8);
  std::vector<double> c(64), T(64);
  projector.project(sky, c);
  const double Y00 = 0.5 / std::sqrt(dl::kPi);
  EXPECT_LT(rel(c[0], Y00 * 2.0 * (4.0 * dl::kPi / 3.0) * truth.zenith_luminance_cd_m2()), kIlluminanceTolerance);
  dl::horizon_clipped_cosine_transfer(8, {0.0, 0.0, 1.0}, T);
  double E = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) E += dl::kPi * c[i] * T[i];
  // The kink of the mirror at the horizon costs SH truncation error (as the intermediate sky's): measured.
  std::printf("overcast latlong 512: SH 8 bands Dv error %.4f %%\n", 100.0 * rel(E, truth.horizontal_sky_illuminance_lx()));
  EXPECT_LT(rel(E, truth.horizontal_sky_illuminance_lx()), 0.02) << E;
}

TEST(SkyMap, FisheyeRotatedNorthRoundTrip) {
  const dl::Sky truth = cie_sky(12, 50.0, 230.0);
  const int n = 768;
  const auto map = std::make_shared<const dl::SkyMap>(fisheye(truth, n, 35.0));
  EXPECT_NEAR(map->sky_solid_angle_sr(), dl::kTwoPi, 0.01);  // pixels straddling the rim: their inner part
  ASSERT_TRUE(map->sun().found);
  const double pixel_deg = 180.0 / n;
  const double apart_deg = dl::rad_to_deg(dl::angle_between_rad(map->sun().direction, truth.sun_direction()));
  EXPECT_LT(apart_deg, pixel_deg * 0.75) << "found sun " << apart_deg << "° from the true one";
  EXPECT_LT(rel(map->sun().normal_illuminance_lx, truth.sun_normal_illuminance_lx()), kSunIlluminanceTolerance)
      << map->sun().normal_illuminance_lx << " vs " << truth.sun_normal_illuminance_lx();
  std::printf("cie:12 fisheye %d north 35°: sun %.4f° off (pixel %.4f°), E_vn error %.5f %%\n", n, apart_deg, pixel_deg,
              100.0 * rel(map->sun().normal_illuminance_lx, truth.sun_normal_illuminance_lx()));
  const dl::Sky sky = tabulated(map);
  expect_same_illuminances(sky, truth, "cie:12 fisheye north 35°");
  // Wrong north: the vertical illuminances must see it (the test can fail).
  dl::SkyMapImage img = fisheye(truth, 256, 35.0 + 90.0);
  img.north_rad = dl::deg_to_rad(35.0);
  const dl::Sky misread = tabulated(std::make_shared<const dl::SkyMap>(std::move(img)));
  EXPECT_GT(rel(misread.vertical_illuminance(dl::deg_to_rad(230.0)).total_lx(),
                truth.vertical_illuminance(dl::deg_to_rad(230.0)).total_lx()),
            0.1);
}

TEST(SkyMap, HostileInput) {
  const dl::Sky truth = cie_sky(0, 40.0, 180.0);
  auto expect_throw = [](dl::SkyMapImage img, const std::string& needle) {
    try {
      const dl::SkyMap m(std::move(img));
      ADD_FAILURE() << "no throw, expected " << needle;
    } catch (const dl::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  dl::SkyMapImage img = latlong(truth, 64);
  img.luminance_cd_m2[70] = std::nanf("");
  expect_throw(img, "pixel (6, 1) luminance = nan");
  img = latlong(truth, 64);
  img.luminance_cd_m2[5] = -1.0f;
  expect_throw(img, "= -1 cd/m2");
  img = latlong(truth, 64);
  std::fill(img.luminance_cd_m2.begin(), img.luminance_cd_m2.begin() + 64 * 16, 0.0f);
  expect_throw(img, "black");
  img = latlong(truth, 64);
  img.projection = dl::SkyMapProjection::Fisheye;
  expect_throw(img, "must be square");
  img = latlong(truth, 64);
  img.luminance_cd_m2.pop_back();
  expect_throw(img, "values for");
  img = latlong(truth, 64);
  img.north_rad = 10.0;
  expect_throw(img, "north angle");
  EXPECT_THROW(dl::parse_sky_map_projection("cubemap"), dl::InvalidArgument);
  dl::SkySpec spec;
  spec.model = dl::SkyModelKind::Tabulated;
  EXPECT_THROW(spec.validate(), dl::InvalidArgument);  // no map
  spec.map = std::make_shared<const dl::SkyMap>(latlong(truth, 64));
  spec.zenith_model = dl::ZenithLuminanceModel::Karayel;
  EXPECT_THROW(spec.validate(), dl::InvalidArgument);
}
