#include "apps/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "apps/raster.hpp"
#include "daylight/error.hpp"
#include "render/text.hpp"

namespace apps {

double plan_cell_size_m(std::span<const Sensor> sensors) {
  constexpr double kMinSpacing_m = 1e-3;
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> v;
    for (const auto& s : sensors) v.push_back(axis == 0 ? s.position.x : s.position.y);
    std::sort(v.begin(), v.end());
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i] - v[i - 1] > kMinSpacing_m) best = std::min(best, v[i] - v[i - 1]);
  }
  return std::isfinite(best) ? best : 1.0;
}

std::vector<PlanSegment> plan_outline(const Mesh& mesh, double z) {
  std::vector<PlanSegment> out;
  for (const auto& t : mesh.triangles) {
    const dl::Vec3 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    std::vector<dl::Vec3> cut;
    for (int e = 0; e < 3; ++e) {
      const dl::Vec3& a = p[e];
      const dl::Vec3& b = p[(e + 1) % 3];
      const double da = a.z - z, db = b.z - z;
      if ((da < 0.0 && db >= 0.0) || (da >= 0.0 && db < 0.0)) {
        const double f = da / (da - db);
        cut.push_back(a + f * (b - a));
      }
    }
    if (cut.size() == 2 && glm::length(cut[1] - cut[0]) > 1e-9) out.push_back({cut[0], cut[1]});
  }
  return out;
}

double plan_cut_height_m(std::span<const Sensor> sensors) {
  if (sensors.empty()) return 0.0;
  std::vector<double> z;
  for (const auto& s : sensors) z.push_back(s.position.z);
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2] + 0.5;
}

render::FalseColourSpec one_two_five_scale(double lo, double hi, render::PhotometricQuantity quantity,
                                           const std::string& title) {
  render::FalseColourSpec spec;
  spec.quantity = quantity;
  spec.title = title;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
    lo = std::isfinite(lo) ? lo : 0.0;
    hi = lo + 1.0;
  }
  if (lo > 0.0 && hi / lo > 20.0) {
    // Whole decades, bands at 1, 2, 5 × 10^k: a side-lit room spans two decades.
    spec.scale = render::FalseColourScale::Log;
    spec.min_value = std::pow(10.0, std::floor(std::log10(lo)));
    spec.max_value = std::pow(10.0, std::ceil(std::log10(hi)));
    if (spec.max_value <= spec.min_value) spec.max_value = 10.0 * spec.min_value;
  } else {
    spec.scale = render::FalseColourScale::Linear;
    spec.min_value = std::min(lo, 0.0);
    spec.max_value = hi;
  }
  spec.band_edges = render::one_two_five_edges(spec.min_value, spec.max_value, spec.scale, 10);
  spec.min_value = spec.band_edges.front();
  spec.max_value = spec.band_edges.back();
  return spec;
}

double scale_bar_length_m(double max_m) {
  if (!(max_m > 0.0)) return 1.0;
  const double mag = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * mag <= max_m * (1 + 1e-12)) return m * mag;
  return mag;
}

namespace {

// Liang–Barsky clip of the segment a→b to [x0, x1] × [y0, y1]; false when nothing is left.
bool clip_segment(double x0, double y0, double x1, double y1, Point2& a, Point2& b) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Point2 a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

}  // namespace

