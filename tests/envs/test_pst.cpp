// Persistent search and track: the model against the rules written out independently, the
// masks, the generative step, and values of one UAV derived by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "envs/pst.hpp"
#include "rl/factored_value_iteration.hpp"
#include "rl/tabular.hpp"

namespace marl::envs {
namespace {

std::shared_ptr<const PstModel> pst(int agents, double noise = 0.0) {
  PstDef def;
  def.agents = agents;
  def.motion_noise = noise;
  return std::make_shared<const PstModel>(def);
}

// The rules of the domain as RLPy's PST.step states them, one joint step at a time, with every
// random outcome enumerated: moves (a noisy move loiters), fuel burn, failures, refuel, repair,
// then the reward from the state before the step and the crash after it.
std::map<int, std::pair<double, double>> rules(const PstModel& m, std::vector<PstUav> uavs,
                                               std::span<const int> actions) {
  const PstDef& d = m.def();
  const int n = static_cast<int>(uavs.size());
  std::map<int, std::pair<double, double>> out;
  bool comms = false;
  int surveilling = 0;
  for (const PstUav& u : uavs) {
    comms = comms || u.location == 2;
    if (u.location == 3 && u.sensor) ++surveilling;
  }
  const double before = comms ? d.surveil_reward * std::min(d.targets, surveilling) : 0.0;
  for (int noise = 0; noise < (1 << n); ++noise) {
    for (int fail = 0; fail < (1 << (2 * n)); ++fail) {
      double p = 1, reward = before;
      std::vector<int> local(static_cast<std::size_t>(n));
      bool crash = false;
      for (int i = 0; i < n; ++i) {
        const PstUav& u = uavs[static_cast<std::size_t>(i)];
        int a = actions[static_cast<std::size_t>(i)];
        const bool noisy = (noise >> i) & 1;
        if (a != 1) {
          p *= noisy ? d.motion_noise : 1 - d.motion_noise;
          if (noisy) a = 1;
        } else if (noisy) {
          p = 0;
        }
        PstUav v = u;
        v.location = u.location + a - 1;
        const bool burns = !(a == 1 && (v.location == 0 || v.location == 1));
        v.fuel = u.fuel - (burns ? 1 : 0);
        reward += burns ? d.fuel_burn_reward : 0.0;
        const bool act_fail = (fail >> (2 * i)) & 1, sen_fail = (fail >> (2 * i + 1)) & 1;
        p *= u.actuator ? (act_fail ? d.actuator_failure : 1 - d.actuator_failure)
                        : (act_fail ? 1.0 : 0.0);
        p *= u.sensor ? (sen_fail ? d.sensor_failure : 1 - d.sensor_failure)
                      : (sen_fail ? 1.0 : 0.0);
        v.actuator = u.actuator && !act_fail;
        v.sensor = u.sensor && !sen_fail;
        if (u.location == 1 && v.location == 1) v.fuel = d.full_fuel;
        if (u.location == 0 && v.location == 0) v.actuator = v.sensor = true;
        crash = crash || (v.fuel <= 0 && v.location != 1);
        local[static_cast<std::size_t>(i)] = m.encode_uav(v);
      }
      if (p == 0) continue;
      if (crash) reward += d.crash_reward;
      auto& entry = out[static_cast<int>(m.index().encode(local))];
      entry.first += p;
      entry.second = reward;  // one reward per outcome: the test below checks it through the model
    }
  }
  return out;
}

void expect_model_follows_rules(const PstModel& m, int stride) {
  const int n = m.num_agents();
  std::vector<Transition> out;
  std::vector<int> local(static_cast<std::size_t>(n)), actions(static_cast<std::size_t>(n));
  int checked = 0;
  for (int s = 0; s < m.num_states(); s += stride) {
    if (m.is_terminal(s)) continue;
    m.index().decode(static_cast<std::size_t>(s), local);
    std::vector<PstUav> uavs;
    for (int l : local) uavs.push_back(m.decode_uav(l));
    for (int a = 0; a < m.num_actions(); ++a) {
      if (!m.action_valid(s, a)) continue;
      m.joint_action(a, actions);
      const auto want = rules(m, uavs, actions);
      m.transitions(s, a, out);
      ASSERT_EQ(out.size(), want.size()) << m.action_name(a) << " in state " << s;
      for (const Transition& t : out) {
        const auto it = want.find(t.next_state);
        ASSERT_NE(it, want.end());
        EXPECT_NEAR(t.probability, it->second.first, 1e-15);
        EXPECT_DOUBLE_EQ(t.reward, it->second.second);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Pst, OneUavFollowsTheRulesInEveryStateAndAction) {
  expect_model_follows_rules(*pst(1), 1);
  expect_model_follows_rules(*pst(1, 0.2), 1);
}

TEST(Pst, TwoUavsFollowTheRules) {
  expect_model_follows_rules(*pst(2), 7);
  expect_model_follows_rules(*pst(2, 0.1), 13);
}

TEST(Pst, MasksAreRlpysPossibleActions) {
  const auto m = pst(1);
  struct Case {
    PstUav uav;
    std::array<int, 3> retreat_loiter_advance;
  };
  const Case cases[] = {
      {{0, 10, true, true}, {0, 1, 1}},   // base: no retreat
      {{3, 5, true, true}, {1, 1, 0}},    // surveil: no advance
      {{2, 3, false, true}, {1, 0, 0}},   // failed actuator away from service: retreat only
      {{1, 3, false, true}, {1, 1, 0}},   // at refuel it may loiter (and refuel)
      {{0, 4, false, false}, {0, 1, 0}},  // at base it may loiter (and be repaired)
      {{1, 0, true, true}, {0, 1, 0}},    // no fuel: loiter only
  };
  Pst env(m);
  std::array<std::uint8_t, 3> mask{};
  for (const Case& c : cases) {
    env.set_tabular_state(m->encode_uav(c.uav));
    env.action_mask(0, mask);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(mask[static_cast<std::size_t>(a)],
                c.retreat_loiter_advance[static_cast<std::size_t>(a)])
          << m->describe(m->encode_uav(c.uav)) << " action " << a;
      EXPECT_EQ(m->action_valid(m->encode_uav(c.uav), a), mask[static_cast<std::size_t>(a)] != 0);
    }
  }
  // A forbidden action is refused, not silently replaced.
  env.set_tabular_state(m->encode_uav({0, 10, true, true}));
  std::vector<double> rewards(1);
  Rng rng(1);
  const int retreat[] = {0};
  EXPECT_THROW(env.step(retreat, rewards, rng), std::invalid_argument);
  EXPECT_TRUE(env.forbids_masked_actions());
}

// The generative step samples the model (pooled chi-square over one step from several states).
TEST(Pst, StepSamplesTheModel) {
  const auto m = pst(2, 0.2);
  Pst env(m);
  Rng rng(11);
  std::vector<Transition> out;
  std::vector<double> rewards(2);
  std::vector<int> joint(2);
  double chi2 = 0, dof = 0;
  const int starts[] = {
      m->encode_uav({2, 6, true, true}) + 176 * m->encode_uav({3, 4, true, false}),
      m->encode_uav({1, 2, false, true}) + 176 * m->encode_uav({0, 9, true, true})};
  for (const int s : starts) {
    for (int a = 0; a < m->num_actions(); ++a) {
      if (!m->action_valid(s, a)) continue;
      m->transitions(s, a, out);
      m->joint_action(a, joint);
      std::map<int, int> counts;
      std::map<int, double> reward_of;
      const int n = 4000;
      for (int i = 0; i < n; ++i) {
        env.set_tabular_state(s);
        env.step(joint, rewards, rng);
        ++counts[env.tabular_state()];
        reward_of[env.tabular_state()] = rewards[0] + rewards[1];
      }
      for (const auto& t : out) {
        const double e = n * t.probability;
        chi2 += (counts[t.next_state] - e) * (counts[t.next_state] - e) / e;
        if (reward_of.count(t.next_state)) {
          EXPECT_NEAR(reward_of[t.next_state], t.reward, 1e-12);
        }
        counts.erase(t.next_state);
      }
      EXPECT_TRUE(counts.empty());
      dof += static_cast<double>(out.size()) - 1;
    }
  }
  ASSERT_GT(dof, 20);
  const double z = 3.0902, c = 2.0 / (9.0 * dof);  // Wilson-Hilferty, 0.1% level
  EXPECT_LT(chi2, dof * std::pow(1.0 - c + z * std::sqrt(c), 3.0));
}

// One UAV can never be at comms and surveil at once, so nothing pays; the best it can do is
// stay free of cost. By hand, with gamma 0.9: V = 0 at base (loitering there is free) and at
// refuel; V = -1 at comms with fuel (one burn back to refuel); V = -1 - 0.9 = -1.9 at surveil
// with fuel >= 2; at surveil with fuel 1 both moves end without fuel away from refuel: -1 - 50.
TEST(Pst, OneUavValuesDerivedByHand) {
  const auto m = pst(1);
  const rl::CompiledModel cm = rl::compile_model(*m);
  std::vector<double> q(static_cast<std::size_t>(cm.num_states * cm.num_actions), 0.0), next(q),
      v(static_cast<std::size_t>(cm.num_states));
  for (int i = 0; i < 1000 && rl::bellman_sweep(cm, 0.9, q, next, v) > 1e-13; ++i) q.swap(next);
  rl::state_values(cm, next, v);
  rl::FactoredValueIterationDef def;
  def.eta = 1e-13;
  const rl::FactoredSolution f = rl::solve_factored(*m, def, true);
  for (int fuel = 0; fuel <= 10; ++fuel) {
    for (const bool act : {false, true}) {
      for (const bool sen : {false, true}) {
        const auto at = [&](int location) {
          return static_cast<std::size_t>(m->encode_uav({location, fuel, act, sen}));
        };
        const double base = fuel == 0 ? 0.0 : 0.0;  // fuel 0 at base is a crash: terminal, 0
        const double comms = fuel == 0 ? 0.0 : -1.0;
        const double surveil = fuel == 0 ? 0.0 : fuel == 1 ? -51.0 : -1.9;
        for (const auto& [location, want] :
             {std::pair{0, base}, std::pair{1, 0.0}, std::pair{2, comms}, std::pair{3, surveil}}) {
          EXPECT_NEAR(v[at(location)], want, 1e-12) << m->describe(static_cast<int>(at(location)));
          EXPECT_NEAR(f.values[at(location)], want, 1e-12);
        }
      }
    }
  }
  EXPECT_NEAR(f.start_value, 0.0, 1e-15);
}

TEST(Pst, ObservationAndStateEncoding) {
  const auto m = pst(2);
  Pst env(m);
  const int s = m->encode_uav({2, 5, true, false}) + 176 * m->encode_uav({3, 10, false, true});
  env.set_tabular_state(s);
  EXPECT_EQ(env.tabular_state(), s);
  std::vector<float> obs(8), state(14);
  env.observe(1, obs);
  EXPECT_EQ(obs, (std::vector<float>{0, 0, 0, 1, 1.0f, 0, 1, 1}));
  env.state(state);
  EXPECT_EQ(state, (std::vector<float>{0, 0, 1, 0, 0.5f, 1, 0, 0, 0, 0, 1, 1.0f, 0, 1}));
  // The reward is the state's before the move: comms covered, one healthy sensor at surveil.
  EXPECT_DOUBLE_EQ(m->state_reward(env.locals()), 20.0);
  EXPECT_EQ(m->num_states(), 176 * 176);
  EXPECT_EQ(m->state_coordinates(s), (std::vector<std::int64_t>{2, 5, 1, 0, 3, 10, 0, 1}));
}

TEST(Pst, LargeTeamsHaveAFactoredModelOnly) {
  PstDef def;
  def.agents = 5;
  const auto m = std::make_shared<const PstModel>(def);
  Pst env(m);
  EXPECT_EQ(env.tabular_model(), nullptr);
  EXPECT_NE(env.factored_model(), nullptr);
  EXPECT_DOUBLE_EQ(m->index().size(), std::pow(176.0, 5));
  PstDef four;
  four.agents = 4;
  EXPECT_TRUE(PstModel(four).has_tabular_model());  // 959,512,576 fits an int
}

}  // namespace
}  // namespace marl::envs
