#pragma once
// What identifies a render's samples, for partial renders, merges and checkpoints
// (docs/distributed.md, "Rendering on many machines"; docs/accuracy.md, "Checkpoints and resume"):
// the key hashes the text of every input file and every setting that changes the image; the build
// id hashes the executable itself.
#include <cstdint>
#include <string>
#include "rendeq/scene/scene.hpp"

namespace rendeq::cli {

// FNV-1a, 64 bits [Fowler, Noll & Vo 1991; IETF draft-eastlake-fnv, sec. 2].
std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull);

// Hex hash of the contents of scene.inputs and of `settings`; throws IoError if an input is unreadable.
std::string render_key(const Scene& scene, const std::string& settings);
// Hex hash of this executable (/proc/self/exe), "unknown" if it cannot be read.
const std::string& build_id();

}  // namespace rendeq::cli
