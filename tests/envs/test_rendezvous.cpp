// Properties every explicit model must have, and the Rendezvous domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "envs/gridworld.hpp"
#include "envs/rendezvous.hpp"
#include "rl/factored_value_iteration.hpp"
#include "rl/tabular.hpp"
#include "rl/value_iteration.hpp"
#include "test_support.hpp"

namespace marl::envs {
namespace {

using namespace marl::rl;  // the exact solution of the joint model

// Every (s, a) row is a distribution over valid states with finite rewards; terminal states are
// absorbing with reward 0; the initial distribution sums to 1 over non-terminal states.
void check_tabular_model(const TabularModel& m) {
  std::vector<Transition> out;
  for (int s = 0; s < m.num_states(); ++s) {
    for (int a = 0; a < m.num_actions(); ++a) {
      m.transitions(s, a, out);
      ASSERT_FALSE(out.empty());
      double total = 0;
      for (const auto& t : out) {
        ASSERT_GE(t.next_state, 0);
        ASSERT_LT(t.next_state, m.num_states());
        ASSERT_GT(t.probability, 0.0);
        ASSERT_TRUE(std::isfinite(t.reward));
        total += t.probability;
      }
      ASSERT_NEAR(total, 1.0, 1e-12) << "s=" << s << " a=" << a;
      if (m.is_terminal(s)) {
        ASSERT_EQ(out.size(), 1u);
        ASSERT_EQ(out[0].next_state, s);
        ASSERT_EQ(out[0].reward, 0.0);
      }
    }
  }
  double total = 0;
  for (const auto& [s, p] : m.initial_distribution()) {
    EXPECT_FALSE(m.is_terminal(s));
    total += p;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}

std::shared_ptr<const RendezvousModel> rendezvous(int agents, bool random_start = false) {
  RendezvousDef def;
  def.agents = agents;
  def.random_start = random_start;
  return std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      def);
}

TEST(TabularModels, GridWorldsAreProperModels) {
  for (const char* map : {"4x3.txt", "4x5.txt"}) {
    for (bool random : {false, true}) {
      GridWorldDef def;
      def.random_start = random;
      check_tabular_model(
          GridWorldModel(load_grid_map(testing::source_dir() / "configs/maps" / map), def));
    }
  }
}

TEST(TabularModels, RendezvousIsAProperModel) {
  check_tabular_model(*rendezvous(1, true));
  check_tabular_model(*rendezvous(2));
  check_tabular_model(*rendezvous(2, true));
}

// With one agent, Rendezvous is a GridWorld whose goals are the meeting points: same values.
TEST(Rendezvous, OneAgentMatchesGridWorld) {
  GridMap map = load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                              GridMapOptions{.several_starts = true});
  // Keep the first start only.
  for (std::size_t k = 1; k < map.starts.size(); ++k) {
    map.cells[static_cast<std::size_t>(map.starts[k])] = Cell::Empty;
  }
  map.starts.resize(1);
  RendezvousDef def;
  def.agents = 1;
  const auto r = std::make_shared<const RendezvousModel>(map, def);
  const GridWorldModel g(map, GridWorldDef{});
  const CompiledModel mr = compile_model(*r), mg = compile_model(g);
  std::vector<double> qr(static_cast<std::size_t>(mr.num_states) * 5, 0), qg = qr, nr = qr, ng = qr;
  std::vector<double> vr(static_cast<std::size_t>(mr.num_states)), vg = vr;
  for (int i = 0; i < 500; ++i) {
    bellman_sweep(mr, 0.9, qr, nr, vr);
    bellman_sweep(mg, 0.9, qg, ng, vg);
    qr.swap(nr);
    qg.swap(ng);
  }
  ASSERT_EQ(mr.num_states, mg.num_states);
  for (std::size_t k = 0; k < qr.size(); ++k) EXPECT_NEAR(qr[k], qg[k], 1e-12);
}

TEST(Rendezvous, JointDynamicsAndRewards) {
  const auto m = rendezvous(2);
  EXPECT_EQ(m->num_states(), 23 * 23);
  EXPECT_EQ(m->num_actions(), 25);
  Rendezvous env(m);
  Rng rng(3);
  env.reset(rng);
  // Starts in reading order: agent 0 at (0, 4), agent 1 at (4, 0).
  EXPECT_EQ(m->row_of(env.cells()[0]), 0);
  EXPECT_EQ(m->col_of(env.cells()[0]), 4);
  EXPECT_EQ(m->row_of(env.cells()[1]), 4);
  // The joint model of two independent agents: joint probabilities are products.
  std::vector<Transition> out;
  const int s = env.tabular_state();
  m->transitions(s, /*agent 0 left, agent 1 up*/ 2 + 5 * 0, out);
  double total = 0;
  for (const auto& t : out) total += t.probability;
  EXPECT_NEAR(total, 1.0, 1e-12);
  // Agent 0 at (0,4) left: (0,3), up bumps (stays), down (1,4); agent 1 at (4,0) up: (3,0),
  // left bumps (stays), right (4,1): 3 x 3 joint outcomes.
  EXPECT_EQ(out.size(), 9u);
  // Both on the 1.0 meeting point: each agent gets step + 1.0 / 2.
  std::vector<double> rewards(2);
  m->rewards_for(std::vector<int>{0, 0}, rewards);
  EXPECT_DOUBLE_EQ(rewards[0], -0.04 + 0.5);
  EXPECT_DOUBLE_EQ(rewards[1], -0.04 + 0.5);
  m->rewards_for(std::vector<int>{0, 1}, rewards);
  EXPECT_DOUBLE_EQ(rewards[0], -0.04);
  EXPECT_TRUE(m->is_terminal(m->encode(std::vector<int>{0, 0})));
  EXPECT_FALSE(m->is_terminal(m->encode(std::vector<int>{0, 1})));
  // Local observations: own position, then visible / offset of the other agent.
  std::vector<float> obs(5);
  env.observe(0, obs);
  EXPECT_EQ(obs[0], 0.0f);
  EXPECT_EQ(obs[1], 4.0f);
  EXPECT_EQ(obs[2], 0.0f);  // the other agent is 4 cells away: not visible with radius 1
  std::vector<float> state(4);
  env.state(state);
  EXPECT_EQ(state[2], 4.0f);
  EXPECT_EQ(state[3], 0.0f);
}

// The generative step samples the joint model (pooled chi-square over the first step).
TEST(Rendezvous, StepSamplesTheJointModel) {
  const auto m = rendezvous(2);
  Rendezvous env(m);
  Rng rng(4);
  std::vector<Transition> out;
  double chi2 = 0, dof = 0;
  std::vector<double> rewards(2);
  for (int a = 0; a < m->num_actions(); a += 3) {
    env.reset(rng);
    const int s = env.tabular_state();
    m->transitions(s, a, out);
    std::map<int, int> counts;
    const int n = 2000;
    std::vector<int> joint(2);
    m->joint_action(a, joint);
    for (int i = 0; i < n; ++i) {
      env.reset(rng);
      env.step(joint, rewards, rng);
      ++counts[env.tabular_state()];
    }
    for (const auto& t : out) {
      const double e = n * t.probability;
      chi2 += (counts[t.next_state] - e) * (counts[t.next_state] - e) / e;
      counts.erase(t.next_state);
    }
    EXPECT_TRUE(counts.empty());
    dof += static_cast<double>(out.size()) - 1;
  }
  const double z = 3.0902, c = 2.0 / (9.0 * dof);
  EXPECT_LT(chi2, dof * std::pow(1.0 - c + z * std::sqrt(c), 3.0));
}

// The factored model (each agent's moves on their own, the meeting on arrival) has the values of
// the compiled joint model, state by state: two agents on the 5x5 map, three on a small one, both
// with random starts, solved to 1e-12 either way.
TEST(Rendezvous, FactoredValuesEqualTheJointModels) {
  RendezvousDef three;
  three.agents = 3;
  three.random_start = true;
  const std::vector<std::shared_ptr<const RendezvousModel>> models = {
      rendezvous(2, true),
      std::make_shared<const RendezvousModel>(
          parse_grid_map("3=1.0 0 0\n0 1 0\n0 0 3=0.5\n", "small", {}), three)};
  for (const auto& model : models) {
    const CompiledModel m = compile_model(*model);
    const auto rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
    std::vector<double> q(rows, 0.0), next(rows), v(static_cast<std::size_t>(m.num_states));
    while (bellman_sweep(m, 0.95, q, next, v) > 1e-13) q.swap(next);
    state_values(m, next, v);
    FactoredValueIterationDef def;
    def.gamma = 0.95;
    def.eta = 1e-13;
    const FactoredSolution f = solve_factored(*model, def, true);
    ASSERT_EQ(f.values.size(), v.size());
    double worst = 0;
    for (std::size_t s = 0; s < v.size(); ++s)
      worst = std::max(worst, std::fabs(f.values[s] - v[s]));
    EXPECT_LT(worst, 1e-10) << model->num_agents() << " agents";
    double start = 0;
    for (const auto& [s, p] : m.initial) start += p * v[static_cast<std::size_t>(s)];
    EXPECT_NEAR(f.start_value, start, 1e-10);
  }
}

TEST(Rendezvous, RejectsUnusableMaps) {
  RendezvousDef def;
  def.agents = 3;
  try {
    RendezvousModel(parse_grid_map("2 0 3\n2 0 0\n", "m", {true}), def);
    ADD_FAILURE() << "two start cells for three agents were taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "the map has 2 start cells (cells written 2) for 3 agents: with start: map it "
                 "needs one, shared by all agents, or one per agent, 3 start cells; or use "
                 "start: random");
  }
  EXPECT_THROW(RendezvousModel(parse_grid_map("2 0 0\n", "m", {true}), def),
               std::invalid_argument);  // no meeting point
  EXPECT_THROW(RendezvousModel(parse_grid_map("2 4 3\n", "m", {true}), def),
               std::invalid_argument);                                            // a pit
  EXPECT_NO_THROW(RendezvousModel(parse_grid_map("2 0 3\n", "m", {true}), def));  // shared start
}

