#include "apps/image_io.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

// Debian's libstb ships the implementations compiled: include the declarations only.
#include <stb_image.h>
#include <stb_image_write.h>

#include "apps/file_io.hpp"
#include "daylight/error.hpp"
#include "daylight/version.hpp"

namespace apps {

namespace fs = std::filesystem;

ImageAttributes RenderMetadata::to_attributes() const {
  ImageAttributes a;
  auto put = [&](const char* key, const std::string& v) {
    if (!v.empty()) a[std::string("daylight.") + key] = v;
  };
  auto put_num = [&](const char* key, const std::optional<double>& v) {
    if (v) a[std::string("daylight.") + key] = dl::format_value(*v);
  };
  put("time", time_iso8601);
  put_num("latitude_deg", latitude_deg);
  put_num("longitude_deg", longitude_deg);
  put_num("sun_altitude_deg", sun_altitude_deg);
  put_num("sun_azimuth_deg", sun_azimuth_deg);
  put("sky_model", sky_model);
  put_num("zenith_luminance_cd_m2", zenith_luminance_cd_m2);
  put("quantity", quantity);
  put("command_line", command_line);
  put("version", version.empty() ? std::string(dl::version()) : version);
  return a;
}

void write_exr(const fs::path& path, const render::ImageF* Y, const render::ImageRgbF* rgb,
               const ImageAttributes& attributes, const std::vector<ExrChannel>& extra) {
  if (Y == nullptr && rgb == nullptr)
    throw dl::InvalidArgument("EXR '" + path.string() + "': nothing to write (no Y and no RGB image)");
  const int w = Y ? Y->width() : rgb->width();
  const int h = Y ? Y->height() : rgb->height();
  if (Y && rgb && (rgb->width() != w || rgb->height() != h))
    throw dl::InvalidArgument("EXR '" + path.string() + "': Y image " + std::to_string(w) + "x" + std::to_string(h) +
                              " and RGB image " + std::to_string(rgb->width()) + "x" +
                              std::to_string(rgb->height()) + " differ in size");
  if (w < 1 || h < 1)
    throw dl::InvalidArgument("EXR '" + path.string() + "': image size " + std::to_string(w) + "x" +
                              std::to_string(h) + " must be at least 1x1");

  for (const ExrChannel& c : extra) {
    if (c.image == nullptr || c.image->width() != w || c.image->height() != h)
      throw dl::InvalidArgument("EXR '" + path.string() + "': channel '" + c.name + "' is missing or not " +
                                std::to_string(w) + "x" + std::to_string(h));
    if (c.name.empty() || c.name == "Y" || c.name == "R" || c.name == "G" || c.name == "B")
      throw dl::InvalidArgument("EXR '" + path.string() + "': extra channel name '" + c.name + "' is reserved or empty");
    if (std::count_if(extra.begin(), extra.end(), [&](const ExrChannel& o) { return o.name == c.name; }) > 1)
      throw dl::InvalidArgument("EXR '" + path.string() + "': extra channel '" + c.name + "' given twice");
  }
  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;
  // Standard attribute: luminance (cd/m²) of RGB = (1, 1, 1) — pixel values are absolute.
  Imf::addWhiteLuminance(header, 1.0f);
  for (const auto& [key, value] : attributes) {
    try {
      header.insert(key, Imf::StringAttribute(value));
    } catch (const std::exception& e) {  // e.g. a standard attribute name of another type ("compression")
      throw dl::InvalidArgument("EXR '" + path.string() + "': attribute '" + key + "' cannot be a string: " + e.what());
    }
  }

  Imf::FrameBuffer fb;
  const std::size_t row = static_cast<std::size_t>(w);
  if (Y) {
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(Y->data())), sizeof(float),
                              sizeof(float) * row));
  }
  if (rgb) {
    char* base = reinterpret_cast<char*>(const_cast<render::Rgb*>(rgb->data()));
    const std::size_t xs = sizeof(render::Rgb), ys = sizeof(render::Rgb) * row;
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    fb.insert("R", Imf::Slice(Imf::FLOAT, base + offsetof(render::Rgb, r), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + offsetof(render::Rgb, g), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + offsetof(render::Rgb, b), xs, ys));
  }

  for (const ExrChannel& c : extra) {
    header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    fb.insert(c.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(c.image->data())),
                                 sizeof(float), sizeof(float) * row));
  }

  const fs::path tmp = temporary_path_for(path);
  try {
    Imf::OutputFile file(tmp.string().c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write EXR '" + path.string() + "': " + e.what());
  }
  commit_temporary(tmp, path);
}

