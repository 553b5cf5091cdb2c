#include "rl/exact_policy_value.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/joint_action_space.hpp"
#include "core/memory.hpp"
#include "rl/factored_value_iteration.hpp"

namespace marl::rl {
namespace {

double rows_of(const TabularModel& model) {
  return static_cast<double>(model.num_states()) * model.num_actions();
}

// Compiled where the model is small enough and its rows fit the run's memory budget (a model of
// 5e6 rows with many outcomes each can need gigabytes), else factored where that fits.
bool compiles(const TabularModel& model) {
  return rows_of(model) <= ExactPolicyValue::kMaxRows &&
         MemoryBudget::current().fits(estimate_compiled_size(model).bytes(2));
}

bool solves_factored(const Environment& env) {
  const double states = env.tabular_model()->num_states();
  return env.factored_model() != nullptr && states <= ExactPolicyValue::kMaxFactoredStates &&
         MemoryBudget::current().fits(factored_solve_bytes(states, false));
}

}  // namespace

bool ExactPolicyValue::available(const Environment& env) {
  const TabularModel* model = env.tabular_model();
  if (model == nullptr) return false;
  return compiles(*model) || solves_factored(env);
}

std::unique_ptr<ExactPolicyValue> ExactPolicyValue::create(const Environment& env, double gamma) {
  const TabularModel* model = env.tabular_model();
  if (model == nullptr) return nullptr;
  if (compiles(*model)) {
    MemoryBudget::current().plan(estimate_compiled_size(*model).bytes(2));
    return std::make_unique<ExactPolicyValue>(*model, gamma);
  }
  if (solves_factored(env)) {
    MemoryBudget::current().plan(factored_solve_bytes(env.tabular_model()->num_states(), false));
    return std::make_unique<ExactPolicyValue>(*model, *env.factored_model(), gamma);
  }
  return nullptr;
}

ExactPolicyValue::ExactPolicyValue(const TabularModel& model, double gamma)
    : tabular_(model), model_(compile_model(model)), gamma_(gamma) {
  const auto rows = static_cast<std::size_t>(model_.num_states) * model_.num_actions;
  std::vector<double> q(rows, 0.0), next(rows), v(static_cast<std::size_t>(model_.num_states));
  for (int i = 0; i < 100000 && bellman_sweep(model_, gamma_, q, next, v) > 1e-12; ++i) {
    q.swap(next);
  }
  state_values(model_, next, v);
  optimal_value_ = start_value(v);
  reached_ = static_cast<std::size_t>(model_.num_states);
}

ExactPolicyValue::ExactPolicyValue(const TabularModel& model, const FactoredModel& factored,
                                   double gamma)
    : tabular_(model), compiled_(false), gamma_(gamma) {
  FactoredValueIterationDef def;
  def.gamma = gamma;
  def.eta = 1e-12 * (1 - gamma);  // the value error is below eta gamma / (1 - gamma)
  const FactoredSolution sol = solve_factored(factored, def, false);
  optimal_value_ = sol.start_value;
}

double ExactPolicyValue::start_value(std::span<const double> v) const {
  double total = 0;
  for (const auto& [s, p] : model_.initial) total += p * v[static_cast<std::size_t>(s)];
  return total;
}

double ExactPolicyValue::value(std::span<const int> policy) const {
  if (!compiled_) {
    return reached_value([&](int s) { return policy[static_cast<std::size_t>(s)]; });
  }
  return start_value(policy_values(model_, gamma_, policy, 1e-12));
}

double ExactPolicyValue::reached_value(const std::function<int(int)>& action_of) const {
  // The states the policy reaches from the start, breadth first, with their outgoing outcomes.
  slot_.assign(static_cast<std::size_t>(tabular_.num_states()), -1);
  std::vector<int> states;
  std::vector<std::size_t> begin{0};
  std::vector<int> next;
  std::vector<double> prob, reward;  // reward: expected, per reached state
  const auto reach = [&](int s) {
    if (slot_[static_cast<std::size_t>(s)] < 0) {
      slot_[static_cast<std::size_t>(s)] = static_cast<int>(states.size());
      states.push_back(s);
    }
  };
  for (const auto& [s, p] : tabular_.initial_distribution()) reach(s);
  std::vector<Transition> out;
  std::vector<unsigned char> terminal;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const int s = states[k];
    double r = 0;
    const bool end = tabular_.is_terminal(s);
    terminal.push_back(end ? 1 : 0);
    if (!end) {
      const int a = action_of(s);
      if (a < 0 || a >= tabular_.num_actions() || !tabular_.action_valid(s, a)) {
        throw std::invalid_argument("the policy takes action " + std::to_string(a) +
                                    ", which the model forbids, in state " + std::to_string(s));
      }
      tabular_.transitions(s, a, out);
      for (const Transition& t : out) {
        reach(t.next_state);
        next.push_back(t.next_state);
        prob.push_back(t.probability);
        r += t.probability * t.reward;
      }
    }
    reward.push_back(r);
    begin.push_back(next.size());
  }
  for (auto& n : next) n = slot_[static_cast<std::size_t>(n)];
  reached_ = states.size();
  // Gauss-Seidel sweeps of V(s) = r(s) + gamma sum p V(s') in breadth-first order.
  std::vector<double> v(states.size(), 0.0);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0;
    for (std::size_t k = 0; k < states.size(); ++k) {
      if (terminal[k]) continue;
      double e = 0;
      for (std::size_t j = begin[k]; j < begin[k + 1]; ++j) {
        e += prob[j] * v[static_cast<std::size_t>(next[j])];
      }
      const double value = reward[k] + gamma_ * e;
      change = std::max(change, std::fabs(value - v[k]));
      v[k] = value;
    }
    if (change < 1e-13) break;
  }
  double total = 0;
  for (const auto& [s, p] : tabular_.initial_distribution()) {
    total += p * v[static_cast<std::size_t>(slot_[static_cast<std::size_t>(s)])];
  }
  return total;
}

