#pragma once
// Random numbers drawn per (pixel, sample, bounce, dimension slot): the samplers.
//
// Every use of a random number has a fixed slot (Dim) in its bounce, so a kernel that skips work (no
// NEE, no Russian roulette) draws exactly the same numbers for everything else, and every number is a
// pure function of (seed, pixel, sample index, bounce, slot): the image does not depend on the thread
// count, the pass split, the MPI rank count or a merge of sample ranges
// (docs/path-tracer.md, "Random numbers").
//
//  - independent: each bounce of each sample gets its own PCG32 generator [O'Neill 2014, "PCG: A
//    Family of Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
//    Generation"], its state a hash of (seed, pixel, sample, bounce).
//  - sobol (default): each (pixel, bounce, slot pair) draws from its own shuffled, Owen-scrambled 2D
//    Sobol sequence indexed by the sample number (math/sobol.hpp; pbrt-v4's PaddedSobolSampler, book
//    sec. 8.7). The samples are split into two interleaved replicas (even and odd sample indices), each
//    with its own scrambles, so that the error can be estimated from two independent randomizations
//    [Owen, "Monte Carlo theory, methods and examples", ch. 17] (film.hpp, qmc_variance).
#include <pcg_random.hpp>
#include <array>
#include <cstdint>
#include "rendeq/math/sobol.hpp"
#include "rendeq/math/vec.hpp"

namespace rendeq {

// 64-bit finaliser of MurmurHash3 [Appleby 2008, "MurmurHash3", fmix64].
inline std::uint64_t mix64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

// Converts 32 random bits to a float in [0, 1): the top 24 bits times 2^-24 [pbrt-v4, sec. B.2.2].
inline float to_unit_float(std::uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }

enum class SamplerKind { kSobol, kIndependent };
// Its name: sampler_name() and the name table in integrators/kinds.hpp.
// Number of independent randomizations the sobol sampler interleaves (sample index mod kReplicas).
inline constexpr int kReplicas = 2;

// Dimension slots of one bounce (the independent sampler's order of draws). The sobol sampler groups
// them in 2D streams: (FilmX, FilmY), (LightPick, Lobe), (LightU, LightV), (BsdfU, BsdfV) and the 1D
// stream Roulette.
enum Dim : int {
  kDimFilmX = 0, kDimFilmY,       // bounce 0 only: jitter inside the pixel
  kDimLightPick, kDimLightU, kDimLightV,  // next-event estimation
  kDimLobe, kDimBsdfU, kDimBsdfV,         // BSDF sampling
  kDimRoulette,                           // Russian roulette
  kDims
};

// What a sample's random numbers share over all its bounces, hashed once per camera path: the
// bounces' samplers derive from it with one more hash (BounceSampler), not three.
class SampleKey {
 public:
  SampleKey(SamplerKind kind, std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample) : kind_(kind) {
    if (kind == SamplerKind::kIndependent) {
      key_ = mix64(seed ^ mix64(pixel * 0x9E3779B97F4A7C15ULL ^ mix64(sample + 0x632BE59BD9B4E019ULL)));
    } else {
      // Replica r = sample mod 2 has its own scrambles; its points are indexed by sample / 2.
      rev_index_ = sobol::reverse_bits(std::uint32_t(sample / kReplicas));
      replica_ = std::uint32_t(sample % kReplicas);
      key_ = mix64(seed ^ (pixel * 0x9E3779B97F4A7C15ULL));
    }
  }

 private:
  friend class BounceSampler;
  SamplerKind kind_;
  std::uint32_t rev_index_ = 0, replica_ = 0;
  std::uint64_t key_ = 0;
};

class BounceSampler {
 public:
  BounceSampler(SamplerKind kind, std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample,
                std::uint32_t bounce)
      : BounceSampler(SampleKey(kind, seed, pixel, sample), bounce) {}
  BounceSampler(const SampleKey& k, std::uint32_t bounce) : kind_(k.kind_) {
    if (kind_ == SamplerKind::kIndependent) {
      // The bounce goes into the hashed state, not the PCG stream selector: PCG streams that share a
      // state are correlated [O'Neill 2014, sec. 4.3.2; Vigna 2018], which biased long paths.
      pcg32 rng(mix64(k.key_ ^ (0xD1B54A32D192ED03ULL * (std::uint64_t(bounce) + 1))));
      for (auto& v : u_) v = to_unit_float(rng());
    } else {
      rev_index_ = k.rev_index_;
      key_ = mix64(k.key_ ^ ((std::uint64_t(bounce) * kReplicas + k.replica_ + 1) * 0x632BE59BD9B4E019ULL));
    }
  }
  float get(Dim d) const {
    if (kind_ == SamplerKind::kIndependent) return u_[d];
    // 1D slots: one coordinate of a 2D stream (the light pick and the lobe share one).
    const sobol::StreamSeeds st = seeds(stream(d));
    const std::uint32_t j = sobol::shuffle(rev_index_, st.shuffle);
    return sobol::bits_to_unit(d == kDimLobe ? sobol::y_of(j, st.y) : sobol::x_of(j, st.x));
  }
  Vec2 get2(Dim d) const {
    if (kind_ == SamplerKind::kIndependent) return Vec2(u_[d], u_[d + 1]);
    const sobol::StreamSeeds st = seeds(stream(d));
    const std::uint32_t j = sobol::shuffle(rev_index_, st.shuffle);
    return Vec2(sobol::bits_to_unit(sobol::x_of(j, st.x)), sobol::bits_to_unit(sobol::y_of(j, st.y)));
  }

 private:
  static int stream(Dim d) {
    switch (d) {
      case kDimFilmX: case kDimFilmY: return 0;
      case kDimLightPick: case kDimLobe: return 1;
      case kDimLightU: case kDimLightV: return 2;
      case kDimBsdfU: case kDimBsdfV: return 3;
      default: return 4;
    }
  }
  sobol::StreamSeeds seeds(int stream) const {
    std::uint64_t h = mix64(key_ ^ (0xD1B54A32D192ED03ULL * (std::uint64_t(stream) + 1)));
    std::uint64_t h2 = h * 0x9E3779B97F4A7C15ULL;
    return {std::uint32_t(h), std::uint32_t(h >> 32), std::uint32_t(h2 >> 32)};
  }

  SamplerKind kind_;
  std::uint32_t rev_index_ = 0;  // the bit-reversed point index, shared by every stream
  std::uint64_t key_ = 0;
  std::array<float, kDims> u_{};
};

}  // namespace rendeq