ExrImage read_exr(const fs::path& path) {
  try {
    Imf::InputFile file(path.string().c_str());
    const Imf::Header& header = file.header();
    const Imath::Box2i dw = header.dataWindow();
    ExrImage out;
    out.width = dw.max.x - dw.min.x + 1;
    out.height = dw.max.y - dw.min.y + 1;
    const std::size_t row = static_cast<std::size_t>(out.width);
    const Imf::ChannelList& channels = header.channels();
    Imf::FrameBuffer fb;
    if (channels.findChannel("Y")) {
      out.Y.emplace(out.width, out.height);
      fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, out.Y->data(), dw, sizeof(float), sizeof(float) * row));
    }
    if (channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B")) {
      out.rgb.emplace(out.width, out.height);
      char* base = reinterpret_cast<char*>(out.rgb->data());
      const std::size_t xs = sizeof(render::Rgb), ys = sizeof(render::Rgb) * row;
      fb.insert("R", Imf::Slice::Make(Imf::FLOAT, base + offsetof(render::Rgb, r), dw, xs, ys));
      fb.insert("G", Imf::Slice::Make(Imf::FLOAT, base + offsetof(render::Rgb, g), dw, xs, ys));
      fb.insert("B", Imf::Slice::Make(Imf::FLOAT, base + offsetof(render::Rgb, b), dw, xs, ys));
    }
    for (auto c = channels.begin(); c != channels.end(); ++c) {
      const std::string name = c.name();
      if (name == "Y" || name == "R" || name == "G" || name == "B" || c.channel().type != Imf::FLOAT ||
          c.channel().xSampling != 1 || c.channel().ySampling != 1)
        continue;  // (subsampled channels are not read)
      render::ImageF& img = out.extra.emplace(name, render::ImageF(out.width, out.height)).first->second;
      fb.insert(name, Imf::Slice::Make(Imf::FLOAT, img.data(), dw, sizeof(float), sizeof(float) * row));
    }
    if (out.Y || out.rgb || !out.extra.empty()) {  // none: the caller says what is missing (nothing to read into)
      file.setFrameBuffer(fb);
      file.readPixels(dw.min.y, dw.max.y);
    }
    for (auto it = header.begin(); it != header.end(); ++it)
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) out.attributes[it.name()] = s->value();
    return out;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read EXR '" + path.string() + "': " + e.what());
  }
}

namespace {

void append_bytes(void* context, void* data, int size) {
  auto* bytes = static_cast<std::vector<unsigned char>*>(context);
  const auto* p = static_cast<const unsigned char*>(data);
  bytes->insert(bytes->end(), p, p + size);
}

}  // namespace

void write_png(const fs::path& path, const render::Image8& image) {
  if (image.width() < 1 || image.height() < 1)
    throw dl::InvalidArgument("PNG '" + path.string() + "': image size " + std::to_string(image.width()) + "x" +
                              std::to_string(image.height()) + " must be at least 1x1");
  static_assert(sizeof(render::Rgb8) == 3, "Rgb8 must be packed as 3 bytes for stb_image_write");
  std::vector<unsigned char> bytes;
  const int ok = stbi_write_png_to_func(&append_bytes, &bytes, image.width(), image.height(), 3, image.data(),
                                        image.width() * 3);
  if (ok == 0 || bytes.empty()) throw std::runtime_error("cannot encode PNG '" + path.string() + "'");
  write_bytes_atomically(path, bytes);
}

render::Image8 read_png(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open PNG '" + path.string() + "' for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int w = 0, h = 0, n = 0;
  unsigned char* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 3);
  if (pixels == nullptr)
    throw std::runtime_error("cannot decode PNG '" + path.string() + "': " + stbi_failure_reason());
  render::Image8 out;
  try {
    out = render::Image8(w, h);
    std::memcpy(out.data(), pixels, static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  } catch (...) {
    stbi_image_free(pixels);
    throw;
  }
  stbi_image_free(pixels);
  return out;
}

}  // namespace apps
