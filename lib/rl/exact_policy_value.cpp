#include "rl/exact_policy_value.hpp"

#include <algorithm>

#include "core/joint_action_space.hpp"

namespace marl::rl {

bool ExactPolicyValue::available(const Environment& env) {
  const TabularModel* model = env.tabular_model();
  return model != nullptr &&
         static_cast<double>(model->num_states()) * model->num_actions() <= kMaxRows;
}

std::unique_ptr<ExactPolicyValue> ExactPolicyValue::create(const Environment& env, double gamma) {
  if (!available(env)) return nullptr;
  return std::make_unique<ExactPolicyValue>(*env.tabular_model(), gamma);
}

ExactPolicyValue::ExactPolicyValue(const TabularModel& model, double gamma)
    : model_(compile_model(model)), gamma_(gamma) {
  const auto rows = static_cast<std::size_t>(model_.num_states) * model_.num_actions;
  std::vector<double> q(rows, 0.0), next(rows), v(static_cast<std::size_t>(model_.num_states));
  for (int i = 0; i < 100000 && bellman_sweep(model_, gamma_, q, next, v) > 1e-12; ++i) {
    q.swap(next);
  }
  state_values(model_, next, v);
  optimal_value_ = start_value(v);
}

double ExactPolicyValue::start_value(std::span<const double> v) const {
  double total = 0;
  for (const auto& [s, p] : model_.initial) total += p * v[static_cast<std::size_t>(s)];
  return total;
}

double ExactPolicyValue::value(std::span<const int> policy) const {
  return start_value(policy_values(model_, gamma_, policy, 1e-12));
}

double ExactPolicyValue::greedy_value(QNetwork& q, Environment& env) {
  greedy_policy(q, env, policy_);
  return value(policy_);
}

double ExactPolicyValue::value_of(const JointPolicy& policy, Environment& env) {
  const JointActionSpace space = JointActionSpace::of(env);
  std::vector<int> joint(static_cast<std::size_t>(space.agents()));
  policy_.assign(static_cast<std::size_t>(model_.num_states), 0);
  for (int s = 0; s < model_.num_states; ++s) {
    env.set_tabular_state(s);
    policy(env, joint);
    policy_[static_cast<std::size_t>(s)] = space.encode(joint);
  }
  return value(policy_);
}

void ExactPolicyValue::greedy_policy(QNetwork& q, Environment& env,
                                     std::vector<int>& policy) const {
  constexpr int kChunk = 256;
  const int S = model_.num_states;
  const auto d = static_cast<std::size_t>(q.input_size());
  policy.assign(static_cast<std::size_t>(S), 0);
  nn::Matrix<float> batch(q.input_size(), kChunk);
  for (int s0 = 0; s0 < S; s0 += kChunk) {
    const int count = std::min(kChunk, S - s0);
    for (int k = 0; k < count; ++k) {
      env.set_tabular_state(s0 + k);
      q.encode(env, {batch.col(k).data(), d});
    }
    const auto out = q.net().forward(batch.leftCols(count));
    for (int k = 0; k < count; ++k) {
      Eigen::Index best = 0;
      out.col(k).maxCoeff(&best);
      policy[static_cast<std::size_t>(s0 + k)] = static_cast<int>(best);
    }
  }
}

}  // namespace marl::rl
