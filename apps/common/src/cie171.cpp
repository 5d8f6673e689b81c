// CIE 171:2006 daylight test cases 5.9–5.14: scenes, points, skies, published values and the
// independent reference quadrature (cie171.hpp).

#include "apps/cie171.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "daylight/error.hpp"

namespace apps::cie171 {

namespace {

using dl::Vec3;

constexpr double kRoomX = 4.0, kRoomY = 4.0, kRoomZ = 3.0;
constexpr double kEndless = 40.0;           // half-length of the "endless" overhang and obstruction [m]
constexpr double kObstructionDistance = 6.0, kObstructionHeight = 3.0;

// Adds the rectangle {o + s·u + t·v : s, t ∈ [0, 1]} as two triangles wound counter-clockwise seen from
// `normal`'s side; ρ = 0.
void add_rect(dl::SceneGeometry& g, const Vec3& o, const Vec3& u, const Vec3& v, const Vec3& normal) {
  const auto base = static_cast<std::uint32_t>(g.positions.size());
  for (const Vec3& p : {o, o + u, o + u + v, o + v}) {
    g.positions.push_back(p);
    g.normals.push_back(normal);
  }
  const bool ccw = glm::dot(glm::cross(u, v), normal) > 0.0;
  if (ccw) {
    g.triangles.push_back({base, base + 1, base + 2});
    g.triangles.push_back({base, base + 2, base + 3});
  } else {
    g.triangles.push_back({base, base + 2, base + 1});
    g.triangles.push_back({base, base + 3, base + 2});
  }
  g.triangle_reflectance.insert(g.triangle_reflectance.end(), 2, 0.0);
}

// An axis-aligned rectangle [a0, a1] × [b0, b1] in a plane (axes ia, ib; the third coordinate fixed),
// minus an optional hole [h_a0, h_a1] × [h_b0, h_b1] inside it, as up to four rectangles.
void add_wall(dl::SceneGeometry& g, int ia, int ib, double fixed, double a0, double a1, double b0, double b1,
              const Vec3& normal, const double* hole = nullptr) {
  const int ic = 3 - ia - ib;
  auto rect = [&](double s0, double s1, double t0, double t1) {
    if (s1 <= s0 || t1 <= t0) return;
    Vec3 o(0.0), u(0.0), v(0.0);
    o[ia] = s0;
    o[ib] = t0;
    o[ic] = fixed;
    u[ia] = s1 - s0;
    v[ib] = t1 - t0;
    add_rect(g, o, u, v, normal);
  };
  if (!hole) {
    rect(a0, a1, b0, b1);
    return;
  }
  const double ha0 = hole[0], ha1 = hole[1], hb0 = hole[2], hb1 = hole[3];
  rect(a0, a1, b0, hb0);    // below the hole
  rect(a0, a1, hb1, b1);    // above
  rect(a0, ha0, hb0, hb1);  // left
  rect(ha1, a1, hb0, hb1);  // right
}

// The pane of 5.10/5.12 [CIE171, §5.10], for the quadrature (the scene's pane is dl::Glazing's own code).
double cie_pane_transmittance(double c) {
  const double t = -0.028378 + 3.156075 * c - 3.058376 * c * c - 1.428919 * std::pow(c, 3) + 4.014235 * std::pow(c, 4) -
                   1.775827 * std::pow(c, 5);
  return std::max(t, 0.0);
}
double cie_pane_normal_transmittance() { return cie_pane_transmittance(1.0); }

double integrate(const std::function<double(double)>& f, double a, double b, double tol) {
  if (!(b > a)) return 0.0;
  return boost::math::quadrature::gauss_kronrod<double, 15>::integrate(f, a, b, 18, tol);
}

// ∫_{a}^{b} f with extra break points (sorted, clipped).
double integrate_split(const std::function<double(double)>& f, double a, double b, std::vector<double> breaks,
                       double tol) {
  breaks.push_back(a);
  breaks.push_back(b);
  std::sort(breaks.begin(), breaks.end());
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double lo = std::clamp(breaks[i], a, b), hi = std::clamp(breaks[i + 1], a, b);
    if (hi > lo) sum += integrate(f, lo, hi, tol);
  }
  return sum;
}

}  // namespace

