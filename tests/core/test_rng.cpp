#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace marl {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, NamedStreamsAreReproducibleAndDistinct) {
  const RngStreams streams(7);
  Rng env1 = streams.stream("environment");
  Rng env2 = streams.stream("environment");
  Rng eval = streams.stream("evaluation");
  Rng other_seed = RngStreams(8).stream("environment");
  int equal_eval = 0, equal_seed = 0;
  for (int i = 0; i < 100; ++i) {
    const auto x = env1.next_u64();
    EXPECT_EQ(x, env2.next_u64());
    equal_eval += x == eval.next_u64();
    equal_seed += x == other_seed.next_u64();
  }
  EXPECT_EQ(equal_eval, 0);
  EXPECT_EQ(equal_seed, 0);
}

// Uniform on [0, 1): mean 1/2 and variance 1/12, checked at about 5 standard errors.
TEST(Rng, UniformMomentsMatch) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
}

// Pearson chi-square of below(7) against the uniform distribution; 6 degrees of freedom, the
// 0.999 quantile is 22.46.
TEST(Rng, BelowIsUniform) {
  Rng rng(2);
  const int k = 7, n = 70000;
  std::vector<int> counts(k);
  for (int i = 0; i < n; ++i) {
    const auto x = rng.below(k);
    ASSERT_LT(x, static_cast<std::uint64_t>(k));
    ++counts[x];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / double(k)) * (c - n / double(k)) / (n / double(k));
  EXPECT_LT(chi2, 22.46);
}

TEST(Rng, CategoricalFollowsProbabilities) {
  Rng rng(3);
  const std::vector<double> p = {0.1, 0.6, 0.3};
  const int n = 100000;
  std::vector<int> counts(3);
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(rng.categorical(p))];
  double chi2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double expected = n * p[static_cast<std::size_t>(i)];
    chi2 += (counts[static_cast<std::size_t>(i)] - expected) *
            (counts[static_cast<std::size_t>(i)] - expected) / expected;
  }
  EXPECT_LT(chi2, 13.82);  // 2 degrees of freedom, 0.999 quantile
}

}  // namespace
}  // namespace marl
