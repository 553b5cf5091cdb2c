#pragma once

#include <memory>
#include <vector>

#include "core/algorithm.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/features.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {

struct TbviDef {
  enum class Representation { Tabular, Linear, Network };
  double gamma = 0.9;
  double epsilon = 0.2;      ///< exploration of the trajectories
  double alpha = 1.0;        ///< step size (1 is exact for the tabular representation)
  int samples = 0;           ///< L1 next states drawn per visited (s, a); 0: the expectation
  double threshold = 0.005;  ///< converged when max |delta| of a trajectory stays below this...
  int consecutive = 100;     ///< ...for this many trajectories in a row (RLPy: 5)
  int max_trajectories = 100000;
  /// The initial Q of every non-terminal (s, a). Trajectories only correct the values they visit,
  /// so an optimistic start (at least the best return) makes them explore; 0 can stop early on a
  /// poor path.
  double q_init = 1.0;
  Representation representation = Representation::Tabular;
  FeatureDef features;  ///< for Linear
  /// For Network: Q(s, .) = net(state coordinates scaled to [0, 1]); the (s, Q+) pairs of each
  /// trajectory are fitted with `epochs` gradient steps of the masked squared loss.
  nn::NetworkDef network;
  nn::OptimizerDef optimizer;
  int epochs = 10;
};

/// Trajectory-based value iteration (report Algorithm 2): epsilon-greedy trajectories through the
/// environment; at each visited (s, a), L1 next states s'_j ~ T(s, a, .) from the explicit model,
/// Q+ = mean_j [r_j + gamma max_a' Q(s'_j, a')], delta = Q+ - Q(s, a) and
/// theta <- theta + alpha delta phi(s, a). Tabular, linear over StateFeatures with one weight
/// block per action, or a network fitted to the trajectory's targets.
class Tbvi final : public Algorithm {
 public:
  /// With `masked`, trajectories, targets and the greedy policy use only the actions the model's
  /// mask allows (TabularModel::action_valid): for domains that forbid the others.
  Tbvi(const TabularModel& model, TbviDef def, bool masked = false);

  /// values.csv lists every state up to this many (policy.txt is always written).
  static constexpr int kMaxListedStates = 1000000;

  /// The network of the Network representation (nullptr otherwise).
  const nn::Network<float>* network() const { return net_.get(); }

  void run(RunContext& ctx) override;
  /// The greedy policy saved in values.csv.
  bool can_evaluate_saved() const override { return model_.num_states() <= kMaxListedStates; }
  bool resumable() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override {
    return evaluate_tabular_policy(model_, read_tabular_policy(run_dir, model_), env, rngs,
                                   episodes, def_.gamma);
  }

  double q(int state, int action) const;
  int greedy(int state) const;

 private:
  double max_q(int state) const;
  /// The greedy action of `state` with `net` in place of net_ (a thread's replica).
  int greedy_on(nn::Network<float>* net, int state) const;
  /// The workers of an evaluation on RunContext::threads() threads: the training environment
  /// and the policy for the first, further instances and `replicas` of the network for the rest.
  std::vector<EvaluationWorker> evaluation_workers(
      RunContext& ctx, std::vector<std::unique_ptr<nn::Network<float>>>& replicas) const;
  void update(int state, int action, double step);
  /// max_a Q(s, a) of several states at once (one network forward for all of them).
  void max_q_many(std::span<const int> states, std::span<double> out) const;
  void fit_network(std::span<const int> states, std::span<const int> actions,
                   std::span<const double> targets);
  /// The epsilon-greedy action of the trajectory in `state` (over the valid actions).
  int explore(int state, Rng& explore_rng);
  /// The backup's target for (state, action): the expectation over the model's transitions, or
  /// over def_.samples of them drawn from `model_rng`; counts the transitions read.
  double backup_target(int state, int action, Rng& model_rng, long long& model_calls);
  /// Where a run stands after a trajectory (what the curve, the checkpoints and the summary say).
  struct Progress {
    long long backups = 0, model_calls = 0;
    int trajectory = 0, quiet_trajectories = 0;
    bool converged = false;
    double max_delta, q_start = 0;
    ReturnStats last_eval;
  };
  /// values.csv and policy.txt, the summary's metrics, the model file and the report.
  void finish(RunContext& ctx, const Progress& at) const;

  const TabularModel& model_;
  TbviDef def_;
  bool masked_;
  int actions_;
  std::unique_ptr<StateFeatures> features_;  ///< Linear only
  std::vector<double> theta_;                ///< Tabular: S x A; Linear: A x F
  std::unique_ptr<nn::Network<float>> net_;  ///< Network
  std::unique_ptr<nn::Optimizer<float>> optimizer_;
  nn::Matrix<float> inputs_;  ///< scaled state coordinates, one column per state
  mutable nn::Matrix<float> batch_;
  // A backup's scratch.
  std::vector<Transition> out_;
  std::vector<double> probabilities_, weights_, next_values_;
  std::vector<int> next_states_, sampled_, valid_;
};

}  // namespace marl::rl
