// CIE 171:2006 daylight test cases 5.9, 5.11, 5.13 and 5.14 (unglazed openings) and 5.10, 5.12 (glazed with
// the Tregenza–Sharples pane), 16 skies, apps/cie171.hpp.
//
// The yardstick is the independent reference quadrature of apps::cie171 (the sky function integrated over the
// opening; no transfer, sky-patch or SH code), itself checked here against closed forms (uniform sky below a
// square roof opening, configuration factor [Howell, case B-3]) and against values printed in CIE 171:2006.
// CIE's printed tables are known to be wrong by up to ~9 % at wall points beside the large openings (shown for
// the uniform sky by the exact contour integral): the pipeline is therefore compared with the quadrature
// everywhere, and the printed values are used only where they are right (the cross-checks below).
// Tolerances in % of the unobstructed horizontal sky illuminance D_v (SC + ERC), or relative.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "apps/cie171.hpp"
#include "apps/study.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/transfer/transfer.hpp"

namespace {

namespace c171 = apps::cie171;

constexpr double kClosedFormTol_pct = 2e-5;    // the closed forms are printed to 5 decimals
constexpr double kPublishedTol_pct = 0.01;  // 2 printed decimals; CIE’s own values differ by up to 0.006 (L′)
constexpr double kConvergenceRel = 1e-7;       // quadrature at tolerance 1e-7 vs 1e-11
constexpr double kSuiteMeanRel = 0.01;         // the targets: mean ≤ 1 %, worst ≤ 3 %
constexpr double kSuiteWorstRel = 0.03;

const c171::Case& find_case(const std::string& id) {
  static const auto all = c171::cases();
  for (const auto& c : all)
    if (c.id == id) return c;
  throw std::runtime_error("no case " + id);
}

c171::Point find_point(const c171::Case& c, const std::string& name) {
  for (const auto& p : c171::points(c))
    if (p.name == name) return p;
  throw std::runtime_error("no point " + name);
}

}  // namespace

TEST(Cie171Quadrature, UniformSkyBelowASquareRoofOpeningIsTheConfigurationFactor) {
  // CIE type 5 is the uniform sky; SC = 100 F, F of a 1 × 1 m (4 × 4 m) square 3 m above its centre:
  // 4 × (1/2π)[X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))], X = Y = a/(2·3) → 3.41068 % (35.76847 %).
  const c171::Point centre{"centre", {2.0, 2.0, 0.0}, {0.0, 0.0, 1.0}};
  const dl::Sky uniform = c171::sky(5);
  EXPECT_NEAR(c171::reference_percent(find_case("5.9 1x1"), centre, uniform), 3.41068, kClosedFormTol_pct);
  EXPECT_NEAR(c171::reference_percent(find_case("5.9 4x4"), centre, uniform), 35.76847, kClosedFormTol_pct);
}

