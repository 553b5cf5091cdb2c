#include "envs/blocksworld.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <set>

namespace marl::envs {
namespace {

BlocksWorldModel model(BlocksWorldDef::Variant variant, int n, double drop = 0.1) {
  BlocksWorldDef def;
  def.variant = variant;
  def.blocks = n;
  def.drop = drop;
  return BlocksWorldModel(def);
}

// Brute force, independent of the ranking: every assignment of blocks to slots with an order
// within each slot (Report), every "block i is on j or on the table" vector that forms chains
// (Rlpy).
std::uint64_t count_by_enumeration(BlocksWorldDef::Variant variant, int n) {
  if (variant == BlocksWorldDef::Variant::Report) {
    std::uint64_t count = 0;
    std::vector<int> slot(static_cast<std::size_t>(n));
    std::function<void(int)> assign = [&](int b) {
      if (b == n) {
        // Orders within each slot: product of (size)!.
        std::vector<int> size(static_cast<std::size_t>(n), 0);
        for (int s : slot) ++size[static_cast<std::size_t>(s)];
        std::uint64_t orders = 1;
        for (int k : size) {
          for (int i = 2; i <= k; ++i) orders *= static_cast<std::uint64_t>(i);
        }
        count += orders;
        return;
      }
      for (int s = 0; s < n; ++s) {
        slot[static_cast<std::size_t>(b)] = s;
        assign(b + 1);
      }
    };
    assign(0);
    return count;
  }
  std::uint64_t count = 0;
  std::vector<int> on(static_cast<std::size_t>(n));
  std::function<void(int)> choose = [&](int b) {
    if (b == n) {
      std::vector<int> below(static_cast<std::size_t>(n), 0);
      for (int i = 0; i < n; ++i) {
        if (on[static_cast<std::size_t>(i)] != i &&
            ++below[static_cast<std::size_t>(on[static_cast<std::size_t>(i)])] > 1)
          return;
      }
      for (int i = 0; i < n; ++i) {  // no cycles: following "on" reaches the table
        int x = i, steps = 0;
        while (on[static_cast<std::size_t>(x)] != x && steps++ <= n)
          x = on[static_cast<std::size_t>(x)];
        if (steps > n) return;
      }
      ++count;
      return;
    }
    for (int j = 0; j < n; ++j) {
      on[static_cast<std::size_t>(b)] = j;
      choose(b + 1);
    }
  };
  choose(0);
  return count;
}

TEST(BlocksWorld, StateCountsMatchEnumeration) {
  for (auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    for (int n = 1; n <= 5; ++n) {
      EXPECT_EQ(blocksworld_state_count(variant, n), count_by_enumeration(variant, n)) << n;
      // One block has one state, the goal: the model refuses it (nothing to plan).
      if (n == 1) {
        EXPECT_THROW(model(variant, n), std::invalid_argument);
        continue;
      }
      EXPECT_EQ(static_cast<std::uint64_t>(model(variant, n).num_states()),
                blocksworld_state_count(variant, n));
    }
  }
  // The report's Figure 3 values and OEIS A000262.
  EXPECT_EQ(blocksworld_state_count(BlocksWorldDef::Variant::Report, 6), 332640u);
  EXPECT_EQ(blocksworld_state_count(BlocksWorldDef::Variant::Rlpy, 6), 4051u);
}

TEST(BlocksWorld, RankUnrankRoundTripsOverAllStates) {
  for (auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    for (int n = 2; n <= 5; ++n) {
      const auto m = model(variant, n);
      std::set<std::vector<std::vector<int>>> seen;
      for (int s = 0; s < m.num_states(); ++s) {
        const Stacks stacks = m.unrank(s);
        ASSERT_EQ(m.rank(stacks), s) << "n=" << n << " " << format_stacks(stacks);
        EXPECT_TRUE(seen.insert(stacks).second) << "two states unrank to the same stacks";
      }
    }
  }
}

TEST(BlocksWorld, EveryRowIsADistributionAndTheGoalAbsorbs) {
  for (auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    const auto m = model(variant, 4, 0.2);
    std::vector<Transition> out;
    for (int s = 0; s < m.num_states(); ++s) {
      for (int a = 0; a < m.num_actions(); ++a) {
        m.transitions(s, a, out);
        double total = 0;
        for (const auto& t : out) {
          ASSERT_TRUE(std::isfinite(t.reward));
          total += t.probability;
        }
        ASSERT_NEAR(total, 1.0, 1e-12);
        if (m.is_terminal(s)) {
          ASSERT_EQ(out.size(), 1u);
          ASSERT_EQ(out[0].next_state, s);
          ASSERT_EQ(out[0].reward, 0.0);
        }
      }
    }
  }
}

TEST(BlocksWorld, ReportDynamicsAndEdgeCases) {
  const auto m = model(BlocksWorldDef::Variant::Report, 4, 0.2);
  std::vector<Transition> out;
  auto probability_of = [&](const std::string& stacks) {
    const int target = m.rank(parse_stacks(stacks, 4, 4));
    double p = 0;
    for (const auto& t : out) p += t.next_state == target ? t.probability : 0.0;
    return p;
  };
  // unstack(3) from slot 1 of "0 | 1 2 3 | | ": the nearest free slot is 2 (distance 1, right;
  // slot 0 is taken); a drop goes to slot 1 (back, unchanged) or slot 3.
  const int s = m.rank(parse_stacks("0 | 1 2 3 | |", 4, 4));
  m.transitions(s, 1 + 3, out);
  EXPECT_DOUBLE_EQ(probability_of("0 | 1 2 | 3 |"), 0.8);
  EXPECT_DOUBLE_EQ(probability_of("0 | 1 2 3 | |"), 0.1);
  EXPECT_DOUBLE_EQ(probability_of("0 | 1 2 | | 3"), 0.1);
  // stack(0, slot 3) at the right edge: the only neighbour (slot 2) takes the whole drop.
  m.transitions(s, 1 + 4 + 0 * 4 + 3, out);
  EXPECT_DOUBLE_EQ(probability_of(" | 1 2 3 | | 0"), 0.8);
  EXPECT_DOUBLE_EQ(probability_of(" | 1 2 3 | 0 |"), 0.2);
  // Invalid: 1 is not on top; 0 is alone on the floor (unstack); 0 to its own slot.
  EXPECT_FALSE(m.action_valid(s, 1 + 1));
  EXPECT_FALSE(m.action_valid(s, 1 + 0));
  EXPECT_FALSE(m.action_valid(s, 1 + 4 + 0 * 4 + 0));
  EXPECT_FALSE(m.action_valid(s, 0));  // do-nothing
  EXPECT_TRUE(m.action_valid(s, 1 + 4 + 3 * 4 + 0));
  m.transitions(s, 1 + 1, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].next_state, s);
  // The goal pays step + goal reward.
  const int near = m.rank(parse_stacks("0 1 2 | 3 | |", 4, 4));
  m.transitions(near, 1 + 4 + 3 * 4 + 0, out);
  for (const auto& t : out) {
    if (t.next_state == m.goal_state()) {
      EXPECT_DOUBLE_EQ(t.probability, 0.8);
      EXPECT_DOUBLE_EQ(t.reward, -0.01 + 1.0);
    }
  }
}

TEST(BlocksWorld, RlpyDynamicsMatchRlpy) {
  const auto m = model(BlocksWorldDef::Variant::Rlpy, 3, 0.3);
  std::vector<Transition> out;
  const int all_on_table = m.rank(parse_stacks("0 | 1 | 2", 3, 0));
  // Move 1 onto 0: 0.7 nominal, 0.3 dropped on the table (unchanged here).
  m.transitions(all_on_table, 1 * 3 + 0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].probability, 0.7);
  EXPECT_EQ(out[0].next_state, m.rank(parse_stacks("0 1 | 2", 3, 0)));
  EXPECT_DOUBLE_EQ(out[0].reward, -0.01);
  // The goal step pays the goal reward only (RLPy's convention).
  const int almost = m.rank(parse_stacks("0 1 | 2", 3, 0));
  m.transitions(almost, 2 * 3 + 1, out);
  EXPECT_EQ(out[0].next_state, m.goal_state());
  EXPECT_DOUBLE_EQ(out[0].reward, 1.0);
  // Moving a block that sits on the table to the table, or a covered block, does nothing.
  EXPECT_FALSE(m.action_valid(all_on_table, 0 * 3 + 0));
  EXPECT_FALSE(m.action_valid(almost, 0 * 3 + 2));
  EXPECT_TRUE(m.action_valid(almost, 1 * 3 + 1));  // 1 to the table
}

