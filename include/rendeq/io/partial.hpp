#pragma once
// Partial renders (--samples A:B) and their merge: an EXR whose UINT channels hold the exact
// per-pixel fixed-point sums of film.hpp, with the sample range and what must match in its header
// (docs/distributed.md, "Rendering on many machines").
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
  std::string build;                 // checkpoints: the executable's hash (cli/render_id.hpp); "" if absent
};

void write_partial(const std::string& path, const Film& film, const PartialInfo& info,
                   const std::map<std::string, std::string>& extra = {});
Film read_partial(const std::string& path, PartialInfo& info);

// Checks that the parts tile [0, N) exactly once and agree on scene, settings, seed and size; sums
// them. Throws IoError naming the offending files (gap, overlap, mismatch).
Film merge_partials(const std::vector<std::string>& paths, PartialInfo& merged);

}  // namespace rendeq
