// A run's saved policy acting on what an ObservedEnvironment is shown (the way marl_run's
// load_policy serves it): stepped by the caller through the streams of the run's evaluation, it
// plays that evaluation's episodes and earns its return to the bit.
#include "core/observed_environment.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/experiment.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

namespace fs = std::filesystem;

fs::path train(const fs::path& dir, const std::string& config,
               const std::vector<std::string>& overrides) {
  ConfigDocument doc = ConfigDocument::from_file(testing::source_dir() / "configs" / config);
  for (const std::string& o : overrides) doc.apply_override(o);
  RunOptions options;
  options.out_dir = dir / fs::path(config).stem();
  return run_experiment(resolve_experiment(doc, "policy"), options).run_dir;
}

// The mean team return of the run's evaluation episodes, each played here on its own stream (of
// the run's seed plus `seed_offset`) with the saved policy shown only the agents' observations
// and masks (and the state where it reads it).
double replayed_return(const fs::path& run_dir, std::uint64_t seed_offset = 0) {
  SavedRunPolicy saved = load_saved_policy(run_dir);
  ObservedEnvironment& seen = *saved.observed;
  Environment& env = *saved.env;
  const int n = env.num_agents();
  std::vector<int> joint(static_cast<std::size_t>(n));
  std::vector<double> rewards(static_cast<std::size_t>(n));
  double sum = 0;
  const int episodes = saved.spec.evaluation.episodes;
  for (int e = 0; e < episodes; ++e) {
    Rng rng =
        evaluation_episode_stream(RngStreams(saved.spec.seed + seed_offset).stream("evaluation"),
                                  static_cast<std::uint64_t>(e));
    env.reset(rng);
    if (saved.policy.episode_start) saved.policy.episode_start();
    double total = 0;
    StepStatus status;
    do {
      for (int i = 0; i < n; ++i) {
        env.observe(i, seen.observation(i));
        env.action_mask(i, seen.mask(i));
      }
      if (saved.policy.reads_state) env.state(seen.global_state());
      saved.policy.act(seen, joint);
      status = env.step(joint, rewards, rng);
      double team = 0;
      for (double r : rewards) team += r;
      total += team;
    } while (!status.terminated && !status.truncated);
    sum += total;
  }
  return sum / episodes;
}

TEST(ObservedEnvironment, ASavedPolicyShownWhatTheAgentsSeePlaysTheRunsLastEvaluation) {
  testing::TempDir dir;
  // A VDN team on Rendezvous (stochastic moves), dqn on GridWorld's state (slips), a recurrent
  // QMIX team on the T-maze (its gru's memory starts afresh each episode) and a centralized
  // actor-critic on Rendezvous' state.
  // Short runs: the networks need not be good, only saved and replayed (a few hundred steps;
  // this test runs under the sanitizers too).
  const fs::path runs[] = {
      train(
          dir.path(), "team_rendezvous.yaml",
          {"algorithm.total_steps=400", "algorithm.learning_starts=200", "evaluation.episodes=20"}),
      train(
          dir.path(), "dqn_gridworld.yaml",
          {"algorithm.total_steps=400", "algorithm.learning_starts=200", "evaluation.episodes=20"}),
      train(dir.path(), "tmaze_vdn.yaml",
            {"algorithm.type=qmix", "algorithm.total_steps=400", "algorithm.learning_starts=200",
             "algorithm.batch_size=4", "evaluation.every=400", "evaluation.episodes=10"}),
      train(dir.path(), "pg_rendezvous.yaml",
            {"algorithm.execution=centralized", "algorithm.total_steps=1024",
             "algorithm.rollout_steps=256", "evaluation.every=1024", "evaluation.episodes=20"}),
  };

  for (const fs::path& run : runs) {
    const ReturnStats evaluated = evaluate_saved_run(run, std::nullopt);
    // The episodes differ (slips, random starts), so only the run's own streams give its mean.
    ASSERT_GT(evaluated.return_std, 0) << run;
    EXPECT_EQ(replayed_return(run), evaluated.return_mean) << run;
    EXPECT_NE(replayed_return(run, 1), evaluated.return_mean) << run;
  }
  EXPECT_TRUE(load_saved_policy(runs[1]).policy.reads_state);
  EXPECT_FALSE(load_saved_policy(runs[0]).policy.reads_state);
  EXPECT_TRUE(load_saved_policy(runs[2]).policy.episode_start);
  EXPECT_TRUE(load_saved_policy(runs[3]).policy.reads_state);
}

TEST(ObservedEnvironment, PoliciesThatAreTablesOrRulesAreRefused) {
  testing::TempDir dir;
  const fs::path planner = train(dir.path(), "quickstart.yaml", {});
  try {
    load_saved_policy(planner);
    ADD_FAILURE() << "value iteration's table was loaded as a policy";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saves no model of a policy over what its agents observe"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_saved_policy(dir.path() / "nothing"), InputError);
}

TEST(ObservedEnvironment, ShowsWhatItIsGivenAndCannotBeStepped) {
  ConfigDocument doc = ConfigDocument::from_file(testing::source_dir() / "configs/pst3.yaml");
  const ExperimentSpec spec = resolve_experiment(doc, "pst");
  const auto env = build_environment(spec);
  ObservedEnvironment seen(*env);
  ASSERT_EQ(seen.num_agents(), env->num_agents());
  EXPECT_EQ(seen.forbids_masked_actions(), env->forbids_masked_actions());
  EXPECT_EQ(seen.state_shape(), env->state_shape());
  for (int i = 0; i < seen.num_agents(); ++i) {
    EXPECT_EQ(seen.observation_shape(i), env->observation_shape(i));
    EXPECT_EQ(seen.num_actions(i), env->num_actions(i));
    seen.observation(i)[0] = static_cast<float>(i + 1);
    seen.mask(i)[0] = 0;
    std::vector<float> obs(seen.observation(i).size());
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(seen.num_actions(i)));
    seen.observe(i, obs);
    seen.action_mask(i, mask);
    EXPECT_EQ(obs[0], static_cast<float>(i + 1));
    EXPECT_EQ(mask[0], 0);
    EXPECT_EQ(mask.back(), 1);
  }
  Rng rng(0);
  EXPECT_THROW(seen.reset(rng), std::logic_error);
}

}  // namespace
}  // namespace marl