double ExactPolicyValue::greedy_value(QNetwork& q, Environment& env) {
  if (!compiled_) {
    return reached_value([&](int s) {
      env.set_tabular_state(s);
      return q.greedy(env);
    });
  }
  greedy_policy(q, env, policy_);
  return value(policy_);
}

double ExactPolicyValue::value_of(const JointPolicy& policy, Environment& env) {
  const JointActionSpace space = JointActionSpace::of(env);
  std::vector<int> joint(static_cast<std::size_t>(space.agents()));
  const auto action_of = [&](int s) {
    env.set_tabular_state(s);
    policy(env, joint);
    return space.encode(joint);
  };
  if (!compiled_) return reached_value(action_of);
  policy_.assign(static_cast<std::size_t>(model_.num_states), 0);
  for (int s = 0; s < model_.num_states; ++s) {
    policy_[static_cast<std::size_t>(s)] =
        model_.terminal[static_cast<std::size_t>(s)] ? 0 : action_of(s);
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
  std::vector<std::uint8_t> mask;
  for (int s0 = 0; s0 < S; s0 += kChunk) {
    const int count = std::min(kChunk, S - s0);
    for (int k = 0; k < count; ++k) {
      env.set_tabular_state(s0 + k);
      q.encode(env, {batch.col(k).data(), d});
    }
    const auto out = q.net().forward(batch.leftCols(count));
    for (int k = 0; k < count; ++k) {
      const int s = s0 + k;
      if (model_.valid.empty()) {
        Eigen::Index best = 0;
        out.col(k).maxCoeff(&best);
        policy[static_cast<std::size_t>(s)] = static_cast<int>(best);
      } else if (!model_.terminal[static_cast<std::size_t>(s)]) {
        int best = -1;
        for (int a = 0; a < model_.num_actions; ++a) {
          if (!model_.is_valid(model_.row(s, a))) continue;
          if (best < 0 || out(a, k) > out(best, k)) best = a;
        }
        policy[static_cast<std::size_t>(s)] = best;
      }
    }
  }
}

}  // namespace marl::rl
