#pragma once
// Partial renders (--samples A:B) and their merge: an EXR whose UINT channels hold the exact
// per-pixel fixed-point sums of film.hpp, with the sample range and what must match in its header
// (docs/distributed.md, "Rendering on many machines").
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>
#include "rendeq/film/film.hpp"

namespace rendeq {

struct PartialInfo {
  std::uint64_t begin = 0, end = 0;  // sample indices [begin, end) of every pixel
  std::string key;                   // hash of the scene text and every setting that changes the image
  std::uint64_t seed = 0;
  std::string sampler;               // "sobol" or "independent" (math/rng.hpp)
  std::string scene;
  std::string build;                 // the executable's hash (cli/render_id.hpp); "" if absent
  int width = 0, height = 0;         // of the film, when read
};

// Every partial file carries rendeq:checksum, 16 hex digits of partial_checksum over its other
// rendeq: string attributes, its data window (min x, min y, max x, max y) and its 36 sum planes
// (sum, sum2, sum_odd x R, G, B x limbs 0-3, each w x h words): read_partial refuses any mismatch.
inline constexpr const char* kChecksumKey = "rendeq:checksum";
std::string partial_checksum(const std::map<std::string, std::string>& attrs, const std::array<int, 4>& window,
                             const std::vector<const std::uint32_t*>& planes, std::size_t plane_size);

void write_partial(const std::string& path, const Film& film, const PartialInfo& info,
                   const std::map<std::string, std::string>& extra = {});
// Reads a partial file, refusing (IoError) one that is not a rendeq partial, has no checksum or
// another one than its content gives, a window that does not start at (0, 0) or differs from the
// display window, or sums that samples cannot give (partial_check.hpp).
Film read_partial(const std::string& path, PartialInfo& info);

// What the file at `path` is, from its header alone: "checkpoint" (render --checkpoint), "partial"
// (render --samples), or "" (no rendeq partial, not an EXR, unreadable). Never throws.
std::string partial_kind(const std::string& path) noexcept;

// Checks that the parts tile [0, N) exactly once and agree on scene, settings, seed, build and size; sums
// them. Throws IoError naming the offending files (gap, overlap, mismatch).
Film merge_partials(const std::vector<std::string>& paths, PartialInfo& merged);

}  // namespace rendeq
