// apps/image_io: EXR round trip with metadata, PNG round trip, atomic writes (no file left on failure).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "apps/image_io.hpp"
#include "daylight/error.hpp"
#include "daylight/version.hpp"

namespace {

namespace fs = std::filesystem;
using render::Image8;
using render::ImageF;
using render::ImageRgbF;
using render::Rgb;
using render::Rgb8;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::path(DAYLIGHT_BINARY_DIR) / "test-output" /
            ("image_io_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_dir, ec);
  }
  /// Files in the test directory (temporary files must not survive).
  std::size_t file_count() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(m_dir)) { (void)e; ++n; }
    return n;
  }
  fs::path m_dir;
};

ImageF luminance_ramp(int w, int h) {
  ImageF img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = static_cast<float>(std::pow(10.0, 0.1 * x - 2.0) + 1000.0 * y);
  return img;
}

TEST_F(ImageIo, ExrRoundTripWithMetadata) {
  const ImageF Y = luminance_ramp(37, 11);  // 1e-2 … 1e4 cd/m²: float values must survive bit-exactly
  ImageRgbF rgb(37, 11);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 37; ++x) rgb.at(x, y) = Rgb{Y.at(x, y) * 1.1f, Y.at(x, y), Y.at(x, y) * 0.7f};
  apps::RenderMetadata meta;
  meta.time_iso8601 = "2024-06-21T12:00:00+02:00";
  meta.latitude_deg = 47.3769;
  meta.longitude_deg = 8.5417;
  meta.sun_altitude_deg = 66.08;
  meta.sun_azimuth_deg = 180.5;
  meta.sky_model = "cie-general type 12";
  meta.zenith_luminance_cd_m2 = 5432.1;
  meta.command_line = "daylight render --exr out.exr";
  apps::ImageAttributes attrs = meta.to_attributes();
  attrs["custom.note"] = "ünïcode ok";
  const fs::path path = m_dir / "render.exr";
  apps::write_exr(path, &Y, &rgb, attrs);
  EXPECT_EQ(file_count(), 1u);

  const apps::ExrImage back = apps::read_exr(path);
  ASSERT_TRUE(back.Y.has_value());
  ASSERT_TRUE(back.rgb.has_value());
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(*back.Y, Y);
  EXPECT_EQ(*back.rgb, rgb);
  EXPECT_EQ(back.attributes.at("daylight.time"), "2024-06-21T12:00:00+02:00");
  EXPECT_EQ(back.attributes.at("daylight.latitude_deg"), "47.3769");
  EXPECT_EQ(back.attributes.at("daylight.longitude_deg"), "8.5417");
  EXPECT_EQ(back.attributes.at("daylight.sun_altitude_deg"), "66.08");
  EXPECT_EQ(back.attributes.at("daylight.sun_azimuth_deg"), "180.5");
  EXPECT_EQ(back.attributes.at("daylight.sky_model"), "cie-general type 12");
  EXPECT_EQ(back.attributes.at("daylight.zenith_luminance_cd_m2"), "5432.1");
  EXPECT_EQ(back.attributes.at("daylight.command_line"), "daylight render --exr out.exr");
  EXPECT_EQ(back.attributes.at("daylight.version"), dl::version());
  EXPECT_EQ(back.attributes.at("daylight.quantity"), "luminance");
  EXPECT_EQ(back.attributes.at("custom.note"), "ünïcode ok");
}

TEST_F(ImageIo, ExrSingleChannelSets) {
  const ImageF Y = luminance_ramp(8, 5);
  apps::write_exr(m_dir / "y.exr", &Y, nullptr);
  const apps::ExrImage y = apps::read_exr(m_dir / "y.exr");
  EXPECT_TRUE(y.Y.has_value());
  EXPECT_FALSE(y.rgb.has_value());
  EXPECT_EQ(*y.Y, Y);

  ImageRgbF rgb(3, 2, Rgb{1.0f, 2.0f, 3.0f});
  apps::write_exr(m_dir / "rgb.exr", nullptr, &rgb);
  const apps::ExrImage c = apps::read_exr(m_dir / "rgb.exr");
  EXPECT_FALSE(c.Y.has_value());
  EXPECT_EQ(*c.rgb, rgb);
}

