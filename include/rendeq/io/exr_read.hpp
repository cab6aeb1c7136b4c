#pragma once
// Reading an EXR image that is an input of a scene (an environment map, an image texture): the file
// read whole with the loader's input checks (input/input.hpp: no FIFO, device or directory, a size
// limit), decoded by OpenEXR from memory (scanline or tiled, half/float/uint channels, any
// compression), and every texel checked. docs/lights.md, "Environment maps".
#include <cstdint>
#include <stdexcept>
#include <string>
#include "rendeq/film/image.hpp"

namespace rendeq {

// Why an input image cannot be used; what() is the predicate after "FILE: ", e.g. "does not exist",
// "is not an OpenEXR file (...)", "is 0x0 texels", "texel (12, 7) (column, row from the top-left) has
// a NaN in G".
struct ImageInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint64_t kMaxImageBytes = 2ull << 30;     // 2 GiB of file
inline constexpr std::uint64_t kMaxImageTexels = 1ull << 27;    // 134 M texels (1.6 GB as float RGB)

// The linear RGB texels of the EXR at `path`: channels R, G, B (a missing one of them is an error),
// or Y alone (grey, copied to R, G, B); (0,0) is the top-left texel of the data window. Refuses (with
// ImageInputError): a file that cannot be read, is not a complete EXR (truncated: missing pixel data),
// has an empty data window or more than kMaxImageTexels, or a texel that is NaN, infinite or
// negative (naming the first such texel and channel).
Image read_exr_input(const std::string& path);

}  // namespace rendeq
