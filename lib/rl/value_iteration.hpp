#pragma once

#include <vector>

#include "core/algorithm.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {

struct ValueIterationDef {
  double gamma = 0.9;
  double eta = 1e-6;  ///< stop when max |Q_{l+1} - Q_l| < eta
  int max_iterations = 1000;
};

/// Q-value iteration over an explicit model (report Algorithm 1). Logs one curve row per sweep:
/// the Bellman residual, the estimated value of the start distribution and the greedy policy's
/// evaluation return; writes values.csv and policy.txt.
class ValueIteration final : public Algorithm {
 public:
  /// Compiles the model on up to `threads` threads (the same bytes for any number).
  ValueIteration(const TabularModel& model, ValueIterationDef def, int threads = 1);

  void run(RunContext& ctx) override;
  /// The greedy policy saved in values.csv.
  bool can_evaluate_saved() const override { return true; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override {
    return evaluate_tabular_policy(model_, read_tabular_policy(run_dir, model_), env, rngs,
                                   episodes, def_.gamma);
  }

  /// The final Q table, row-major (state, action).
  const std::vector<double>& q() const { return q_; }

 private:
  const TabularModel& model_;
  ValueIterationDef def_;
  CompiledModel compiled_;
  std::vector<double> q_;
};

}  // namespace marl::rl
