// False colour, legend and bitmap text (render/false_colour.hpp, render/text.hpp).
// Colour-map references: references/tone/turbo_colormap.csv [Mikhailov2019], viridis_anchors.csv
// [vanDerWalt2015, matplotlib _viridis_data].
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daylight/error.hpp"
#include "render/false_colour.hpp"
#include "render/text.hpp"
#include "render/tone.hpp"
#include "render/tone_glsl.hpp"

namespace {

using namespace render;

constexpr double kPositionTolerance = 1e-12;       // scale positions (dimensionless)
constexpr double kTableTolerance = 1e-9;            // table entries vs CSV (5-decimal data)
constexpr double kViridisFitTolerance = 0.015;      // polynomial fit vs matplotlib table (sRGB units)
constexpr double kLabelRelativeTolerance = 5e-3;    // labels carry 3 significant digits

std::vector<std::vector<double>> read_csv(const std::string& name) {
  std::ifstream in(std::string(DAYLIGHT_REFERENCES_DIR) + "/tone/" + name);
  EXPECT_TRUE(in) << name;
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) { header = false; continue; }
    std::vector<double> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(ColourMap, TurboEqualsPublishedTableAtEntries) {
  const auto rows = read_csv("turbo_colormap.csv");
  ASSERT_EQ(rows.size(), 256u);
  for (const auto& r : rows) {
    const Rgb c = colour_map(ColourMap::Turbo, r[0] / 255.0);
    EXPECT_NEAR(c.r, r[1], kTableTolerance + 1e-7) << r[0];  // + float storage
    EXPECT_NEAR(c.g, r[2], kTableTolerance + 1e-7) << r[0];
    EXPECT_NEAR(c.b, r[3], kTableTolerance + 1e-7) << r[0];
  }
  // Half-way between entries 0 and 1: the mean of both (linear interpolation).
  const Rgb mid = colour_map(ColourMap::Turbo, 0.5 / 255.0);
  EXPECT_NEAR(mid.r, 0.5 * (rows[0][1] + rows[1][1]), 1e-7);
}

TEST(ColourMap, ViridisFitFollowsMatplotlib) {
  const auto rows = read_csv("viridis_anchors.csv");
  ASSERT_EQ(rows.size(), 5u);
  for (const auto& r : rows) {
    const Rgb c = colour_map(ColourMap::Viridis, r[0] / 255.0);
    EXPECT_NEAR(c.r, r[1], kViridisFitTolerance) << r[0];
    EXPECT_NEAR(c.g, r[2], kViridisFitTolerance) << r[0];
    EXPECT_NEAR(c.b, r[3], kViridisFitTolerance) << r[0];
  }
}

TEST(FalseColour, LinearAndLogPositions) {
  FalseColourSpec lin;
  lin.min_value = 100.0;
  lin.max_value = 600.0;
  EXPECT_NEAR(scale_position(lin, 350.0), 0.5, kPositionTolerance);
  EXPECT_EQ(scale_position(lin, 0.0), 0.0);    // clamped below
  EXPECT_EQ(scale_position(lin, 1e9), 1.0);    // clamped above
  EXPECT_TRUE(std::isnan(scale_position(lin, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(false_colour(lin, std::numeric_limits<double>::quiet_NaN()), kNoDataColour);

  FalseColourSpec log;
  log.scale = FalseColourScale::Log;
  log.min_value = 1.0;
  log.max_value = 1e4;
  EXPECT_NEAR(scale_position(log, 100.0), 0.5, kPositionTolerance);
  EXPECT_NEAR(scale_position(log, 10.0), 0.25, kPositionTolerance);
  EXPECT_EQ(scale_position(log, 0.0), 0.0);
  EXPECT_EQ(scale_position(log, -1.0), 0.0);
  EXPECT_NEAR(value_at_position(log, 0.75), 1000.0, 1e-9);
  EXPECT_NEAR(value_at_position(lin, 0.2), 200.0, 1e-12);
}

TEST(FalseColour, BandedSteps) {
  FalseColourSpec s;
  s.min_value = 0.0;
  s.max_value = 100.0;
  s.bands = 4;
  // Every value inside a band gets the colour of the band centre; boundaries start the next band.
  EXPECT_EQ(false_colour(s, 0.0), false_colour(s, 12.5));
  EXPECT_EQ(false_colour(s, 24.999), false_colour(s, 12.5));
  EXPECT_EQ(false_colour(s, 25.0), false_colour(s, 37.5));
  EXPECT_EQ(false_colour(s, 100.0), false_colour(s, 87.5));  // the maximum belongs to the top band
  EXPECT_NE(false_colour(s, 24.999), false_colour(s, 25.0));
  EXPECT_NEAR(banded_position(s, 0.3), 0.375, kPositionTolerance);
  std::set<std::tuple<int, int, int>> colours;
  for (int i = 0; i <= 1000; ++i) {
    const Rgb8 c = false_colour(s, i * 0.1);
    colours.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(colours.size(), 4u);
  // Log scale with bands: 1…1e4 in 4 bands → one band per decade.
  FalseColourSpec log = s;
  log.scale = FalseColourScale::Log;
  log.min_value = 1.0;
  log.max_value = 1e4;
  EXPECT_EQ(false_colour(log, 2.0), false_colour(log, 9.99));
  EXPECT_NE(false_colour(log, 9.99), false_colour(log, 10.01));
}

TEST(FalseColour, ValidationNamesTheField) {
  FalseColourSpec s;
  s.scale = FalseColourScale::Log;
  s.min_value = 0.0;
  try {
    validate(s);
    FAIL() << "log scale with minimum 0 accepted";
  } catch (const dl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("minimum"), std::string::npos) << e.what();
  }
  s = {};
  s.max_value = s.min_value;
  EXPECT_THROW(validate(s), dl::InvalidArgument);
  s = {};
  s.bands = 1;
  EXPECT_THROW(validate(s), dl::InvalidArgument);
  s.bands = 65;
  EXPECT_THROW(validate(s), dl::InvalidArgument);
  EXPECT_THROW(parse_colour_map("jet"), dl::InvalidArgument);
  EXPECT_EQ(parse_false_colour_scale("log"), FalseColourScale::Log);
}

TEST(Legend, LabelFormatting) {
  EXPECT_EQ(format_legend_value(0.0), "0");
  EXPECT_EQ(format_legend_value(0.05), "0.05");
  EXPECT_EQ(format_legend_value(12.5), "12.5");
  EXPECT_EQ(format_legend_value(250.0), "250");
  EXPECT_EQ(format_legend_value(10000.0), "10000");
  EXPECT_EQ(format_legend_value(3162.2776601683795), "3162");
  EXPECT_EQ(format_legend_value(31.622776601683793), "31.6");
  EXPECT_EQ(format_legend_value(1.5e6), "1.50e+06");
  EXPECT_EQ(format_legend_value(-20.0), "-20");
}

void expect_ticks_match_scale(const FalseColourSpec& spec, std::size_t expected_count) {
  const auto ticks = legend_ticks(spec);
  ASSERT_EQ(ticks.size(), expected_count);
  for (const LegendTick& t : ticks) {
    EXPECT_NEAR(t.position, scale_position(spec, t.value), kPositionTolerance);
    const double printed = std::stod(t.label);
    EXPECT_NEAR(printed, t.value, std::abs(t.value) * kLabelRelativeTolerance + 1e-12) << t.label;
  }
  EXPECT_NEAR(ticks.front().position, 0.0, kPositionTolerance);
  EXPECT_NEAR(ticks.back().position, 1.0, kPositionTolerance);
}

TEST(Legend, TicksMatchTheScale) {
  FalseColourSpec lin;
  lin.min_value = 0.0;
  lin.max_value = 2000.0;
  expect_ticks_match_scale(lin, 6);  // 0, 400, …, 2000
  EXPECT_EQ(legend_ticks(lin)[1].label, "400");

  FalseColourSpec log;
  log.scale = FalseColourScale::Log;
  log.min_value = 1.0;
  log.max_value = 1e5;
  expect_ticks_match_scale(log, 6);  // decades 1 … 1e5
  EXPECT_EQ(legend_ticks(log)[3].label, "1000");

  FalseColourSpec narrow = log;      // fewer than 3 decades inside: ends added
  narrow.min_value = 50.0;
  narrow.max_value = 2000.0;
  expect_ticks_match_scale(narrow, 4);  // 50, 100, 1000, 2000
  EXPECT_EQ(legend_ticks(narrow)[1].label, "100");

  FalseColourSpec banded = log;
  banded.bands = 10;
  expect_ticks_match_scale(banded, 11);
  EXPECT_EQ(legend_ticks(banded)[1].label, "3.16");  // 10^0.5
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(legend_ticks(banded)[static_cast<std::size_t>(k)].position, k / 10.0, kPositionTolerance);
}

TEST(Legend, BarShowsTheColoursOfTheScale) {
  FalseColourSpec spec;
  spec.quantity = PhotometricQuantity::Luminance;
  spec.scale = FalseColourScale::Log;
  spec.min_value = 10.0;
  spec.max_value = 1e4;
  spec.bands = 6;
  const int height = 200;
  const LegendLayout layout;
  Image8 img(legend_width(spec, layout) + 10, height, Rgb8{1, 2, 3});
  draw_legend(img, 5, 0, height, spec, layout);
  const LegendBarRect bar = legend_bar_rect(5, 0, height, spec, layout);
  ASSERT_GT(bar.height, 100);
  // Every bar row shows false_colour of the value at that row; band k's middle row shows band k's colour.
  for (int r = 0; r < bar.height; ++r) {
    const double t = 1.0 - static_cast<double>(r) / (bar.height - 1);
    EXPECT_EQ(img.at(bar.x + bar.width / 2, bar.y + r), false_colour(spec, value_at_position(spec, t))) << r;
  }
  for (int k = 0; k < spec.bands; ++k) {
    const double centre_value = value_at_position(spec, (k + 0.5) / spec.bands);
    const int row = bar.y + legend_bar_row((k + 0.5) / spec.bands, bar.height);
    EXPECT_EQ(img.at(bar.x + 1, row), false_colour(spec, centre_value)) << k;
  }
  // Labels are drawn right of the bar (ink of the foreground colour near each tick row).
  const auto ticks = legend_ticks(spec);
  for (const LegendTick& t : ticks) {
    const int row = bar.y + legend_bar_row(t.position, bar.height);
    int ink = 0;
    for (int y = row - 4; y <= row + 4; ++y)
      for (int x = bar.x + bar.width + 6; x < img.width() - 5; ++x)
        if (img.contains(x, y) && img.at(x, y) == layout.foreground) ++ink;
    EXPECT_GT(ink, 3) << t.label;
  }
  // The unit appears in the title: "Luminance [cd/m²]" is wider than "Luminance []".
  EXPECT_GT(legend_width(spec, layout), 2 * layout.margin + measure_text("Luminance []").width);
}

TEST(Legend, WithLegendWidensTheImage) {
  FalseColourSpec spec;
  Image8 img(40, 30, Rgb8{9, 9, 9});
  const Image8 out = with_legend(img, spec);
  EXPECT_EQ(out.width(), 40 + legend_width(spec));
  EXPECT_EQ(out.height(), 120);  // minimum legend height
  EXPECT_EQ(out.at(0, 0), (Rgb8{9, 9, 9}));
  EXPECT_EQ(out.at(0, 100), LegendLayout{}.background);
}

TEST(FalseColourGpu, PacksLogRangeAsDecades) {
  FalseColourSpec s;
  s.scale = FalseColourScale::Log;
  s.min_value = 10.0;
  s.max_value = 1e5;
  s.bands = 8;
  s.map = ColourMap::Viridis;
  const FalseColourGpu g = false_colour_gpu(s);
  EXPECT_EQ(g.mode[0], 1);
  EXPECT_EQ(g.mode[1], 1);
  EXPECT_EQ(g.mode[2], 8);
  EXPECT_FLOAT_EQ(g.range[0], 1.0f);
  EXPECT_FLOAT_EQ(g.range[1], 5.0f);
}

TEST(Text, MeasureAndDraw) {
  EXPECT_EQ(measure_text("12.5").width, 4 * kGlyphAdvance - 1);
  EXPECT_EQ(measure_text("12.5").height, kGlyphHeight);
  EXPECT_EQ(measure_text("12.5", 3).width, 3 * (4 * kGlyphAdvance - 1));
  EXPECT_EQ(measure_text("ab\nabc").height, kLineHeight + kGlyphHeight);
  EXPECT_EQ(measure_text("ab\nabc").width, 3 * kGlyphAdvance - 1);
  EXPECT_EQ(measure_text("°²").width, 2 * kGlyphAdvance - 1);  // UTF-8: one glyph per code point
  EXPECT_EQ(measure_text("").width, 0);
  EXPECT_THROW(measure_text("x", 0), dl::InvalidArgument);

  // '1' as designed: ..#.. / .##.. / ..#.. ×4 / .###.
  const char* one[7] = {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."};
  const Rgb8 ink{255, 0, 0}, paper{0, 0, 0};
  Image8 img(5, 9, paper);
  draw_text(img, 0, 0, "1", ink);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 5; ++x) {
      const bool set = y < 7 && one[y][x] == '#';
      EXPECT_EQ(img.at(x, y) == ink, set) << x << "," << y;
    }
  // Scale 2: each font pixel becomes 2 × 2.
  Image8 big(10, 18, paper);
  draw_text(big, 0, 0, "1", ink, 2);
  EXPECT_EQ(big.at(4, 0), ink);
  EXPECT_EQ(big.at(5, 1), ink);
  EXPECT_EQ(big.at(3, 0), paper);
  // Clipping: text hanging off every edge neither crashes nor wraps.
  Image8 small(4, 4, paper);
  draw_text(small, -3, -5, "Hello, world\n123", ink, 2);
  draw_text(small, 2, 2, "W", ink, 5);
  // Unknown code points draw as '?'; '°' has its own glyph.
  Image8 q(5, 9, paper), u(5, 9, paper), deg(5, 9, paper);
  draw_text(q, 0, 0, "?", ink);
  draw_text(u, 0, 0, "\xE2\x82\xAC", ink);  // '€' (U+20AC): not in the font
  draw_text(deg, 0, 0, "°", ink);
  EXPECT_EQ(q, u);
  EXPECT_NE(q, deg);
}

TEST(Text, ContrastingColour) {
  EXPECT_EQ(contrasting_text_colour(Rgb8{255, 255, 255}), (Rgb8{0, 0, 0}));
  EXPECT_EQ(contrasting_text_colour(Rgb8{0, 0, 0}), (Rgb8{255, 255, 255}));
  EXPECT_EQ(contrasting_text_colour(Rgb8{255, 255, 0}), (Rgb8{0, 0, 0}));   // yellow: light
  EXPECT_EQ(contrasting_text_colour(Rgb8{0, 0, 160}), (Rgb8{255, 255, 255}));  // dark blue
}

TEST(Image, FlipVertical) {
  ImageF img(2, 3);
  for (int y = 0; y < 3; ++y) img.at(1, y) = static_cast<float>(y);
  img.flip_vertical();
  EXPECT_EQ(img.at(1, 0), 2.0f);
  EXPECT_EQ(img.at(1, 2), 0.0f);
  EXPECT_THROW(ImageF(-1, 2), dl::InvalidArgument);
}

TEST(Image, UpscaleNearest) {
  Image8 grid(2, 1);
  grid.at(1, 0) = Rgb8{9, 8, 7};
  const Image8 big = upscale_nearest(grid, 3);
  EXPECT_EQ(big.width(), 6);
  EXPECT_EQ(big.height(), 3);
  EXPECT_EQ(big.at(2, 2), Rgb8{});
  EXPECT_EQ(big.at(3, 0), (Rgb8{9, 8, 7}));
  EXPECT_EQ(big.at(5, 2), (Rgb8{9, 8, 7}));
  EXPECT_THROW(upscale_nearest(grid, 0), dl::InvalidArgument);
}

}  // namespace

TEST(FalseColour, OneTwoFiveEdgesOnLogAndLinearScales) {
  // Log: every 1, 2, 5 × 10^k inside the range plus its ends (the study's old 3-per-decade bands gave
  // 2.15, 4.64, 21.5, 46.4).
  const auto log = one_two_five_edges(10.0, 10000.0, FalseColourScale::Log);
  const std::vector<double> want{10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000};
  ASSERT_EQ(log.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(log[k], want[k], 1e-9 * want[k]);
  // Linear: the smallest 1–2–5 step with at most max_bands bands, the range rounded out to it.
  EXPECT_EQ(one_two_five_edges(0.0, 100.0, FalseColourScale::Linear, 10),
            (std::vector<double>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100}));
  const auto lin = one_two_five_edges(0.0, 1865.0, FalseColourScale::Linear, 10);
  EXPECT_NEAR(lin[1], 200.0, 1e-9);
  EXPECT_NEAR(lin.back(), 2000.0, 1e-9);
  EXPECT_LE(lin.size(), 11u);
  EXPECT_THROW(one_two_five_edges(0.0, 10.0, FalseColourScale::Log), dl::InvalidArgument);
  EXPECT_THROW(one_two_five_edges(5.0, 5.0, FalseColourScale::Linear), dl::InvalidArgument);
}

TEST(FalseColour, ExplicitBandEdgesColourAndTick) {
  FalseColourSpec spec;
  spec.scale = FalseColourScale::Log;
  spec.min_value = 10.0;
  spec.max_value = 1000.0;
  spec.band_edges = one_two_five_edges(10.0, 1000.0, FalseColourScale::Log);  // 10 20 50 100 200 500 1000
  const auto ticks = legend_ticks(spec);
  ASSERT_EQ(ticks.size(), 7u);
  EXPECT_EQ(ticks[1].label, "20");
  EXPECT_EQ(ticks[2].label, "50");
  // Values inside one band share its colour (the centre of [log 20, log 50] on the scale); bands differ.
  EXPECT_EQ(false_colour(spec, 21.0), false_colour(spec, 49.0));
  EXPECT_NE(false_colour(spec, 49.0), false_colour(spec, 51.0));
  const double t20 = scale_position(spec, 20.0), t50 = scale_position(spec, 50.0);
  EXPECT_NEAR(banded_position(spec, scale_position(spec, 30.0)), 0.5 * (t20 + t50), kPositionTolerance);
  // Edges must span the range and increase; the GPU path refuses them.
  FalseColourSpec bad = spec;
  bad.band_edges = {10.0, 50.0, 20.0, 1000.0};
  EXPECT_THROW(validate(bad), dl::InvalidArgument);
  bad.band_edges = {20.0, 1000.0};
  EXPECT_THROW(validate(bad), dl::InvalidArgument);
  EXPECT_THROW(false_colour_gpu(spec), dl::InvalidArgument);
}
