// A tabulated sky from an HDR environment map (see sky_map.hpp for the projections, the evaluation and
// the sun-separation rule).

#include "daylight/sky_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "daylight/error.hpp"

namespace dl {

std::string to_string(SkyMapProjection p) { return p == SkyMapProjection::Fisheye ? "fisheye" : "latlong"; }

SkyMapProjection parse_sky_map_projection(std::string_view text, std::string_view what) {
  if (text == "latlong") return SkyMapProjection::LatLong;
  if (text == "fisheye") return SkyMapProjection::Fisheye;
  throw InvalidArgument(std::string(what) + " = '" + std::string(text) + "' is not one of latlong, fisheye");
}

namespace {

// Gauss–Legendre nodes and weights on [−1, 1] [AbramowitzStegun1964, Table 25.4].
constexpr std::array<double, 2> kGl2x{-0.5773502691896257645, 0.5773502691896257645};
constexpr std::array<double, 4> kGl4x{-0.8611363115940525752, -0.3399810435848562648, 0.3399810435848562648,
                                      0.8611363115940525752};
constexpr std::array<double, 4> kGl4w{0.3478548451374538574, 0.6521451548625461426, 0.6521451548625461426,
                                      0.3478548451374538574};

std::size_t at(int x, int y, int w) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x); }

// Fisheye: dω/dA in units of R² at normalised radius ρ: (π/2)·sin(πρ/2)/ρ, its limit π²/4 at ρ = 0.
double fisheye_jacobian(double rho) {
  if (rho < 1e-8) return kHalfPi * kHalfPi;
  return kHalfPi * std::sin(kHalfPi * rho) / rho;
}

}  // namespace

