// What a partial render or checkpoint must be to be read (docs/distributed.md, "What merge and resume
// check"): its checksum, its window, and sums that samples could have given.
#include "partial_check.hpp"
#include <cmath>
#include <cstdio>
#include "rendeq/io/output.hpp"

namespace rendeq {

namespace {
// FNV-1a, 64-bit [Fowler, Noll, Vo; draft-eastlake-fnv-17, sec. 2]; over 32-bit words for the planes:
// each step (h ^ w) * p is a bijection of w and of h, so a change of any one word changes the result.
constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull, kFnvPrime = 0x100000001b3ull;
void mix(std::uint64_t& h, std::uint64_t w) { h = (h ^ w) * kFnvPrime; }
void mix_bytes(std::uint64_t& h, const std::string& s) {
  mix(h, s.size());  // length first: "ab"+"c" and "a"+"bc" differ
  for (unsigned char c : s) mix(h, c);
}

// Largest sum of n samples, each at most Film::kMaxSample = 2^35, in fixed point with `bits`
// fractional bits (squares: 2^70 per sample).
u128 max_sum(std::uint64_t n, int exponent, int bits) { return u128(n) << (exponent + bits); }

[[noreturn]] void impossible(const std::string& path, const Film& film, std::size_t i, int c, std::uint64_t n,
                             const char* why) {
  static const char* ch = "RGB";
  char where[96];
  std::snprintf(where, sizeof where, "pixel (%zu, %zu) %c: ", i % std::size_t(film.width()),
                i / std::size_t(film.width()), ch[c]);
  throw IoError(path + ": " + where + "impossible sums for " + std::to_string(n) + " samples (" + why +
                "): the file is damaged or was edited");
}
}  // namespace

std::string partial_checksum(const std::map<std::string, std::string>& attrs, const std::array<int, 4>& window,
                             const std::vector<const std::uint32_t*>& planes, std::size_t plane_size) {
  std::uint64_t h = kFnvBasis;
  for (const auto& [k, v] : attrs)
    if (k != kChecksumKey) mix_bytes(h, k), mix_bytes(h, v);
  for (int x : window) mix(h, std::uint32_t(x));
  for (const std::uint32_t* p : planes)
    for (std::size_t i = 0; i < plane_size; ++i) mix(h, p[i]);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  return hex;
}

void check_partial_sums(const std::string& path, const Film& film, std::uint64_t begin, std::uint64_t end) {
  const std::uint64_t n = end - begin, n_odd = end / 2 - begin / 2, n_even = n - n_odd;  // odd k < x: x / 2
  const long double resolution2 = 0x1p-32L;  // truncation of each square, Film::kSquareBits
  for (std::size_t i = 0; i < film.size(); ++i) {
    const PixelSums& p = film.sums(i);
    for (int c = 0; c < 3; ++c) {
      if (p.odd[c] > p.s[c]) impossible(path, film, i, c, n, "the odd samples' sum exceeds the sum");
      if (p.odd[c] > max_sum(n_odd, 35, Film::kValueBits) || p.s[c] - p.odd[c] > max_sum(n_even, 35, Film::kValueBits))
        impossible(path, film, i, c, n, "a sum above 2^35 per sample");
      if (p.s2[c] > max_sum(n, 70, Film::kSquareBits)) impossible(path, film, i, c, n, "a sum of squares above 2^70 per sample");
      // Cauchy-Schwarz, (sum x)^2 <= n sum x^2, with each square truncated by at most 2^-32; and
      // x^2 <= 2^35 x for x <= 2^35, with each value truncated by at most 2^-64.
      const long double s = std::ldexp((long double)p.s[c], -Film::kValueBits);
      const long double q = std::ldexp((long double)p.s2[c], -Film::kSquareBits);
      const long double slack = 1 + 1e-12L;
      if (s * s > (long double)n * (q + (long double)n * resolution2) * slack)
        impossible(path, film, i, c, n, "the sum of squares is too small for the sum");
      if (q > 0x1p35L * (s + (long double)n * 0x1p-64L) * slack)
        impossible(path, film, i, c, n, "the sum of squares is too large for the sum");
    }
  }
}

}  // namespace rendeq
