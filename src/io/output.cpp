#include <ImfChannelList.h>
#include <ImfChromaticitiesAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <png.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include "exr_stream.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/io/exr_read.hpp"
#include "rendeq/input/input.hpp"

namespace rendeq {

void write_exr(const std::string& path, const std::vector<ExrLayer>& layers,
               const std::map<std::string, std::string>& attributes) {
  if (layers.empty()) throw IoError(path + ": nothing to write");
  const int w = layers[0].image->width, h = layers[0].image->height;
  write_exr_stream(path, [&](Imf::OStream& os) {
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::addChromaticities(header, Imf::Chromaticities());  // Rec.709 primaries, D65 white (the default)
    for (auto& [k, v] : attributes) header.insert(k, Imf::StringAttribute(v));
    Imf::FrameBuffer fb;
    for (const auto& layer : layers) {
      const char* names[3] = {"R", "G", "B"};
      for (int c = 0; c < 3; ++c) {
        std::string name = layer.prefix + names[c];
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        char* base = reinterpret_cast<char*>(const_cast<float*>(&layer.image->px[0][c]));
        fb.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(Color), sizeof(Color) * std::size_t(w)));
      }
    }
    Imf::OutputFile file(os, header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  });
}

Image read_exr(const std::string& path, const std::string& prefix, std::map<std::string, std::string>* attributes) {
  try {
    check_input_file(path);  // a FIFO blocked Imf::InputFile's open() forever
  } catch (const InputFileError& e) {
    throw IoError(path + ": cannot open the image: it " + e.what());
  }
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    // The declared size before anything is allocated (docs/robustness.md, "Size limits"): a small
    // compressed file may declare 12000 x 12000 pixels (3.4 GB as float RGB).
    const std::int64_t w64 = std::int64_t(dw.max.x) - dw.min.x + 1, h64 = std::int64_t(dw.max.y) - dw.min.y + 1;
    const std::string size = std::to_string(w64) + "x" + std::to_string(h64) + " pixels";
    if (w64 <= 0 || h64 <= 0) throw IoError(path + ": its data window is empty (" + size + ")");
    if (w64 * h64 > std::int64_t(kMaxImageTexels))
      throw IoError(path + ": its data window is " + size + ", more than the limit of 134217728 (2^27) pixels");
    const int w = int(w64), h = int(h64);
    Image img(w, h);
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      std::string name = prefix + names[c];
      if (!file.header().channels().findChannel(name)) throw IoError(path + ": no channel '" + name + "'");
      char* base = reinterpret_cast<char*>(&img.px[0][c]) -
                   (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w) * std::ptrdiff_t(sizeof(Color));
      fb.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(Color), sizeof(Color) * std::size_t(w)));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (attributes) {
      for (auto it = file.header().begin(); it != file.header().end(); ++it)
        if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) (*attributes)[it.name()] = s->value();
    }
    return img;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path + ": cannot read EXR (" + e.what() + ")");
  }
}

std::vector<unsigned char> to_srgb8(const Image& img, float exposure) {
  std::vector<unsigned char> out(img.px.size() * 3);
  const float scale = std::exp2(exposure);
  for (std::size_t i = 0; i < img.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      float v = img.px[i][c] * scale;
      v = std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f;
      // sRGB opto-electronic transfer function [IEC 61966-2-1:1999, sec. 5.2].
      float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
      out[3 * i + c] = static_cast<unsigned char>(std::lround(s * 255.f));
    }
  return out;
}

void write_png_rgb8(const std::string& path, int w, int h, const std::vector<unsigned char>& rgb) {
  write_atomically_fd(path, [&](int fd) {
    // libpng writes to a stdio stream on a duplicate of the temporary file's descriptor.
    const int dup_fd = ::dup(fd);
    std::FILE* f = dup_fd >= 0 ? ::fdopen(dup_fd, "wb") : nullptr;
    if (!f) {
      const int e = errno;
      if (dup_fd >= 0) ::close(dup_fd);
      throw WriteError(std::strerror(e));
    }
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(w);
    image.height = png_uint_32(h);
    image.format = PNG_FORMAT_RGB;
    errno = 0;
    const bool ok = png_image_write_to_stdio(&image, f, 0, rgb.data(), 0, nullptr) && std::fflush(f) == 0 &&
                    !std::ferror(f);
    const int e = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok) throw WriteError(e ? std::strerror(e) : std::string("libpng: ") + image.message);
    if (!closed) throw WriteError(std::strerror(errno));
  });
}

void write_png(const std::string& path, const Image& img, float exposure) {
  write_png_rgb8(path, img.width, img.height, to_srgb8(img, exposure));
}

void write_text(const std::string& path, const std::string& text) {
  write_atomically_fd(path, [&](int fd) { write_all(fd, text.data(), text.size()); });
}

}  // namespace rendeq
