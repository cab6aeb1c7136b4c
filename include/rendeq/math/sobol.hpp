#pragma once
// Owen-scrambled 2D Sobol points with hash-based scrambling.
//
// The first two Sobol dimensions form a (0,2)-sequence in base 2: every aligned block of 2^m
// consecutive points is a (0,m,2)-net [Sobol 1967; Niederreiter 1992, ch. 4]. Owen's nested uniform
// scrambling keeps the net property and makes each point uniform on [0,1)^2 [Owen 1995, 1997]; it is
// done here with a hash on the reversed bits [Burley 2020, "Practical Hash-based Owen Scrambling",
// JCGT 9(4)], using Vegdahl's improved Laine-Karras hash [Vegdahl 2021, "Building a better LK hash"].
// The same nested scramble applied to the sample index shuffles the sequence so that every aligned
// block of indices maps onto an aligned block (Burley 2020, sec. 4): independent 2D streams per
// (pixel, bounce, slot pair), as pbrt-v4's PaddedSobolSampler (pbrt-v4 book, sec. 8.7).
#include <cstdint>

namespace rendeq::sobol {

inline std::uint32_t reverse_bits(std::uint32_t v) {
  // Swap bytes, nibbles, pairs, bits [Warren, "Hacker's Delight", 2nd ed., sec. 7-1].
  v = __builtin_bswap32(v);
  v = ((v & 0x0f0f0f0fu) << 4) | ((v >> 4) & 0x0f0f0f0fu);
  v = ((v & 0x33333333u) << 2) | ((v >> 2) & 0x33333333u);
  v = ((v & 0x55555555u) << 1) | ((v >> 1) & 0x55555555u);
  return v;
}

// Laine-Karras-style permutation: output bit k depends only on input bits <= k (multiplications
// by even constants and additions carry upward only) [Vegdahl 2021; Burley 2020, sec. 3].
inline std::uint32_t lk_permute(std::uint32_t v, std::uint32_t seed) {
  v ^= v * 0x3d20adeau;
  v += seed;
  v *= (seed >> 16) | 1u;
  v ^= v * 0x05526c56u;
  v ^= v * 0x53a22864u;
  return v;
}

// Nested uniform (Owen) scramble of a 32-bit binary fraction: each digit is flipped by a function of
// the more significant digits and the seed [Burley 2020, listing 2].
inline std::uint32_t owen_scramble(std::uint32_t v, std::uint32_t seed) {
  return reverse_bits(lk_permute(reverse_bits(v), seed));
}

// Sobol dimension 0: the van der Corput sequence, the bit reversal of the index.
inline std::uint32_t sobol_dim0(std::uint32_t i) { return reverse_bits(i); }

// Sobol dimension 1, primitive polynomial x + 1: direction numbers v_1 = 2^31,
// v_k = v_(k-1) XOR (v_(k-1) >> 1) (the Pascal matrix mod 2) [Sobol 1967; Joe & Kuo 2008].
inline std::uint32_t sobol_dim1(std::uint32_t i) {
  std::uint32_t r = 0;
  for (std::uint32_t v = 1u << 31; i; i >>= 1, v ^= v >> 1)
    if (i & 1u) r ^= v;
  return r;
}

// The same, bit-reversed (the domain the scramble works in), by tables of the XOR of the reversed
// direction numbers for each byte of the index: four lookups instead of one step per index bit.
struct Dim1Tables {
  std::uint32_t t[4][256];
};
constexpr Dim1Tables make_dim1_tables() {
  Dim1Tables tab{};
  std::uint32_t v[32]{};
  v[0] = 1u << 31;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int b = 0; b < 4; ++b)
    for (std::uint32_t x = 0; x < 256; ++x) {
      std::uint32_t r = 0;
      for (int k = 0; k < 8; ++k)
        if (x & (1u << k)) r ^= v[8 * b + k];
      std::uint32_t rev = 0;  // reverse_bits, constexpr
      for (int k = 0; k < 32; ++k)
        if (r & (1u << k)) rev |= 1u << (31 - k);
      tab.t[b][x] = rev;
    }
  return tab;
}
inline constexpr Dim1Tables kDim1Tables = make_dim1_tables();
inline std::uint32_t sobol_dim1_reversed(std::uint32_t i) {
  return kDim1Tables.t[0][i & 255u] ^ kDim1Tables.t[1][(i >> 8) & 255u] ^ kDim1Tables.t[2][(i >> 16) & 255u] ^
         kDim1Tables.t[3][i >> 24];
}

// 32 bits to [0,1): the top 24 bits times 2^-24 [pbrt-v4, sec. B.2.2].
inline float bits_to_unit(std::uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }

// Seeds of one stream (one 1D or 2D slot of one bounce of one pixel).
struct StreamSeeds {
  std::uint32_t shuffle, x, y;
};

// The shuffled index of sample i of a stream, from rev_i = reverse_bits(i) (shared by every stream
// of a bounce): the nested uniform scramble of i [Burley 2020, sec. 4].
inline std::uint32_t shuffle(std::uint32_t rev_i, std::uint32_t seed) { return reverse_bits(lk_permute(rev_i, seed)); }
// Coordinates of the j-th point, scrambled: owen_scramble(sobol_dim0(j)) = reverse(LK(j)), and
// owen_scramble(sobol_dim1(j)) with the reversed dimension-1 value taken from the tables.
inline std::uint32_t x_of(std::uint32_t j, std::uint32_t seed) { return reverse_bits(lk_permute(j, seed)); }
inline std::uint32_t y_of(std::uint32_t j, std::uint32_t seed) {
  return reverse_bits(lk_permute(sobol_dim1_reversed(j), seed));
}

// The i-th point of a shuffled, scrambled 2D (0,2)-sequence.
inline void point2(std::uint32_t i, const StreamSeeds& s, std::uint32_t& x, std::uint32_t& y) {
  std::uint32_t j = shuffle(reverse_bits(i), s.shuffle);
  x = x_of(j, s.x);
  y = y_of(j, s.y);
}

}  // namespace rendeq::sobol
