// Sky patches (Reinhart subdivision), their unshadowed coefficients and the patch-mean sky luminance.
// See sky_patches.hpp for the definitions and sources.

#include "daylight/sky_patches.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "daylight/error.hpp"
#include "daylight/math.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_models.hpp"

namespace dl {

namespace {

// [Tregenza1987] patches per 12° row, horizon to the last row below the cap.
constexpr std::array<int, 7> kTregenzaRow{30, 30, 24, 24, 18, 12, 6};

// F(u) = q u + s sin u, the antiderivative of q + s cos u.
double primitive(double q, double s, double u) { return q * u + s * std::sin(u); }

// ∫_{u0}^{u1} max(q + s cos u, 0) du for s ≥ 0, any real u0 ≤ u1 (closed form; the positive set is
// ∪_k [2πk − β, 2πk + β], cos β = −q/s).
double clipped_cosine_integral(double q, double s, double u0, double u1) {
  if (q >= s) return primitive(q, s, u1) - primitive(q, s, u0);
  if (q <= -s) return 0.0;
  const double beta = safe_acos(-q / s);
  double sum = 0.0;
  const long k0 = static_cast<long>(std::floor((u0 - beta) / kTwoPi)) - 1;
  const long k1 = static_cast<long>(std::ceil((u1 + beta) / kTwoPi)) + 1;
  for (long k = k0; k <= k1; ++k) {
    const double c = kTwoPi * static_cast<double>(k);
    const double lo = std::max(u0, c - beta), hi = std::min(u1, c + beta);
    if (hi > lo) sum += primitive(q, s, hi) - primitive(q, s, lo);
  }
  return sum;
}

Vec3 direction_za(double z, double azimuth_rad) {
  const double r = safe_sqrt(1.0 - z * z);
  return {r * std::sin(azimuth_rad), r * std::cos(azimuth_rad), z};
}

// Gauss–Legendre rule mapped to [0, 1].
void unit_gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(static_cast<std::size_t>(n));
  w.resize(static_cast<std::size_t>(n));
  sh::gauss_legendre(n, x, w);
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = 0.5 * (x[static_cast<std::size_t>(i)] + 1.0);
    w[static_cast<std::size_t>(i)] *= 0.5;
  }
}

// One axis of a refined patch: pieces [lo, hi] with the grading end (−1 none, 0 lo, 1 hi).
struct Piece {
  double lo, hi;
  int graded;
};

// The pieces of [lo, hi] split at `at` (graded towards it) when it lies inside; else one ungraded piece.
std::vector<Piece> split_axis(double lo, double hi, double at) {
  if (at > lo && at < hi) return {{lo, at, 1}, {at, hi, 0}};
  if (at == lo) return {{lo, hi, 0}};
  if (at == hi) return {{lo, hi, 1}};
  return {{lo, hi, -1}};
}

// Nodes and weights of a piece from a rule on [0, 1]; grading x = lo + (hi − lo) t² towards lo.
void piece_nodes(const Piece& p, const std::vector<double>& gx, const std::vector<double>& gw,
                 std::vector<double>& x, std::vector<double>& w) {
  x.clear();
  w.clear();
  const double len = p.hi - p.lo;
  for (std::size_t i = 0; i < gx.size(); ++i) {
    const double t = gx[i];
    if (p.graded < 0) {
      x.push_back(p.lo + len * t);
      w.push_back(len * gw[i]);
    } else if (p.graded == 0) {
      x.push_back(p.lo + len * t * t);
      w.push_back(2.0 * t * len * gw[i]);
    } else {
      x.push_back(p.hi - len * t * t);
      w.push_back(2.0 * t * len * gw[i]);
    }
  }
}

}  // namespace

