// Factored value iteration against value iteration on the compiled joint model, and the exact
// policy value on the states a policy reaches against the compiled evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "envs/pst.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/factored_value_iteration.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {
namespace {

std::shared_ptr<const envs::PstModel> pst(int agents, double noise = 0.0, int targets = 1) {
  envs::PstDef def;
  def.agents = agents;
  def.motion_noise = noise;
  def.targets = targets;
  return std::make_shared<const envs::PstModel>(def);
}

std::vector<double> compiled_optimum(const TabularModel& m, double gamma) {
  const CompiledModel cm = compile_model(m);
  std::vector<double> q(static_cast<std::size_t>(cm.num_states) * cm.num_actions, 0.0), next(q),
      v(static_cast<std::size_t>(cm.num_states));
  for (int i = 0; i < 2000 && bellman_sweep(cm, gamma, q, next, v) > 1e-13; ++i) q.swap(next);
  state_values(cm, next, v);
  return v;
}

// Every one of the 30,976 joint states of two UAVs, with and without motion noise and with two
// targets, to 1e-12.
TEST(FactoredValueIteration, MatchesCompiledValueIterationOnTwoUavs) {
  for (const auto& m : {pst(2), pst(2, 0.15), pst(2, 0.0, 2)}) {
    const std::vector<double> want = compiled_optimum(*m, 0.9);
    FactoredValueIterationDef def;
    def.eta = 1e-13;
    const FactoredSolution got = solve_factored(*m, def, true);
    ASSERT_TRUE(got.converged);
    ASSERT_EQ(got.values.size(), want.size());
    double worst = 0;
    for (std::size_t s = 0; s < want.size(); ++s) {
      worst = std::max(worst, std::fabs(got.values[s] - want[s]));
    }
    EXPECT_LT(worst, 1e-12);
    // Its greedy policy is optimal: evaluated on the compiled model it is worth V*.
    const CompiledModel cm = compile_model(*m);
    const std::vector<double> v = policy_values(cm, 0.9, got.greedy, 1e-13);
    const int s0 = m->initial_distribution().front().first;
    EXPECT_NEAR(v[static_cast<std::size_t>(s0)], want[static_cast<std::size_t>(s0)], 1e-11);
    EXPECT_NEAR(got.start_value, want[static_cast<std::size_t>(s0)], 1e-12);
  }
}

TEST(FactoredValueIteration, TheThreadCountDoesNotChangeTheResult) {
  const auto m = pst(2, 0.1);
  FactoredValueIterationDef def;
  def.eta = 1e-9;
  def.threads = 1;
  const FactoredSolution one = solve_factored(*m, def, true);
  def.threads = 3;
  const FactoredSolution three = solve_factored(*m, def, true);
  EXPECT_EQ(one.values, three.values);
  EXPECT_EQ(one.greedy, three.greedy);
  EXPECT_EQ(one.sweeps, three.sweeps);
}

TEST(FactoredValueIteration, RefusesGammaOutsideTheOpenInterval) {
  const auto m = pst(1);
  EXPECT_THROW(FactoredBellman(*m, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(FactoredBellman(*m, 0.0, 1), std::invalid_argument);
}

// The factored way of ExactPolicyValue (V* from FactoredBellman, a policy evaluated on the
// states it reaches) gives the compiled way's numbers.
TEST(ExactPolicyValue, FactoredWayAgreesWithTheCompiledWay) {
  const auto m = pst(2, 0.1);
  const ExactPolicyValue compiled(*m, 0.9);
  const ExactPolicyValue factored(*m, *m, 0.9);
  EXPECT_NEAR(factored.optimal_value(), compiled.optimal_value(), 1e-10);
  // A fixed patrol (advance when allowed, else retreat, else loiter) and the optimal policy.
  std::vector<int> patrol(static_cast<std::size_t>(m->num_states()), 0);
  std::vector<int> actions(2);
  for (int s = 0; s < m->num_states(); ++s) {
    std::vector<int> local(2);
    m->index().decode(static_cast<std::size_t>(s), local);
    for (int i = 0; i < 2; ++i) {
      int a = 1;
      for (const int b : {2, 0, 1}) {
        if (m->local_action_valid(i, local[static_cast<std::size_t>(i)], b)) {
          a = b;
          break;
        }
      }
      actions[static_cast<std::size_t>(i)] = a;
    }
    patrol[static_cast<std::size_t>(s)] = actions[0] + 3 * actions[1];
  }
  EXPECT_NEAR(factored.value(patrol), compiled.value(patrol), 1e-10);
  EXPECT_LT(factored.reached_states(), static_cast<std::size_t>(m->num_states()));
  FactoredValueIterationDef def;
  def.eta = 1e-12;
  const FactoredSolution opt = solve_factored(*m, def, true);
  EXPECT_NEAR(factored.value(opt.greedy), compiled.optimal_value(), 1e-10);
  EXPECT_LT(compiled.value(patrol), compiled.optimal_value() - 1);
  // A policy that takes a forbidden action is refused by both.
  std::vector<int> bad(patrol);
  const int s0 = m->initial_distribution().front().first;
  bad[static_cast<std::size_t>(s0)] = 0;  // retreat at base
  EXPECT_THROW(factored.value(bad), std::invalid_argument);
  EXPECT_THROW(compiled.value(bad), std::invalid_argument);
}

}  // namespace
}  // namespace marl::rl