render::Image8 render_plan(std::span<const Sensor> sensors, std::span<const double> values, const PlanOptions& o) {
  if (sensors.empty()) throw dl::InvalidArgument("plan: no sensors");
  if (values.size() != sensors.size())
    throw dl::InvalidArgument("plan: " + std::to_string(values.size()) + " values for " + std::to_string(sensors.size()) + " sensors");
  dl::require_in_range("plan cell size", o.cell_px, 8, 400, "px");
  dl::require_in_range("plan decimals", o.decimals, 0, 4);
  render::validate(o.scale);
  const double cell_m = plan_cell_size_m(sensors);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& s : sensors) {
    x0 = std::min(x0, s.position.x); x1 = std::max(x1, s.position.x);
    y0 = std::min(y0, s.position.y); y1 = std::max(y1, s.position.y);
  }
  const double px_per_m = o.cell_px / cell_m;
  // The drawing extends one cell around the cells, so walls just outside them show.
  const int pad = o.outline.empty() ? 0 : o.cell_px;
  const int margin = 20, title_h = 36, footer_h = 40;
  const int plan_w = static_cast<int>(std::lround((x1 - x0) * px_per_m)) + o.cell_px + 2 * pad;
  const int plan_h = static_cast<int>(std::lround((y1 - y0) * px_per_m)) + o.cell_px + 2 * pad;
  const int height = std::max(plan_h + title_h + footer_h + 2 * margin, 220);
  const int legend_h = height - title_h - margin;
  render::LegendLayout layout;
  layout.scale = 1;
  const int lw = render::legend_width(o.scale, layout);
  render::Image8 img(plan_w + 2 * margin + lw + margin, height, {255, 255, 255});
  const render::Rgb8 black{0, 0, 0};
  // World (x, y) → pixel: cell centres at the sensors.
  const double ox = margin + pad + 0.5 * o.cell_px, oy = title_h + margin + pad + 0.5 * o.cell_px;
  auto to_px = [&](double x, double y) { return Point2{ox + (x - x0) * px_per_m, oy + (y1 - y) * px_per_m}; };

  const int text_scale = o.cell_px >= 48 ? 2 : 1;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Point2 c = to_px(sensors[i].position.x, sensors[i].position.y);
    const auto colour = render::false_colour(o.scale, values[i]);
    const int left = static_cast<int>(std::lround(c.x - 0.5 * o.cell_px));
    const int top = static_cast<int>(std::lround(c.y - 0.5 * o.cell_px));
    render::fill_rect(img, left, top, o.cell_px, o.cell_px, colour);
    if (o.cell_px >= 16) render::draw_rect(img, left, top, o.cell_px, o.cell_px, {255, 255, 255});
    if (!o.print_values) continue;
    char buf[32];
    if (std::isfinite(values[i])) std::snprintf(buf, sizeof buf, "%.*f", o.decimals, values[i]);
    else std::snprintf(buf, sizeof buf, "-");
    int s = text_scale;
    while (s > 1 && render::measure_text(buf, s).width > o.cell_px - 4) --s;
    if (render::measure_text(buf, s).width > o.cell_px - 2) continue;
    render::draw_text_centred(img, static_cast<int>(c.x), static_cast<int>(c.y), buf,
                              render::contrasting_text_colour(colour), s);
  }
  // The room outline (a section of the scene), clipped to the drawing.
  const double cx0 = x0 - 0.5 * cell_m - pad / px_per_m, cx1 = x1 + 0.5 * cell_m + pad / px_per_m;
  const double cy0 = y0 - 0.5 * cell_m - pad / px_per_m, cy1 = y1 + 0.5 * cell_m + pad / px_per_m;
  for (const auto& seg : o.outline) {
    Point2 a{seg[0].x, seg[0].y}, b{seg[1].x, seg[1].y};
    if (!clip_segment(cx0, cy0, cx1, cy1, a, b)) continue;
    draw_line(img, to_px(a.x, a.y), to_px(b.x, b.y), black, 2.0);
  }
  render::draw_text(img, margin, 10, o.title, black, 2);
  // North arrow, grid note and a metre scale in the footer.
  const int fy = height - footer_h;
  draw_line(img, {margin + 8.0, fy + 22.0}, {margin + 8.0, fy + 4.0}, black, 2.0);
  draw_line(img, {margin + 8.0, fy + 4.0}, {margin + 3.0, fy + 10.0}, black, 2.0);
  draw_line(img, {margin + 8.0, fy + 4.0}, {margin + 13.0, fy + 10.0}, black, 2.0);
  char note[96];
  std::snprintf(note, sizeof note, "N    cell %.2f m   %zu sensors", cell_m, sensors.size());
  render::draw_text(img, margin + 18, fy + 8, note, black);
  const double bar_m = scale_bar_length_m(0.4 * (plan_w - o.cell_px) / px_per_m + 0.4 * cell_m);
  const double bar_px = bar_m * px_per_m;
  const double bx = margin + 18, by = fy + 28;
  draw_line(img, {bx, by}, {bx + bar_px, by}, black, 2.0);
  draw_line(img, {bx, by - 4}, {bx, by + 4}, black, 1.5);
  draw_line(img, {bx + bar_px, by - 4}, {bx + bar_px, by + 4}, black, 1.5);
  if (bar_m / 2 * px_per_m >= 12.0) draw_line(img, {bx + bar_px / 2, by - 3}, {bx + bar_px / 2, by + 3}, black, 1.0);
  const std::string bar_label = render::format_legend_value(bar_m) + " m";
  render::draw_text(img, static_cast<int>(bx + bar_px) + 6, static_cast<int>(by) - 3, bar_label, black);
  render::draw_legend(img, plan_w + 2 * margin, title_h, legend_h, o.scale, layout);
  return img;
}

