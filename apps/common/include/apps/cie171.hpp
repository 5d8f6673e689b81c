#pragma once
// CIE 171:2006 "Test cases to assess the accuracy of lighting computer programs", the daylight cases:
// 5.9 (roof opening), 5.11 (facade opening), 5.13 (facade opening under an overhang), 5.14 (facade opening
// facing an obstruction), and the glazed 5.10 (roof opening) and 5.12 (facade opening) — scenes, points,
// skies, published values, and an independent reference quadrature (references/cie171.md has the set-up
// and its sources).
//
// Set-up [CIE171, §5.9–5.14, as summarised in the project's issue]: a 4 m (x) × 4 m (y) × 3 m (z) room,
// every interior surface black (ρ = 0), zero-thickness walls; the south wall is y = 0 (outside y < 0),
// the north wall y = 4. The 16 skies are the CIE general skies 1–15 and the traditional CIE overcast sky,
// the sun at 60° altitude due south placing the sky pattern only (no direct sun); results are the sky
// component plus the externally reflected component, SC + ERC, in % of the unobstructed horizontal sky
// illuminance D_v. The outside ground is at floor level, ρ_g = 0.3, of uniform luminance ρ_g D_v / π.
// Points at x = 2 m: A–F on the north wall (normal −y) at z = 2.75 … 0.25 (0.5 m apart), G–N on the
// floor (normal +z) at y = 3.75 … 0.25, and for the facade cases G′–N′ on the ceiling (normal −z).
// 5.9: opening centred in the ceiling, 1 × 1 m or 4 × 4 m. 5.11: opening in the south wall, 2 × 1 m
// (x 1–3, sill 1 m) or 4 × 3 m (the whole wall). 5.13: the 2 × 1 m window under an endless overhang at
// z = 3 m, 0.5, 1 or 2 m deep. 5.14: the 2 × 1 m window facing an endless wall 6 m away, 3 m high.
// 5.10 and 5.12: the openings of 5.9 and 5.11 glazed with a clear pane whose transmittance is the
// Tregenza–Sharples polynomial of CIE 171 §5.10, τ(c) = −0.028378 + 3.156075c − 3.058376c² − 1.428919c³ +
// 4.014235c⁴ − 1.775827c⁵ at c = cos(incidence) (τ(0°) = 0.8788; the quadrature multiplies its integrand by
// it, with its own copy of the polynomial; the scene's pane is dl::GlazingModel::TregenzaSharples). The
// overhang and the wall are black (CIE's printed 5.13/5.14 values assume an obstruction brightness the report
// does not state: those cases are compared with the quadrature only). "Endless" is ±40 m in the scene
// (beyond the reach of any ray through the openings from the points) and truly endless in the quadrature.
//
// Reference quadrature (independent of the transfer, the sky patches and the SH code: it integrates the
// sky function directly over the opening): E = ∫_opening L(ω) (n·ω) cos θ_o / r² dA, split into sky,
// ground and blocked regions by the horizontal lines (in the opening plane) of the point's horizon, the
// overhang's or the obstruction's edge and the obstruction's foot, and at the sun's image (the cusp of the
// circumsolar indicatrix); nested adaptive Gauss–Kronrod (7/15) of Boost.Math in each region.

#include <string>
#include <vector>

#include "apps/study.hpp"
#include "daylight/conventions.hpp"
#include "daylight/sky.hpp"
#include "daylight/transfer/transfer.hpp"

namespace apps::cie171 {

enum class Test { RoofOpening, FacadeOpening, Overhang, Obstruction };

struct Case {
  std::string id;            ///< "5.9 1x1", "5.9 4x4", "5.11 2x1", "5.11 4x3", "5.13 0.5m", "5.13 1m", "5.13 2m",
                             ///< "5.14", "5.10 1x1", "5.10 4x4", "5.12 2x1", "5.12 4x3"
  Test test;
  double x0, x1, lo, hi;     ///< opening: x range, and y range (roof, z = 3) or z range (facade, y = 0) [m]
  double overhang_depth_m = 0.0;  ///< 5.13
  bool glazed = false;       ///< 5.10, 5.12: a Tregenza–Sharples pane in the opening
};

/// The twelve cases, in the order above (the unglazed eight first).
std::vector<Case> cases();

struct Point {
  std::string name;  ///< "A" … "N", "G'" … "N'"
  dl::Vec3 position;
  dl::Vec3 normal;
};

/// A–F, G–N, and for the facade cases (5.11, 5.12, 5.13, 5.14) G′–N′.
std::vector<Point> points(const Case& c);

/// The black room with its opening (glazed for 5.10/5.12), and the overhang or obstruction (ρ = 0 everywhere).
dl::SceneGeometry scene(const Case& c);

/// The sky of the suite: `sky_type` 1…15 = CIE general sky, 0 = the traditional CIE overcast sky; sun at
/// 60° altitude, azimuth 180°, no direct sun, ρ_g = 0.3, zenith luminance 10 000 cd/m² (results are relative).
dl::Sky sky(int sky_type);
/// "cie:N" or "cie-overcast".
std::string sky_name(int sky_type);
/// 0, 1, …, 15: the 16 skies.
std::vector<int> sky_types();

/// SC + ERC [% of D_v] at a point by the reference quadrature, to a relative tolerance (default 1e-9).
/// A point may also be any other point inside the room facing the opening (tests use the one under the
/// roof opening's centre).
double reference_percent(const Case& c, const Point& p, const dl::Sky& sky, double relative_tolerance = 1e-9);

/// The reference values of the whole suite, cases() × sky_types() × points(case), in that nesting order
/// [% of D_v], by reference_percent at `relative_tolerance` (~3 s of CPU at 1e-8).
std::vector<double> reference_table(double relative_tolerance = 1e-8);

/// The pipeline of `daylight study` with `settings` (one sensor transfer per case, every sky evaluated in
/// the basis the settings choose) against a reference table: errors relative to max(value, 0.5 % SC), as
/// CIE 171's assessment uses, and the CPU time of the transfers and of the sky evaluations.
struct SuiteResult {
  std::size_t values = 0;
  double mean_relative_error = 0.0, worst_relative_error = 0.0;
  std::string worst_at;          ///< "case sky point: value vs reference"
  double transfer_cpu_s = 0.0;   ///< all eight transfers (this process's CPU time)
  double evaluate_cpu_s = 0.0;   ///< every sky projected and evaluated at every point
  struct PerCaseSky {
    std::string case_id, sky;
    double mean_relative_error, worst_relative_error;
  };
  std::vector<PerCaseSky> per_case_sky;
  std::vector<double> values_pct;  ///< the pipeline's values, in reference_table() order
};
SuiteResult run_suite(const StudySettings& settings, const std::vector<double>& reference);

/// Relative errors are taken against max(reference, this) [% of D_v] (CIE 171's floor for small values).
inline constexpr double kRelativeFloor_pct = 0.5;

/// A value printed in CIE 171:2006 that the suite cross-checks [% of D_v].
struct Published {
  std::string case_id, point;
  int sky_type;  ///< −1 = any (the ERC of a uniform ground)
  double value_pct;
  std::string what;  ///< "SC", "ERC", "SC+ERC"
};
std::vector<Published> published_values();

}  // namespace apps::cie171