SkyPatches::SkyPatches(int subdivision, int group) : m_mf(subdivision), m_group(group) {
  require_in_range("sky patch subdivision (Reinhart MF)", subdivision, 1, kMaxSubdivision);
  require_in_range("sky patch group", group, 1, subdivision);
  if (subdivision % group != 0)
    throw InvalidArgument("sky patch group = " + std::to_string(group) + " must divide the subdivision MF = " +
                          std::to_string(subdivision));
  const double alpha = kHalfPi / (7.0 * m_mf + 0.5);  // the fine rows' height
  const int rows_below_cap = 7 * m_mf / m_group;
  const int m = m_mf / m_group;                       // columns per Tregenza column
  m_alpha_rad = m_group * alpha;
  for (int r = 0; r < rows_below_cap; ++r) {
    const int n = m * kTregenzaRow[static_cast<std::size_t>(r / m)];
    const double width = kTwoPi / n;
    // Column 0 of the fine row is centred on north; a group starts where its first fine column does.
    const double start = -0.5 * kTwoPi / (m_mf * kTregenzaRow[static_cast<std::size_t>(r / m)]);
    const double z0 = std::sin(r * m_alpha_rad), z1 = std::sin((r + 1) * m_alpha_rad);
    m_row_offset.push_back(count());
    m_row_width.push_back(width);
    m_row_start.push_back(start);
    m_row_z0.push_back(z0);
    for (int c = 0; c < n; ++c)
      m_patches.push_back({z0, z1, start + c * width, start + (c + 1) * width, width * (z1 - z0), r});
  }
  const double zc = std::sin(rows_below_cap * m_alpha_rad);
  m_cap_altitude_rad = rows_below_cap * m_alpha_rad;
  m_row_offset.push_back(count());
  m_row_width.push_back(kTwoPi);
  m_row_start.push_back(0.0);
  m_row_z0.push_back(zc);
  m_patches.push_back({zc, 1.0, 0.0, kTwoPi, kTwoPi * (1.0 - zc), rows_below_cap});
  m_row_offset.push_back(count());
}

Vec3 SkyPatches::centre(int k) const {
  const Patch& p = patch(k);
  if (k == count() - 1) return {0.0, 0.0, 1.0};
  const double alt = 0.5 * (std::asin(p.z0) + std::asin(p.z1));
  return direction_from_horizontal(alt, 0.5 * (p.a0 + p.a1));
}

int SkyPatches::index(const Vec3& u) const {
  if (!(u.z >= 0.0)) return -1;
  const double alt = std::atan2(u.z, std::hypot(u.x, u.y));
  if (alt >= m_cap_altitude_rad) return count() - 1;
  const int r = std::min(static_cast<int>(alt / m_alpha_rad), rows() - 2);
  double a = std::atan2(u.x, u.y);  // clockwise from north, (−π, π]
  if (a < 0.0) a += kTwoPi;
  const auto rs = static_cast<std::size_t>(r);
  const int n = m_row_offset[rs + 1] - m_row_offset[rs];
  int c = static_cast<int>(std::floor((a - m_row_start[rs]) / m_row_width[rs]));
  if (c >= n) c -= n;
  return m_row_offset[rs] + std::clamp(c, 0, n - 1);
}

int SkyPatches::index_za(double z, double a) const {
  if (!(z >= 0.0 && z <= 1.0)) return -1;
  // The last row whose lower bound is ≤ z (the first row's is 0).
  const auto it = std::upper_bound(m_row_z0.begin(), m_row_z0.end(), z);
  const auto r = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - m_row_z0.begin()) - 1));
  if (r + 1 == m_row_z0.size()) return count() - 1;
  const int n = m_row_offset[r + 1] - m_row_offset[r];
  const double u = (a - m_row_start[r]) / m_row_width[r];
  int c = static_cast<int>(std::floor(u)) % n;
  if (c < 0) c += n;
  return m_row_offset[r] + c;
}

