#include "core/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/parallel.hpp"

namespace marl {

void ReturnStats::save(StateWriter& w) const {
  w.put(episodes);
  w.put(return_mean);
  w.put(return_std);
  w.put(discounted_return_mean);
  w.put(steps_mean);
  w.put(terminated);
  w.put_vector(agent_return_means);
}

void ReturnStats::load(StateReader& r) {
  episodes = r.get<int>();
  return_mean = r.get<double>();
  return_std = r.get<double>();
  discounted_return_mean = r.get<double>();
  steps_mean = r.get<double>();
  terminated = r.get_in<int>(0, episodes, "terminated episodes");
  r.get_vector(agent_return_means);
}

namespace {

// What one episode adds to the statistics.
struct EpisodeOutcome {
  double total = 0, discounted = 0, steps = 0;
  bool terminated = false;
};

void run_episode(EvaluationWorker& w, double gamma, Rng& rng, std::vector<int>& action,
                 std::vector<double>& rewards, EpisodeOutcome& out,
                 std::span<double> agent_returns) {
  Environment& env = *w.env;
  const JointPolicy& policy = w.policy;
  env.reset(rng);
  if (w.episode_start) w.episode_start();
  double discount = 1;
  StepStatus status;
  do {
    policy(env, action);
    status = env.step(action, rewards, rng);
    double team = 0;
    for (std::size_t i = 0; i < rewards.size(); ++i) {
      team += rewards[i];
      agent_returns[i] += rewards[i];
    }
    out.total += team;
    out.discounted += discount * team;
    discount *= gamma;
    out.steps += 1;
  } while (!status.terminated && !status.truncated);
  out.terminated = status.terminated;
}

}  // namespace

ReturnStats evaluate_policy(std::span<EvaluationWorker> workers, int episodes, double gamma,
                            Rng& rng) {
  if (workers.empty()) throw std::invalid_argument("an evaluation needs at least one worker");
  const auto agents = static_cast<std::size_t>(workers[0].env->num_agents());
  const auto n_episodes = static_cast<std::size_t>(std::max(0, episodes));
  const std::uint64_t seed = rng.next_u64();
  std::vector<EpisodeOutcome> outcomes(n_episodes);
  std::vector<double> agent_returns(n_episodes * agents, 0.0);
  const int threads =
      static_cast<int>(std::min<std::size_t>(workers.size(), std::max<std::size_t>(n_episodes, 1)));
  parallel_for_threads(threads, [&](int t) {
    EvaluationWorker& w = workers[static_cast<std::size_t>(t)];
    std::vector<int> action(agents);
    std::vector<double> rewards(agents);
    const Share share = share_of(n_episodes, t, threads);
    for (std::size_t e = share.begin; e < share.end; ++e) {
      Rng episode_rng = substream(seed, e);
      run_episode(w, gamma, episode_rng, action, rewards, outcomes[e],
                  {agent_returns.data() + e * agents, agents});
    }
  });
  // Summed in episode order, whichever thread ran which episode.
  ReturnStats stats;
  stats.episodes = episodes;
  stats.agent_return_means.assign(agents, 0.0);
  double sum = 0, sum_sq = 0, discounted_sum = 0, steps_sum = 0;
  for (std::size_t e = 0; e < n_episodes; ++e) {
    const EpisodeOutcome& o = outcomes[e];
    sum += o.total;
    sum_sq += o.total * o.total;
    discounted_sum += o.discounted;
    steps_sum += o.steps;
    stats.terminated += o.terminated ? 1 : 0;
    for (std::size_t i = 0; i < agents; ++i)
      stats.agent_return_means[i] += agent_returns[e * agents + i];
  }
  if (episodes > 0) {
    const double n = episodes;
    stats.return_mean = sum / n;
    stats.discounted_return_mean = discounted_sum / n;
    stats.steps_mean = steps_sum / n;
    for (double& r : stats.agent_return_means) r /= n;
    if (episodes > 1) {
      const double var = (sum_sq - n * stats.return_mean * stats.return_mean) / (n - 1);
      stats.return_std = std::sqrt(std::max(0.0, var));
    }
  }
  return stats;
}

ReturnStats evaluate_policy(std::span<Environment* const> envs, const JointPolicy& policy,
                            int episodes, double gamma, Rng& rng) {
  std::vector<EvaluationWorker> workers;
  for (Environment* env : envs) workers.push_back({env, policy});
  return evaluate_policy(workers, episodes, gamma, rng);
}

ReturnStats evaluate_policy(Environment& env, const JointPolicy& policy, int episodes, double gamma,
                            Rng& rng) {
  EvaluationWorker worker{&env, policy};
  return evaluate_policy(std::span<EvaluationWorker>(&worker, 1), episodes, gamma, rng);
}

}  // namespace marl
