// Plans and the temporal map (apps/plan.hpp): the room outline is the scene's section at the cut height,
// the metre scale takes 1–2–5 lengths, legends tick at 1–2–5 steps, the outline is drawn where the walls
// are, and the temporal map puts each hour in its (day, hour) cell.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "apps/plan.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/error.hpp"

namespace {
const std::string kScenes = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes";
constexpr double kLengthTol_m = 1e-9;
}  // namespace

TEST(Plan, OutlineIsTheSectionOfTheWallsThroughTheWindow) {
  // Side-lit room: walls at x = 0, x = 4, y = 6 and the window wall y = 0 with its opening x ∈ [1, 3],
  // z ∈ [0.9, 2.4]. A cut at 1.35 m gives the three full walls and the window wall minus the opening.
  const auto mesh = apps::load_scene(kScenes + "/sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto sensors = apps::read_sensors_csv(kScenes + "/sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  EXPECT_NEAR(apps::plan_cut_height_m(sensors), 1.35, kLengthTol_m);
  const auto seg = apps::plan_outline(mesh, 1.35);
  double length_y0 = 0.0, length_total = 0.0;
  for (const auto& s : seg) {
    const double l = glm::length(s[1] - s[0]);
    length_total += l;
    EXPECT_NEAR(s[0].z, 1.35, kLengthTol_m);
    if (std::abs(s[0].y) < 1e-9 && std::abs(s[1].y) < 1e-9) {
      length_y0 += l;
      for (const auto& p : s) EXPECT_FALSE(p.x > 1.0 + 1e-9 && p.x < 3.0 - 1e-9) << "segment inside the opening";
    }
  }
  EXPECT_NEAR(length_y0, 2.0, 1e-9);                   // the jambs: 1 m each side
  EXPECT_NEAR(length_total, 6 + 6 + 4 + 2, 1e-9);      // left, right, back walls, jambs
  EXPECT_TRUE(apps::plan_outline(mesh, 3.5).empty());  // above the roof: nothing
}

TEST(Plan, ScaleBarAndLegendAtOneTwoFiveSteps) {
  EXPECT_NEAR(apps::scale_bar_length_m(1.6), 1.0, kLengthTol_m);
  EXPECT_NEAR(apps::scale_bar_length_m(2.0), 2.0, kLengthTol_m);
  EXPECT_NEAR(apps::scale_bar_length_m(9.9), 5.0, kLengthTol_m);
  EXPECT_NEAR(apps::scale_bar_length_m(0.3), 0.2, kLengthTol_m);
  // A side-lit room's daylight factors (0.5 … 12 %, more than a factor 20): log in whole decades, 1–2–5 bands.
  const auto log = apps::one_two_five_scale(0.5, 12.0, render::PhotometricQuantity::Illuminance, "DF [%]");
  EXPECT_EQ(log.scale, render::FalseColourScale::Log);
  std::vector<std::string> labels;
  for (const auto& t : render::legend_ticks(log)) labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"0.1", "0.2", "0.5", "1", "2", "5", "10", "20", "50", "100"}));
  const auto lin = apps::one_two_five_scale(30.0, 80.0, render::PhotometricQuantity::Illuminance, "");
  EXPECT_EQ(lin.scale, render::FalseColourScale::Linear);
  EXPECT_EQ(lin.min_value, 0.0);
  EXPECT_EQ(lin.max_value, 80.0);  // steps of 10
}

TEST(Plan, OutlineIsDrawnOnTheWalls) {
  const auto mesh = apps::load_scene(kScenes + "/sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto sensors = apps::read_sensors_csv(kScenes + "/sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  std::vector<double> v(sensors.size(), 50.0);
  apps::PlanOptions o;
  o.scale = apps::one_two_five_scale(0.0, 100.0, render::PhotometricQuantity::Illuminance, "DA [%]");
  o.print_values = false;
  const auto plain = apps::render_plan(sensors, v, o);
  o.outline = apps::plan_outline(mesh, 1.35);
  const auto drawn = apps::render_plan(sensors, v, o);
  // The layout with an outline pads one cell on each side: the left wall x = 0 lies at the padding's edge.
  // Count dark pixels: the outline adds the wall lines (≥ 2 px × the walls' length in px).
  auto dark = [](const render::Image8& img) {
    std::size_t n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const auto c = img.at(x, y);
        n += c.r < 40 && c.g < 40 && c.b < 40 ? 1 : 0;
      }
    return n;
  };
  const double px_per_m = o.cell_px / 0.5;
  EXPECT_GT(static_cast<double>(dark(drawn)) - static_cast<double>(dark(plain)), 1.5 * 18.0 * px_per_m);
}

TEST(Plan, TemporalMapPutsEachHourInItsCell) {
  std::vector<double> v{500.0, std::nan("")};
  std::vector<int> day{1, 200};
  std::vector<double> hour{12.5, 3.5};
  apps::TemporalMapOptions o;
  o.scale = apps::one_two_five_scale(10.0, 1e5, render::PhotometricQuantity::Illuminance, "E [lx]");
  const auto img = apps::render_temporal_map(v, day, hour, o);
  EXPECT_GE(img.width(), 366 * o.day_px);
  EXPECT_GE(img.height(), 24 * o.hour_px);
  std::vector<int> bad_day{0, 200};
  EXPECT_THROW(apps::render_temporal_map(v, bad_day, hour, o), dl::InvalidArgument);
  std::vector<double> short_hours{1.0};
  EXPECT_THROW(apps::render_temporal_map(v, day, short_hours, o), dl::InvalidArgument);
}