void SkyPatches::unshadowed_coefficients(const Vec3& n, std::span<double> out) const {
  if (out.size() < m_patches.size()) throw InvalidArgument("unshadowed_coefficients: output span too small");
  // n·ω at (z, A) = q + s cos(A − A_n), q = n_z z, s = R √(1 − z²), R = |n_xy|, A_n = atan2(n_x, n_y).
  const double R = std::hypot(n.x, n.y);
  const double A_n = R > 0.0 ? std::atan2(n.x, n.y) : 0.0;
  constexpr int kNodes = 16;
  static const auto rule = [] {
    std::pair<std::vector<double>, std::vector<double>> r;
    unit_gauss_legendre(kNodes, r.first, r.second);
    return r;
  }();
  std::vector<double> breaks;
  for (std::size_t k = 0; k < m_patches.size(); ++k) {
    const Patch& p = m_patches[k];
    auto inner = [&](double z) {
      return clipped_cosine_integral(n.z * z, R * safe_sqrt(1.0 - z * z), p.a0 - A_n, p.a1 - A_n);
    };
    // Break points in z: where n's horizon turns (z = ±R) and where it crosses the patch's meridians.
    breaks.assign({p.z0, p.z1});
    for (double zb : {R, -R}) breaks.push_back(zb);
    if (n.z != 0.0)
      for (double a : {p.a0, p.a1}) {
        const double C = R * std::cos(a - A_n);
        const double den = std::hypot(n.z, C);
        if (den > 0.0) breaks.push_back(-(n.z > 0.0 ? 1.0 : -1.0) * C / den);
      }
    // Integrate in the altitude h (z = sin h, dz = cos h dh), smooth up to the zenith, unlike z.
    for (double& b : breaks) b = safe_asin(b);
    std::sort(breaks.begin(), breaks.end());
    const double h0 = safe_asin(p.z0), h1 = safe_asin(p.z1);
    double sum = 0.0;
    double prev = h0;
    for (double b : breaks) {
      const double hi = std::clamp(b, h0, h1);
      if (hi <= prev) continue;
      const double len = hi - prev;
      for (int i = 0; i < kNodes; ++i) {
        const double h = prev + len * rule.first[static_cast<std::size_t>(i)];
        sum += len * rule.second[static_cast<std::size_t>(i)] * std::cos(h) * inner(std::sin(h));
      }
      prev = hi;
    }
    out[k] = sum / kPi;
  }
}

// ---- SkyPatchProjector ---------------------------------------------------------------------------------

