#pragma once
// Thin glazing: the angular visible transmittance τ(θ) of a pane (DESIGN.md §4, references/glazing.md).
// θ is the angle of incidence on the pane (between the ray and the pane's normal, either side: a pane
// transmits the same both ways by reciprocity); c = |cos θ| ∈ [0, 1].

#include <string>
#include <string_view>

namespace dl {

enum class GlazingModel {
  /// A clear pane of refractive index n with the bulk absorption that gives τ_n at normal incidence:
  /// two Fresnel interfaces, multiple internal reflections, internal transmittance a^(1/cos θ_t), each
  /// polarisation separately then averaged — Radiance's `glass` [Ward, Radiance reference manual, "glass";
  /// Born & Wolf 1999, §1.5.3 (Fresnel), §7.6 (the multiply reflected plate)].
  Fresnel,
  /// The clear-glass polynomial of CIE 171:2006 (test cases 5.10, 5.12), after Tregenza & Sharples:
  /// P(c) = −0.028378 + 3.156075c − 3.058376c² − 1.428919c³ + 4.014235c⁴ − 1.775827c⁵ (P(1) = 0.878830),
  /// scaled to τ_n: τ(c) = τ_n · max(P(c), 0)/P(1). (P is negative below c ≈ 0.0090, ~89.5°: clamped to 0.)
  TregenzaSharples,
  /// An ideal neutral filter: τ(c) = τ_n at every angle (τ_n = 1 is an open hole, τ_n = 0 a black pane —
  /// the closed state of an LM-83 aperture group, annual.hpp; for tests and blinds).
  Neutral,
};

std::string to_string(GlazingModel model);
/// "fresnel", "tregenza-sharples", "neutral"; empty optional-like: throws InvalidArgument otherwise.
GlazingModel parse_glazing_model(std::string_view text);

struct Glazing {
  GlazingModel model = GlazingModel::Fresnel;
  double normal_transmittance = 0.88;  ///< τ_n, visible (photopic) transmittance at normal incidence
  double refractive_index = 1.52;      ///< n, [1, 5] (Fresnel only)

  /// Throws InvalidArgument for τ_n out of (0, max] (Neutral: [0, 1]) or n out of [1, 5]; max = 1, or for
  /// Fresnel fresnel_max_transmittance(n) (a lossless pane still reflects at its two surfaces).
  void validate() const;
  /// τ(c) ∈ [0, 1] for c = |cos θ| (clamped into [0, 1]); τ(1) = τ_n, τ(0) = 0 for the Fresnel and
  /// Tregenza–Sharples panes (grazing light is reflected). Finite for every finite c.
  double transmittance(double abs_cos_incidence) const;
  /// Specular reflectance R(c) ∈ [0, 1] of the pane (either side; the reflection the renderer draws, not
  /// carried by the ray paths): Fresnel and Tregenza–Sharples panes reflect as the Fresnel pane of index n
  /// with τ_n (τ_n limited to fresnel_max_transmittance(n)): R(1) = 0.079 for n = 1.52, τ_n = 0.88 (0.082 lossless),
  /// R(0) = 1.
  /// A Neutral filter reflects nothing (R = 0). For a lossless Fresnel pane R + τ = 1 at every angle.
  double reflectance(double abs_cos_incidence) const;
  /// Hemispherical (diffuse) transmittance 2∫₀¹ τ(c) c dc — the pane's transmittance of a uniform sky.
  double diffuse_transmittance() const;
};

/// A Glazing's τ(c) with its constants (the Fresnel pane's internal transmittance, the polynomial's P(1))
/// computed once: what the ray tracer evaluates at every pane crossing. Same values as
/// Glazing::transmittance, which uses it.
class GlazingTransmittance {
 public:
  explicit GlazingTransmittance(const Glazing& glazing);
  double operator()(double abs_cos_incidence) const;

 private:
  Glazing m_glazing;
  double m_internal = 1.0;  // Fresnel: a of fresnel_internal_transmittance (τ_n limited to the lossless pane)
  double m_scale = 1.0;     // Tregenza–Sharples: τ_n / P(1)
};

/// The largest normal-incidence transmittance of a non-absorbing Fresnel pane of index n: (1 − r)/(1 + r),
/// r = ((n − 1)/(n + 1))² (0.918 for n = 1.52).
double fresnel_max_transmittance(double refractive_index);

/// The single-pass internal transmittance a ∈ (0, 1] of a Fresnel pane with normal-incidence
/// transmittance τ_n: the positive root of τ_n r² a² + (1 − r)² a − τ_n = 0 (Radiance's "transmissivity").
double fresnel_internal_transmittance(double normal_transmittance, double refractive_index);

}  // namespace dl