TEST(Cie171Quadrature, GlazedOpeningsAreTheUnglazedOnesTimesThePane) {
  // Under the roof opening's centre the 1 × 1 m pane, 3 m up, is seen at incidences up to atan(0.707/3) =
  // 13.3°: the glazed value is the unglazed one times a weighted mean of τ(c) over c ∈ [cos 13.3°, 1], so
  // it lies between the least and the largest τ there (the polynomial peaks slightly above τ(0°)).
  auto tau = [](double c) {
    return -0.028378 + 3.156075 * c - 3.058376 * c * c - 1.428919 * c * c * c + 4.014235 * c * c * c * c -
           1.775827 * c * c * c * c * c;
  };
  double lo = 1.0, hi = 0.0;
  const double c_min = std::cos(std::atan(std::sqrt(0.5) / 3.0));
  for (int i = 0; i <= 10000; ++i) {
    const double t = tau(c_min + (1.0 - c_min) * i / 10000.0);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const c171::Point centre{"centre", {2.0, 2.0, 0.0}, {0.0, 0.0, 1.0}};
  for (int type : {1, 5, 12}) {
    const dl::Sky sky = c171::sky(type);
    const double open = c171::reference_percent(find_case("5.9 1x1"), centre, sky);
    const double glazed = c171::reference_percent(find_case("5.10 1x1"), centre, sky);
    EXPECT_GE(glazed / open, lo - 1e-9) << type;
    EXPECT_LE(glazed / open, hi + 1e-9) << type;
  }
}

TEST(Cie171Quadrature, ReproducesThePublishedValues) {
  for (const auto& pub : c171::published_values()) {
    const auto& c = find_case(pub.case_id);
    const auto p = find_point(c, pub.point);
    const double v = c171::reference_percent(c, p, c171::sky(pub.sky_type < 0 ? 12 : pub.sky_type));
    EXPECT_NEAR(v, pub.value_pct, kPublishedTol_pct) << pub.case_id << " " << pub.point << " sky " << pub.sky_type;
  }
  // The ERC of the ceiling points sees only the uniform ground: the same under every sky.
  const auto& c = find_case("5.11 2x1");
  const auto p = find_point(c, "M'");
  EXPECT_NEAR(c171::reference_percent(c, p, c171::sky(1)), c171::reference_percent(c, p, c171::sky(15)), 1e-9);
}

TEST(Cie171Quadrature, ConvergesAtTheCircumsolarCuspAndTheObstructionEdges) {
  // Points that see the sun's image (G, H under the roof light; M through the window), the overhang's and
  // the obstruction's edges.
  const std::pair<const char*, const char*> hard[] = {{"5.9 1x1", "G"}, {"5.9 1x1", "H"}, {"5.11 2x1", "M"},
                                                      {"5.13 1m", "K"}, {"5.14", "B"}, {"5.14", "L"}};
  for (int type : {8, 12, 15}) {
    const dl::Sky sky = c171::sky(type);
    for (const auto& [cid, pname] : hard) {
      const auto& c = find_case(cid);
      const auto p = find_point(c, pname);
      const double coarse = c171::reference_percent(c, p, sky, 1e-7);
      const double fine = c171::reference_percent(c, p, sky, 1e-11);
      EXPECT_NEAR(coarse / fine, 1.0, kConvergenceRel) << cid << " " << pname << " sky " << type;
    }
  }
}

namespace {

const std::vector<double>& reference() {
  static const std::vector<double> table = c171::reference_table();
  return table;
}

c171::SuiteResult suite(dl::SkyBasisMode mode) {
  apps::StudySettings settings;  // the defaults of `daylight study`
  settings.sky_basis = mode;
  return c171::run_suite(settings, reference());
}

}  // namespace

TEST(Cie171Suite, StudyDefaultsMeetTheTargetsOnEveryCaseSkyAndPoint) {
  const auto e = suite(dl::SkyBasisMode::Automatic);
  std::printf("CIE 171 5.9–5.14, 16 skies, %zu values, study defaults: mean %.3f %%, worst %.3f %% (%s)\n",
              e.values, 100.0 * e.mean_relative_error, 100.0 * e.worst_relative_error, e.worst_at.c_str());
  EXPECT_EQ(e.values, 12u * 16u * 22u - 4u * 16u * 8u);  // 22 points per facade case, 14 per roof case
  EXPECT_LE(e.mean_relative_error, kSuiteMeanRel);
  EXPECT_LE(e.worst_relative_error, kSuiteWorstRel) << e.worst_at;
  // The glazed cases alone (the target for 5.10/5.12 is the same: mean ≤ 1 %, worst ≤ 3 %).
  const auto all = c171::cases();
  std::size_t at = 0, glazed = 0;
  double sum = 0.0, worst = 0.0;
  for (const auto& c : all) {
    const std::size_t n = 16 * c171::points(c).size();
    for (std::size_t i = at; i < at + n; ++i) {
      if (!c.glazed) continue;
      const double rel = std::abs(e.values_pct[i] - reference()[i]) / std::max(reference()[i], c171::kRelativeFloor_pct);
      sum += rel;
      worst = std::max(worst, rel);
      ++glazed;
    }
    at += n;
  }
  std::printf("  glazed 5.10/5.12 alone, %zu values: mean %.3f %%, worst %.3f %%\n", glazed, 100.0 * sum / glazed, 100.0 * worst);
  EXPECT_EQ(glazed, 2u * 16u * 14u + 2u * 16u * 22u);
  EXPECT_LE(sum / glazed, kSuiteMeanRel);
  EXPECT_LE(worst, kSuiteWorstRel);
}

TEST(Cie171Suite, ShAloneCannotMeetThem) {
  // The reason for the sky patches: SH at the study's 3 bands misses the circumsolar peaks seen through
  // the small openings (the issue measured a mean of 11 % and a worst of 52 %).
  const auto e = suite(dl::SkyBasisMode::SphericalHarmonics);
  std::printf("same with SH only (3 bands): mean %.3f %%, worst %.3f %% (%s)\n", 100.0 * e.mean_relative_error,
              100.0 * e.worst_relative_error, e.worst_at.c_str());
  EXPECT_GT(e.mean_relative_error, 5.0 * kSuiteMeanRel);
  EXPECT_GT(e.worst_relative_error, 5.0 * kSuiteWorstRel);
}
