// docs/design.md, "How to add a learner": tabular Q-learning composed of the learner parts
// (the exploration schedule comes from the example section), judged on the exact value of its
// greedy policy.
#include <algorithm>
#include <cmath>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/tabular_model.hpp"
#include "examples/example_section.hpp"
#include "rl/tabular.hpp"

namespace marl::examples {
namespace {

using namespace marl::rl;

struct QLearningDef {
  double gamma = 0.9;
  double alpha = 1.0;           // step size of the first visit of (s, a)...
  double alpha_exponent = 0.8;  // ...then alpha / n^exponent at the n-th (a polynomial rate)
  long long steps = 50000;
  EpsilonSchedule exploration;  // from the example_exploration: section
};

class QLearning final : public Algorithm {
 public:
  QLearning(const TabularModel& model, QLearningDef def) : model_(model), def_(std::move(def)) {}

  void run(RunContext& ctx) override {
    Environment& env = ctx.env();
    Rng env_rng = ctx.rngs().stream("environment");
    Rng explore_rng = ctx.rngs().stream("exploration");
    const int A = model_.num_actions();
    std::vector<double> q(static_cast<std::size_t>(model_.num_states()) * A, 0.0);
    std::vector<long long> visits(q.size(), 0);
    const auto row = [&](int s) { return std::span<double>(q).subspan(std::size_t(s) * A, A); };
    std::vector<int> action(1);
    std::vector<double> reward(1);
    env.reset(env_rng);
    for (long long step = 1; step <= def_.steps; ++step) {
      const int s = env.tabular_state();
      const double eps = def_.exploration.at(step);
      action[0] = explore_rng.bernoulli(eps) ? static_cast<int>(explore_rng.below(A))
                                             : greedy_action(row(s));
      const StepStatus status = env.step(action, reward, env_rng);
      const int next = env.tabular_state();
      const auto next_row = row(next);
      const double bootstrap =
          status.terminated ? 0.0 : *std::max_element(next_row.begin(), next_row.end());
      const std::size_t sa = std::size_t(s) * A + std::size_t(action[0]);
      const double alpha =
          def_.alpha / std::pow(static_cast<double>(++visits[sa]), def_.alpha_exponent);
      q[sa] += alpha * (reward[0] + def_.gamma * bootstrap - q[sa]);
      if (status.terminated || status.truncated) env.reset(env_rng);
    }
    // The greedy policy's exact value against the optimum, from the model.
    const CompiledModel m = compile_model(model_);
    std::vector<int> policy(static_cast<std::size_t>(m.num_states));
    for (int s = 0; s < m.num_states; ++s) policy[std::size_t(s)] = greedy_action(row(s));
    const auto v = policy_values(m, def_.gamma, policy);
    std::vector<double> q_star(q.size(), 0.0), next(q.size()), scratch(v.size());
    while (bellman_sweep(m, def_.gamma, q_star, next, scratch) > 1e-12) q_star.swap(next);
    state_values(m, next, scratch);
    double value = 0, optimum = 0;
    for (const auto& [s, p] : m.initial) {
      value += p * v[std::size_t(s)];
      optimum += p * scratch[std::size_t(s)];
    }
    ctx.set_metric("policy_value", value);
    ctx.set_metric("optimal_value", optimum);
  }

 private:
  const TabularModel& model_;
  QLearningDef def_;
};

const Fields<QLearningDef>& q_learning_fields() {
  static const Fields<QLearningDef> fields = [] {
    Fields<QLearningDef> f;
    f.add("gamma", &QLearningDef::gamma, "discount factor").in_range(0, 1);
    f.add("alpha", &QLearningDef::alpha, "step size of the first visit of (s, a)").in_range(0, 1);
    f.add("alpha_exponent", &QLearningDef::alpha_exponent,
          "the n-th visit's step size is alpha / n^alpha_exponent")
        .in_range(0.5, 1);
    f.add("steps", &QLearningDef::steps, "environment steps").in_range(1, 1e10);
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build(QLearningDef def, const Params& p, const AlgorithmContext& c) {
  if (!c.env.tabular_model()) {
    throw InputError(p.section_where(), p.section() + ".type",
                     "example_q_learning needs an environment with a tabular model");
  }
  def.exploration = exploration_section(c.sections);
  return std::make_unique<QLearning>(*c.env.tabular_model(), def);
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("example_q_learning", "tabular Q-learning (the how-to example)",
                                 q_learning_fields(), &build)
        .needing({traits::kTabularModel}));

}  // namespace
}  // namespace marl::examples
