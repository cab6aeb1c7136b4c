// Reading input EXR images (include/rendeq/io/exr_read.hpp).
#include "rendeq/io/exr_read.hpp"
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfVersion.h>
#include <cmath>
#include <cstring>
#include "rendeq/input/input.hpp"

namespace rendeq {

namespace {

// An Imf::IStream over bytes in memory; reading past the end throws, as OpenEXR's own streams do.
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), b_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || pos_ + std::uint64_t(n) > b_.size()) throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, b_.data() + pos_, std::size_t(n));
    pos_ += std::uint64_t(n);
    return pos_ < b_.size();
  }
  std::uint64_t tellg() override { return pos_; }
  void seekg(std::uint64_t pos) override { pos_ = pos; }
  void clear() override {}

 private:
  const std::string& b_;
  std::uint64_t pos_ = 0;
};

// The first texel that is not a finite non-negative number, as "texel (x, y) ... has ... in C".
void check_texels(const Image& img) {
  static const char* names[3] = {"R", "G", "B"};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Color& c = img.at(x, y);
      for (int k = 0; k < 3; ++k) {
        const float v = c[k];
        if (std::isfinite(v) && v >= 0.f) continue;
        const char* what = std::isnan(v) ? "a NaN" : std::isinf(v) ? "an infinity" : "a negative value";
        throw ImageInputError("texel (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") (column, row from the top-left) has " + what + " in " + names[k] +
                              (std::isnan(v) ? "" : " (" + std::to_string(v) + ")"));
      }
    }
}

Image decode(const std::string& bytes, const std::string& path) {
  MemoryIStream is(bytes, path);
  Imf::InputFile file(is);
  const Imath::Box2i dw = file.header().dataWindow();
  const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1, h = std::int64_t(dw.max.y) - dw.min.y + 1;
  if (w <= 0 || h <= 0)
    throw ImageInputError("is " + std::to_string(std::max<std::int64_t>(w, 0)) + "x" +
                          std::to_string(std::max<std::int64_t>(h, 0)) + " texels (an empty image)");
  if (std::uint64_t(w) * std::uint64_t(h) > kMaxImageTexels)
    throw ImageInputError("is " + std::to_string(w) + "x" + std::to_string(h) + " texels, more than the limit of " +
                          std::to_string(kMaxImageTexels) + " texels");
  const Imf::ChannelList& ch = file.header().channels();
  const bool rgb = ch.findChannel("R") || ch.findChannel("G") || ch.findChannel("B");
  std::string have;
  for (auto it = ch.begin(); it != ch.end(); ++it) have += std::string(have.empty() ? "" : ", ") + it.name();
  if (rgb) {
    for (const char* n : {"R", "G", "B"})
      if (!ch.findChannel(n)) throw ImageInputError("has no channel " + std::string(n) + " (it has " + have + ")");
  } else if (!ch.findChannel("Y")) {
    throw ImageInputError("has neither R, G, B nor Y channels (it has " + (have.empty() ? "none" : have) + ")");
  }
  Image img{int(w), int(h)};
  Imf::FrameBuffer fb;
  const std::ptrdiff_t origin = (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w) * std::ptrdiff_t(sizeof(Color));
  for (int c = 0; c < (rgb ? 3 : 1); ++c) {
    char* base = reinterpret_cast<char*>(&img.px[0][c]) - origin;
    fb.insert(rgb ? std::string(1, "RGB"[c]) : "Y", Imf::Slice(Imf::FLOAT, base, sizeof(Color), sizeof(Color) * std::size_t(w)));
  }
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  if (!file.isComplete()) throw ImageInputError("is incomplete (truncated: some pixel data is missing)");
  if (!rgb)
    for (Color& c : img.px) c = Color(c.x);
  return img;
}

}  // namespace

Image read_exr_input(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_input_file(path, kMaxImageBytes, "image");
  } catch (const InputFileError& e) {
    throw ImageInputError(e.what());
  }
  if (bytes.size() < 4 || !Imf::isImfMagic(bytes.data()))
    throw ImageInputError("is not an OpenEXR file (it does not start with the EXR magic number)");
  Image img;
  try {
    img = decode(bytes, path);
  } catch (const ImageInputError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageInputError(std::string("cannot be read as OpenEXR (") + e.what() + ")");
  }
  check_texels(img);
  return img;
}

}  // namespace rendeq
