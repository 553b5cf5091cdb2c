#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/environment.hpp"
#include "core/rng.hpp"

namespace marl {

/// Restores an environment in the middle of an episode without a state format of its own: the
/// environment stream as it was before the episode's reset and the joint actions taken since.
/// Environments are deterministic given their stream, so replaying that reset and those steps
/// puts the environment, and the stream, exactly where they were. A learner resets and steps its
/// training environment through the record, and saves the record in its checkpoints.
class EpisodeRecord {
 public:
  /// Starts an episode: env.reset(env_rng), remembering the stream as it was.
  void reset(Environment& env, Rng& env_rng) {
    rng_at_reset_ = env_rng;
    actions_.clear();
    steps_ = 0;
    env.reset(env_rng);
  }
  /// env.step, remembering the joint action.
  StepStatus step(Environment& env, std::span<const int> joint, std::span<double> rewards,
                  Rng& env_rng) {
    actions_.insert(actions_.end(), joint.begin(), joint.end());
    ++steps_;
    return env.step(joint, rewards, env_rng);
  }
  /// The steps taken since the reset.
  long long steps() const { return steps_; }

  /// The record and the stream as it is now (to check the replay against).
  void save(StateWriter& w, const Rng& env_rng) const {
    w.put(rng_at_reset_);
    w.put(env_rng);
    w.put(steps_);
    w.put_vector(actions_);
  }
  /// Reads what save() wrote and replays it on `env`, leaving `env` and `env_rng` as they were
  /// at save(); a replay that ends elsewhere (a changed build or environment) fails on `r`.
  void restore(StateReader& r, Environment& env, Rng& env_rng) {
    const auto at_reset = r.get<Rng>();
    const auto at_save = r.get<Rng>();
    const auto steps = r.get<long long>();
    std::vector<int> actions;
    r.get_vector(actions);
    const auto agents = static_cast<std::size_t>(env.num_agents());
    if (steps < 0 || actions.size() % agents != 0 ||
        actions.size() / agents != static_cast<std::uint64_t>(steps)) {
      r.fail("holds an episode whose actions do not match its " + std::to_string(steps) +
             " steps of " + std::to_string(agents) + " agents");
    }
    for (std::size_t k = 0; k < actions.size(); ++k) {
      const int a = actions[k];
      if (a < 0 || a >= env.num_actions(static_cast<int>(k % agents))) {
        r.fail("holds an action outside the environment's actions");
      }
    }
    env_rng = at_reset;
    reset(env, env_rng);
    std::vector<double> rewards(agents);
    for (long long t = 0; t < steps; ++t) {
      const std::span<const int> joint(actions.data() + static_cast<std::size_t>(t) * agents,
                                       agents);
      const StepStatus status = step(env, joint, rewards, env_rng);
      if (status.terminated || status.truncated) {
        r.fail("holds an episode that ends before its last step when replayed");
      }
    }
    if (!(env_rng == at_save)) {
      r.fail("holds an episode that does not replay to the saved environment stream");
    }
  }

 private:
  Rng rng_at_reset_{0};
  std::vector<int> actions_;
  long long steps_ = 0;
};

}  // namespace marl
