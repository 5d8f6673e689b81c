#include "render/false_colour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "daylight/error.hpp"
#include "colour_tables.hpp"
#include "render/tone.hpp"

namespace render {

std::string_view to_string(ColourMap map) {
  switch (map) {
    case ColourMap::Turbo: return "turbo";
    case ColourMap::Viridis: return "viridis";
  }
  return "unknown";
}

std::string_view to_string(FalseColourScale scale) {
  return scale == FalseColourScale::Log ? "log" : "linear";
}

ColourMap parse_colour_map(std::string_view name) {
  if (name == "turbo") return ColourMap::Turbo;
  if (name == "viridis") return ColourMap::Viridis;
  throw dl::InvalidArgument("colour map '" + std::string(name) + "' is not one of: turbo, viridis");
}

FalseColourScale parse_false_colour_scale(std::string_view name) {
  if (name == "linear") return FalseColourScale::Linear;
  if (name == "log") return FalseColourScale::Log;
  throw dl::InvalidArgument("false-colour scale '" + std::string(name) + "' is not one of: linear, log");
}

std::string_view unit_of(PhotometricQuantity q) { return q == PhotometricQuantity::Luminance ? "cd/m²" : "lx"; }

void validate(const FalseColourSpec& spec) {
  const std::string unit(unit_of(spec.quantity));
  dl::require_finite("false-colour minimum", spec.min_value);
  dl::require_finite("false-colour maximum", spec.max_value);
  if (spec.scale == FalseColourScale::Log && !(spec.min_value > 0.0))
    throw dl::InvalidArgument("false-colour minimum = " + dl::format_value(spec.min_value) + " " + unit +
                              " must be > 0 on a log scale");
  if (!(spec.max_value > spec.min_value))
    throw dl::InvalidArgument("false-colour maximum = " + dl::format_value(spec.max_value) + " " + unit +
                              " must be greater than the minimum " + dl::format_value(spec.min_value) + " " + unit);
  if (spec.bands != 0) dl::require_in_range("false-colour bands", spec.bands, 2, 64);
  if (!spec.band_edges.empty()) {
    const auto& e = spec.band_edges;
    dl::require_in_range("false-colour band edges", static_cast<int>(e.size()), 2, 65);
    const double tol = 1e-9 * (std::abs(spec.max_value) + std::abs(spec.min_value));
    if (std::abs(e.front() - spec.min_value) > tol || std::abs(e.back() - spec.max_value) > tol)
      throw dl::InvalidArgument("false-colour band edges must start at the minimum " + dl::format_value(spec.min_value) +
                                " and end at the maximum " + dl::format_value(spec.max_value) + " " + unit);
    for (std::size_t k = 1; k < e.size(); ++k)
      if (!(e[k] > e[k - 1]))
        throw dl::InvalidArgument("false-colour band edges must increase (edge " + std::to_string(k) + " = " +
                                  dl::format_value(e[k]) + " " + unit + ")");
  }
}

std::vector<double> one_two_five_edges(double lo, double hi, FalseColourScale scale, int max_bands) {
  dl::require_finite("legend minimum", lo);
  dl::require_finite("legend maximum", hi);
  dl::require_in_range("legend bands", max_bands, 1, 64);
  if (!(hi > lo)) throw dl::InvalidArgument("legend maximum " + dl::format_value(hi) + " must exceed the minimum " + dl::format_value(lo));
  constexpr double kSnap = 1e-9;  // relative: 2.0000000001 counts as 2
  std::vector<double> e;
  if (scale == FalseColourScale::Log) {
    if (!(lo > 0.0)) throw dl::InvalidArgument("legend minimum " + dl::format_value(lo) + " must be > 0 on a log scale");
    e.push_back(lo);
    for (int k = static_cast<int>(std::floor(std::log10(lo))) - 1; k <= static_cast<int>(std::ceil(std::log10(hi))); ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, k);
        if (v > lo * (1 + kSnap) && v < hi * (1 - kSnap)) e.push_back(v);
      }
    e.push_back(hi);
    return e;
  }
  const double span = hi - lo;
  double step = 0.0;
  for (int k = static_cast<int>(std::floor(std::log10(span / max_bands))) - 1; step == 0.0; ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double s = m * std::pow(10.0, k);
      const double a = std::floor(lo / s + kSnap), b = std::ceil(hi / s - kSnap);
      if (b - a <= max_bands) {
        step = s;
        break;
      }
    }
  const double a = std::floor(lo / step + kSnap), b = std::ceil(hi / step - kSnap);
  for (double k = a; k <= b + 0.5; k += 1.0) e.push_back(k * step == 0.0 ? 0.0 : k * step);
  return e;
}

