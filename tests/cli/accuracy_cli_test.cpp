// `daylight accuracy --quick`: the report and its plots exist, each section has its table, and the
// default study settings meet issue 6's target against the shipped brute-force reference
// (references/scenes/sidelit_room_overcast_df_reference.csv): mean relative DF error < 2 %.

#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "../support/cli_runner.hpp"
#include "apps/csv.hpp"
#include "apps/image_io.hpp"

namespace fs = std::filesystem;

namespace {
constexpr double kStudyTargetMeanRelErr_pct = 2.0;  // issue 6 §5
constexpr double kSpaMaxError_deg = 0.0005;         // issue 2 §6, against the independent ephemeris

// The cells of the markdown table row that starts with `prefix`.
std::vector<std::string> row_cells(const std::string& md, const std::string& prefix) {
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) {
      std::vector<std::string> cells;
      std::istringstream l(line);
      std::string c;
      while (std::getline(l, c, '|')) {
        const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
        if (b != std::string::npos) cells.push_back(c.substr(b, e - b + 1));
      }
      return cells;
    }
  return {};
}
}  // namespace

TEST(AccuracyCli, QuickReportHasItsSectionsAndMeetsTheStudyTarget) {
  const auto out = cli_test::scratch("accuracy");
  const auto r = cli_test::run_daylight("accuracy --quick --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = cli_test::slurp(out / "accuracy.md");
  for (const char* s : {"## 1. Sun position algorithms", "## 2. SH bands per sky type", "## 3. The study pipeline"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  for (const char* png : {"sun_algorithms.png", "sh_bands.png", "study_pipeline.png"}) {
    const auto img = apps::read_png(out / png);
    EXPECT_EQ(img.width(), 960) << png;
  }
  const auto spa = row_cells(md, "| SPA, 1950-2100");
  ASSERT_GE(spa.size(), 5u) << md;
  EXPECT_LT(apps::parse_double(spa[2], "SPA max error"), kSpaMaxError_deg);
  const auto study = row_cells(md, "| 8192 | 256 | 8 | 0.5 |");
  ASSERT_GE(study.size(), 8u) << md;
  EXPECT_LT(apps::parse_double(study[4], "mean relative DF error"), kStudyTargetMeanRelErr_pct);
  // The CIE overcast sky is band-limited with the horizon in the transfer: 2 bands are exact.
  const auto overcast = row_cells(md, "| cie-overcast | 45 | 2 | none |");
  ASSERT_GE(overcast.size(), 6u);
  EXPECT_LT(apps::parse_double(overcast[4], "overcast Eh error"), 1e-9);
  // CIE 171 (issue 9's target with the defaults: mean ≤ 1 %, worst ≤ 3 %) and the sunny room against its
  // stored 1M-path reference (default settings: 0.47 % mean when measured; 1 % is the target).
  for (const char* s : {"## 4. CIE 171:2006 daylight test cases", "## 5. The side-lit room with the sun"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  const auto cie = row_cells(md, "| default (auto) |");
  ASSERT_GE(cie.size(), 6u) << md;
  EXPECT_LT(apps::parse_double(cie[1], "CIE 171 mean error"), 1.0);
  EXPECT_LT(apps::parse_double(cie[2], "CIE 171 worst error"), 3.0);
  const auto sh = row_cells(md, "| SH 3 bands |");
  ASSERT_GE(sh.size(), 6u) << md;
  EXPECT_GT(apps::parse_double(sh[1], "CIE 171 SH mean error"), 2.0);  // why the patches exist
  const auto sunny = row_cells(md, "| cie:12 | 35 / 180 | default |");
  ASSERT_GE(sunny.size(), 8u) << md;
  EXPECT_LT(apps::parse_double(sunny[3], "sunny room mean error"), 1.0);
}

TEST(AccuracyCli, MissingReferenceIsAClearError) {
  const auto out = cli_test::scratch("accuracy_bad");
  const auto r = cli_test::run_daylight("accuracy --quick --reference /nonexistent/ref.csv --out '" + out.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/ref.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(out)) << "nothing may be written on bad input";
}
