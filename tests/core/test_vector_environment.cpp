// Vectorised environments: copy k's episode is that of one environment stepped alone on
// substream(seed, k), on any number of threads; a finished copy keeps its last state until it
// is reset.
#include "core/vector_environment.hpp"

#include <gtest/gtest.h>

#include "sim/uav_team.hpp"

namespace marl {
namespace {

// A small mission that draws at every physics step (gusts, lossy links, missed detections).
std::shared_ptr<const sim::UavTeamModel> windy_mission() {
  sim::UavTeamDef d;
  d.team = {"multirotor", "fixed_wing"};
  d.max_decisions = 4;
  d.wind.speed = 3;
  d.wind.gust_intensity = 1;
  d.comm_drop = 0.3;
  d.detection_probability = 0.7;
  d.start_jitter = 20;
  return std::make_shared<const sim::UavTeamModel>(d);
}

// Every copy's trace of positions, rewards and episode ends over `steps` steps of the patrol.
std::vector<double> trace(int copies, int threads, int steps) {
  const auto model = windy_mission();
  VectorEnvironment envs([&] { return std::make_unique<sim::UavTeam>(model); }, copies, 42,
                         threads);
  envs.reset();
  const auto n = static_cast<std::size_t>(envs.agents());
  std::vector<int> actions(static_cast<std::size_t>(copies) * n);
  std::vector<double> rewards(actions.size());
  std::vector<StepStatus> status(static_cast<std::size_t>(copies));
  std::vector<double> out;
  for (int s = 0; s < steps; ++s) {
    for (int k = 0; k < copies; ++k) {
      envs.env(k).heuristic_action(std::span(actions).subspan(static_cast<std::size_t>(k) * n, n));
    }
    envs.step(actions, rewards, status);
    envs.reset_finished(status);
    for (int k = 0; k < copies; ++k) {
      const auto& env = dynamic_cast<const sim::UavTeam&>(envs.env(k));
      for (int i = 0; i < env.num_agents(); ++i) {
        for (int c = 0; c < 3; ++c) out.push_back(env.world().body(i).position[c]);
      }
      out.push_back(status[static_cast<std::size_t>(k)].truncated);
    }
    out.insert(out.end(), rewards.begin(), rewards.end());
  }
  return out;
}

TEST(VectorEnvironment, TheSameEpisodesOnAnyNumberOfThreads) {
  const std::vector<double> one = trace(5, 1, 10);
  EXPECT_EQ(trace(5, 2, 10), one);
  EXPECT_EQ(trace(5, 3, 10), one);
  EXPECT_EQ(trace(5, 8, 10), one) << "more threads than copies";
}

TEST(VectorEnvironment, CopyKIsOneEnvironmentOnItsOwnStreamResetWhenAsked) {
  const auto model = windy_mission();
  const int copies = 3, steps = 6;  // the episodes last 4 decisions: each copy resets once
  VectorEnvironment envs([&] { return std::make_unique<sim::UavTeam>(model); }, copies, 7, 2);
  envs.reset();
  std::vector<std::unique_ptr<sim::UavTeam>> alone;
  std::vector<Rng> rngs;
  for (int k = 0; k < copies; ++k) {
    alone.push_back(std::make_unique<sim::UavTeam>(model));
    rngs.push_back(substream(7, static_cast<std::uint64_t>(k)));
    alone.back()->reset(rngs.back());
  }
  std::vector<int> actions(2 * copies);
  std::vector<double> rewards(actions.size()), own(2);
  std::vector<StepStatus> status(copies);
  for (int s = 0; s < steps; ++s) {
    for (int k = 0; k < copies; ++k) {
      alone[static_cast<std::size_t>(k)]->heuristic_action(std::span(actions).subspan(2 * k, 2));
    }
    envs.step(actions, rewards, status);
    std::vector<double> last_positions;
    for (int k = 0; k < copies; ++k) {
      const auto& v = dynamic_cast<const sim::UavTeam&>(envs.env(k));
      last_positions.push_back(v.world().body(1).position.x());
    }
    envs.reset_finished(status);
    for (int k = 0; k < copies; ++k) {
      sim::UavTeam& a = *alone[static_cast<std::size_t>(k)];
      const StepStatus st =
          a.step(std::span(actions).subspan(2 * k, 2), own, rngs[static_cast<std::size_t>(k)]);
      EXPECT_EQ(st.truncated, status[static_cast<std::size_t>(k)].truncated);
      EXPECT_EQ(own[0], rewards[static_cast<std::size_t>(2 * k)]) << "copy " << k << " step " << s;
      // Before the reset, the copy still showed the state its episode ended in.
      EXPECT_EQ(last_positions[static_cast<std::size_t>(k)], a.world().body(1).position.x());
      if (st.truncated) a.reset(rngs[static_cast<std::size_t>(k)]);
      const auto& v = dynamic_cast<const sim::UavTeam&>(envs.env(k));
      EXPECT_EQ(v.world().body(1).position, a.world().body(1).position);
      EXPECT_EQ(v.decisions(), a.decisions());
    }
  }
}

TEST(VectorEnvironment, AnErrorInACopyReachesTheCaller) {
  const auto model = windy_mission();
  VectorEnvironment envs([&] { return std::make_unique<sim::UavTeam>(model); }, 2, 1, 2);
  envs.reset();
  std::vector<int> actions = {0, 0, 0, 99};  // copy 1, agent 1: no such action
  std::vector<double> rewards(4);
  std::vector<StepStatus> status(2);
  EXPECT_THROW(envs.step(actions, rewards, status), std::out_of_range);
  actions[3] = 0;
  EXPECT_NO_THROW(envs.step(actions, rewards, status)) << "the pool survives an error";
}

}  // namespace
}  // namespace marl