double scale_position(const FalseColourSpec& spec, double v) {
  if (std::isnan(v)) return v;
  double t;
  if (spec.scale == FalseColourScale::Log) {
    if (!(v > 0.0)) return 0.0;
    const double lo = std::log10(spec.min_value), hi = std::log10(spec.max_value);
    t = (std::log10(v) - lo) / (hi - lo);
  } else {
    t = (v - spec.min_value) / (spec.max_value - spec.min_value);
  }
  return std::clamp(t, 0.0, 1.0);
}

double banded_position(const FalseColourSpec& spec, double t) {
  if (std::isnan(t)) return t;
  if (!spec.band_edges.empty()) {
    const auto& e = spec.band_edges;
    double lo = 0.0;
    for (std::size_t k = 1; k < e.size(); ++k) {
      const double hi = scale_position(spec, e[k]);
      if (t < hi || k + 1 == e.size()) return 0.5 * (lo + hi);
      lo = hi;
    }
    return t;
  }
  if (spec.bands <= 0) return t;
  const double n = spec.bands;
  const double k = std::min(std::floor(std::clamp(t, 0.0, 1.0) * n), n - 1.0);
  return (k + 0.5) / n;
}

double value_at_position(const FalseColourSpec& spec, double t) {
  t = std::clamp(t, 0.0, 1.0);
  if (spec.scale == FalseColourScale::Log) {
    const double lo = std::log10(spec.min_value), hi = std::log10(spec.max_value);
    return std::pow(10.0, lo + t * (hi - lo));
  }
  return spec.min_value + t * (spec.max_value - spec.min_value);
}

// Turbo [Mikhailov2019]: the published 256-entry table, linearly interpolated: x = 255 t, i = min(⌊x⌋, 254),
// c = T_i (1 − f) + T_{i+1} f with f = x − i (exact at the entries).
// Viridis [vanDerWalt2015], degree-6 polynomial fit (M. Zucker, 2020, CC0): c(t) = Σ_{i=0..6} c_i t^i,
// clamped to [0, 1]; within 0.013 of matplotlib's table at the entries in references/tone/viridis_anchors.csv.
Rgb colour_map(ColourMap map, double t) {
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  if (map == ColourMap::Viridis) {
    auto horner = [t](std::initializer_list<double> a) {
      double s = 0.0;
      for (auto it = std::rbegin(a); it != std::rend(a); ++it) s = s * t + *it;
      return static_cast<float>(std::clamp(s, 0.0, 1.0));
    };
    return {horner({0.2777273272234177, 0.1050930431085774, -0.3308618287255563, -4.634230498983486,
                    6.228269936347081, 4.776384997670288, -5.435455855934631}),
            horner({0.005407344544966578, 1.404613529898575, 0.214847559468213, -5.799100973351585,
                    14.17993336680509, -13.74514537774601, 4.645852612178535}),
            horner({0.3340998053353061, 1.384590162594685, 0.09509516302823659, -19.33244095627987,
                    56.69055260068105, -65.35303263337234, 26.3124352495832})};
  }
  const double x = 255.0 * t;
  const int i = std::min(static_cast<int>(std::floor(x)), 254);
  const double f = x - i;
  const auto& a = detail::kTurboTable[static_cast<std::size_t>(i)];
  const auto& b = detail::kTurboTable[static_cast<std::size_t>(i) + 1];
  auto lerp = [f](double u, double v) { return static_cast<float>(u + f * (v - u)); };
  return {lerp(a[0], b[0]), lerp(a[1], b[1]), lerp(a[2], b[2])};
}

Rgb8 false_colour(const FalseColourSpec& spec, double value) {
  const double t = scale_position(spec, value);
  if (std::isnan(t)) return kNoDataColour;
  const Rgb c = colour_map(spec.map, banded_position(spec, t));
  return {to_code8(static_cast<double>(c.r)), to_code8(static_cast<double>(c.g)), to_code8(static_cast<double>(c.b))};
}

Image8 false_colour_image(const ImageF& values, const FalseColourSpec& spec) {
  validate(spec);
  Image8 out(values.width(), values.height());
  for (std::size_t i = 0; i < values.size(); ++i) out.data()[i] = false_colour(spec, static_cast<double>(values.data()[i]));
  return out;
}

std::string format_legend_value(double v) {
  if (v == 0.0) return "0";
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  const double a = std::abs(v);
  if (a >= 0.01 && a < 1e6) {
    const int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(a))));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s(buf);
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s;
  }
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