SkyPatchProjector::SkyPatchProjector(const SkyPatches& patches, double node_spacing_rad, double refine_radius,
                                     int refined_nodes)
    : m_patches(patches), m_refine_radius(refine_radius), m_refined_nodes(refined_nodes) {
  require_in_range("patch quadrature node spacing", node_spacing_rad, 1e-4, 1.0, "rad");
  require_in_range("patch refinement radius [row heights]", refine_radius, 0.0, 100.0);
  require_in_range("refined patch quadrature nodes", refined_nodes, 1, 64);
  m_rules.resize(65);
  for (int n = 1; n <= 64; ++n) unit_gauss_legendre(n, m_rules[static_cast<std::size_t>(n)].first, m_rules[static_cast<std::size_t>(n)].second);
  const int cap = m_patches.count() - 1;
  // Distinct node altitudes (every patch of a row has the same altitude nodes), for node_luminance.
  std::vector<std::pair<double, std::uint32_t>> z_index;  // exact z → slot, small: searched linearly from the back
  auto add_node_z = [&](double z) {
    for (auto it = z_index.rbegin(); it != z_index.rend() && it - z_index.rbegin() < 128; ++it)
      if (it->first == z) {
        m_node_zi.push_back(it->second);
        return;
      }
    z_index.emplace_back(z, static_cast<std::uint32_t>(m_node_z.size()));
    m_node_zi.push_back(static_cast<std::uint32_t>(m_node_z.size()));
    m_node_z.push_back(z);
  };
  const double alpha = m_patches.row_height_rad();
  auto nodes_for = [&](double extent_rad) {
    return std::clamp(static_cast<int>(std::ceil(extent_rad / node_spacing_rad - 1e-9)), 2, 64);
  };
  // Altitude nodes per row: from the spacing, and near the horizon as many as the steepest gradation
  // φ = 1 + a·exp(b / sin h) of the models needs (b ∈ [−1, −0.1], |a| ≤ 4; exp(b/sin h) is flat but not
  // analytic at h = 0): the fewest with |error of the row mean of exp(b / sin h)| ≤ 1e-6 against a
  // 64-point rule, so the gradation's patch means are within 4e-6 absolute (|a| ≤ 4).
  std::vector<double> gx, gw, rx, rw;
  unit_gauss_legendre(64, rx, rw);
  std::vector<int> row_nh(static_cast<std::size_t>(m_patches.rows()));
  for (int r = 0; r + 1 < m_patches.rows(); ++r) {
    const double h0 = r * alpha, h1 = (r + 1) * alpha;
    int n = nodes_for(alpha);
    for (; n < 64; ++n) {
      unit_gauss_legendre(n, gx, gw);
      bool ok = true;
      for (double b : {-0.1, -0.15, -0.32, -0.55, -0.8, -1.0}) {
        auto mean = [&](const std::vector<double>& x, const std::vector<double>& w) {
          double num = 0.0, den = 0.0;
          for (std::size_t i = 0; i < x.size(); ++i) {
            const double h = h0 + (h1 - h0) * x[i];
            num += w[i] * std::cos(h) * std::exp(b / std::sin(h));
            den += w[i] * std::cos(h);
          }
          return num / den;
        };
        ok = ok && std::abs(mean(gx, gw) - mean(rx, rw)) <= 1e-6;
      }
      if (ok) break;
    }
    row_nh[static_cast<std::size_t>(r)] = n;
  }
  m_offset.push_back(0);
  for (int k = 0; k < m_patches.count(); ++k) {
    const auto& p = m_patches.patch(k);
    if (k == cap) {
      // The cap in (u, A), z = 1 − u²: dω = 2u du dA and √(1 − z²) = u √(2 − u²) are smooth at the pole.
      const double u1 = std::sqrt(1.0 - p.z0);
      const int nu = nodes_for(0.5 * alpha), na = std::min(64, nodes_for(kTwoPi * std::sin(0.5 * alpha)) + 2);
      unit_gauss_legendre(nu, gx, gw);
      m_base_nodes.emplace_back(nu, na);
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < na; ++j) {
          const double u = u1 * gx[static_cast<std::size_t>(i)];
          const double a = kTwoPi * (j + 0.5) / na;
          m_dir.push_back(direction_za(1.0 - u * u, a));
          add_node_z(1.0 - u * u);
          m_weight.push_back(u1 * gw[static_cast<std::size_t>(i)] * 2.0 * u * kTwoPi / na);
        }
    } else {
      // Rows in (h, A): dω = cos h dh dA, smooth in h up to the cap (z = sin h is not, near the pole).
      const double h0 = std::asin(p.z0), h1 = std::asin(p.z1);
      const int nh = row_nh[static_cast<std::size_t>(p.row)];
      const int na = nodes_for((p.a1 - p.a0) * std::cos(h0));
      std::vector<double> ax, aw;
      m_base_nodes.emplace_back(nh, na);
      unit_gauss_legendre(nh, gx, gw);
      unit_gauss_legendre(na, ax, aw);
      for (int i = 0; i < nh; ++i)
        for (int j = 0; j < na; ++j) {
          const double h = h0 + (h1 - h0) * gx[static_cast<std::size_t>(i)];
          const double a = p.a0 + (p.a1 - p.a0) * ax[static_cast<std::size_t>(j)];
          m_dir.push_back(direction_from_horizontal(h, a));
          add_node_z(m_dir.back().z);
          m_weight.push_back((h1 - h0) * gw[static_cast<std::size_t>(i)] * std::cos(h) * (p.a1 - p.a0) *
                             aw[static_cast<std::size_t>(j)]);
        }
    }
    m_offset.push_back(m_dir.size());
  }
  // A patch is refined when the (anti)sun lies within refine_radius row heights of its nearest point: the
  // centre distance minus the patch's half diagonal (an over-estimate of the distance, so conservative).
  const double reach = m_refine_radius * m_patches.row_height_rad();
  for (int k = 0; k < m_patches.count(); ++k) {
    const auto& p = m_patches.patch(k);
    const double half_diag = k == cap ? std::acos(p.z0)
                                      : 0.5 * std::hypot(std::asin(p.z1) - std::asin(p.z0),
                                                         (p.a1 - p.a0) * std::sqrt(1.0 - p.z0 * p.z0));
    m_centre.push_back(m_patches.centre(k));
    m_cos_reach.push_back(half_diag + reach >= kPi ? -2.0 : std::cos(half_diag + reach));
  }
}