SkyMap::SkyMap(SkyMapImage image)
    : m_width(image.width), m_height(image.height), m_projection(image.projection), m_north_rad(image.north_rad),
      m_name(std::move(image.name)), m_recorded_sun(image.recorded_sun) {
  const int w = m_width, h = m_height;
  const bool fisheye = m_projection == SkyMapProjection::Fisheye;
  if (fisheye) {
    if (w != h)
      throw InvalidArgument(m_name + ": a fisheye sky map must be square (180° circle inscribed), got " +
                            std::to_string(w) + " × " + std::to_string(h) + " pixels");
    if (w < 8) throw InvalidArgument(m_name + ": fisheye size = " + std::to_string(w) + " pixels must be at least 8");
  } else if (w < 8 || h < 4) {
    throw InvalidArgument(m_name + ": latitude-longitude map of " + std::to_string(w) + " × " + std::to_string(h) +
                          " pixels is too small (at least 8 × 4)");
  }
  if (image.luminance_cd_m2.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    throw InvalidArgument(m_name + ": " + std::to_string(image.luminance_cd_m2.size()) + " values for " +
                          std::to_string(w) + " × " + std::to_string(h) + " pixels");
  require_in_range(m_name + ": north angle", m_north_rad, -kTwoPi, kTwoPi, "rad");
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = image.luminance_cd_m2[at(x, y, w)];
      if (!(std::isfinite(v) && v >= 0.0f))
        throw InvalidArgument(m_name + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") luminance = " + format_value(static_cast<double>(v)) +
                              " cd/m2 must be finite and non-negative");
    }

  // Pixel directions, exact solid angles and the sky mask.
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<Vec3> dir(n);
  std::vector<double> omega(n, 0.0);
  std::vector<char> sky(n, 0);
  const double R = 0.5 * w;
  if (fisheye) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double dx = (x + 0.5 - R) / R, dy = (y + 0.5 - R) / R;
        const double rho = std::hypot(dx, dy);
        const std::size_t k = at(x, y, w);
        // Corner radii decide the rule: inside → 4×4 Gauss; straddling the rim → 16×16 clipped midpoints.
        const double near = std::hypot(std::max(0.0, std::abs(dx) - 0.5 / R), std::max(0.0, std::abs(dy) - 0.5 / R));
        const double far = std::hypot(std::abs(dx) + 0.5 / R, std::abs(dy) + 0.5 / R);
        double o = 0.0;
        if (far <= 1.0) {
          for (std::size_t i = 0; i < 4; ++i)
            for (std::size_t j = 0; j < 4; ++j) {
              const double sx = dx + 0.5 * kGl4x[i] / R, sy = dy + 0.5 * kGl4x[j] / R;
              o += 0.25 * kGl4w[i] * kGl4w[j] * fisheye_jacobian(std::hypot(sx, sy));
            }
        } else if (near < 1.0) {
          constexpr int kSub = 16;
          for (int i = 0; i < kSub; ++i)
            for (int j = 0; j < kSub; ++j) {
              const double sx = dx + ((i + 0.5) / kSub - 0.5) / R, sy = dy + ((j + 0.5) / kSub - 0.5) / R;
              const double r = std::hypot(sx, sy);
              if (r <= 1.0) o += fisheye_jacobian(r) / (kSub * kSub);
            }
        }
        omega[k] = o / (R * R);  // the pixel is 1/R² in normalised units
        if (rho <= 1.0) {
          sky[k] = 1;
          const double theta = kHalfPi * rho;
          const double A = std::atan2(-dx, -dy) - m_north_rad;
          dir[k] = {std::sin(theta) * std::sin(A), std::sin(theta) * std::cos(A), std::cos(theta)};
        }
      }
  } else {
    m_last_sky_row = (h - 1) / 2;  // centre altitude π/2 − π(y + ½)/h ≥ 0 ⇔ y ≤ (h − 1)/2
    const double dphi = kTwoPi / w;
    for (int y = 0; y <= m_last_sky_row; ++y) {
      const double top = kHalfPi - kPi * y / h, bottom = std::max(0.0, kHalfPi - kPi * (y + 1) / h);
      const double alt = kHalfPi - kPi * (y + 0.5) / h;
      for (int x = 0; x < w; ++x) {
        const std::size_t k = at(x, y, w);
        sky[k] = 1;
        omega[k] = dphi * (std::sin(top) - std::sin(bottom));
        dir[k] = direction_from_horizontal(alt, dphi * (x + 0.5) - m_north_rad);
      }
    }
  }
  std::vector<double> L(n);
  for (std::size_t k = 0; k < n; ++k) L[k] = static_cast<double>(image.luminance_cd_m2[k]);
  image.luminance_cd_m2 = {};

  // ---- Sun separation (sky_map.hpp) -------------------------------------------------------------------
  std::vector<std::size_t> order;
  double total_omega = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (sky[k]) {
      order.push_back(k);
      total_omega += omega[k];
    }
  m_sky_solid_angle_sr = total_omega;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return L[a] > L[b]; });
  double above = 0.0, P = 0.0;
  for (std::size_t k : order) {
    above += omega[k];
    P = L[k];
    if (above >= (1.0 - kSunPercentile) * total_omega) break;
  }
  m_sun.quantile_cd_m2 = P;
  m_sun.peak_cd_m2 = order.empty() ? 0.0 : L[order.front()];
  m_sun.threshold_cd_m2 = kSunThresholdFactor * P;
  if (m_sun.peak_cd_m2 > m_sun.threshold_cd_m2) {
    // The 8-connected region above the threshold around the brightest pixel (LatLong wraps in x).
    std::vector<char> in(n, 0);
    std::vector<std::size_t> region, stack{order.front()};
    in[order.front()] = 1;
    auto neighbour = [&](int x, int y, int ox, int oy, std::size_t& out) {
      int nx = x + ox, ny = y + oy;
      if (ny < 0 || ny >= h) return false;
      if (fisheye) {
        if (nx < 0 || nx >= w) return false;
      } else {
        nx = (nx + w) % w;
      }
      out = at(nx, ny, w);
      return sky[out] != 0;
    };
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      region.push_back(k);
      const int x = static_cast<int>(k % static_cast<std::size_t>(w)), y = static_cast<int>(k / static_cast<std::size_t>(w));
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          std::size_t q = 0;
          if ((ox != 0 || oy != 0) && neighbour(x, y, ox, oy, q) && !in[q] && L[q] > m_sun.threshold_cd_m2) {
            in[q] = 1;
            stack.push_back(q);
          }
        }
    }
    // Harmonic fill: boundary mean first, then Gauss–Seidel sweeps of the 4-neighbour mean.
    double boundary = 0.0;
    int boundary_n = 0;
    for (std::size_t k : region) {
      const int x = static_cast<int>(k % static_cast<std::size_t>(w)), y = static_cast<int>(k / static_cast<std::size_t>(w));
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          std::size_t q = 0;
          if (neighbour(x, y, ox, oy, q) && !in[q]) {
            boundary += L[q];
            ++boundary_n;
          }
        }
    }
    const double start = boundary_n > 0 ? boundary / boundary_n : 0.0;
    std::vector<double> original(region.size());
    for (std::size_t i = 0; i < region.size(); ++i) {
      original[i] = L[region[i]];
      L[region[i]] = start;
    }
    for (int sweep = 0; sweep < 10000; ++sweep) {
      double change = 0.0;
      for (std::size_t k : region) {
        const int x = static_cast<int>(k % static_cast<std::size_t>(w)), y = static_cast<int>(k / static_cast<std::size_t>(w));
        double s = 0.0;
        int c = 0;
        const int off[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& o : off) {
          std::size_t q = 0;
          if (neighbour(x, y, o[0], o[1], q)) {
            s += L[q];
            ++c;
          }
        }
        if (c == 0) continue;
        const double v = s / c;
        change = std::max(change, std::abs(v - L[k]));
        L[k] = v;
      }
      if (change <= 1e-9 * std::max(start, 1e-30)) break;
    }
    Vec3 centroid{0.0};
    for (std::size_t i = 0; i < region.size(); ++i) {
      const std::size_t k = region[i];
      const double e = std::max(0.0, original[i] - L[k]) * omega[k];
      m_sun.normal_illuminance_lx += e;
      m_sun.solid_angle_sr += omega[k];
      centroid += e * dir[k];
    }
    m_sun.pixels = static_cast<int>(region.size());
    if (m_sun.normal_illuminance_lx > 0.0 && glm::length(centroid) > 0.0) {
      m_sun.found = true;
      m_sun.direction = glm::normalize(centroid);
      m_sun.angles = horizontal_from_direction(m_sun.direction);
    }
  }

  // ---- Tabulation -------------------------------------------------------------------------------------
  m_L = std::move(L);
  if (fisheye) {
    // Dilate the sky twice beyond the rim so that the bilinear lookup is defined up to ρ = 1.
    std::vector<char> valid = sky;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<char> next = valid;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t k = at(x, y, w);
          if (valid[k]) continue;
          double s = 0.0;
          int c = 0;
          for (int oy = -1; oy <= 1; ++oy)
            for (int ox = -1; ox <= 1; ++ox) {
              const int nx = x + ox, ny = y + oy;
              if (nx < 0 || ny < 0 || nx >= w || ny >= h || !valid[at(nx, ny, w)]) continue;
              s += m_L[at(nx, ny, w)];
              ++c;
            }
          if (c > 0) {
            m_L[k] = s / c;
            next[k] = 1;
          }
        }
      valid = std::move(next);
    }
    m_zenith_cd_m2 = lookup(R - 0.5, R - 0.5);
  } else {
    double s = 0.0;
    for (int x = 0; x < w; ++x) s += m_L[at(x, 0, w)];
    m_pole_cd_m2 = s / w;
    m_zenith_cd_m2 = m_pole_cd_m2;
  }
  if (fisheye) {
    m_Dv_lx = integrate([](const Vec3& u) { return u.z; });
  } else {
    // The weight cos Z does not depend on the azimuth, and the azimuthal mean of the periodic linear
    // interpolant of a row is the mean of its pixels: Dv = 2π ∫ L̄(θ) cos θ sin θ dθ with L̄ piecewise
    // linear in θ between the row centres (the pole value above row 0, constant below the last sky row),
    // 4-point Gauss per interval — the same rule as integrate(), at the cost of one pass over the rows.
    std::vector<double> mean(static_cast<std::size_t>(m_last_sky_row) + 1, 0.0);
    for (int y = 0; y <= m_last_sky_row; ++y) {
      for (int x = 0; x < w; ++x) mean[static_cast<std::size_t>(y)] += m_L[at(x, y, w)];
      mean[static_cast<std::size_t>(y)] /= w;
    }
    auto row_theta = [&](int y) { return kPi * (y + 0.5) / h; };
    auto interval = [&](double t0, double t1, double L0, double L1) {  // L linear from L0 at t0 to L1 at t1
      double s = 0.0;
      for (std::size_t q = 0; q < 4; ++q) {
        const double u = 0.5 + 0.5 * kGl4x[q], theta = t0 + (t1 - t0) * u;
        s += 0.5 * kGl4w[q] * ((1.0 - u) * L0 + u * L1) * std::cos(theta) * std::sin(theta);
      }
      return s * (t1 - t0);
    };
    double s = interval(0.0, row_theta(0), m_pole_cd_m2, mean[0]);
    for (int y = 0; y < m_last_sky_row; ++y)
      s += interval(row_theta(y), row_theta(y + 1), mean[static_cast<std::size_t>(y)], mean[static_cast<std::size_t>(y) + 1]);
    if (row_theta(m_last_sky_row) < kHalfPi) s += interval(row_theta(m_last_sky_row), kHalfPi, mean.back(), mean.back());
    m_Dv_lx = kTwoPi * s;
  }
  if (!(m_Dv_lx > 0.0))
    throw InvalidArgument(m_name + ": the sky above the horizon is black (diffuse horizontal illuminance Dv = " +
                          format_value(m_Dv_lx) + " lx after removing the sun); no sky to use");
  if (!(m_zenith_cd_m2 > 0.0))
    throw InvalidArgument(m_name + ": zenith luminance = " + format_value(m_zenith_cd_m2) +
                          " cd/m2; a sky map needs a positive zenith (its relative distribution is L/Lz)");
}

