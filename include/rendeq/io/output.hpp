#pragma once
// Writing images and reports: OpenEXR (linear float RGB), PNG previews and whole files written
// atomically (a temporary file renamed into place, so an existing output is never half overwritten).
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>
#include "rendeq/film/image.hpp"

namespace rendeq {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws IoError if a file cannot be created at `path` (checked before a long render starts).
void check_writable(const std::string& path);
// Checks every non-empty output before a long run: refuses (IoError naming both) an output that names
// an input or another output, or that exists and is not a regular file; then check_writable.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);
// Runs write(tmp) on a temporary name beside `path`, then renames it to `path`; removes it on failure.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

struct ExrLayer {
  std::string prefix;  // "" for R,G,B; e.g. "variance." for variance.R, variance.G, variance.B
  const Image* image;
};
// Linear float32 RGB with Rec.709/sRGB chromaticities and string attributes in the header.
void write_exr(const std::string& path, const std::vector<ExrLayer>& layers,
               const std::map<std::string, std::string>& attributes = {});
// Reads the R,G,B channels with the given prefix; the attributes (string ones) if asked.
Image read_exr(const std::string& path, const std::string& prefix = "",
               std::map<std::string, std::string>* attributes = nullptr);

// 8-bit sRGB preview: colour * 2^exposure, clamped, sRGB transfer curve [IEC 61966-2-1].
void write_png(const std::string& path, const Image& img, float exposure = 0.f);
void write_png_rgb8(const std::string& path, int w, int h, const std::vector<unsigned char>& rgb);
std::vector<unsigned char> to_srgb8(const Image& img, float exposure = 0.f);

void write_text(const std::string& path, const std::string& text);

}  // namespace rendeq
