// The sum tree and experience replay against direct computations.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "rl/replay.hpp"
#include "rl/sum_tree.hpp"

namespace marl::rl {
namespace {

TEST(SumTree, PrefixSearchMatchesALinearScan) {
  Rng rng(1);
  for (std::size_t capacity : {1u, 2u, 7u, 64u, 1000u}) {
    SumTree tree(capacity);
    std::vector<double> values(capacity);
    for (std::size_t i = 0; i < capacity; ++i) {
      values[i] = rng.bernoulli(0.2) ? 0.0 : rng.uniform() * 10;
      tree.set(i, values[i]);
    }
    const double total = std::accumulate(values.begin(), values.end(), 0.0);
    ASSERT_NEAR(tree.total(), total, 1e-9 * std::max(1.0, total));
    if (total == 0) continue;
    for (int trial = 0; trial < 2000; ++trial) {
      const double mass = rng.uniform() * total;
      std::size_t expected = 0;
      double prefix = 0;
      for (std::size_t i = 0; i < capacity; ++i) {
        if (values[i] > 0 && mass < prefix + values[i]) {
          expected = i;
          break;
        }
        prefix += values[i];
        if (values[i] > 0) expected = i;
      }
      ASSERT_EQ(tree.find(mass), expected) << "capacity " << capacity << " mass " << mass;
    }
    EXPECT_EQ(tree.min(), *std::min_element(values.begin(), values.end()));
    // The batched search gives the single search's answer for every mass, edges included.
    std::vector<double> masses = {0.0, total, total * 2, -1.0};
    while (masses.size() < 64) masses.push_back(rng.uniform() * total);
    std::vector<std::size_t> leaves(masses.size());
    tree.find_many(masses, leaves);
    for (std::size_t i = 0; i < masses.size(); ++i) {
      ASSERT_EQ(leaves[i], tree.find(masses[i])) << "mass " << masses[i];
    }
  }
}

// 10^6 prioritized draws against p_i / sum p: Pearson chi-square, 0.999 quantile.
TEST(Replay, PrioritizedSamplingFollowsThePriorities) {
  ReplayDef def;
  def.capacity = 50;
  def.prioritized = true;
  Replay replay(def, 1);
  const float obs[] = {0.0f};
  for (int i = 0; i < 50; ++i) replay.add(obs, 0, 0.0f, obs, false);
  std::vector<std::size_t> indices(50);
  std::vector<double> td(50);
  Rng rng(2);
  for (std::size_t i = 0; i < 50; ++i) {
    indices[i] = i;
    td[i] = rng.uniform() * 3;
  }
  replay.update_priorities(indices, td);
  std::vector<double> p(50);
  for (std::size_t i = 0; i < 50; ++i) p[i] = std::pow(td[i] + def.eps, def.alpha);
  const double total = std::accumulate(p.begin(), p.end(), 0.0);
  std::vector<int> counts(50);
  ReplaySample sample;
  const int batches = 31250;  // x 32 = 10^6 draws
  for (int b = 0; b < batches; ++b) {
    replay.sample(32, rng, sample);
    for (auto i : sample.indices) ++counts[i];
  }
  double chi2 = 0;
  const double n = batches * 32.0;
  for (std::size_t i = 0; i < 50; ++i) {
    const double e = n * p[i] / total;
    chi2 += (counts[i] - e) * (counts[i] - e) / e;
  }
  // Stratified sampling is less variable than multinomial, so the test is conservative.
  EXPECT_LT(chi2, 85.35);  // 49 degrees of freedom, 0.999 quantile
}

TEST(Replay, ImportanceWeightsMatchTheDefinition) {
  for (auto normalize : {ReplayDef::Normalize::Memory, ReplayDef::Normalize::Batch}) {
    ReplayDef def;
    def.capacity = 8;
    def.prioritized = true;
    def.alpha = 0.7;
    def.beta0 = 0.5;
    def.beta_steps = 4;
    def.normalize = normalize;
    Replay replay(def, 1);
    const float obs[] = {0.0f};
    for (int i = 0; i < 8; ++i) replay.add(obs, i, 0.0f, obs, false);
    const std::vector<std::size_t> idx = {0, 1, 2, 3, 4, 5, 6, 7};
    const std::vector<double> td = {0.1, 0.5, 1, 2, 0.2, 0.3, 4, 0.05};
    replay.update_priorities(idx, td);
    std::vector<double> p;
    for (double d : td) p.push_back(std::pow(d + def.eps, def.alpha));
    const double total = std::accumulate(p.begin(), p.end(), 0.0);
    Rng rng(3);
    ReplaySample s;
    for (int step = 0; step < 6; ++step) {
      const double beta = std::min(1.0, 0.5 + 0.5 * step / 4.0);
      EXPECT_DOUBLE_EQ(replay.beta(), beta);
      replay.sample(5, rng, s);
      double largest = 0;
      if (normalize == ReplayDef::Normalize::Memory) {
        largest = std::pow(8 * *std::min_element(p.begin(), p.end()) / total, -beta);
      } else {
        for (auto i : s.indices) largest = std::max(largest, std::pow(8 * p[i] / total, -beta));
      }
      for (std::size_t k = 0; k < 5; ++k) {
        const double w = std::pow(8 * p[s.indices[k]] / total, -beta) / largest;
        EXPECT_NEAR(s.weights[k], w, 1e-6);
        EXPECT_LE(s.weights[k], 1.0f + 1e-6f);
      }
    }
    EXPECT_DOUBLE_EQ(replay.beta(), 1.0);  // annealed to 1 and held there
  }
}

TEST(Replay, CapacityWrapsAroundFirstInFirstOut) {
  ReplayDef def;
  def.capacity = 3;
  Replay replay(def, 2);
  for (int i = 0; i < 5; ++i) {
    const float o[] = {static_cast<float>(i), 0.5f}, n[] = {static_cast<float>(i + 1), 0.5f};
    replay.add(o, i, static_cast<float>(10 * i), n, i == 4);
  }
  EXPECT_EQ(replay.size(), 3u);
  // Slots 0 and 1 were overwritten by transitions 3 and 4; slot 2 still holds transition 2.
  EXPECT_EQ(replay.action(0), 3);
  EXPECT_EQ(replay.action(1), 4);
  EXPECT_EQ(replay.action(2), 2);
  EXPECT_EQ(replay.observation(1)[0], 4.0f);
  EXPECT_EQ(replay.next_observation(1)[0], 5.0f);
  EXPECT_EQ(replay.reward(0), 30.0f);
  EXPECT_TRUE(replay.terminal(1));
  EXPECT_FALSE(replay.terminal(2));
  Rng rng(4);
  ReplaySample s;
  replay.sample(1000, rng, s);
  for (auto i : s.indices) EXPECT_LT(i, 3u);
}

TEST(Replay, NewTransitionsGetTheMaximumPriority) {
  ReplayDef def;
  def.capacity = 4;
  def.prioritized = true;
  Replay replay(def, 1);
  const float o[] = {0.0f};
  replay.add(o, 0, 0, o, false);
  const std::vector<std::size_t> i0 = {0};
  const std::vector<double> big = {9.0};
  replay.update_priorities(i0, big);
  replay.add(o, 1, 0, o, false);
  EXPECT_EQ(replay.priority(1), replay.priority(0));
  // Priorities are powers taken in single precision.
  EXPECT_NEAR(replay.priority(1), std::pow(9.0 + def.eps, def.alpha), 1e-6 * replay.priority(1));
}

}  // namespace
}  // namespace marl::rl
