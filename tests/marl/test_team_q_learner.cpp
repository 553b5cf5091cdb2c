// The team learners against exact optima: 2-agent Rendezvous (value iteration's V*), the
// two-step game of the QMIX paper (QMIX reaches 8, VDN and IQL settle for 7, as published),
// action masks, determinism and save/eval.
#include "marl/team_q_learner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string_view>

#include "core/environment_wrapper.hpp"
#include "envs/matrix_game.hpp"
#include "envs/rendezvous.hpp"
#include "nn/topology.hpp"
#include "test_support.hpp"

namespace marl::team {
namespace {

using namespace marl::envs;  // the domains the learners are tested on

struct Outcome {
  double policy_value = 0, optimal_value = 0, eval_return = 0;
  bool converged = false;
};

template <class Env, class Model>
Outcome run(TeamQLearner& learner, const std::shared_ptr<const Model>& model, std::uint64_t seed,
            const std::filesystem::path& dir, EvaluationSettings evaluation = {50, 1000},
            int threads = 1) {
  Env env(model);
  const RngStreams rngs(seed);
  RunContext ctx(env, rngs, evaluation, dir, nullptr);
  ctx.set_threads(threads);
  ctx.set_environment_factory([&] { return std::make_unique<Env>(model); });
  learner.run(ctx);
  ctx.finish();
  return {testing::metric(ctx, "policy_value"), testing::metric(ctx, "optimal_value"),
          testing::metric(ctx, "eval_return_mean"), testing::metric(ctx, "converged") == 1};
}

// configs/team/vdn_rendezvous.yaml and its iql and qmix siblings.
TeamQDef rendezvous_def(const std::string& mixer) {
  TeamQDef def;
  def.mixer = mixer_spec(mixer);
  def.gamma = 0.95;
  def.total_steps = 40000;
  def.learning_starts = 1000;
  def.double_dqn = true;
  def.target.tau = 0.01;
  def.epsilon.decay_steps = 10000;
  def.reference.kind = rl::ReferenceDef::Kind::Optimum;
  def.reference.tolerance = 0.02;
  def.optimizer.decay_steps = 40000;
  def.optimizer.final_learning_rate = 2e-5;
  def.network = nn::parse_network_def(
      "{layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]}");
  return def;
}

std::shared_ptr<const RendezvousModel> fully_observed_rendezvous() {
  return std::make_shared<const RendezvousModel>(
      load_grid_map(testing::source_dir() / "configs/maps/rendezvous5x5.txt",
                    GridMapOptions{.several_starts = true}),
      RendezvousDef{.view_radius = 10});
}

class TeamLearnerOnRendezvous : public ::testing::TestWithParam<std::string> {};

// Each learner's decentralized greedy policy, valued exactly on the joint model, ends within
// 0.02 of V*(start) = 0.3277 and stays there (docs/results.md has 5 seeds of each).
TEST_P(TeamLearnerOnRendezvous, ReachesTheValueIterationOptimum) {
  const auto model = fully_observed_rendezvous();
  Rendezvous probe(model);
  TeamQLearner learner(probe, rendezvous_def(GetParam()));
  testing::TempDir dir;
  const Outcome o = run<Rendezvous>(learner, model, 0, dir.path());
  EXPECT_NEAR(o.optimal_value, 0.3277, 1e-4);
  EXPECT_NEAR(o.policy_value, o.optimal_value, 0.02);
  EXPECT_TRUE(o.converged);
  // n |A| outputs per agent network, not |A|^n: the utility network has 5 outputs.
  EXPECT_EQ(learner.agents().net(0).output_size(), 5);
}

// Three-step returns (rl/n_step.hpp): VDN still ends within 0.02 of V*.
TEST(TeamQLearner, ThreeStepReturnsReachTheValueIterationOptimum) {
  const auto model = fully_observed_rendezvous();
  Rendezvous probe(model);
  TeamQDef def = rendezvous_def("vdn");
  def.n_step = 3;
  TeamQLearner learner(probe, def);
  testing::TempDir dir;
  const Outcome o = run<Rendezvous>(learner, model, 0, dir.path());
  EXPECT_NEAR(o.policy_value, o.optimal_value, 0.02);
  EXPECT_TRUE(o.converged);
}

INSTANTIATE_TEST_SUITE_P(Mixings, TeamLearnerOnRendezvous, ::testing::Values("iql", "vdn", "qmix"),
                         [](const auto& info) {
                           std::string name = info.param;
                           name[0] = static_cast<char>(name[0] - 'a' + 'A');
                           return name;
                         });

// VDN collecting from four copies of Rendezvous at once: the optimum still, and the same run on
// one thread and on two; pipelined (acting one round behind the updates), the optimum too,
// another run, and again the same on one thread and on two.
TEST(TeamQLearner, CopiesOfTheEnvironmentReachTheOptimumTheSameOnAnyThreadCount) {
  const auto model = fully_observed_rendezvous();
  Rendezvous probe(model);
  std::string first[2];
  for (bool pipeline : {false, true}) {
    for (int threads : {1, 2}) {
      TeamQDef def = rendezvous_def("vdn");
      def.collection = {4, threads, pipeline};
      TeamQLearner learner(probe, def);
      testing::TempDir dir;
      const Outcome o = run<Rendezvous>(learner, model, 0, dir.path(), {50, 1000}, threads);
      EXPECT_NEAR(o.policy_value, o.optimal_value, 0.02) << threads << " threads";
      const std::string curve = testing::read_text(dir.path() / "curves.csv");
      ASSERT_NE(curve.find("\n40000,"), std::string::npos) << "a curve to the last step";
      if (threads == 1) {
        first[pipeline] = curve;
      } else {
        EXPECT_EQ(curve, first[pipeline]) << "pipeline " << pipeline;
      }
    }
  }
  EXPECT_NE(first[0], first[1]);
}

// configs/team/two_step_qmix.yaml: uniform exploration throughout, as in the paper's section 6.1.
TeamQDef two_step_def(const std::string& mixer) {
  TeamQDef def;
  def.mixer = mixer_spec(mixer);
  def.gamma = 0.99;
  def.total_steps = 5000;
  def.learning_starts = 100;
  def.target.hard_every = 200;
  def.epsilon.start = def.epsilon.end = 1.0;
  def.replay.capacity = 500;
  def.reference.kind = rl::ReferenceDef::Kind::Optimum;
  def.network = nn::parse_network_def("{layers: [{dense: 32, activation: relu}]}");
  return def;
}

std::shared_ptr<const MatrixGameModel> two_step() {
  return std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games/two_step.yaml"), 1);
}

TEST(TeamQLearner, TwoStepGameQmixFindsEightVdnAndIqlSevenAsPublished) {
  const auto model = two_step();
  MatrixGameEnv probe(model);
  for (std::uint64_t seed : {0, 1}) {
    for (const char* m : {"qmix", "vdn", "iql"}) {
      TeamQLearner learner(probe, two_step_def(m));
      testing::TempDir dir;
      const Outcome o = run<MatrixGameEnv>(learner, model, seed, dir.path(), {1, 500});
      EXPECT_NEAR(o.optimal_value, 0.99 * 8, 1e-12);
      // Rashid et al. 2018, Table 1 and Figure 3: QMIX's greedy policy earns 8, VDN's 7.
      EXPECT_EQ(o.eval_return, std::string(m) == "qmix" ? 8.0 : 7.0) << m << " seed " << seed;
    }
  }
}

// The two-step game with every payoff x 1000 + 5000: the same game for any policy (its two
// steps earn 10,000 more whatever is played, the rest a thousandfold), with values of about
// 17,000 that networks initialised for values of order one take most of a run to reach. With
// value_normalization every learner finds the published policy of the game as given, its
// return now 1000 x 8 + 10,000 for QMIX (and Weighted QMIX), 1000 x 7 + 10,000 for VDN and IQL
// (and so do lambda-returns on chunks of episodes: tests/apps/test_marl_run.cpp).
TEST(TeamQLearner, ValueNormalizationFindsThePublishedPoliciesWhateverThePayoffsUnits) {
  testing::TempDir dir;
  const std::filesystem::path game = dir.path() / "two_step_scaled.yaml";
  std::ofstream(game) << "name: two_step_scaled\nagents: 2\nstages:\n"
                         "  - payoff: [[5000, 5000], [5000, 5000]]\n"
                         "    next: [[1, 1], [2, 2]]\n"
                         "  - payoff: [[12000, 12000], [12000, 12000]]\n"
                         "  - payoff: [[5000, 6000], [6000, 13000]]\n";
  const auto model = std::make_shared<const MatrixGameModel>(load_matrix_game(game), 1);
  MatrixGameEnv probe(model);
  for (const char* m : {"qmix", "cw_qmix", "vdn", "iql"}) {
    TeamQDef def = two_step_def(m);
    def.value_normalization = true;
    TeamQLearner learner(probe, def);
    testing::TempDir run_dir;
    const Outcome o = run<MatrixGameEnv>(learner, model, 0, run_dir.path(), {1, 500});
    const bool monotonic_mix = std::string_view(m).ends_with("qmix");
    EXPECT_EQ(o.eval_return, monotonic_mix ? 18000.0 : 17000.0) << m;
  }
}

// The non-monotonic one-step game of Weighted QMIX (configs/games/nonmonotonic.yaml) under
// uniform exploration: the published outcome, both weightings at the optimum 8 on five of five
// seeds, QMIX and VDN at 0 (Rashid et al. 2020, Table 1 and section 6.1). The same learner with
// its weighting turned off (weight 1) settles for 0 as well: tests/apps/test_marl_run.cpp.
TEST(TeamQLearner, NonmonotonicGameWeightedQmixFindsEightQmixAndVdnZeroAsPublished) {
  const auto model = std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games/nonmonotonic.yaml"), 1);
  MatrixGameEnv probe(model);
  for (const char* m : {"cw_qmix", "ow_qmix", "qmix", "vdn"}) {
    const bool weighted = std::string_view(m).ends_with("w_qmix");
    for (std::uint64_t seed = 0; seed < (weighted ? 5u : 1u); ++seed) {
      TeamQDef def = two_step_def(m);
      def.total_steps = 1500;
      TeamQLearner learner(probe, def);
      testing::TempDir dir;
      const Outcome o = run<MatrixGameEnv>(learner, model, seed, dir.path(), {1, 500});
      EXPECT_NEAR(o.optimal_value, 8, 1e-12);
      EXPECT_EQ(o.eval_return, weighted ? 8.0 : 0.0) << m << " seed " << seed;
      // Weighted: at the optimum from the first evaluation (step 500) to the last.
      EXPECT_EQ(o.converged, weighted) << m << " seed " << seed;
    }
  }
}

// The two-step game with each agent's observation of k numbers shown as an image of k constant
// 2 x 2 planes: the utility networks then convolve it (and the shared one takes the agent id as
// planes too), and must reach the published values as on flat observations.
struct TwoStepGame {
  explicit TwoStepGame(std::shared_ptr<const MatrixGameModel> model) : game(std::move(model)) {}
  MatrixGameEnv game;
};
class TwoStepAsPlanes final : private TwoStepGame, public EnvironmentWrapper {
 public:
  explicit TwoStepAsPlanes(std::shared_ptr<const MatrixGameModel> model)
      : TwoStepGame(std::move(model)), EnvironmentWrapper(game) {}
  std::vector<int> observation_shape(int agent) const override {
    return {game.observation_shape(agent)[0], 2, 2};
  }
  void observe(int agent, std::span<float> out) const override {
    std::vector<float> flat(static_cast<std::size_t>(game.observation_shape(agent)[0]));
    game.observe(agent, flat);
    for (std::size_t k = 0; k < flat.size(); ++k) std::fill_n(out.begin() + 4 * k, 4, flat[k]);
  }
};

// A decision's greedy actions in one forward per network are those of one forward per agent:
// the team learner acts through act_all(), a saved policy through act().
TEST(AgentNetworks, ActAllGivesTheActionsOfActOneAtATime) {
  TwoStepAsPlanes probe(two_step());
  const TeamLayout layout = TeamLayout::of(probe);
  const std::vector<int> actions(2, probe.num_actions(0));
  for (const char* topology :
       {"{layers: [{conv: 8, kernel: 2, activation: relu}, {dense: 32, activation: relu}]}",
        "{layers: [{dense: 16, activation: relu}]}"}) {
    for (const bool share : {true, false}) {
      AgentNetworks nets(layout, actions, nn::parse_network_def(topology), share);
      Rng rng(5);
      nets.initialize(rng);
      const auto d = static_cast<std::size_t>(layout.observation_size);
      std::vector<float> obs(12 * d);
      // Plane values that repeat, so some samples have constant planes and others do not.
      for (auto& v : obs) v = static_cast<float>(rng.below(3)) - 1.0f;
      const std::vector<std::uint8_t> mask(2, 1);
      std::vector<AgentNetworks::Query> queries;
      for (std::size_t q = 0; q < 12; ++q) {
        queries.push_back({static_cast<int>(q % 2), {obs.data() + q * d, d}, mask});
      }
      std::vector<int> together(queries.size());
      nets.act_all(queries, together);
      for (std::size_t q = 0; q < queries.size(); ++q) {
        EXPECT_EQ(together[q], nets.act(queries[q].agent, queries[q].observation, mask, rng))
            << topology << (share ? " shared" : " per agent") << ", query " << q;
      }
    }
  }
}

TEST(TeamQLearner, ConvolutionalUtilitiesOnImageObservationsReachThePublishedValues) {
  const auto model = two_step();
  TwoStepAsPlanes probe(model);
  ASSERT_EQ(TeamLayout::of(probe).observation_image.size(), 3u);
  for (const char* m : {"qmix", "vdn"}) {
    TeamQDef def = two_step_def(m);
    def.network = nn::parse_network_def(
        "{layers: [{conv: 8, kernel: 2, activation: relu}, {dense: 32, activation: relu}]}");
    TeamQLearner learner(probe, def);
    // The shared network's input: the observation's planes and one id plane per agent.
    const nn::Shape in = learner.agents().input_shape();
    EXPECT_EQ(in, (nn::Shape{probe.observation_shape(0)[0] + 2, 2, 2}));
    std::vector<float> obs(static_cast<std::size_t>(in.size() - 8)),
        x(static_cast<std::size_t>(in.size()));
    Rng reset_rng(0);
    probe.reset(reset_rng);
    probe.observe(1, obs);
    learner.agents().encode(1, obs, x);
    EXPECT_EQ(std::vector<float>(x.end() - 8, x.end()),
              (std::vector<float>{0, 0, 0, 0, 1, 1, 1, 1}))
        << "agent 1's id plane is all ones, agent 0's all zeros";
    testing::TempDir dir;
    TwoStepAsPlanes env(model);
    const RngStreams rngs(0);
    RunContext ctx(env, rngs, {1, 500}, dir.path(), nullptr);
    ctx.set_environment_factory([&] { return std::make_unique<TwoStepAsPlanes>(model); });
    learner.run(ctx);
    ctx.finish();
    EXPECT_EQ(testing::metric(ctx, "eval_return_mean"), std::string(m) == "qmix" ? 8.0 : 7.0) << m;
  }
}

TEST(TeamQLearner, NeverChoosesAMaskedAction) {
  const auto model = std::make_shared<const MatrixGameModel>(
      load_matrix_game(testing::source_dir() / "configs/games/climbing.yaml"), 1);
  for (const char* m : {"iql", "vdn", "qmix"}) {
    testing::MaskedClimbing probe(model);
    TeamQDef def = two_step_def(m);
    def.total_steps = 2000;
    def.epsilon.end = 0.1;
    def.epsilon.decay_steps = 1000;
    def.reference.kind = rl::ReferenceDef::Kind::None;
    TeamQLearner learner(probe, def);
    testing::MaskedClimbing::violations = 0;
    testing::TempDir dir;
    const Outcome o = run<testing::MaskedClimbing>(learner, model, 0, dir.path(), {20, 200});
    EXPECT_EQ(testing::MaskedClimbing::violations, 0) << m;
    EXPECT_LT(o.eval_return, 11.0);  // the masked optimum (a0, a0) is out of reach
  }
}

TEST(TeamQLearner, OneSeedGivesTheSameBytesAndSavedPoliciesEvaluateAlike) {
  const auto model = two_step();
  MatrixGameEnv probe(model);
  TeamQDef def = two_step_def("qmix");
  def.total_steps = 1500;
  def.share_parameters = false;
  def.replay.prioritized = true;
  testing::TempDir a, b;
  TeamQLearner first(probe, def), second(probe, def);
  run<MatrixGameEnv>(first, model, 3, a.path(), {5, 500});
  const Outcome o = run<MatrixGameEnv>(second, model, 3, b.path(), {5, 500});
  for (const char* file : {"curves.csv", "model_agent0.bin", "model_agent1.bin", "mixer0.bin"}) {
    EXPECT_EQ(testing::read_text(a.path() / file), testing::read_text(b.path() / file)) << file;
  }
  TeamQLearner reloaded(probe, def);
  MatrixGameEnv env(model);
  const ReturnStats saved = reloaded.evaluate_saved(a.path(), env, RngStreams(3), 5);
  EXPECT_EQ(saved.return_mean, o.eval_return);
  ASSERT_EQ(saved.agent_return_means.size(), 2u);
  EXPECT_DOUBLE_EQ(saved.agent_return_means[0] + saved.agent_return_means[1], saved.return_mean);
}

}  // namespace
}  // namespace marl::team
