#pragma once
// The checks of partial renders and checkpoints as they are read (partial.cpp; docs/distributed.md,
// "What merge and resume check"). Internal to src/io.
#include "rendeq/io/partial.hpp"

namespace rendeq {

// Throws IoError naming the pixel and channel if the sums of [begin, end) cannot come from samples
// (each finite, in [0, 2^35]): the odd samples' sum above the sum, a sum above 2^35 per sample, a
// sum of squares that is too small or too large for the sum.
void check_partial_sums(const std::string& path, const Film& film, std::uint64_t begin, std::uint64_t end);

}  // namespace rendeq