// Every (state, action) row of both variants, 2 to 5 blocks, with and without drops: validity,
// next states, probabilities and rewards, folded into one hash pinned from the Stacks-based model
// that the allocation-free one replaced (the tests above check those rows against the rules).
TEST(BlocksWorld, TransitionsAreThoseOfTheStacksModel) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](std::uint64_t v) {
    for (int k = 0; k < 8; ++k) {
      h ^= (v >> (8 * k)) & 0xff;
      h *= 1099511628211ULL;
    }
  };
  std::vector<Transition> out;
  for (const auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    for (int n = 2; n <= 5; ++n) {
      for (const double drop : {0.0, 0.1}) {
        const BlocksWorldModel m = model(variant, n, drop);
        for (int s = 0; s < m.num_states(); ++s) {
          for (int a = 0; a < m.num_actions(); ++a) {
            mix(m.action_valid(s, a));
            m.transitions(s, a, out);
            for (const Transition& t : out) {
              mix(static_cast<std::uint64_t>(t.next_state));
              mix(std::bit_cast<std::uint64_t>(t.probability));
              mix(std::bit_cast<std::uint64_t>(t.reward));
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(h, 14418067475101329833ULL);
}

// The mask, decided from the heights alone, against its definition: an action is masked exactly
// when its one outcome is the state itself.
TEST(BlocksWorld, ValidityIsWhetherTheActionChangesTheState) {
  std::vector<Transition> out;
  for (const auto variant : {BlocksWorldDef::Variant::Report, BlocksWorldDef::Variant::Rlpy}) {
    for (int n = 2; n <= 5; ++n) {
      for (const double drop : {0.0, 0.1}) {
        const BlocksWorldModel m = model(variant, n, drop);
        int masked = 0;
        for (int s = 0; s < m.num_states(); ++s) {
          if (m.is_terminal(s)) continue;
          for (int a = 0; a < m.num_actions(); ++a) {
            m.transitions(s, a, out);
            const bool stays = out.size() == 1 && out[0].next_state == s;
            ASSERT_EQ(m.action_valid(s, a), !stays)
                << n << " blocks, state " << s << ", action " << a;
            masked += stays ? 1 : 0;
          }
        }
        EXPECT_GT(masked, 0);
      }
    }
  }
}

TEST(BlocksWorld, EnvironmentExposesTheActionMask) {
  BlocksWorldDef def;
  def.blocks = 3;
  def.random_start = false;
  def.start = parse_stacks("0 1 | 2 |", 3, 3);
  BlocksWorld env(std::make_shared<const BlocksWorldModel>(def));
  Rng rng(1);
  env.reset(rng);
  std::vector<std::uint8_t> mask(13);
  const Environment& generic = env;
  generic.action_mask(0, mask);
  // Valid: unstack 1; stack 1 on slots 1, 2; stack 2 on slots 0, 2. Nothing else.
  const std::vector<int> valid = {1 + 1, 4 + 1 * 3 + 1, 4 + 1 * 3 + 2, 4 + 2 * 3 + 0,
                                  4 + 2 * 3 + 2};
  for (int a = 0; a < 13; ++a) {
    const bool expected = std::find(valid.begin(), valid.end(), a) != valid.end();
    EXPECT_EQ(mask[static_cast<std::size_t>(a)], expected ? 1 : 0) << a;
  }
}

TEST(BlocksWorld, ParsesStacksWithClearErrors) {
  EXPECT_EQ(format_stacks(parse_stacks("0 1 | | 2", 3, 3)), "0 1 | | 2");
  EXPECT_EQ(format_stacks(parse_stacks("0 1", 3 - 1, 3)), "0 1 | |");
  auto error = [](const std::string& text) {
    try {
      parse_stacks(text, 3, 3);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("0 1 | 1 2"), "block 1 appears twice");
  EXPECT_EQ(error("0 1"), "block 2 is missing");
  EXPECT_EQ(error("0 x 1 2"), "'x' is not a block number (0 to 2)");
  EXPECT_EQ(error("0 | 1 | 2 |"), "more stacks than the 3 slots");
}

}  // namespace
}  // namespace marl::envs
