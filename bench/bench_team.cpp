// One minibatch update of the team learners at n = 2, 4, 8 agents on 10x10 Rendezvous, against
// the centralized joint-action DQN update at the same n, in one run: QMIX (32 team transitions),
// VDN, and the factorized actor-critic (one PPO pass over 256 steps in 4 minibatches), all with
// the 64-64 ReLU network of configs/scale_rendezvous.yaml. BM_VdnCnnUpdate is the update of
// configs/uav_area10_cnn.yaml (VDN, double DQN, 5 x 12 x 12 maps through conv-pool-conv-dense) at
// n = 2, 4, 8 on the surveillance mission; bench/compare_cnn.py times the same work in PyTorch. The
// joint-action DQN has 5^n outputs: at n = 8 (390,625) it is refused, as marl-run refuses it.
// scripts/reproduce.py reads the JSON output and reports the ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "envs/rendezvous.hpp"
#include "marl/policy_gradient.hpp"
#include "marl/team_q_learner.hpp"
#include "nn/loss.hpp"
#include "nn/topology.hpp"
#include "rl/learner_parts.hpp"
#include "rl/q_network.hpp"
#include "rl/replay.hpp"
#include "sim/uav_team.hpp"

namespace {

using namespace marl;

constexpr int kBatch = 32;

std::shared_ptr<const envs::RendezvousModel> rendezvous(int agents) {
  return std::make_shared<const envs::RendezvousModel>(
      envs::load_grid_map(MARL_SOURCE_DIR "/configs/maps/rendezvous10x10.txt",
                          envs::GridMapOptions{.several_starts = true}),
      envs::RendezvousDef{.agents = agents, .view_radius = 3});
}

nn::NetworkDef network() {
  return nn::parse_network_def(
      "{layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]}");
}

// A team memory of `steps` steps of random play.
team::TeamReplay filled(Environment& env, int steps = 1000) {
  const team::TeamLayout layout = team::TeamLayout::of(env);
  rl::ReplayDef def;
  def.capacity = 1000;
  team::TeamReplay replay(def, layout);
  const auto n = static_cast<std::size_t>(layout.agents);
  const auto d = static_cast<std::size_t>(layout.observation_size);
  std::vector<float> obs(n * d), next(n * d), s(static_cast<std::size_t>(layout.state_size)),
      s2(s.size());
  std::vector<int> joint(n);
  std::vector<double> rewards(n);
  std::vector<std::uint8_t> masks(n * static_cast<std::size_t>(layout.max_actions), 1);
  Rng rng(1);
  env.reset(rng);
  for (int t = 0; t < steps; ++t) {
    for (std::size_t i = 0; i < n; ++i) env.observe(static_cast<int>(i), {&obs[i * d], d});
    env.state(s);
    for (auto& a : joint) a = static_cast<int>(rng.below(5));
    const StepStatus status = env.step(joint, rewards, rng);
    for (std::size_t i = 0; i < n; ++i) env.observe(static_cast<int>(i), {&next[i * d], d});
    env.state(s2);
    replay.add({obs, next, s, s2, joint, rewards, masks, masks, status});
    if (status.terminated || status.truncated) env.reset(rng);
  }
  return replay;
}

void time_updates(benchmark::State& state, Environment& env, team::TeamQDef def, int replay_steps) {
  def.batch_size = kBatch;
  def.double_dqn = true;
  team::TeamQLearner learner(env, def);
  const team::TeamReplay replay = filled(env, replay_steps);
  Rng rng(2);
  rl::ReplaySample sample;
  rl::UpdateStats stats;
  for (auto _ : state) {
    // Drawing 32 indices costs nanoseconds next to the update; pausing the clock would cost more.
    sample.indices.resize(kBatch);
    sample.weights.assign(kBatch, 1.0f);
    for (auto& i : sample.indices) i = static_cast<std::size_t>(rng.below(replay.size()));
    benchmark::DoNotOptimize(learner.update(replay, sample.indices, sample.weights, stats));
  }
  state.counters["agents"] = env.num_agents();
  state.counters["parameters"] = static_cast<double>(learner.num_params());
  state.SetItemsProcessed(state.iterations());
}

void team_update(benchmark::State& state, const char* mixer) {
  envs::Rendezvous env(rendezvous(static_cast<int>(state.range(0))));
  team::TeamQDef def;
  def.mixer = team::mixer_spec(mixer);
  def.network = network();
  time_updates(state, env, def, 1000);
}

// configs/uav_area10_cnn.yaml's mission, network and update; the team repeats its four kinds.
void BM_VdnCnnUpdate(benchmark::State& state) {
  sim::UavTeamDef mission;
  const char* const kinds[] = {"multirotor", "helicopter", "fixed_wing", "multirotor"};
  mission.team.clear();
  for (int i = 0; i < state.range(0); ++i) mission.team.emplace_back(kinds[i % 4]);
  mission.rows = mission.cols = 10;
  mission.cell_size = 100;
  mission.sensor_radius = 60;
  mission.physics_dt = 0.05;  // the replay's contents do not change the update's cost
  mission.observation = sim::ObservationKind::Map;
  mission.map_height = mission.map_width = 12;
  mission.map_radius = 500;
  sim::UavTeam env(std::make_shared<const sim::UavTeamModel>(mission));
  team::TeamQDef def;
  def.mixer = team::mixer_spec("vdn");
  def.network = nn::parse_network_def(
      "{layers: [{conv: 16, kernel: 3, activation: relu}, {maxpool: 2},"
      " {conv: 16, kernel: 3, activation: relu}, {dense: 64, activation: relu}]}");
  def.loss.kind = nn::LossKind::Huber;
  time_updates(state, env, def, 200);
}

void BM_QmixUpdate(benchmark::State& state) {
  team_update(state, "qmix");
}
void BM_VdnUpdate(benchmark::State& state) {
  team_update(state, "vdn");
}

void BM_FactorizedActorCriticUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto model = rendezvous(n);
  envs::Rendezvous env(model);
  team::PolicyGradientDef def;
  def.rollout_steps = 256;
  def.epochs = 1;
  def.minibatches = 4;
  def.network = network();
  team::PolicyGradient learner(env, def);
  team::PolicyGradient::Rollout rollout = learner.make_rollout(256);
  Rng rng(3);
  for (std::size_t t = 0; t < rollout.advantages.size(); ++t) {
    rollout.advantages[t] = rng.normal();
    rollout.returns[t] = rng.normal();
  }
  double p = 0, v = 0, h = 0, c = 0;
  for (auto _ : state) {
    learner.update(rollout, rng, p, v, h, c);
    benchmark::DoNotOptimize(p);
  }
  state.counters["agents"] = n;
  state.counters["parameters"] = static_cast<double>(learner.num_params());
  // One pass of 4 minibatches of 64 steps: 4 gradient steps, as many as 4 DQN updates.
  state.SetItemsProcessed(state.iterations() * 4);
}

