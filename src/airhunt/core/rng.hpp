#pragma once
/// @file
/// Seeded random streams. Every consumer draws from its own named stream derived from one episode
/// seed, so adding draws in one module never shifts another's numbers. The distributions are
/// implemented here (not std::uniform_real_distribution & co., whose output differs between
/// standard libraries), so a seed gives the same numbers on every platform.

#include <cstdint>
#include <string_view>

namespace airhunt {

/// SplitMix64 step: a good 64-bit mixer, used to derive stream seeds.
[[nodiscard]] constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// FNV-1a over a string, for turning a stream name into a number.
[[nodiscard]] constexpr std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

/// xoshiro256** generator with portable distributions. Satisfies UniformRandomBitGenerator.
class Rng {
 public:
  using result_type = std::uint64_t;
  explicit Rng(std::uint64_t seed = 0);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() { return Next(); }

  std::uint64_t Next();
  /// Uniform in [0, 1).
  double Uniform01();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  /// Uniform integer in [lo, hi] (inclusive, unbiased). Requires lo <= hi.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal (Box-Muller, both values used).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  /// True with probability p (clamped to [0, 1]).
  bool Bernoulli(double p);

 private:
  std::uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

/// Derives independent named streams from one seed: Stream("lidar") is the same for the same seed.
class RngStreams {
 public:
  explicit RngStreams(std::uint64_t seed) : seed_(seed) {}
  [[nodiscard]] std::uint64_t seed() const { return seed_; }
  [[nodiscard]] Rng Stream(std::string_view name) const { return Rng(SplitMix64(seed_ ^ HashName(name))); }
  [[nodiscard]] Rng Stream(std::string_view name, std::uint64_t index) const {
    return Rng(SplitMix64(SplitMix64(seed_ ^ HashName(name)) + index));
  }

 private:
  std::uint64_t seed_;
};

}  // namespace airhunt
