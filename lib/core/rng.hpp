#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace marl {

/// xoshiro256** with our own distributions, so a seed gives the same numbers on every standard
/// library (std::uniform_real_distribution and friends are implementation-defined).
/// There is no global generator: every function that draws takes an Rng&.
class Rng {
 public:
  /// A generator seeded with `seed`.
  explicit Rng(std::uint64_t seed);

  /// The next 64 random bits.
  std::uint64_t next_u64();
  /// Uniform on [0, 1) with 53 random bits.
  double uniform();
  /// Uniform integer in [0, n); n > 0. Unbiased (Lemire's multiply-and-reject).
  std::uint64_t below(std::uint64_t n);
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller; one draw of two uniforms per value, no hidden cached state).
  double normal();
  /// Index drawn with the given probabilities (which must sum to about 1; the last index absorbs
  /// rounding so a draw never falls off the end).
  int categorical(std::span<const double> probabilities);

  /// Whether two generators are in the same state (will draw the same numbers).
  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  std::array<std::uint64_t, 4> s_;
};

/// The `index`-th of a family of independent generators sharing `seed` (an evaluation's episodes:
/// each its own stream, so that they can run on any threads in any order and draw the same).
Rng substream(std::uint64_t seed, std::uint64_t index);

/// One experiment seed, many independent named streams ("environment", "evaluation",
/// "exploration", "replay", "init"). A stream depends only on (seed, name): adding a new stream
/// or drawing more from one never shifts the numbers of another.
class RngStreams {
 public:
  /// The streams of the run's seed.
  explicit RngStreams(std::uint64_t seed) : seed_(seed) {}

  /// The run's seed.
  std::uint64_t seed() const { return seed_; }
  /// A fresh generator at the start of the named stream; calling it twice gives equal generators.
  Rng stream(std::string_view name) const;

 private:
  std::uint64_t seed_;
};

}  // namespace marl
