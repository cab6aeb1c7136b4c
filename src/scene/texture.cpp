// Texture lookup, filtering and image reading (include/rendeq/scene/texture.hpp).
#include "rendeq/scene/texture.hpp"
#include <stb_image.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include "rendeq/io/exr_read.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/mipmap.hpp"

namespace rendeq {

float srgb_to_linear(float v) {
  // IEC 61966-2-1:1999, sec. 5.2: the inverse of the sRGB transfer function, in double for the
  // last digit of the float.
  const double c = v;
  return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

namespace {

// An index in [-1, n] (after fold) wrapped into [0, n): no integer division.
int wrap_index(int i, int n, TextureWrap wrap) {
  if (wrap == TextureWrap::kClamp) return std::clamp(i, 0, n - 1);
  return i < 0 ? i + n : i >= n ? i - n : i;
}

// The lookup coordinate folded into [0, 1] (repeat: its fractional part, exact in floating point;
// clamp: clamped), so that huge or negative st never overflow the texel index.
float fold(float s, TextureWrap wrap) {
  if (!std::isfinite(s)) return 0.f;
  return wrap == TextureWrap::kClamp ? std::clamp(s, 0.f, 1.f) : s - std::floor(s);
}

template <class Im> Color bilinear_of(const Im& im, Vec2 st, TextureWrap wrap) {
  const float x = fold(st.x, wrap) * float(im.width) - 0.5f;
  const float y = (1.f - fold(st.y, wrap)) * float(im.height) - 0.5f;
  const float x0f = std::floor(x), y0f = std::floor(y);
  const float fx = x - x0f, fy = y - y0f;
  const int x0 = int(x0f), y0 = int(y0f);
  const int xa = wrap_index(x0, im.width, wrap), xb = wrap_index(x0 + 1, im.width, wrap);
  const int ya = wrap_index(y0, im.height, wrap), yb = wrap_index(y0 + 1, im.height, wrap);
  return (1.f - fy) * ((1.f - fx) * im.at(xa, ya) + fx * im.at(xb, ya)) +
         fy * ((1.f - fx) * im.at(xa, yb) + fx * im.at(xb, yb));
}

}  // namespace

Color bilinear(const TextureImage& im, Vec2 st, TextureWrap wrap) { return bilinear_of(im, st, wrap); }
Color bilinear(const Image& im, Vec2 st, TextureWrap wrap) { return bilinear_of(im, st, wrap); }

Color Texture::eval(Vec2 st) const {
  st *= scale;
  if (image) return factor * bilinear(*image, st, wrap);
  if (!std::isfinite(st.x) || !std::isfinite(st.y)) return factor * check_a;
  const double k = std::floor(double(st.x)) + std::floor(double(st.y));
  return factor * (std::fmod(k, 2.0) == 0.0 ? check_a : check_b);
}

void Texture::range(Color& lo, Color& hi) const {
  if (!image) {
    lo = glm::min(check_a, check_b) * factor, hi = glm::max(check_a, check_b) * factor;
    return;
  }
  lo = Color(kInf), hi = Color(-kInf);
  for (int y = 0; y < image->height; ++y)
    for (int x = 0; x < image->width; ++x) lo = glm::min(lo, image->at(x, y)), hi = glm::max(hi, image->at(x, y));
  lo *= factor, hi *= factor;
}

Bsdf MaterialTextures::at(Vec2 st, const TexFootprint* fp) const {
  Color v[16];
  std::copy(base.begin(), base.end(), v);
  for (const TextureBinding& b : bindings) {
    Color c = fp ? b.tex.eval(st, *fp) : b.tex.eval(st);
    if (b.scalar) c = Color((c.x + c.y + c.z) * (1.f / 3.f));
    v[b.slot] = glm::clamp(c, b.lo, b.hi);
  }
  try {
    return build(v);
  } catch (const ParamError&) {
    return fallback;
  }
}

namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

std::string stb_reason() {
  const char* r = stbi_failure_reason();
  return r ? r : "unknown reason";
}

// A PNG's size from its IHDR chunk (PNG spec, sec. 11.2.2: the signature, then IHDR's length, type,
// width and height as big-endian 32-bit numbers), or false: stb_image's info refuses a PNG over 2^30
// bytes decoded without saying why ("unknown image type").
bool png_size(const std::string& b, std::uint64_t& w, std::uint64_t& h) {
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) return false;
  auto be32 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | std::uint8_t(b[at + i]);
    return v;
  };
  w = be32(16), h = be32(20);
  return true;
}

// A paletted PNG (IHDR colour type 3) with its PLTE padded to 256 entries of `fill`, or "" if it is
// not one with fewer. PNG spec, sec. 11.2.3: PLTE has 1 to 256 entries and an index beyond them is an
// error, which stb_image does not check (it reads its uninitialised palette: nondeterministic
// texels); decoded with two fills, such an index shows as a texel that differs. stb_image skips the
// chunks' CRCs (its header: "no CRC checking"), so the padded chunk keeps the old one.
std::string png_padded_palette(const std::string& b, char fill, std::size_t& entries) {
  if (b.size() < 33 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b[25] != 3) return "";
  for (std::size_t at = 8; at + 12 <= b.size();) {
    std::uint64_t len = 0;
    for (std::size_t i = 0; i < 4; ++i) len = len << 8 | std::uint8_t(b[at + i]);
    if (len > b.size() - at - 12) return "";
    if (b.compare(at + 4, 4, "PLTE") == 0) {
      if (len >= 768 || len % 3 != 0) return "";
      entries = std::size_t(len / 3);
      return b.substr(0, at) + std::string("\0\0\x03\0PLTE", 8) + b.substr(at + 8, len) + std::string(768 - len, fill) +
             b.substr(at + 8 + len);
    }
    at += 12 + len;
  }
  return "";
}