std::vector<Case> cases() {
  return {
      {"5.9 1x1", Test::RoofOpening, 1.5, 2.5, 1.5, 2.5, 0.0},
      {"5.9 4x4", Test::RoofOpening, 0.0, 4.0, 0.0, 4.0, 0.0},
      {"5.11 2x1", Test::FacadeOpening, 1.0, 3.0, 1.0, 2.0, 0.0},
      {"5.11 4x3", Test::FacadeOpening, 0.0, 4.0, 0.0, 3.0, 0.0},
      {"5.13 0.5m", Test::Overhang, 1.0, 3.0, 1.0, 2.0, 0.5},
      {"5.13 1m", Test::Overhang, 1.0, 3.0, 1.0, 2.0, 1.0},
      {"5.13 2m", Test::Overhang, 1.0, 3.0, 1.0, 2.0, 2.0},
      {"5.14", Test::Obstruction, 1.0, 3.0, 1.0, 2.0, 0.0},
      {"5.10 1x1", Test::RoofOpening, 1.5, 2.5, 1.5, 2.5, 0.0, true},
      {"5.10 4x4", Test::RoofOpening, 0.0, 4.0, 0.0, 4.0, 0.0, true},
      {"5.12 2x1", Test::FacadeOpening, 1.0, 3.0, 1.0, 2.0, 0.0, true},
      {"5.12 4x3", Test::FacadeOpening, 0.0, 4.0, 0.0, 3.0, 0.0, true},
  };
}

std::vector<Point> points(const Case& c) {
  std::vector<Point> p;
  const char* wall = "ABCDEF";
  const char* floor = "GHIJKLMN";
  for (int i = 0; i < 6; ++i) p.push_back({std::string(1, wall[i]), {2.0, kRoomY, 2.75 - 0.5 * i}, {0.0, -1.0, 0.0}});
  for (int i = 0; i < 8; ++i) p.push_back({std::string(1, floor[i]), {2.0, 3.75 - 0.5 * i, 0.0}, {0.0, 0.0, 1.0}});
  if (c.test != Test::RoofOpening)
    for (int i = 0; i < 8; ++i)
      p.push_back({std::string(1, floor[i]) + "'", {2.0, 3.75 - 0.5 * i, kRoomZ}, {0.0, 0.0, -1.0}});
  return p;
}

dl::SceneGeometry scene(const Case& c) {
  dl::SceneGeometry g;
  add_wall(g, 0, 1, 0.0, 0.0, kRoomX, 0.0, kRoomY, {0, 0, 1});  // floor
  const double roof_hole[4] = {c.x0, c.x1, c.lo, c.hi};
  if (c.test == Test::RoofOpening) {
    if (!(c.x0 <= 0.0 && c.x1 >= kRoomX && c.lo <= 0.0 && c.hi >= kRoomY))
      add_wall(g, 0, 1, kRoomZ, 0.0, kRoomX, 0.0, kRoomY, {0, 0, -1}, roof_hole);
  } else {
    add_wall(g, 0, 1, kRoomZ, 0.0, kRoomX, 0.0, kRoomY, {0, 0, -1});
  }
  add_wall(g, 0, 2, kRoomY, 0.0, kRoomX, 0.0, kRoomZ, {0, -1, 0});  // north
  add_wall(g, 1, 2, 0.0, 0.0, kRoomY, 0.0, kRoomZ, {1, 0, 0});      // west
  add_wall(g, 1, 2, kRoomX, 0.0, kRoomY, 0.0, kRoomZ, {-1, 0, 0});  // east
  const double window[4] = {c.x0, c.x1, c.lo, c.hi};
  if (c.test == Test::RoofOpening) {
    add_wall(g, 0, 2, 0.0, 0.0, kRoomX, 0.0, kRoomZ, {0, 1, 0});
  } else if (!(c.x0 <= 0.0 && c.x1 >= kRoomX && c.lo <= 0.0 && c.hi >= kRoomZ)) {
    add_wall(g, 0, 2, 0.0, 0.0, kRoomX, 0.0, kRoomZ, {0, 1, 0}, window);  // south, with the window
  }
  if (c.test == Test::Overhang)
    add_wall(g, 0, 1, kRoomZ, -kEndless, kRoomX + kEndless, -c.overhang_depth_m, 0.0, {0, 0, -1});
  if (c.test == Test::Obstruction)
    add_wall(g, 0, 2, -kObstructionDistance, -kEndless, kRoomX + kEndless, 0.0, kObstructionHeight, {0, 1, 0});
  if (c.glazed) {
    const std::size_t before = g.triangles.size();
    if (c.test == Test::RoofOpening) add_wall(g, 0, 1, kRoomZ, c.x0, c.x1, c.lo, c.hi, {0, 0, -1});
    else add_wall(g, 0, 2, 0.0, c.x0, c.x1, c.lo, c.hi, {0, 1, 0});
    g.glazings.push_back({dl::GlazingModel::TregenzaSharples, cie_pane_normal_transmittance(), 1.52});
    g.triangle_glazing.assign(g.triangles.size(), -1);
    for (std::size_t t = before; t < g.triangles.size(); ++t) g.triangle_glazing[t] = 0;
  }
  return g;
}

