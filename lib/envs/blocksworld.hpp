#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/tabular_model.hpp"
#include "envs/stacks.hpp"
#include "envs/tabular_episode.hpp"

namespace marl::envs {

struct BlocksWorldDef {
  enum class Variant {
    // The report's model (section 4.1, Figures 2 and 3): n blocks on n floor slots. Actions:
    // do-nothing; unstack(b), moving a top block b whose stack has at least two blocks to the
    // nearest free slot (ties to the left); stack(b, slot), putting a top block b on the stack at
    // another slot (empty or not). With probability `drop` the moved block falls instead onto the
    // left or right neighbour of its target slot (half each); at the first or last slot the one
    // neighbour takes the whole drop probability, and with a single slot it cannot fall. Every
    // step pays step_reward, reaching the goal adds goal_reward and ends the episode.
    Report,
    // RLPy's BlocksWorld: block i on block j or on the table, n^2 actions "move A onto B"
    // (A onto A means onto the table) for clear blocks; with probability `drop` the block falls
    // on the table instead. As in RLPy the goal step pays goal_reward and every other step
    // step_reward (not both), gamma 1; the goal is the tower 0, 1, ..., n-1 from the table up.
    Rlpy,
  };
  Variant variant = Variant::Report;
  int blocks = 4;
  double drop = 0.1;
  double goal_reward = 1.0;
  double step_reward = -0.01;
  Stacks goal;               ///< Report: one list per slot; Rlpy: the stacks (order irrelevant)
  bool random_start = true;  ///< uniform over non-goal states
  Stacks start;              ///< when not random
  int max_steps = 100;
};

/// Number of states: Report (2n - 1)! / (n - 1)! (n labelled blocks in n ordered stacks on
/// distinguishable slots); Rlpy the number of sets of lists of n labelled blocks (OEIS A000262).
std::uint64_t blocksworld_state_count(BlocksWorldDef::Variant variant, int blocks);

/// The constant model with a perfect state index: rank/unrank between configurations and
/// 0..|S|-1 (Report: closed form, heights composition x permutation; Rlpy: a sorted table).
class BlocksWorldModel final : public TabularModel {
 public:
  /// A configuration without heap storage (at most 8 blocks): the blocks of each stack, bottom to
  /// top. Building the explicit model visits every (state, action) pair, millions of them at six
  /// blocks, so ranking, unranking and moving work on this rather than on Stacks.
  struct Layout {
    static constexpr int kMax = 8;
    int stacks = 0;  ///< Report: the n slots; Rlpy: the non-empty stacks
    std::array<std::int8_t, kMax> height{};
    std::array<std::array<std::int8_t, kMax>, kMax> block{};
  };

  explicit BlocksWorldModel(BlocksWorldDef def);

  const BlocksWorldDef& def() const { return def_; }
  int blocks() const { return def_.blocks; }
  int rank(const Stacks& stacks) const;
  Stacks unrank(int state) const;
  int goal_state() const { return goal_; }
  bool action_valid(int state, int action) const override;

  /// TabularModel
  int num_states() const override { return num_states_; }
  int num_actions() const override { return num_actions_; }
  void transitions(int state, int action, std::vector<Transition>& out) const override;
  bool is_terminal(int state) const override { return state == goal_; }
  std::vector<std::pair<int, double>> initial_distribution() const override;
  /// Report: per block its slot and its level (0 = on the floor). Rlpy: per block what it is on
  /// (-1 the table).
  std::vector<std::string> state_columns() const override;
  std::vector<std::int64_t> state_coordinates(int state) const override;
  std::string action_name(int action) const override;
  std::string render_policy(std::span<const int> greedy,
                            std::span<const double> values) const override;

 private:
  /// At most three outcomes of an action (the intended one and two drops).
  struct Outcomes {
    int count = 0;
    std::array<Layout, 3> layout;
    std::array<double, 3> probability{};
  };
  /// The outcomes (configurations and probabilities) of an action, before ranking.
  void outcomes(const Layout& s, int action, Outcomes& out) const;
  int rank(const Layout& layout) const;
  Layout unrank_layout(int state) const;
  /// unrank_layout of the state asked last in this thread, kept: the explicit model asks for
  /// every action of a state in turn.
  const Layout& layout_of(int state) const;
  std::uint64_t rlpy_key(const Layout& layout) const;
  std::uint64_t compositions(int total, int parts) const {
    return compositions_[static_cast<std::size_t>(total)][static_cast<std::size_t>(parts)];
  }

  BlocksWorldDef def_;
  int num_states_ = 0;
  int num_actions_ = 0;
  int goal_ = 0;
  int start_ = -1;
  std::vector<std::uint64_t> rlpy_keys_;  ///< sorted, Rlpy only
  /// compositions_[total][parts] and factorials_[k] for the Report ranking.
  std::array<std::array<std::uint64_t, Layout::kMax + 1>, Layout::kMax + 1> compositions_{};
  std::array<std::uint64_t, Layout::kMax + 1> factorials_{};
  std::uint64_t id_;  ///< tells this model's cached layout from another's
};

class BlocksWorld final : public TabularEpisode {
 public:
  explicit BlocksWorld(std::shared_ptr<const BlocksWorldModel> model);

  const BlocksWorldModel& model() const { return *model_; }

  int num_agents() const override { return 1; }
  int num_actions(int) const override { return model_->num_actions(); }
  /// Per block its slot (Report) or the block it is on (Rlpy), then its level; -1 for the table.
  std::vector<int> observation_shape(int) const override { return {2 * model_->blocks()}; }
  std::vector<int> state_shape() const override { return {2 * model_->blocks()}; }
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override { observe(0, out); }
  int step_limit() const override { return model_->def().max_steps; }
  const TabularModel* tabular_model() const override { return model_.get(); }
  /// 1 where the action can change the configuration; invalid actions leave it unchanged.
  void action_mask(int agent, std::span<std::uint8_t> mask) const override;

 private:
  std::shared_ptr<const BlocksWorldModel> model_;
};

}  // namespace marl::envs
