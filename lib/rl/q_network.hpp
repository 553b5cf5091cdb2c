#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "core/joint_action_space.hpp"
#include "core/rng.hpp"
#include "nn/network.hpp"
#include "nn/topology.hpp"

namespace marl::rl {

/// What a Q-network reads of an environment: its global state, a one-hot of its tabular state, or
/// what the agents observe (their observations one after another, agent 0 first: a partially
/// observed task, and the only input observation.history stacks).
enum class QInput { State, OneHot, Observations };

/// A network that gives Q over an environment's joint action, shared by the deep learners: the
/// encoding of the environment as network input (QInput), the decoding of a joint action into one
/// action per agent (agent 0 fastest, as in the tabular models), and the greedy policy.
class QNetwork {
 public:
  QNetwork(const Environment& env, const nn::NetworkDef& spec, QInput input);

  int input_size() const { return input_size_; }
  /// (channels, height, width) of a 3-dimensional state (pixels), else (input_size, 1, 1).
  const nn::Shape& input_shape() const { return input_shape_; }
  int joint_actions() const { return static_cast<int>(space_.size()); }
  const JointActionSpace& action_space() const { return space_; }
  nn::Network<float>& net() { return *net_; }
  const nn::Network<float>& net() const { return *net_; }

  void encode(const Environment& env, std::span<float> out) const;
  void decode_action(int joint, std::span<int> per_agent) const;
  /// The argmax of Q in the environment's state, among the valid joint actions where the
  /// environment forbids masked actions.
  int greedy(const Environment& env);
  /// The greedy action of every environment of `envs` into `actions`, in one forward: the
  /// actions greedy() gives one at a time, the same bytes (a column's outputs do not depend on
  /// the batch).
  void greedy_all(std::span<const Environment* const> envs, std::span<int> actions);
  JointPolicy greedy_policy();
  /// Writes the valid joint actions of the environment's state (every agent's action allowed by
  /// its mask) into `mask`, joint_actions() entries.
  void joint_mask(const Environment& env, std::span<std::uint8_t> mask) const;
  /// The best valid joint action of column `k` of q (joint_actions() x columns) for `env`'s
  /// state.
  int best_of(nn::ConstRef<float> q, Eigen::Index k, const Environment& env);
  /// A uniformly drawn valid joint action (each agent's action uniform among its valid ones).
  int random_valid(const Environment& env, Rng& rng) const;

  /// An independent copy with these parameters (its own activations and scratch), for another
  /// thread of an evaluation.
  std::unique_ptr<QNetwork> replica() const;

  /// Loads run_dir/model.bin; returns the greedy policy (a learner's load_policy).
  GreedyPolicy load_greedy(const std::filesystem::path& run_dir);

 private:
  struct Replica {};
  QNetwork(const QNetwork& source, Replica);

  QInput input_;
  JointActionSpace space_;
  int input_size_ = 1;
  nn::Shape input_shape_;
  nn::NetworkDef spec_;
  std::unique_ptr<nn::Network<float>> net_;
  nn::Matrix<float> single_, batch_;
  mutable std::vector<std::uint8_t> agent_mask_, joint_mask_;
  mutable std::vector<int> per_agent_;
};

}  // namespace marl::rl