double SkyMap::lookup(double fx, double fy) const {
  const int w = m_width;
  if (m_projection == SkyMapProjection::Fisheye) {
    fx = std::clamp(fx, 0.0, w - 1.0);
    fy = std::clamp(fy, 0.0, m_height - 1.0);
    const int x0 = std::min(static_cast<int>(fx), w - 2), y0 = std::min(static_cast<int>(fy), m_height - 2);
    const double tx = fx - x0, ty = fy - y0;
    const double a = m_L[at(x0, y0, w)], b = m_L[at(x0 + 1, y0, w)];
    const double c = m_L[at(x0, y0 + 1, w)], d = m_L[at(x0 + 1, y0 + 1, w)];
    return (1.0 - ty) * ((1.0 - tx) * a + tx * b) + ty * ((1.0 - tx) * c + tx * d);
  }
  fx -= w * std::floor(fx / w);
  int x0 = static_cast<int>(fx);
  if (x0 >= w) x0 = 0;
  const double tx = fx - x0;
  const int x1 = (x0 + 1) % w;
  auto row = [&](int y) { return (1.0 - tx) * m_L[at(x0, y, w)] + tx * m_L[at(x1, y, w)]; };
  if (fy < 0.0) {  // between the pole (fy = −½) and the top row's centres
    const double t = std::clamp(2.0 * (fy + 0.5), 0.0, 1.0);
    return (1.0 - t) * m_pole_cd_m2 + t * row(0);
  }
  if (fy >= m_last_sky_row) return row(m_last_sky_row);  // constant to the horizon
  const int y0 = static_cast<int>(fy);
  const double ty = fy - y0;
  return (1.0 - ty) * row(y0) + ty * row(y0 + 1);
}