// Per-call buffers of the refined rule (reused by the patches of one projection).
struct SkyPatchProjector::RefinedScratch {
  std::vector<double> x1, w1, x2, w2;
  std::vector<double> r1, z1, phi1;  // per axis-1 node: horizontal radius, z, gradation
  std::vector<double> sa, ca;        // per axis-2 node: sin and cos of the azimuth
  std::vector<double> weights, values;
  const IndicatrixTable* indicatrix = nullptr;  // the sky's F, built once per projection (separable models)
};

SkyPatchProjector::RefinedSums SkyPatchProjector::refined_patch(const RelativeSkyModel& model, double scale, int k,
                                                                const Vec3& sun, RefinedScratch& q) const {
  const auto& p = m_patches.patch(k);
  const bool cap = k == m_patches.count() - 1;
  const HorizontalAngles s = horizontal_from_direction(sun);
  // Axis 1: altitude h (rows) or u = √(1 − z) (cap); axis 2: azimuth, the sun's azimuth unwrapped into the patch's range.
  std::vector<Piece> ax1, ax2;
  double as = s.azimuth_rad;
  if (cap) {
    const double us = std::sqrt(std::max(0.0, 1.0 - sun.z)), u1 = std::sqrt(1.0 - p.z0);
    ax1 = split_axis(0.0, u1, us);
    if (us < u1) {
      ax2 = {{as, as + kPi, 0}, {as + kPi, as + kTwoPi, 1}};
    } else {
      ax2 = {{0.0, kPi, -1}, {kPi, kTwoPi, -1}};
    }
  } else {
    ax1 = split_axis(std::asin(p.z0), std::asin(p.z1), s.altitude_rad);
    while (as > p.a1) as -= kTwoPi;
    while (as < p.a0) as += kTwoPi;
    ax2 = split_axis(p.a0, p.a1, as);
  }
  // Graded pieces (the sun on their edge) take the refined rule, the others half as many nodes per axis —
  // each at least the patch's base rule along that axis (the horizon rows need many altitude nodes).
  const auto& base = m_base_nodes[static_cast<std::size_t>(k)];
  const auto rule = [&](int n) -> const std::pair<std::vector<double>, std::vector<double>>& {
    return m_rules[static_cast<std::size_t>(std::clamp(n, 1, 64))];
  };
  const auto& g1 = rule(std::max(m_refined_nodes, base.first));
  const auto& g2 = rule(std::max(m_refined_nodes, base.second));
  const auto& u1 = rule(std::max(std::max(4, m_refined_nodes / 2), base.first));
  const auto& u2 = rule(std::max(std::max(4, m_refined_nodes / 2), base.second));
  auto nodes = [&](const Piece& pc, int axis, std::vector<double>& x, std::vector<double>& w) {
    const auto& r = pc.graded >= 0 ? (axis == 1 ? g1 : g2) : (axis == 1 ? u1 : u2);
    piece_nodes(pc, r.first, r.second, x, w);
  };
  // Tensor rules: the direction (r sin A, r cos A, z) from per-axis factors, the gradation per axis-1 node
  // for the separable models (RelativeSkyModel::separable), the indicatrix per node.
  const bool separable = model.separable();
  const Vec3 s_dir = model.model_sun_direction();
  std::optional<IndicatrixTable> own;  // when the caller built none
  if (separable && !q.indicatrix) own.emplace(model);
  const IndicatrixTable* F = q.indicatrix ? q.indicatrix : own ? &*own : nullptr;
  q.weights.clear();
  q.values.clear();
  CompensatedSum sum, omega, cos_sum;
  for (const Piece& a : ax1) {
    nodes(a, 1, q.x1, q.w1);
    const std::size_t n1 = q.x1.size();
    q.r1.resize(n1);
    q.z1.resize(n1);
    q.phi1.resize(n1);
    for (std::size_t i = 0; i < n1; ++i) {
      if (cap) {
        const double z = 1.0 - q.x1[i] * q.x1[i];
        q.z1[i] = z;
        q.r1[i] = safe_sqrt(1.0 - z * z);
        q.w1[i] *= 2.0 * q.x1[i];  // dω = 2u du dA
      } else {
        q.z1[i] = std::sin(q.x1[i]);
        q.r1[i] = std::cos(q.x1[i]);
        q.w1[i] *= q.r1[i];  // dω = cos h dh dA
      }
      q.phi1[i] = separable ? model.gradation(q.z1[i]) : 1.0;
    }
    for (const Piece& b : ax2) {
      nodes(b, 2, q.x2, q.w2);
      const std::size_t n2 = q.x2.size();
      q.sa.resize(n2);
      q.ca.resize(n2);
      for (std::size_t j = 0; j < n2; ++j) {
        q.sa[j] = std::sin(q.x2[j]);
        q.ca[j] = std::cos(q.x2[j]);
      }
      for (std::size_t i = 0; i < n1; ++i) {
        CompensatedSum row_sum, row_omega;
        for (std::size_t j = 0; j < n2; ++j) {
          const Vec3 d{q.r1[i] * q.sa[j], q.r1[i] * q.ca[j], q.z1[i]};
          const double v = scale * (separable ? q.phi1[i] * (*F)(glm::dot(d, s_dir))
                                              : model.extended_relative_luminance(d));
          const double w = q.w1[i] * q.w2[j];
          q.weights.push_back(w);
          q.values.push_back(v);
          row_sum += w * v;
          row_omega += w;
        }
        sum += row_sum.value();
        omega += row_omega.value();
        cos_sum += q.z1[i] * row_sum.value();
      }
    }
  }
  // Normalised by the rule's own solid angle, so a constant sky is exact; integrals rescaled to Ω_p.
  RefinedSums r;
  const double mean = sum.value() / omega.value();
  r.integral = mean * p.solid_angle_sr;
  r.cos_integral = cos_sum.value() / omega.value() * p.solid_angle_sr;
  for (std::size_t i = 0; i < q.values.size(); ++i) r.abs_dev += q.weights[i] * std::abs(q.values[i] - mean);
  return r;
}

