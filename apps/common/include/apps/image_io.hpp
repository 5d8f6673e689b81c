#pragma once
// Image files: OpenEXR (float luminance "Y" and/or linear "R","G","B" in cd/m² — or lx for illuminance
// maps — with string metadata) and PNG (8-bit sRGB). Every writer goes through a temporary file beside the
// target and a rename (apps/file_io.hpp), so a failure never leaves a partial or stray file.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace apps {

/// EXR attribute name → value, written as OpenEXR string attributes.
using ImageAttributes = std::map<std::string, std::string>;

/// Metadata every render records (STYLE.md: command line, version, computed sun angles). Empty optional
/// fields are omitted. to_attributes() names them "daylight.time", "daylight.latitude_deg", … .
struct RenderMetadata {
  std::string time_iso8601;                 ///< civil time with UTC offset, e.g. 2024-06-21T12:00:00+02:00
  std::optional<double> latitude_deg;       ///< [−90, 90], north positive
  std::optional<double> longitude_deg;      ///< [−180, 180], east positive
  std::optional<double> sun_altitude_deg;   ///< apparent altitude
  std::optional<double> sun_azimuth_deg;    ///< clockwise from north
  std::string sky_model;                    ///< e.g. "cie-general type 12"
  std::optional<double> zenith_luminance_cd_m2;
  std::string quantity = "luminance";       ///< what the pixels hold: "luminance" (cd/m²) / "illuminance" (lx)
  std::string command_line;
  std::string version;                      ///< dl::version() when empty
  ImageAttributes to_attributes() const;
};

struct ExrImage {
  std::optional<render::ImageF> Y;      ///< channel "Y"
  std::optional<render::ImageRgbF> rgb; ///< channels "R","G","B"
  ImageAttributes attributes;           ///< every string attribute in the header
  /// Every other FLOAT channel by name (e.g. "Y_se", the per-pixel standard error of a reference image).
  std::map<std::string, render::ImageF> extra;
  int width = 0, height = 0;
};

/// A named extra channel for write_exr (not Y, R, G or B; the image's size).
struct ExrChannel {
  std::string name;
  const render::ImageF* image = nullptr;
};

/// Writes an EXR (32-bit float channels, ZIP compression) holding Y and/or RGB — at least one, equal
/// sizes — plus `attributes` as string attributes and the standard attribute whiteLuminance = 1 (pixel
/// values are absolute, in cd/m²). Throws dl::InvalidArgument for bad images, std::runtime_error naming
/// the path when the file cannot be written (no file is left behind). `extra`: further FLOAT channels.
void write_exr(const std::filesystem::path& path, const render::ImageF* Y, const render::ImageRgbF* rgb,
               const ImageAttributes& attributes = {}, const std::vector<ExrChannel>& extra = {});
/// Reads channels Y and R,G,B when present, every other FLOAT channel into `extra` (a file with none of
/// them gives an ExrImage without pixels, its size and attributes only), and all string attributes. Throws
/// std::runtime_error naming the path on failure.
ExrImage read_exr(const std::filesystem::path& path);

/// Writes an 8-bit RGB PNG (sRGB-encoded values as given). Throws std::runtime_error naming the path.
void write_png(const std::filesystem::path& path, const render::Image8& image);
/// Reads a PNG (any channel count; grey is expanded to RGB, alpha dropped). Throws std::runtime_error.
render::Image8 read_png(const std::filesystem::path& path);

}  // namespace apps