double SkyMap::evaluate_upper(const Vec3& u) const {
  const double horizontal = std::hypot(u.x, u.y);
  const double A = horizontal > 0.0 ? std::atan2(u.x, u.y) : 0.0;
  const double image_angle = A + m_north_rad;
  if (m_projection == SkyMapProjection::Fisheye) {
    const double rho = std::atan2(horizontal, u.z) / kHalfPi;  // θ/(π/2) ∈ [0, 1]
    const double R = 0.5 * m_width;
    return lookup(R + (-rho * std::sin(image_angle)) * R - 0.5, R + (-rho * std::cos(image_angle)) * R - 0.5);
  }
  const double alt = std::atan2(u.z, horizontal);
  return lookup(image_angle / kTwoPi * m_width - 0.5, (kHalfPi - alt) / kPi * m_height - 0.5);
}

double SkyMap::luminance_cd_m2(const Vec3& u) const {
  return evaluate_upper(u.z >= 0.0 ? u : Vec3{u.x, u.y, -u.z});
}

template <class Weight>
double SkyMap::integrate(const Weight& weight) const {
  // ∫_{z≥0} L(ω) weight(ω) dω with dω = sin θ dθ dA (θ zenith angle). θ: 4-point Gauss–Legendre on intervals
  // between the LatLong row centres (plus the pole and horizon intervals, where the interpolant changes its
  // form), or on R uniform intervals (Fisheye); A: 2-point Gauss on intervals between the column centres
  // (LatLong; the interpolant is linear there) or on 4R uniform intervals (Fisheye).
  std::vector<double> theta_edges;
  int n_az = 0;
  double az0 = 0.0;
  if (m_projection == SkyMapProjection::LatLong) {
    theta_edges.push_back(0.0);
    for (int y = 0; y <= m_last_sky_row; ++y) theta_edges.push_back(kPi * (y + 0.5) / m_height);
    if (theta_edges.back() < kHalfPi) theta_edges.push_back(kHalfPi);
    n_az = m_width;
    az0 = kTwoPi * 0.5 / m_width - m_north_rad;  // column centres
  } else {
    const int n = std::max(8, m_width / 2);
    for (int i = 0; i <= n; ++i) theta_edges.push_back(kHalfPi * i / n);
    n_az = 2 * m_width;
  }
  const double daz = kTwoPi / n_az;
  std::vector<double> sin_a(static_cast<std::size_t>(2 * n_az)), cos_a(sin_a.size());
  for (int j = 0; j < n_az; ++j)
    for (std::size_t g = 0; g < 2; ++g) {
      const double A = az0 + daz * (j + 0.5 + 0.5 * kGl2x[g]);
      sin_a[2 * static_cast<std::size_t>(j) + g] = std::sin(A);
      cos_a[2 * static_cast<std::size_t>(j) + g] = std::cos(A);
    }
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < theta_edges.size(); ++i) {
    const double t0 = theta_edges[i], t1 = theta_edges[i + 1];
    for (std::size_t q = 0; q < 4; ++q) {
      const double theta = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * kGl4x[q];
      const double st = std::sin(theta), ct = std::cos(theta);
      double ring = 0.0;
      for (std::size_t k = 0; k < sin_a.size(); ++k) {
        const Vec3 u{st * sin_a[k], st * cos_a[k], ct};
        const double wgt = weight(u);
        if (wgt != 0.0) ring += wgt * evaluate_upper(u);
      }
      total += ring * 0.5 * daz * 0.5 * (t1 - t0) * kGl4w[q] * st;
    }
  }
  return total;
}

double SkyMap::illuminance_lx(const Vec3& n_in) const {
  const Vec3 n = glm::normalize(n_in);
  if (n.z >= 1.0) return m_Dv_lx;
  return integrate([&](const Vec3& u) { return std::max(0.0, glm::dot(n, u)); });
}

}  // namespace dl
