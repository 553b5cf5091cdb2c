#pragma once

#include <memory>

#include "core/algorithm.hpp"
#include "core/vector_environment.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/learner_parts.hpp"
#include "rl/q_network.hpp"

namespace marl::rl {

struct NfqDef {
  double gamma = 0.95;
  int iterations = 20;  ///< collect-then-refit rounds
  int episodes_per_iteration = 20;
  double epsilon = 0.2;  ///< exploration while collecting (the first round is random)
  int fit_epochs = 20;   ///< passes over the whole stored set per round
  int batch_size = 64;
  QInput input = QInput::State;  ///< what the network reads (QInput)
  CollectionDef collection;      ///< each round's episodes, K at a time on K copies
  nn::NetworkDef network;
  nn::OptimizerDef optimizer;
};

/// Neural fitted Q iteration (Riedmiller 2005; report section 4.11): every round collects episodes
/// into a growing set of transitions, freezes the targets r + gamma max_a' Q(s', a') of the whole
/// set under the current network, and refits the network to them for `fit_epochs` passes of
/// shuffled minibatches (masked squared error, eq. 4.14).
class Nfq final : public Algorithm {
 public:
  Nfq(const Environment& env, NfqDef def);

  void run(RunContext& ctx) override;
  bool reads_state() const override { return def_.input == QInput::State; }
  bool reads_observations() const override { return def_.input == QInput::Observations; }
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override;
  GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams& rngs) override;
  const nn::Network<float>& network() const { return q_.net(); }

 private:
  /// The growing set of transitions (s and s' of transition i at [i * d, (i + 1) * d)).
  struct Transitions {
    std::vector<float> states, next_states, rewards;
    std::vector<int> actions;
    std::vector<std::uint8_t> terminals;
    void append(const Transitions& more);
  };
  /// Round `it`'s episodes, in waves of one episode per copy (the last wave may use fewer), the
  /// actions of a step chosen in copy order, appended to `set` in copy order as a wave ends.
  void collect(VectorEnvironment& copies, int it, Rng& explore_rng, Transitions& set);
  /// The frozen targets r + gamma max_a' Q(s', a') of the whole set under the current network.
  void freeze_targets(const Transitions& set, std::vector<float>& targets);
  /// fit_epochs passes of shuffled minibatches towards `targets`; the summed loss, and the
  /// gradient steps taken in `steps`.
  double fit(const Transitions& set, const std::vector<float>& targets, Rng& shuffle_rng,
             long long& steps);

  NfqDef def_;
  QNetwork q_;
  std::unique_ptr<nn::Optimizer<float>> optimizer_;
};

}  // namespace marl::rl