std::vector<LegendTick> legend_ticks(const FalseColourSpec& spec) {
  validate(spec);
  std::vector<double> values;
  if (!spec.band_edges.empty()) {
    values = spec.band_edges;
  } else if (spec.bands > 0) {
    for (int k = 0; k <= spec.bands; ++k) values.push_back(value_at_position(spec, static_cast<double>(k) / spec.bands));
  } else if (spec.scale == FalseColourScale::Linear) {
    constexpr int kIntervals = 5;
    for (int k = 0; k <= kIntervals; ++k) values.push_back(value_at_position(spec, static_cast<double>(k) / kIntervals));
  } else {
    const double lo = std::log10(spec.min_value), hi = std::log10(spec.max_value);
    constexpr double kDecadeSnap = 1e-9;  // a range end within 1e-9 decades of a decade counts as that decade
    const int k0 = static_cast<int>(std::ceil(lo - kDecadeSnap)), k1 = static_cast<int>(std::floor(hi + kDecadeSnap));
    const bool add_ends = k1 - k0 + 1 < 3;
    if (add_ends && !(k0 <= k1 && std::abs(k0 - lo) <= kDecadeSnap)) values.push_back(spec.min_value);
    for (int k = k0; k <= k1; ++k) values.push_back(std::pow(10.0, k));
    if (add_ends && !(k0 <= k1 && std::abs(k1 - hi) <= kDecadeSnap)) values.push_back(spec.max_value);
  }
  std::vector<LegendTick> ticks;
  for (double v : values) ticks.push_back({v, scale_position(spec, v), format_legend_value(v)});
  return ticks;
}

namespace {

std::string legend_title(const FalseColourSpec& spec) {
  if (!spec.title.empty()) return spec.title;
  return std::string(spec.quantity == PhotometricQuantity::Luminance ? "Luminance [" : "Illuminance [") +
         std::string(unit_of(spec.quantity)) + "]";
}

constexpr int kTickLength = 4;   // px
constexpr int kLabelGap = 3;     // px between tick and label
constexpr int kTitleGap = 6;     // px between title and the top label
constexpr int kMinLegendHeight = 120;

}  // namespace

int legend_width(const FalseColourSpec& spec, const LegendLayout& layout) {
  int label_w = 0;
  for (const LegendTick& t : legend_ticks(spec)) label_w = std::max(label_w, measure_text(t.label, layout.scale).width);
  const int body = layout.bar_width + kTickLength + kLabelGap + label_w;
  const int title = measure_text(legend_title(spec), layout.scale).width;
  return 2 * layout.margin + std::max(body, title);
}

LegendBarRect legend_bar_rect(int x, int y, int height, const FalseColourSpec& spec, const LegendLayout& layout) {
  (void)spec;
  const int text_h = kGlyphHeight * layout.scale;
  LegendBarRect r;
  r.x = x + layout.margin;
  r.y = y + layout.margin + text_h + kTitleGap + text_h / 2;
  r.width = layout.bar_width;
  r.height = std::max(2, (y + height - layout.margin - text_h / 2) - r.y);
  return r;
}

int legend_bar_row(double t, int bar_height) {
  return static_cast<int>(std::lround((1.0 - std::clamp(t, 0.0, 1.0)) * (bar_height - 1)));
}

void draw_legend(Image8& image, int x, int y, int height, const FalseColourSpec& spec, const LegendLayout& layout) {
  validate(spec);
  const int w = legend_width(spec, layout);
  fill_rect(image, x, y, w, height, layout.background);
  draw_text(image, x + layout.margin, y + layout.margin, legend_title(spec), layout.foreground, layout.scale);

  const LegendBarRect bar = legend_bar_rect(x, y, height, spec, layout);
  for (int r = 0; r < bar.height; ++r) {
    const double t = 1.0 - static_cast<double>(r) / (bar.height - 1);
    fill_rect(image, bar.x, bar.y + r, bar.width, 1, false_colour(spec, value_at_position(spec, t)));
  }
  draw_rect(image, bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2, layout.foreground);

  // Ticks always; labels from the top down, skipping any that would overlap the previous one drawn.
  const int text_h = kGlyphHeight * layout.scale;
  std::vector<LegendTick> ticks = legend_ticks(spec);
  std::reverse(ticks.begin(), ticks.end());
  int last_label_bottom = -1 << 30;
  for (const LegendTick& t : ticks) {
    const int row = bar.y + legend_bar_row(t.position, bar.height);
    fill_rect(image, bar.x + bar.width + 1, row, kTickLength, 1, layout.foreground);
    const int label_top = row - text_h / 2;
    if (label_top < last_label_bottom + 1) continue;
    draw_text(image, bar.x + bar.width + 1 + kTickLength + kLabelGap, label_top, t.label, layout.foreground, layout.scale);
    last_label_bottom = label_top + text_h;
  }
}

Image8 with_legend(const Image8& image, const FalseColourSpec& spec, const LegendLayout& layout) {
  const int lw = legend_width(spec, layout);
  const int h = std::max(image.height(), kMinLegendHeight * layout.scale);
  Image8 out(image.width() + lw, h, layout.background);
  for (int yy = 0; yy < image.height(); ++yy)
    for (int xx = 0; xx < image.width(); ++xx) out.at(xx, yy) = image.at(xx, yy);
  draw_legend(out, image.width(), 0, h, spec, layout);
  return out;
}

}  // namespace render