void SkyPatchProjector::node_relative_luminance(const RelativeSkyModel& model, std::span<double> values) const {
  if (values.size() < m_dir.size()) throw InvalidArgument("SkyPatchProjector: node span too small");
  if (!model.separable()) {
    model.extended_relative_luminance(m_dir, values);
    return;
  }
  // L/Lz = F(cos χ) · Φ(z): Φ once per distinct node altitude, F per node.
  std::vector<double> phi(m_node_z.size());
  for (std::size_t i = 0; i < m_node_z.size(); ++i) phi[i] = model.gradation(m_node_z[i]);
  const Vec3 s = model.model_sun_direction();
  const IndicatrixTable F(model);
  for (std::size_t i = 0; i < m_dir.size(); ++i) values[i] = phi[m_node_zi[i]] * F(glm::dot(m_dir[i], s));
}

void SkyPatchProjector::node_luminance(const Sky& sky, std::span<double> values) const {
  node_relative_luminance(sky.relative_model(), values);
  const double Lz = sky.zenith_luminance_cd_m2();
  for (std::size_t i = 0; i < m_dir.size(); ++i) values[i] *= Lz;
}

SkyPatchProjector::Result SkyPatchProjector::project(const Sky& sky, std::span<double> out) const {
  std::vector<double> values(m_dir.size());
  node_luminance(sky, values);
  return project_from_nodes(sky, values, out);
}

SkyPatchProjector::Result SkyPatchProjector::project_from_nodes(const Sky& sky, std::span<const double> values,
                                                                std::span<double> out) const {
  return project_from_nodes(sky.relative_model(), sky.zenith_luminance_cd_m2(), values, out);
}