dl::Sky sky(int sky_type) {
  dl::require_in_range("CIE 171 sky type (0 = traditional overcast)", sky_type, 0, 15);
  dl::SkySpec spec;
  spec.model = sky_type == 0 ? dl::SkyModelKind::CieOvercast : dl::SkyModelKind::CieGeneral;
  spec.cie_type = sky_type == 0 ? 12 : sky_type;
  spec.zenith_model = dl::ZenithLuminanceModel::User;
  spec.zenith_luminance_cd_m2 = 10000.0;
  spec.sun_model = dl::SunIlluminanceModel::User;
  spec.sun_normal_illuminance_lx = 0.0;  // the sun places the pattern only
  spec.ground_reflectance = 0.3;
  return dl::Sky(spec, {dl::deg_to_rad(60.0), dl::deg_to_rad(180.0)});
}

std::string sky_name(int sky_type) { return sky_type == 0 ? "cie-overcast" : "cie:" + std::to_string(sky_type); }

std::vector<int> sky_types() {
  std::vector<int> t;
  for (int i = 0; i <= 15; ++i) t.push_back(i);
  return t;
}

double reference_percent(const Case& c, const Point& pt, const dl::Sky& sky, double tol) {
  const Vec3 P = pt.position, n = glm::normalize(pt.normal);
  const Vec3 s = sky.relative_model().model_sun_direction();
  const double Lg = sky.ground_luminance_cd_m2();
  double E = 0.0;
  if (c.test == Test::RoofOpening) {
    // Opening in the plane z = 3: cos θ_o = (3 − P_z)/r; every direction is above the horizon.
    const double h = kRoomZ - P.z;
    auto f = [&](double x, double y) {
      const Vec3 d{x - P.x, y - P.y, h};
      const double r2 = glm::dot(d, d), r = std::sqrt(r2);
      const Vec3 w = d / r;
      const double tau = c.glazed ? cie_pane_transmittance(h / r) : 1.0;
      return tau * sky.luminance_cd_m2(w) * std::max(0.0, glm::dot(n, w)) * (h / r) / r2;
    };
    const double t = h / s.z;
    const double xc = P.x + t * s.x, yc = P.y + t * s.y;  // the sun's image in the opening plane
    auto row = [&](double y) { return integrate_split([&](double x) { return f(x, y); }, c.x0, c.x1, {xc}, tol); };
    E = integrate_split(row, c.lo, c.hi, {yc}, tol);
  } else {
    // Opening in the plane y = 0: cos θ_o = P_y / r. Regions along z bounded by the horizon z = P_z, the
    // overhang's edge, the obstruction's top edge and its foot on the ground.
    const double py = P.y;
    enum class Kind { Sky, Ground, Blocked };
    std::vector<double> breaks{P.z};
    double z_overhang = 1e300, z_obstruction_top = -1e300, z_obstruction_foot = -1e300;
    if (c.test == Test::Overhang) {
      // An upward ray through (x, 0, z) meets z = 3 at y = −(3 − z) P_y/(z − P_z): blocked for y ≥ −depth.
      const double dpt = c.overhang_depth_m;
      z_overhang = (kRoomZ * py + dpt * P.z) / (py + dpt);
      breaks.push_back(z_overhang);
    }
    if (c.test == Test::Obstruction) {
      // At y = −6 the ray through (x, 0, z) is at z + (z − P_z)·6/P_y: the wall for 0 ≤ that ≤ 3.
      const double D = kObstructionDistance;
      z_obstruction_top = (kObstructionHeight * py + D * P.z) / (py + D);
      z_obstruction_foot = D * P.z / (py + D);
      breaks.push_back(z_obstruction_top);
      breaks.push_back(z_obstruction_foot);
    }
    auto kind = [&](double z) {
      if (z > P.z) {
        if (z >= z_overhang) return Kind::Blocked;
        if (z <= z_obstruction_top) return Kind::Blocked;
        return Kind::Sky;
      }
      if (z > z_obstruction_foot && c.test == Test::Obstruction) return Kind::Blocked;
      return Kind::Ground;
    };
    auto f = [&](double x, double z, Kind k) {
      const Vec3 d{x - P.x, -py, z - P.z};
      const double r2 = glm::dot(d, d), r = std::sqrt(r2);
      const Vec3 w = d / r;
      const double L = k == Kind::Sky ? sky.luminance_cd_m2(w) : Lg;
      const double tau = c.glazed ? cie_pane_transmittance(py / r) : 1.0;
      return tau * L * std::max(0.0, glm::dot(n, w)) * (py / r) / r2;
    };
    const double t = py / -s.y;  // s points south (s_y < 0)
    const double xc = P.x + t * s.x, zc = P.z + t * s.z;
    breaks.push_back(zc);
    breaks.push_back(c.lo);
    breaks.push_back(c.hi);
    std::sort(breaks.begin(), breaks.end());
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
      const double lo = std::clamp(breaks[i], c.lo, c.hi), hi = std::clamp(breaks[i + 1], c.lo, c.hi);
      if (!(hi > lo)) continue;
      const Kind k = kind(0.5 * (lo + hi));
      if (k == Kind::Blocked) continue;
      auto row = [&](double z) { return integrate_split([&](double x) { return f(x, z, k); }, c.x0, c.x1, {xc}, tol); };
      E += integrate(row, lo, hi, tol);
    }
  }
  return 100.0 * E / sky.horizontal_sky_illuminance_lx();
}