TEST(Rendezvous, SetTabularStateRoundTrips) {
  auto model = std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      RendezvousDef{});
  Rendezvous env(model);
  for (int s = 0; s < model->num_states(); ++s) {
    env.set_tabular_state(s);
    ASSERT_EQ(env.tabular_state(), s);
  }
  EXPECT_THROW(env.set_tabular_state(model->num_states()), std::out_of_range);
}

// Eight agents on the 10x10 map: too many joint states for a tabular model, but the episode runs,
// every agent sees the others only within its view radius (a presence flag, then offsets), and
// the joint action index of the model code is the one JointActionSpace builds.
TEST(Rendezvous, EightAgentsOnTheTenByTenMap) {
  auto model = std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous10x10.txt",
                    GridMapOptions{.several_starts = true}),
      RendezvousDef{.agents = 8, .view_radius = 2});
  EXPECT_FALSE(model->has_tabular_model());
  Rendezvous env(model);
  ASSERT_EQ(env.observation_shape(0), (std::vector<int>{2 + 3 * 7}));
  Rng rng(0);
  env.reset(rng);
  std::vector<int> joint(8);
  std::vector<double> rewards(8);
  std::vector<float> obs(23);
  for (int t = 0; t < 30; ++t) {
    for (int i = 0; i < 8; ++i) joint[static_cast<std::size_t>(i)] = (i + t) % 4;  // scatter
    if (env.step(joint, rewards, rng).terminated) break;
  }
  env.observe(0, obs);
  const auto& cells = env.cells();
  for (int j = 1, k = 2; j < 8; ++j, k += 3) {
    const int dr = model->row_of(cells[static_cast<std::size_t>(j)]) - model->row_of(cells[0]);
    const int dc = model->col_of(cells[static_cast<std::size_t>(j)]) - model->col_of(cells[0]);
    const bool seen = std::max(std::abs(dr), std::abs(dc)) <= 2;
    EXPECT_EQ(obs[static_cast<std::size_t>(k)], seen ? 1.0f : 0.0f) << j;
    EXPECT_EQ(obs[static_cast<std::size_t>(k + 1)], seen ? static_cast<float>(dr) : 0.0f) << j;
    EXPECT_EQ(obs[static_cast<std::size_t>(k + 2)], seen ? static_cast<float>(dc) : 0.0f) << j;
  }
  // The 2-agent model's joint actions decode as JointActionSpace's (agent 0 fastest).
  auto two = std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      RendezvousDef{});
  const JointActionSpace space({5, 5});
  std::vector<int> a(2), b(2);
  for (int j = 0; j < 25; ++j) {
    two->joint_action(j, a);
    space.decode(j, b);
    EXPECT_EQ(a, b);
  }
}

}  // namespace
}  // namespace marl::envs
