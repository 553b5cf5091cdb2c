#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/joint_action_space.hpp"
#include "core/tabular_model.hpp"

namespace marl::envs {

/// One stage of a matrix game: a reward for every agent under every joint action, and the stage
/// that joint action leads to (-1 ends the play).
struct MatrixGameStage {
  std::vector<double> rewards;  ///< [joint * agents + i]: agent i's reward under `joint`
  std::vector<int> next;        ///< [joint]: the next stage, or -1
};

/// A game file (configs/games/): the agents' action counts and the stages, stage 0 first.
struct MatrixGame {
  std::vector<int> actions;  ///< |A_i| per agent
  std::vector<MatrixGameStage> stages;
  std::string name;  ///< the game's name in the file, for messages
};

/// Reads a game file:
///
///   agents: 2
///   stages:
///     - payoff: [[11, -30, 0], [-30, 7, 6], [0, 0, 5]]   # payoff[a_0][a_1]: the team's
///     - payoff: [[[1, 0], [0, 1]], [[0, 1], [1, 0]]]      # or [a_0][a_1] -> [r_0, r_1]
///       next: [[1, 2], [1, 2]]                            # optional; -1 (the default) ends
///
/// A payoff nested `agents` deep is common: every agent receives payoff / agents, so the team
/// reward (their sum) is the payoff as published. One level deeper gives each agent its own
/// reward (a general-sum game). `next` is an integer or a tensor of the payoff's shape. Every
/// error names the file, line and column.
/// Refuses a cycle of stages (a play that could never end), naming the `next` that closes it.
MatrixGame load_matrix_game(const std::filesystem::path& path);

/// The stages of a cycle along `next` (each leads to the following, the last back to the
/// first), or none: a game without one ends every play.
std::vector<int> stage_cycle(const MatrixGame& game);

/// The most steps a play from stage 0 can take (std::invalid_argument for a cyclic game).
int longest_play(const MatrixGame& game);

/// The constant part of a repeated, possibly multi-stage matrix game: states are (repetition,
/// stage) pairs plus one terminal state; a play goes from stage 0 along `next` until -1, and
/// the game is played `repetitions` times per episode. Deterministic, so the tabular model gives
/// the exact team optimum for checking learners against the published answers.
class MatrixGameModel final : public TabularModel {
 public:
  /// Throws std::invalid_argument when the state count exceeds one million or the stages form
  /// a cycle.
  MatrixGameModel(MatrixGame game, int repetitions);

  const MatrixGame& game() const { return game_; }
  const JointActionSpace& space() const { return space_; }
  int num_agents() const { return space_.agents(); }
  int repetitions() const { return repetitions_; }
  int num_stages() const { return static_cast<int>(game_.stages.size()); }
  int terminal_state() const { return repetitions_ * num_stages(); }
  /// The most steps an episode can take: the longest play times the repetitions.
  int step_limit() const { return step_limit_; }
  /// The state after `joint` in (non-terminal) `state`, and the agents' rewards.
  int next_state(int state, int joint, std::span<double> rewards) const;

  int num_states() const override { return terminal_state() + 1; }
  int num_actions() const override { return joint_actions_; }
  void transitions(int state, int action, std::vector<Transition>& out) const override;
  bool is_terminal(int state) const override { return state == terminal_state(); }
  std::vector<std::pair<int, double>> initial_distribution() const override { return {{0, 1.0}}; }
  std::vector<std::string> state_columns() const override { return {"repetition", "stage"}; }
  std::vector<std::int64_t> state_coordinates(int state) const override;
  std::string action_name(int action) const override;
  void joint_action(int action, std::span<int> per_agent) const override {
    space_.decode(action, per_agent);
  }
  std::string render_policy(std::span<const int> greedy,
                            std::span<const double> values) const override;

 private:
  MatrixGame game_;
  int repetitions_;
  JointActionSpace space_;
  int joint_actions_;
  int step_limit_ = 0;
};

/// The episode state of a matrix game. Every agent observes, and the global state is, the
/// one-hot of the current (repetition, stage): the game is fully observable, so what it checks is
/// coordination, not inference.
class MatrixGameEnv final : public Environment {
 public:
  explicit MatrixGameEnv(std::shared_ptr<const MatrixGameModel> model);

  int num_agents() const override { return model_->num_agents(); }
  int num_actions(int agent) const override { return model_->space().actions(agent); }
  std::vector<int> observation_shape(int) const override { return {model_->terminal_state()}; }
  std::vector<int> state_shape() const override { return {model_->terminal_state()}; }
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override;
  /// A bound, not a cap: the stages lead forward (the loader refuses a cycle), so every episode
  /// terminates within it.
  int step_limit() const override { return model_->step_limit(); }
  const TabularModel* tabular_model() const override { return model_.get(); }
  int tabular_state() const override { return state_; }
  void set_tabular_state(int state) override;

 private:
  std::shared_ptr<const MatrixGameModel> model_;
  int state_ = 0;
};

}  // namespace marl::envs
