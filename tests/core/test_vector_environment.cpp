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

// A checkpoint in the middle of the copies' episodes: a new vector restored from it steps on
// exactly as the saved one does, and the one-copy vector over a borrowed environment is that
// environment stepped on the given stream.
TEST(VectorEnvironment, ASavedVectorRestoresEveryCopyMidEpisode) {
  const auto model = windy_mission();
  const auto make = [&] { return std::make_unique<sim::UavTeam>(model); };
  VectorEnvironment envs(make, 3, 11, 2);
  envs.reset();
  std::vector<int> actions(6);
  std::vector<double> rewards(6), again(6);
  std::vector<StepStatus> status(3), status_again(3);
  const auto patrol = [&](VectorEnvironment& v) {
    for (int k = 0; k < 3; ++k) v.env(k).heuristic_action(std::span(actions).subspan(2 * k, 2));
  };
  for (int s = 0; s < 6; ++s) {  // episodes of 4 decisions: one reset each, then 2 steps in
    patrol(envs);
    envs.step(actions, rewards, status);
    envs.reset_finished(status);
  }
  StateWriter w;
  envs.save(w);
  VectorEnvironment restored(make, 3, 999, 1);  // another seed: the streams come from the file
  StateReader r(w.bytes(), "checkpoint");
  restored.restore(r);
  EXPECT_TRUE(r.at_end());
  for (int s = 0; s < 5; ++s) {
    patrol(envs);
    envs.step(actions, rewards, status);
    restored.step(actions, again, status_again);
    EXPECT_EQ(again, rewards) << "step " << s;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(status_again[static_cast<std::size_t>(k)].truncated,
                status[static_cast<std::size_t>(k)].truncated);
      const auto& a = dynamic_cast<const sim::UavTeam&>(envs.env(k));
      const auto& b = dynamic_cast<const sim::UavTeam&>(restored.env(k));
      EXPECT_EQ(a.world().body(0).position, b.world().body(0).position);
    }
    envs.reset_finished(status);
    restored.reset_finished(status_again);
  }
  VectorEnvironment other(make, 2, 11, 1);
  StateReader wrong(w.bytes(), "checkpoint");
  EXPECT_THROW(other.restore(wrong), std::exception) << "another number of copies";

  sim::UavTeam borrowed(model), alone(model);
  VectorEnvironment one(borrowed, Rng(5));
  Rng rng(5);
  one.reset();
  alone.reset(rng);
  std::vector<int> joint(2);
  std::vector<double> own(2), via(2);
  std::vector<StepStatus> st(1);
  for (int s = 0; s < 3; ++s) {
    alone.heuristic_action(joint);
    alone.step(joint, own, rng);
    one.step(joint, via, st);
    EXPECT_EQ(via, own);
    EXPECT_EQ(borrowed.world().body(1).position, alone.world().body(1).position);
  }
}

// A copy whose flag is clear stands still: its state and status stay as they were.
TEST(VectorEnvironment, InactiveCopiesStandStill) {
  const auto model = windy_mission();
  VectorEnvironment envs([&] { return std::make_unique<sim::UavTeam>(model); }, 2, 3, 2);
  envs.reset();
  std::vector<int> actions(4, 0);
  std::vector<double> rewards(4, -7.0);
  std::vector<StepStatus> status(2);
  status[1].truncated = true;
  const std::vector<std::uint8_t> active = {1, 0};
  const auto before = dynamic_cast<const sim::UavTeam&>(envs.env(1)).world().body(0).position;
  envs.step(actions, rewards, status, active);
  const auto& still = dynamic_cast<const sim::UavTeam&>(envs.env(1));
  EXPECT_EQ(still.world().body(0).position, before);
  EXPECT_EQ(still.decisions(), 0);
  EXPECT_TRUE(status[1].truncated);
  EXPECT_EQ(rewards[2], -7.0);
  EXPECT_EQ(dynamic_cast<const sim::UavTeam&>(envs.env(0)).decisions(), 1);
}

}  // namespace
}  // namespace marl