render::Image8 render_temporal_map(std::span<const double> values, std::span<const int> day_of_year,
                                   std::span<const double> hour_of_day, const TemporalMapOptions& o) {
  if (values.size() != day_of_year.size() || values.size() != hour_of_day.size())
    throw dl::InvalidArgument("temporal map: " + std::to_string(values.size()) + " values, " +
                              std::to_string(day_of_year.size()) + " days, " + std::to_string(hour_of_day.size()) + " hours");
  dl::require_in_range("temporal map day width", o.day_px, 1, 8, "px");
  dl::require_in_range("temporal map hour height", o.hour_px, 2, 40, "px");
  render::validate(o.scale);
  const int margin = 20, title_h = 36, left = 40, bottom = 30;
  const int map_w = 366 * o.day_px, map_h = 24 * o.hour_px;
  render::LegendLayout layout;
  const int lw = render::legend_width(o.scale, layout);
  const int height = std::max(title_h + map_h + bottom + margin, 220);
  render::Image8 img(left + map_w + margin + lw + margin, height, {255, 255, 255});
  const render::Rgb8 black{0, 0, 0};
  const int mx = left, my = title_h;
  render::fill_rect(img, mx, my, map_w, map_h, render::kNoDataColour);
  for (std::size_t k = 0; k < values.size(); ++k) {
    dl::require_in_range("temporal map day of year", day_of_year[k], 1, 366);
    dl::require_in_range("temporal map hour of day", hour_of_day[k], 0.0, 24.0, "h");
    const int hour = std::min(23, static_cast<int>(std::floor(hour_of_day[k])));
    render::fill_rect(img, mx + (day_of_year[k] - 1) * o.day_px, my + hour * o.hour_px, o.day_px, o.hour_px,
                      render::false_colour(o.scale, values[k]));
  }
  render::draw_rect(img, mx - 1, my - 1, map_w + 2, map_h + 2, black);
  static constexpr int kMonthStart[12] = {1, 32, 60, 91, 121, 152, 182, 213, 244, 274, 305, 335};  // common year
  static constexpr const char* kMonth[12] = {"J", "F", "M", "A", "M", "J", "J", "A", "S", "O", "N", "D"};
  for (int m = 0; m < 12; ++m) {
    const int x = mx + (kMonthStart[m] - 1) * o.day_px;
    render::fill_rect(img, x, my + map_h + 1, 1, 5, black);
    const int next = m < 11 ? kMonthStart[m + 1] : 366;
    render::draw_text_centred(img, x + (next - kMonthStart[m]) * o.day_px / 2, my + map_h + 14, kMonth[m], black);
  }
  for (int h = 0; h <= 24; h += 6) {
    const int y = my + h * o.hour_px;
    render::fill_rect(img, mx - 5, y, 4, 1, black);
    char buf[8];
    std::snprintf(buf, sizeof buf, "%02d", h);
    render::draw_text(img, 6, std::min(y - 3, my + map_h - 7), buf, black);
  }
  render::draw_text(img, margin, 10, o.title, black, 2);
  render::draw_legend(img, left + map_w + margin, title_h - 10, map_h + 20, o.scale, layout);
  return img;
}

}  // namespace apps
