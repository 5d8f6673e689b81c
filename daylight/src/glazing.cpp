#include "daylight/glazing.hpp"

#include <algorithm>
#include <cmath>

#include "daylight/error.hpp"

namespace dl {

namespace {

// [CIE171, §5.10]: P(c) in Horner form, coefficients of c⁰ … c⁵.
constexpr double kTs[6] = {-0.028378, 3.156075, -3.058376, -1.428919, 4.014235, -1.775827};

double tregenza_sharples(double c) {
  double p = kTs[5];
  for (int k = 4; k >= 0; --k) p = p * c + kTs[k];
  return p;
}

double normal_reflectance(double n) {
  const double q = (n - 1.0) / (n + 1.0);
  return q * q;
}

}  // namespace

std::string to_string(GlazingModel model) {
  switch (model) {
    case GlazingModel::Fresnel: return "fresnel";
    case GlazingModel::TregenzaSharples: return "tregenza-sharples";
    case GlazingModel::Neutral: return "neutral";
  }
  return "?";
}

GlazingModel parse_glazing_model(std::string_view text) {
  if (text == "fresnel") return GlazingModel::Fresnel;
  if (text == "tregenza-sharples") return GlazingModel::TregenzaSharples;
  if (text == "neutral") return GlazingModel::Neutral;
  throw InvalidArgument("glazing model '" + std::string(text) + "' (valid: fresnel, tregenza-sharples, neutral)");
}

double fresnel_max_transmittance(double n) {
  require_in_range("refractive index", n, 1.0, 5.0);
  const double r = normal_reflectance(n);
  return (1.0 - r) / (1.0 + r);
}

double fresnel_internal_transmittance(double tau_n, double n) {
  const double r = normal_reflectance(n);
  require_in_range("normal-incidence transmittance of a Fresnel pane", tau_n, 1e-9, fresnel_max_transmittance(n));
  if (r == 0.0) return tau_n;  // n = 1: no interfaces
  const double b = (1.0 - r) * (1.0 - r), r2 = r * r;
  // Positive root, in the form without cancellation: 2τ / (b + √(b² + 4τ²r²)).
  return std::min(1.0, 2.0 * tau_n / (b + std::sqrt(b * b + 4.0 * tau_n * tau_n * r2)));
}

void Glazing::validate() const {
  require_in_range("refractive index", refractive_index, 1.0, 5.0);
  const double hi = model == GlazingModel::Fresnel ? fresnel_max_transmittance(refractive_index) : 1.0;
  const bool neutral = model == GlazingModel::Neutral;  // τ_n = 0: a black pane
  if (!((neutral ? normal_transmittance >= 0.0 : normal_transmittance > 0.0) && normal_transmittance <= hi * (1.0 + 1e-12)))
    throw InvalidArgument("normal-incidence transmittance " + format_value(normal_transmittance) + " is out of range " +
                          (neutral ? "[0, " : "(0, ") + format_value(hi) + "] for a " + to_string(model) + " pane" +
                          (model == GlazingModel::Fresnel ? " of index " + format_value(refractive_index) : std::string()));
}

namespace {

// The Fresnel pane at c = |cos θ| ∈ (0, 1]: both interfaces air–glass–air of index n, single-pass internal
// transmittance a at normal incidence, each polarisation separately then averaged [Born & Wolf 1999, §1.5.3
// (Fresnel), §7.6 (the multiply reflected plate)]. With the interface reflectance r and the internal
// transmittance a_t = a^(1/cos θ_t) along the refracted path:
//   τ = (1 − r)² a_t / (1 − r² a_t²),   R = r + (1 − r)² r a_t² / (1 − r² a_t²)   (sums of the internal series).
struct PlateOptics {
  double transmittance, reflectance;
};

PlateOptics fresnel_plate(double c, double n, double a) {
  // Snell: sin θ_t = sin θ / n; both interfaces have the same reflectances (air–glass–air).
  const double sin_t2 = (1.0 - c * c) / (n * n);
  const double ct = std::sqrt(std::max(0.0, 1.0 - sin_t2));
  const double rs = std::pow((c - n * ct) / (c + n * ct), 2.0);
  const double rp = std::pow((ct - n * c) / (ct + n * c), 2.0);
  const double at = std::pow(a, 1.0 / ct);  // path length through the pane ∝ 1/cos θ_t
  auto tau = [&](double r) { return (1.0 - r) * (1.0 - r) * at / (1.0 - r * r * at * at); };
  auto rho = [&](double r) { return r + (1.0 - r) * (1.0 - r) * r * at * at / (1.0 - r * r * at * at); };
  return {std::clamp(0.5 * (tau(rs) + tau(rp)), 0.0, 1.0), std::clamp(0.5 * (rho(rs) + rho(rp)), 0.0, 1.0)};
}

// The Fresnel pane of this index whose normal-incidence transmittance is τ_n (limited to the lossless one).
double internal_transmittance_of(const Glazing& g) {
  const double n = g.refractive_index;
  return fresnel_internal_transmittance(std::min(g.normal_transmittance, fresnel_max_transmittance(n)), n);
}

}  // namespace

GlazingTransmittance::GlazingTransmittance(const Glazing& glazing) : m_glazing(glazing) {
  if (glazing.model == GlazingModel::Fresnel) m_internal = internal_transmittance_of(glazing);
  if (glazing.model == GlazingModel::TregenzaSharples) m_scale = glazing.normal_transmittance / tregenza_sharples(1.0);
}

double GlazingTransmittance::operator()(double c) const {
  c = std::clamp(std::isnan(c) ? 0.0 : c, 0.0, 1.0);
  switch (m_glazing.model) {
    case GlazingModel::Neutral: return m_glazing.normal_transmittance;
    case GlazingModel::TregenzaSharples: return std::clamp(m_scale * std::max(tregenza_sharples(c), 0.0), 0.0, 1.0);
    case GlazingModel::Fresnel: break;
  }
  if (c <= 0.0) return 0.0;
  return fresnel_plate(c, m_glazing.refractive_index, m_internal).transmittance;
}

double Glazing::transmittance(double c) const { return GlazingTransmittance(*this)(c); }

double Glazing::reflectance(double c) const {
  c = std::clamp(std::isnan(c) ? 0.0 : c, 0.0, 1.0);
  if (model == GlazingModel::Neutral) return 0.0;
  if (c <= 0.0) return 1.0;  // grazing: total reflection of the interfaces (r_s = r_p = 1)
  return fresnel_plate(c, refractive_index, internal_transmittance_of(*this)).reflectance;
}

double Glazing::diffuse_transmittance() const {
  // 2∫₀¹ τ(c) c dc by composite Gauss–Legendre (8 points on 64 intervals: τ is smooth, the clamp of the
  // polynomial near c = 0.009 costs < 1e-9).
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  constexpr int kIntervals = 64;
  double sum = 0.0;
  for (int i = 0; i < kIntervals; ++i) {
    const double a = static_cast<double>(i) / kIntervals, h = 1.0 / kIntervals, m = a + 0.5 * h;
    for (int k = 0; k < 4; ++k)
      for (double s : {-1.0, 1.0}) {
        const double c = m + s * 0.5 * h * x[k];
        sum += 0.5 * h * w[k] * transmittance(c) * c;
      }
  }
  return 2.0 * sum;
}

}  // namespace dl