// Refuses a paletted PNG with an index beyond its palette (png_padded_palette), naming the first texel.
void check_palette_indices(const std::string& bytes, int w, int h) {
  std::size_t entries = 0;
  const std::string zero = png_padded_palette(bytes, '\0', entries), full = png_padded_palette(bytes, '\xff', entries);
  if (zero.empty()) return;
  int x = 0, y = 0, c = 0;
  auto decode = [&](const std::string& b) {
    return std::unique_ptr<stbi_uc, StbFree>(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(b.data()), int(b.size()), &x, &y, &c, 3));
  };
  std::unique_ptr<stbi_uc, StbFree> a = decode(zero), b = decode(full);
  if (!a || !b) return;  // the caller's decode reports it
  const std::size_t n = std::size_t(w) * std::size_t(h);
  for (std::size_t i = 0; i < 3 * n; ++i)
    if (a.get()[i] != b.get()[i])
      throw ImageInputError("texel (" + std::to_string(i / 3 % std::size_t(w)) + ", " + std::to_string(i / 3 / std::size_t(w)) +
                            ") has a palette index beyond the PNG's palette of " +
                            std::to_string(entries) + " entries");
}

std::string too_many_texels(std::uint64_t w, std::uint64_t h) {
  return "has " + std::to_string(w) + "x" + std::to_string(h) + " texels, more than the limit of " +
         std::to_string(kMaxImageTexels);
}

// PNG, JPEG, BMP, TGA, HDR ... by stb_image, 3 channels (grey is copied, alpha dropped). The size
// from the header is checked before anything is decoded.
TextureImage decode_stb(const std::string& bytes, bool srgb) {
  const auto* buf = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int len = int(bytes.size());
  int w = 0, h = 0, comp = 0;
  std::uint64_t pw = 0, ph = 0;
  if (png_size(bytes, pw, ph) && pw * ph > kMaxImageTexels) throw ImageInputError(too_many_texels(pw, ph));
  if (!stbi_info_from_memory(buf, len, &w, &h, &comp))
    throw ImageInputError("is not an image rendeq can read (PNG, JPEG, BMP, TGA, HDR or EXR; stb_image: " + stb_reason() + ")");
  if (w <= 0 || h <= 0) throw ImageInputError("is " + std::to_string(w) + "x" + std::to_string(h) + " texels");
  if (std::uint64_t(w) * std::uint64_t(h) > kMaxImageTexels) throw ImageInputError(too_many_texels(w, h));
  TextureImage im;
  im.width = w, im.height = h;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  auto truncated = [&] { return ImageInputError("cannot be decoded, truncated or corrupt (stb_image: " + stb_reason() + ")"); };
  if (stbi_is_hdr_from_memory(buf, len)) {
    std::unique_ptr<float, StbFree> d(stbi_loadf_from_memory(buf, len, &w, &h, &comp, 3));
    if (!d) throw truncated();
    im.linear.resize(n);
    for (std::size_t i = 0; i < n; ++i) im.linear[i] = Color(d.get()[3 * i], d.get()[3 * i + 1], d.get()[3 * i + 2]);
  } else if (stbi_is_16_bit_from_memory(buf, len)) {
    std::unique_ptr<stbi_us, StbFree> d(stbi_load_16_from_memory(buf, len, &w, &h, &comp, 3));
    if (!d) throw truncated();
    im.linear.resize(n);
    for (std::size_t i = 0; i < 3 * n; ++i) {
      const float c = float(d.get()[i]) / 65535.f;
      im.linear[i / 3][int(i % 3)] = srgb ? srgb_to_linear(c) : c;
    }
  } else {
    std::unique_ptr<stbi_uc, StbFree> d(stbi_load_from_memory(buf, len, &w, &h, &comp, 3));
    if (!d) throw truncated();
    check_palette_indices(bytes, w, h);
    for (int c = 0; c < 256; ++c) im.lut[std::size_t(c)] = srgb ? srgb_to_linear(float(c) / 255.f) : float(c) / 255.f;
    im.codes.assign(d.get(), d.get() + 3 * n);
    return im;  // codes: finite and non-negative by construction
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!is_finite(im.linear[i]) || im.linear[i].x < 0.f || im.linear[i].y < 0.f || im.linear[i].z < 0.f)
      throw ImageInputError("texel (" + std::to_string(i % std::size_t(w)) + ", " + std::to_string(i / std::size_t(w)) +
                            ") (column, row from the top-left) is not a finite non-negative colour");
  return im;
}

}  // namespace

std::shared_ptr<const TextureImage> read_texture_image(const std::string& path, bool srgb) {
  std::string bytes;
  try {
    bytes = read_input_file(path, kMaxImageBytes, "an image");
  } catch (const InputFileError& e) {
    throw ImageInputError(e.what());
  }
  if (bytes.empty()) throw ImageInputError("is empty (0 bytes)");
  // OpenEXR's magic number 20000630 [OpenEXR file layout, "Magic Number"]: the EXR reader.
  if (bytes.size() >= 4 && bytes.compare(0, 4, "\x76\x2f\x31\x01") == 0) {
    Image exr = read_exr_input(path);
    TextureImage im;
    im.width = exr.width, im.height = exr.height, im.linear = std::move(exr.px);
    build_mip_levels(im);
    return std::make_shared<const TextureImage>(std::move(im));
  }
  if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
    throw ImageInputError("is too large for stb_image (2 GiB)");
  TextureImage im = decode_stb(bytes, srgb);
  build_mip_levels(im);  // scene/mipmap.hpp
  return std::make_shared<const TextureImage>(std::move(im));
}

}  // namespace rendeq