TEST_F(ImageIo, ExrExtraChannelsRoundTrip) {
  const ImageF Y = luminance_ramp(8, 5);
  ImageF se(8, 5, 0.0f);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 8; ++x) se.at(x, y) = 0.25f * static_cast<float>(x * y + 1);
  apps::write_exr(m_dir / "se.exr", &Y, nullptr, {}, {{"Y_se", &se}});
  const apps::ExrImage back = apps::read_exr(m_dir / "se.exr");
  ASSERT_EQ(back.extra.size(), 1u);
  EXPECT_EQ(back.extra.at("Y_se"), se);
  EXPECT_EQ(*back.Y, Y);
  const ImageF small(4, 4);
  EXPECT_THROW(apps::write_exr(m_dir / "b.exr", &Y, nullptr, {}, {{"Y_se", &small}}), dl::InvalidArgument);
  EXPECT_THROW(apps::write_exr(m_dir / "b.exr", &Y, nullptr, {}, {{"R", &se}}), dl::InvalidArgument);
  EXPECT_THROW(apps::write_exr(m_dir / "b.exr", &Y, nullptr, {}, {{"Y_se", nullptr}}), dl::InvalidArgument);
  EXPECT_THROW(apps::write_exr(m_dir / "b.exr", &Y, nullptr, {}, {{"Y_se", &se}, {"Y_se", &se}}), dl::InvalidArgument);
  EXPECT_FALSE(fs::exists(m_dir / "b.exr"));
}

TEST_F(ImageIo, ExrRejectsBadInput) {
  const ImageF Y(4, 4);
  const ImageRgbF rgb(5, 4);
  EXPECT_THROW(apps::write_exr(m_dir / "a.exr", nullptr, nullptr), dl::InvalidArgument);
  EXPECT_THROW(apps::write_exr(m_dir / "a.exr", &Y, &rgb), dl::InvalidArgument);
  const ImageF empty;
  EXPECT_THROW(apps::write_exr(m_dir / "a.exr", &empty, nullptr), dl::InvalidArgument);
  EXPECT_THROW(apps::write_exr(m_dir / "a.exr", &Y, nullptr, {{"compression", "zip"}}), dl::InvalidArgument);
  EXPECT_EQ(file_count(), 0u);
  EXPECT_THROW(apps::read_exr(m_dir / "missing.exr"), std::runtime_error);
}

TEST_F(ImageIo, PngRoundTrip) {
  Image8 img(19, 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 19; ++x)
      img.at(x, y) = Rgb8{static_cast<std::uint8_t>(13 * x), static_cast<std::uint8_t>(37 * y),
                          static_cast<std::uint8_t>((x * y) % 256)};
  const fs::path path = m_dir / "plan.png";
  apps::write_png(path, img);
  EXPECT_EQ(file_count(), 1u);
  EXPECT_EQ(apps::read_png(path), img);
  // Overwriting replaces the file atomically.
  img.at(0, 0) = Rgb8{1, 2, 3};
  apps::write_png(path, img);
  EXPECT_EQ(apps::read_png(path), img);
  EXPECT_EQ(file_count(), 1u);
}

TEST_F(ImageIo, FailedWritesLeaveNoFile) {
  const ImageF Y = luminance_ramp(4, 4);
  const Image8 img(4, 4);
  // Directory does not exist: nothing is created anywhere.
  const fs::path missing = m_dir / "no-such-dir" / "out.exr";
  EXPECT_THROW(apps::write_exr(missing, &Y, nullptr), std::runtime_error);
  EXPECT_THROW(apps::write_png(m_dir / "no-such-dir" / "out.png", img), std::runtime_error);
  EXPECT_FALSE(fs::exists(m_dir / "no-such-dir"));
  EXPECT_EQ(file_count(), 0u);
  // Target is a directory: the temporary file is written, the rename fails, the temporary is removed and
  // the directory is untouched.
  fs::create_directories(m_dir / "taken.exr" / "inside");
  fs::create_directories(m_dir / "taken.png" / "inside");
  EXPECT_THROW(apps::write_exr(m_dir / "taken.exr", &Y, nullptr), std::runtime_error);
  EXPECT_THROW(apps::write_png(m_dir / "taken.png", img), std::runtime_error);
  EXPECT_EQ(file_count(), 2u);  // only the two directories
  EXPECT_TRUE(fs::is_directory(m_dir / "taken.exr" / "inside"));
  // A failed write keeps an existing file as it was.
  const fs::path good = m_dir / "good.png";
  apps::write_png(good, img);
  const Image8 empty;
  EXPECT_THROW(apps::write_png(good, empty), dl::InvalidArgument);
  EXPECT_EQ(apps::read_png(good), img);
}

TEST_F(ImageIo, ReadPngRejectsGarbage) {
  {
    std::ofstream out(m_dir / "bad.png", std::ios::binary);
    out << "not a png";
  }
  EXPECT_THROW(apps::read_png(m_dir / "bad.png"), std::runtime_error);
  EXPECT_THROW(apps::read_png(m_dir / "missing.png"), std::runtime_error);
}

}  // namespace