SkyPatchProjector::Result SkyPatchProjector::project_from_nodes(const RelativeSkyModel& model, double scale,
                                                                std::span<const double> values,
                                                                std::span<double> out) const {
  const int count = m_patches.count();
  if (out.size() < static_cast<std::size_t>(count)) throw InvalidArgument("SkyPatchProjector: output span too small");
  if (values.size() < m_dir.size()) throw InvalidArgument("SkyPatchProjector: node span too small");
  const Vec3 sun = model.model_sun_direction(), antisun = -sun;
  Result r;
  RefinedScratch scratch;
  std::optional<IndicatrixTable> table;
  if (model.separable()) scratch.indicatrix = &table.emplace(model);
  double abs_dev_total = 0.0;
  CompensatedSum horizontal;
  for (int k = 0; k < count; ++k) {
    const auto& p = m_patches.patch(k);
    const std::size_t b = m_offset[static_cast<std::size_t>(k)], e = m_offset[static_cast<std::size_t>(k) + 1];
    // The indicatrices are functions of χ, so they have a cone at the antisolar point too (exp(dχ) has
    // slope d·exp(dπ) ≠ 0 at χ = π; the intermediate sky's is large): refine around both.
    const Vec3* singular = nullptr;
    if (m_refine_radius > 0.0) {
      const double c = glm::dot(sun, m_centre[static_cast<std::size_t>(k)]);
      const double limit = m_cos_reach[static_cast<std::size_t>(k)];
      if (c > limit) singular = &sun;
      else if (-c > limit) singular = &antisun;
    }
    if (singular) {
      const RefinedSums rs = refined_patch(model, scale, k, *singular, scratch);
      out[static_cast<std::size_t>(k)] = rs.integral / p.solid_angle_sr;
      horizontal += rs.cos_integral;
      abs_dev_total += rs.abs_dev;
    } else {
      double integral = 0.0, omega = 0.0, cos_integral = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        const double wv = m_weight[i] * values[i];
        integral += wv;
        cos_integral += wv * m_dir[i].z;
        omega += m_weight[i];
      }
      const double mean = integral / omega;  // the rule's own Ω: a constant sky is exact
      out[static_cast<std::size_t>(k)] = mean;
      horizontal += cos_integral / omega * p.solid_angle_sr;
      for (std::size_t i = b; i < e; ++i) abs_dev_total += m_weight[i] * std::abs(values[i] - mean);
    }
  }
  r.patch_error_bound_lx = 0.5 * abs_dev_total;
  r.horizontal_illuminance_lx = horizontal.value();
  return r;
}

void SkyPatchProjector::tabulate_sh(int bands) {
  require_in_range("SH bands", bands, 1, sh::kMaxBands);
  const auto nc = static_cast<std::size_t>(bands * bands);
  m_sh_table.resize(m_dir.size() * nc);
  for (std::size_t i = 0; i < m_dir.size(); ++i) sh::evaluate_basis(bands, m_dir[i], {m_sh_table.data() + i * nc, nc});
  m_sh_bands = bands;
}

double SkyPatchProjector::sh_error_bound_lx(const Sky& sky, std::span<const double> c) const {
  std::vector<double> values(m_dir.size());
  node_luminance(sky, values);
  return sh_error_bound_from_nodes(values, c);
}

double SkyPatchProjector::sh_error_bound_from_nodes(std::span<const double> values, std::span<const double> c,
                                                    double stop_above_lx) const {
  const int bands = static_cast<int>(std::lround(std::sqrt(static_cast<double>(c.size()))));
  if (bands < 1 || static_cast<std::size_t>(bands * bands) != c.size())
    throw InvalidArgument("sh_error_bound_lx: the coefficient count must be a square number");
  if (values.size() < m_dir.size()) throw InvalidArgument("sh_error_bound_lx: node span too small");
  std::vector<double> y(c.size());
  const bool tabulated = bands == m_sh_bands;
  double sum = 0.0;
  for (std::size_t i = 0; i < m_dir.size(); ++i) {
    const double* yi = y.data();
    if (tabulated) {
      yi = m_sh_table.data() + i * c.size();
    } else {
      sh::evaluate_basis(bands, m_dir[i], y);
    }
    double l_sh = 0.0;
    for (std::size_t j = 0; j < c.size(); ++j) l_sh += c[j] * yi[j];
    sum += m_weight[i] * std::abs(values[i] - l_sh);
    if ((i & 255) == 255 && sum > stop_above_lx) return sum;
  }
  return sum;
}

}  // namespace dl