// The centralized DQN update of lib/rl/dqn.cpp on the joint action, from its parts.
void BM_JointActionDqnUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto model = rendezvous(n);
  envs::Rendezvous env(model);
  const double joint = std::pow(5.0, n);
  if (joint > 4096) {
    state.SkipWithError("refused: 5^n joint actions exceed dqn's max_joint_actions (4096)");
    return;
  }
  rl::QNetwork online(env, network(), rl::QInput::State);
  nn::Network<float> target(network(), online.input_shape(), online.joint_actions());
  nn::Optimizer<float> optimizer(nn::OptimizerDef{}, online.net().num_params());
  rl::Replay replay(rl::ReplayDef{}, online.input_size());
  Rng rng(4);
  std::vector<float> o(static_cast<std::size_t>(online.input_size()));
  for (int t = 0; t < 1000; ++t) {
    for (auto& x : o) x = static_cast<float>(rng.below(10));
    replay.add(o, static_cast<int>(rng.below(static_cast<std::uint64_t>(joint))), -0.08f, o, false);
  }
  rl::TransitionBatch batch(online.input_size(), kBatch);
  nn::Matrix<float> y(1, kBatch), grad(online.joint_actions(), kBatch);
  rl::ReplaySample sample;
  const rl::TdTarget td(0.95, true);
  for (auto _ : state) {
    replay.sample(kBatch, rng, sample);
    batch.gather(replay, sample.indices);
    td.compute(online.net(), target, batch, y);
    online.net().zero_grad();
    const auto q = online.net().forward(batch.observations());
    benchmark::DoNotOptimize(
        nn::loss_and_gradient<float>(nn::LossDef{}, q, y, sample.weights, batch.actions, grad));
    online.net().backward(grad);
    optimizer.step(online.net().params(), online.net().grads());
  }
  state.counters["agents"] = n;
  state.counters["parameters"] = online.net().num_params();
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_JointActionDqnUpdate)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_VdnUpdate)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_QmixUpdate)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_FactorizedActorCriticUpdate)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_VdnCnnUpdate)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
