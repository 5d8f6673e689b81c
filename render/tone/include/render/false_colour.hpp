#pragma once
// False colour of a photometric quantity — luminance (cd/m²) or illuminance (lx) — on a linear or log10
// scale over a user range, continuous or banded, with a legend (colour bar, labelled values, unit) burned
// into an 8-bit image. The same mapping exists in GLSL (render/tone_glsl.hpp, daylight_false_colour).
//
// Colour maps:
//   Turbo    [Mikhailov2019] rainbow-like map designed for perceptual smoothness: the published 256-entry
//            table (references/tone/turbo_colormap.csv), linearly interpolated;
//   Viridis  [vanDerWalt2015] perceptually uniform matplotlib default, as the degree-6 polynomial fit
//            published by M. Zucker (2020, CC0): within 0.013 of matplotlib's table
//            (references/tone/viridis_anchors.csv).
// The GLSL versions use the same table and polynomial; the legend shows exactly the colours the image uses.

#include <string>
#include <string_view>
#include <vector>

#include "render/image.hpp"
#include "render/text.hpp"

namespace render {

/// GLSL ids (keep stable).
enum class ColourMap : int { Turbo = 0, Viridis = 1 };
enum class FalseColourScale : int { Linear = 0, Log = 1 };
enum class PhotometricQuantity : int { Luminance = 0, Illuminance = 1 };

std::string_view to_string(ColourMap map);            ///< "turbo", "viridis"
std::string_view to_string(FalseColourScale scale);   ///< "linear", "log"
ColourMap parse_colour_map(std::string_view name);    ///< throws InvalidArgument listing valid names
FalseColourScale parse_false_colour_scale(std::string_view name);
/// Unit text for legends: "cd/m²" or "lx".
std::string_view unit_of(PhotometricQuantity quantity);

struct FalseColourSpec {
  PhotometricQuantity quantity = PhotometricQuantity::Illuminance;
  FalseColourScale scale = FalseColourScale::Linear;
  double min_value = 0.0;     ///< unit of `quantity`; > 0 for Log
  double max_value = 1000.0;  ///< > min_value
  int bands = 0;              ///< 0 = continuous; else 2 … 64 equal steps (in the scale's space)
  ColourMap map = ColourMap::Turbo;
  /// Legend title; empty = "Illuminance [lx]" / "Luminance [cd/m²]".
  std::string title;
  /// Explicit band boundaries in the unit of `quantity`, strictly increasing, the first equal to min_value
  /// and the last to max_value, 2 … 65 of them: the bands are these intervals (each drawn in the colour
  /// of its centre on the scale), the legend ticks every boundary, and `bands` is not used. Made by
  /// one_two_five_edges for legends at 1–2–5 steps. CPU only (false_colour_gpu refuses them).
  std::vector<double> band_edges;
};

/// Band boundaries at 1–2–5 steps covering [min, max]: on a log scale every 1, 2 and 5 × 10^k inside the
/// range plus its ends (e.g. 10 … 10000 → 10, 20, 50, 100, …, 10000); on a linear scale multiples of the
/// smallest step s ∈ {1, 2, 5} × 10^k that gives at most max_bands bands, from ⌊min/s⌋·s to ⌈max/s⌉·s.
/// min < max (min > 0 for log), max_bands in [1, 64]; InvalidArgument otherwise.
std::vector<double> one_two_five_edges(double min_value, double max_value, FalseColourScale scale, int max_bands = 12);

/// Throws dl::InvalidArgument naming the field and its valid range (finite range, min < max,
/// min > 0 for Log, bands 0 or 2…64).
void validate(const FalseColourSpec& spec);

/// Position t ∈ [0, 1] of a value on the scale before banding:
///   Linear: t = (v − min)/(max − min);  Log: t = (log10 v − log10 min)/(log10 max − log10 min).
/// Values outside the range clamp to 0 or 1 (v ≤ 0 on a log scale → 0); NaN → NaN.
double scale_position(const FalseColourSpec& spec, double value);
/// t after banding: continuous → t; n bands → the band centre (k + ½)/n with k = min(⌊t n⌋, n − 1);
/// explicit band_edges → the centre (t_k + t_{k+1})/2 of the band [t_k, t_{k+1}) holding t.
double banded_position(const FalseColourSpec& spec, double t);
/// Colour map at t ∈ [0, 1] (clamped; NaN → 0): sRGB-encoded display components in [0, 1] (the maps are
/// defined on display values, so no further encoding is applied).
Rgb colour_map(ColourMap map, double t);
/// Colour of a value: colour_map(banded_position(scale_position(value))); NaN → kNoDataColour.
Rgb8 false_colour(const FalseColourSpec& spec, double value);
/// Inverse of scale_position: the value at position t ∈ [0, 1].
double value_at_position(const FalseColourSpec& spec, double t);

inline constexpr Rgb8 kNoDataColour{128, 128, 128};

/// A whole image of values (unit of spec.quantity) in false colour (no legend).
Image8 false_colour_image(const ImageF& values, const FalseColourSpec& spec);

/// One labelled value of the legend.
struct LegendTick {
  double value = 0.0;     ///< unit of spec.quantity
  double position = 0.0;  ///< t ∈ [0, 1] on the scale (0 = bottom of the colour bar)
  std::string label;      ///< value as printed (format_legend_value)
};

/// The labelled values: explicit band_edges → each edge; banded → every band boundary (bands + 1 ticks); continuous linear → 6 equally
/// spaced values; continuous log → each decade inside the range (plus the ends when fewer than 3 decades
/// fall inside). position = scale_position(value) for every tick.
std::vector<LegendTick> legend_ticks(const FalseColourSpec& spec);

/// Compact number for labels: 3 significant digits, no exponent for 0.01 ≤ |v| < 1e6 ("0.05", "12.5",
/// "250", "10000"), else "1.5e+06".
std::string format_legend_value(double value);

struct LegendLayout {
  int bar_width = 16;   ///< px
  int scale = 1;        ///< text scale (integer)
  int margin = 6;       ///< px around the legend contents
  Rgb8 background{255, 255, 255};
  Rgb8 foreground{0, 0, 0};
};

/// Width of the legend panel for `spec` at `height` px (bar + labels + margins).
int legend_width(const FalseColourSpec& spec, const LegendLayout& layout = {});
/// Draws the legend (title with unit on top, vertical colour bar with high values at the top, tick marks
/// and labels) into the rectangle [x, x + legend_width) × [y, y + height) of `image`. The bar shows, for
/// every pixel row, exactly false_colour(value at that row).
void draw_legend(Image8& image, int x, int y, int height, const FalseColourSpec& spec,
                 const LegendLayout& layout = {});
/// A copy of `image` widened by a legend panel on its right (same height; at least the legend's minimum
/// height of 120 px — shorter images are padded with the background colour at the bottom).
Image8 with_legend(const Image8& image, const FalseColourSpec& spec, const LegendLayout& layout = {});

/// Row of the colour bar (0 = top row of the bar) showing position t, for a bar `bar_height` px tall:
/// row = round((1 − t)(bar_height − 1)). Exposed so tests can read the bar back.
int legend_bar_row(double t, int bar_height);
/// Geometry of the bar inside a legend drawn at (x, y) with `height` (for tests and overlays).
struct LegendBarRect { int x = 0, y = 0, width = 0, height = 0; };
LegendBarRect legend_bar_rect(int x, int y, int height, const FalseColourSpec& spec, const LegendLayout& layout = {});

}  // namespace render
