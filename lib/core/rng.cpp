#include "core/rng.hpp"

#include <bit>
#include <cmath>

namespace marl {

namespace {
__extension__ typedef unsigned __int128 uint128;

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}
}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& word : s_) word = splitmix64(x);
}

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = std::rotl(s_[3], 45);
  return result;
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1], so the logarithm is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

std::uint64_t Rng::below(std::uint64_t n) {
  uint128 m = static_cast<uint128>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = -n % n;
    while (low < threshold) {
      m = static_cast<uint128>(next_u64()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

int Rng::categorical(std::span<const double> probabilities) {
  const double u = uniform();
  double cumulative = 0.0;
  const int last = static_cast<int>(probabilities.size()) - 1;
  for (int i = 0; i < last; ++i) {
    cumulative += probabilities[static_cast<std::size_t>(i)];
    if (u < cumulative) return i;
  }
  return last;
}

Rng substream(std::uint64_t seed, std::uint64_t index) {
  // Two rounds of splitmix64 decorrelate neighbouring indices before Rng's own seeding.
  std::uint64_t x = seed;
  std::uint64_t y = splitmix64(x) ^ index;
  return Rng(splitmix64(y));
}

Rng RngStreams::stream(std::string_view name) const {
  std::uint64_t x = seed_;
  const std::uint64_t a = splitmix64(x);
  return Rng(a ^ fnv1a(name));
}

}  // namespace marl
