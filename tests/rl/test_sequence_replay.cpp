// The sequence replay's chunks (which steps, their burn-in, padding and bootstrap column) and the
// TD targets of a chunk, both against what is worked out by hand on small episodes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "rl/sequence_replay.hpp"

namespace marl::rl {
namespace {

// An observation that names its step: 100 * episode + step (one number).
std::vector<float> obs(int episode, int step) {
  return {static_cast<float>(100 * episode + step)};
}

const int kNoAction[1] = {0};
const float kNoReward[1] = {0.0f};

// Episode 1: steps 0..6, terminated at step 6. Episode 2: steps 0..2, truncated at step 2.
// Each step's action is its step index mod 3, its reward the step index.
void add_two_episodes(SequenceReplay& replay, int copy) {
  for (int t = 0; t < 7; ++t) {
    const int a = t % 3;
    const float r = static_cast<float>(t);
    replay.add(copy, obs(1, t), {&a, 1}, {&r, 1}, obs(1, t + 1), t == 6, t == 6);
  }
  for (int t = 0; t < 3; ++t) {
    const int a = t % 3;
    const float r = static_cast<float>(t);
    replay.add(copy, obs(2, t), {&a, 1}, {&r, 1}, obs(2, t + 1), false, t == 2);
  }
}

// What one sequence of a batch holds, read back column by column.
struct Chunk {
  std::vector<float> burn, inputs;
  std::vector<int> burn_resets, input_resets, valid, terminated;
  bool operator==(const Chunk&) const = default;
};

Chunk chunk_of(const SequenceBatch& b, int s) {
  Chunk c;
  for (int t = 0; t < b.burn_in; ++t) {
    c.burn.push_back(b.burn(0, static_cast<Eigen::Index>(t * b.sequences + s)));
    c.burn_resets.push_back(b.burn_resets[static_cast<std::size_t>(t * b.sequences + s)]);
  }
  for (int t = 0; t <= b.length; ++t) {
    c.inputs.push_back(b.inputs(0, static_cast<Eigen::Index>(t * b.sequences + s)));
    c.input_resets.push_back(b.input_resets[static_cast<std::size_t>(t * b.sequences + s)]);
    if (t < b.length) {
      c.valid.push_back(b.valid[b.index(t, s)]);
      c.terminated.push_back(b.terminated[b.index(t, s)]);
    }
  }
  return c;
}

TEST(SequenceReplay, ChunksStartAtMultiplesOfTheLengthWithTheirEpisodesBurnIn) {
  SequenceReplay replay(100, 1, 1, 0);
  add_two_episodes(replay, 0);
  // Length 3, burn-in 2: the ten steps fall in four chunks, drawn in proportion to their steps.
  const std::map<std::string, Chunk> expected = {
      {"e1 0-2", {{0, 0}, {100, 101, 102, 103}, {0, 0}, {1, 0, 0, 0}, {1, 1, 1}, {0, 0, 0}}},
      {"e1 3-5", {{101, 102}, {103, 104, 105, 106}, {1, 0}, {0, 0, 0, 0}, {1, 1, 1}, {0, 0, 0}}},
      // The last step terminates: padding after its bootstrap column.
      {"e1 6", {{104, 105}, {106, 107, 0, 0}, {1, 0}, {0, 0, 0, 0}, {1, 0, 0}, {1, 0, 0}}},
      // Truncated: the bootstrap column is the observation after the last step.
      {"e2 0-2", {{0, 0}, {200, 201, 202, 203}, {0, 0}, {1, 0, 0, 0}, {1, 1, 1}, {0, 0, 0}}}};
  std::map<std::string, int> drawn;
  SequenceBatch b;
  Rng rng(3);
  replay.sample(4000, {3, 2}, rng, b);
  for (int s = 0; s < b.sequences; ++s) {
    const Chunk c = chunk_of(b, s);
    std::string name;
    for (const auto& [n, e] : expected) {
      if (e == c) name = n;
    }
    ASSERT_FALSE(name.empty()) << "sequence " << s << " is no chunk of the episodes";
    ++drawn[name];
  }
  EXPECT_NEAR(drawn["e1 0-2"] / 4000.0, 0.3, 0.03);
  EXPECT_NEAR(drawn["e1 3-5"] / 4000.0, 0.3, 0.03);
  EXPECT_NEAR(drawn["e1 6"] / 4000.0, 0.1, 0.02);
  EXPECT_NEAR(drawn["e2 0-2"] / 4000.0, 0.3, 0.03);
}

TEST(SequenceReplay, EachCopyKeepsItsOwnEpisodesInOrder) {
  // Two copies' steps arrive interleaved; each chunk still holds one episode's steps in order.
  SequenceReplay replay(40, 2, 1, 0);
  for (int t = 0; t < 7; ++t) {
    for (int copy = 0; copy < 2; ++copy) {
      replay.add(copy, obs(1 + 2 * copy, t), kNoAction, kNoReward, obs(1 + 2 * copy, t + 1), false,
                 t == 6);
    }
  }
  SequenceBatch b;
  Rng rng(4);
  replay.sample(200, {7, 0}, rng, b);
  for (int s = 0; s < b.sequences; ++s) {
    const float first = b.inputs(0, s);
    ASSERT_TRUE(first == 100 || first == 300);
    for (int t = 0; t <= 7; ++t) {
      EXPECT_EQ(b.inputs(0, static_cast<Eigen::Index>(t * b.sequences + s)),
                first + static_cast<float>(t));
    }
  }
}

TEST(SequenceReplay, AnOverwrittenEpisodeStartClipsTheChunkToTheOldestStep) {
  SequenceReplay replay(5, 1, 1, 0);
  for (int t = 0; t < 8; ++t) {
    replay.add(0, obs(1, t), kNoAction, kNoReward, obs(1, t + 1), false, false);
  }
  // Steps 3..7 are kept; with length 4 the chunks are [3] (the rest of its chunk, from step 0,
  // is gone) and [4..7].
  SequenceBatch b;
  Rng rng(5);
  replay.sample(300, {4, 2}, rng, b);
  for (int s = 0; s < b.sequences; ++s) {
    const Chunk c = chunk_of(b, s);
    if (c.inputs[0] == 103) {
      EXPECT_EQ(c.inputs, (std::vector<float>{103, 104, 0, 0, 0}));
      EXPECT_EQ(c.valid, (std::vector<int>{1, 0, 0, 0}));
      EXPECT_EQ(c.input_resets[0], 1);  // no earlier step kept: a zero state
    } else {
      EXPECT_EQ(c.inputs, (std::vector<float>{104, 105, 106, 107, 108}));
      EXPECT_EQ(c.burn, (std::vector<float>{0, 103}));  // one step of burn-in is all there is
      EXPECT_EQ(c.burn_resets, (std::vector<int>{0, 1}));
    }
  }
}

TEST(SequenceTargets, NStepReturnsWithinAChunkAreTheHandComputedOnes) {
  // One chunk of length 3 with rewards 1, 2, 4, then a bootstrap column; two actions. gamma 0.5.
  SequenceBatch b;
  b.sequences = 1;
  b.length = 3;
  b.actions = {0, 1, 0};
  b.rewards = {1, 2, 4};
  b.valid = {1, 1, 1};
  b.terminated = {0, 0, 0};
  nn::Matrix<float> online(2, 4), target(2, 4);
  online << 0.5f, 3, 7, 1,  //
      2, 5, 6, 9;
  target << 10, 20, 30, 40,  //
      11, 19, 33, 38;
  SequenceTargets targets(0.5);
  nn::Matrix<float> y;
  std::vector<float> w;
  // One step: y_t = r_t + 0.5 max_a Q_target(s_{t+1}, a).
  targets.compute(b, online, target, 1, false, y, w);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * 20);
  EXPECT_FLOAT_EQ(y(0, 1), 2 + 0.5f * 33);
  EXPECT_FLOAT_EQ(y(0, 2), 4 + 0.5f * 40);
  // Two steps, the last one truncated to the one step left in the chunk.
  targets.compute(b, online, target, 2, false, y, w);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * 2 + 0.25f * 33);
  EXPECT_FLOAT_EQ(y(0, 1), 2 + 0.5f * 4 + 0.25f * 40);
  EXPECT_FLOAT_EQ(y(0, 2), 4 + 0.5f * 40);
  // Double DQN: the online network picks (column 2: action 0), the target values it (30).
  targets.compute(b, online, target, 2, true, y, w);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * 2 + 0.25f * 30);
  EXPECT_FLOAT_EQ(y(0, 2), 4 + 0.5f * 38);  // column 3: online prefers action 1
  // lambda-returns, from the end: G_2 = 4 + 0.5 * 40, G_1 = 2 + 0.5 (0.5 * 33 + 0.5 G_2),
  // G_0 = 1 + 0.5 (0.5 * 20 + 0.5 G_1); lambda 1 is the three-step return.
  targets.compute(b, online, target, 1, false, y, w, 0.5);
  EXPECT_FLOAT_EQ(y(0, 2), 24);
  EXPECT_FLOAT_EQ(y(0, 1), 16.25f);
  EXPECT_FLOAT_EQ(y(0, 0), 10.0625f);
  targets.compute(b, online, target, 1, false, y, w, 1.0);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * 2 + 0.25f * 4 + 0.125f * 40);
  // A termination at the last step stops the bootstrap; padding weighs nothing.
  b.valid = {1, 1, 0};
  b.terminated = {0, 1, 0};
  const auto sums = targets.compute(b, online, target, 3, false, y, w);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * 2);
  EXPECT_FLOAT_EQ(y(0, 1), 2);
  EXPECT_FLOAT_EQ(y(0, 2), online(0, 2));
  EXPECT_EQ(sums.valid, 2);
  EXPECT_EQ(w, (std::vector<float>{1.5f, 1.5f, 0.0f}));
  // ... for lambda-returns too: G_1 = 2, G_0 = 1 + 0.5 (0.5 * 20 + 0.5 * 2).
  targets.compute(b, online, target, 1, false, y, w, 0.5);
  EXPECT_FLOAT_EQ(y(0, 1), 2);
  EXPECT_FLOAT_EQ(y(0, 0), 1 + 0.5f * (10 + 1));
  EXPECT_FLOAT_EQ(y(0, 2), online(0, 2));
}

}  // namespace
}  // namespace marl::rl