std::vector<double> reference_table(double tol) {
  std::vector<double> out;
  std::vector<dl::Sky> skies;
  for (int t : sky_types()) skies.push_back(sky(t));
  for (const auto& c : cases()) {
    const auto pts = points(c);
    for (const auto& s : skies)
      for (const auto& p : pts) out.push_back(reference_percent(c, p, s, tol));
  }
  return out;
}

SuiteResult run_suite(const StudySettings& settings, const std::vector<double>& reference) {
  settings.validate();
  const dl::SkyBasisProjector projector(settings.basis_settings());
  const bool patches = settings.sky_basis != dl::SkyBasisMode::SphericalHarmonics;
  SuiteResult r;
  double sum = 0.0;
  std::size_t at = 0;
  std::vector<dl::Sky> skies;
  for (int t : sky_types()) skies.push_back(sky(t));
  for (const auto& c : cases()) {
    const auto pts = points(c);
    std::vector<dl::SamplePoint> sp;
    for (const auto& p : pts) sp.push_back({p.position, p.normal});
    const std::clock_t t0 = std::clock();
    const auto transfer = dl::compute_sensor_transfer(scene(c), sp, settings.transfer_settings(patches));
    const std::clock_t t1 = std::clock();
    r.transfer_cpu_s += static_cast<double>(t1 - t0) / CLOCKS_PER_SEC;
    for (std::size_t si = 0; si < skies.size(); ++si) {
      const dl::Sky& s = skies[si];
      const std::clock_t e0 = std::clock();
      const dl::SkyCoefficients coeff = projector.project(s);
      std::vector<double> v(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i)
        v[i] = 100.0 * dl::illuminance_parts(transfer.sky, i, coeff, 0.0, 0.0).total_lx() / s.horizontal_sky_illuminance_lx();
      r.evaluate_cpu_s += static_cast<double>(std::clock() - e0) / CLOCKS_PER_SEC;
      SuiteResult::PerCaseSky pcs{c.id, sky_name(sky_types()[si]), 0.0, 0.0};
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (at >= reference.size()) throw dl::InvalidArgument("CIE 171 reference table too short");
        const double ref = reference[at++];
        const double rel = std::abs(v[i] - ref) / std::max(ref, kRelativeFloor_pct);
        r.values_pct.push_back(v[i]);
        sum += rel;
        pcs.mean_relative_error += rel / static_cast<double>(pts.size());
        pcs.worst_relative_error = std::max(pcs.worst_relative_error, rel);
        if (rel > r.worst_relative_error) {
          r.worst_relative_error = rel;
          char buf[160];
          std::snprintf(buf, sizeof buf, "%s %s %s: %.4f %% vs %.4f %%", c.id.c_str(), pcs.sky.c_str(),
                        pts[i].name.c_str(), v[i], ref);
          r.worst_at = buf;
        }
      }
      r.per_case_sky.push_back(pcs);
    }
  }
  if (at != reference.size()) throw dl::InvalidArgument("CIE 171 reference table does not match the suite");
  r.values = at;
  r.mean_relative_error = sum / static_cast<double>(at);
  return r;
}

std::vector<Published> published_values() {
  // [CIE171, test 5.9 table, 1 × 1 m opening] and [CIE171, test 5.11 table, ERC at the ceiling points].
  std::vector<Published> v{{"5.9 1x1", "J", 1, 4.29, "SC"}, {"5.9 1x1", "G", 12, 5.72, "SC"}};
  const char* names[] = {"G'", "H'", "I'", "J'", "K'", "L'", "M'", "N'"};
  const double erc[] = {0.38, 0.53, 0.75, 1.08, 1.56, 2.14, 2.40, 1.24};
  for (int i = 0; i < 8; ++i) v.push_back({"5.11 2x1", names[i], -1, erc[i], "ERC"});
  // [CIE171, tests 5.10 and 5.12 tables, sky type 1]: the glazed openings.
  v.push_back({"5.10 1x1", "A", 1, 0.15, "SC"});
  v.push_back({"5.10 1x1", "J", 1, 3.78, "SC"});
  v.push_back({"5.12 2x1", "D", 1, 1.33, "SC+ERC"});
  v.push_back({"5.12 2x1", "J", 1, 2.79, "SC"});
  v.push_back({"5.12 2x1", "N", 1, 2.16, "SC"});
  return v;
}

}  // namespace apps::cie171
