#include "core/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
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
  w.put(static_cast<std::int64_t>(metric_names.size()));
  for (const std::string& name : metric_names) w.put_text(name);
  w.put_vector(metric_means);
}

void ReturnStats::load(StateReader& r) {
  episodes = r.get<int>();
  return_mean = r.get<double>();
  return_std = r.get<double>();
  discounted_return_mean = r.get<double>();
  steps_mean = r.get<double>();
  terminated = r.get_in<int>(0, episodes, "terminated episodes");
  r.get_vector(agent_return_means);
  const auto names = r.get_in<std::int64_t>(0, 1 << 16, "episode metrics");
  metric_names.assign(static_cast<std::size_t>(names), std::string());
  for (std::string& name : metric_names) name = r.get_text();
  r.get_vector(metric_means);
  if (metric_means.size() != metric_names.size())
    r.fail("holds episode metrics without their names");
}

namespace {

// What one episode adds to the statistics.
struct EpisodeOutcome {
  double total = 0, discounted = 0, steps = 0;
  bool terminated = false;
};

void run_episode(EvaluationWorker& w, double gamma, Rng& rng, std::vector<int>& action,
                 std::vector<double>& rewards, EpisodeOutcome& out, std::span<double> agent_returns,
                 std::span<double> metrics) {
  Environment& env = *w.env;
  const JointPolicy& policy = w.policy;
  env.reset(rng);
  if (w.episode_start) w.episode_start();
  const int limit = env.step_limit();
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
    if (!status.terminated && !status.truncated && out.steps >= limit) {
      // An environment's bound is part of its contract: past it, the episode may never end.
      throw std::logic_error("an evaluation episode passed the environment's step limit of " +
                             std::to_string(limit) + " steps without ending");
    }
  } while (!status.terminated && !status.truncated);
  out.terminated = status.terminated;
  if (!metrics.empty()) env.episode_metrics(metrics);
}

// Rewards near the largest double overflow a return. The mean is then an infinity, also where
// overflows of both signs met (NaN): curves and metrics read an infinity as a diverged run, while
// a NaN there means "no value".
double overflowed_as_infinite(double value) {
  return std::isnan(value) ? std::numeric_limits<double>::infinity() : value;
}

// The mean of `n` values that add up to `sum`: where the sum overflowed and the values did not (a
// goal reward of 1e308 in every episode), they are scaled before they are added, so that only a
// mean past the largest double is an infinity.
template <class Value>
double mean_of(double sum, std::size_t n, Value value) {
  if (std::isfinite(sum)) return sum / static_cast<double>(n);
  double scaled = 0;
  for (std::size_t e = 0; e < n; ++e) scaled += value(e) / static_cast<double>(n);
  return overflowed_as_infinite(scaled);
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
  const std::vector<std::string> metric_names = workers[0].env->episode_metric_names();
  const std::size_t m = metric_names.size();
  std::vector<double> metrics(n_episodes * m, 0.0);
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
                  {agent_returns.data() + e * agents, agents}, {metrics.data() + e * m, m});
    }
  });
  // Summed in episode order, whichever thread ran which episode.
  ReturnStats stats;
  stats.episodes = episodes;
  stats.agent_return_means.assign(agents, 0.0);
  stats.metric_names = metric_names;
  stats.metric_means.assign(m, 0.0);
  for (std::size_t e = 0; e < n_episodes; ++e) {
    for (std::size_t k = 0; k < m; ++k) stats.metric_means[k] += metrics[e * m + k];
  }
  for (std::size_t k = 0; k < m && n_episodes > 0; ++k) {
    stats.metric_means[k] /= static_cast<double>(n_episodes);
  }
  if (n_episodes == 0) {
    std::fill(stats.metric_means.begin(), stats.metric_means.end(),
              std::numeric_limits<double>::quiet_NaN());
  }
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
    stats.return_mean = mean_of(sum, n_episodes, [&](std::size_t e) { return outcomes[e].total; });
    stats.discounted_return_mean =
        mean_of(discounted_sum, n_episodes, [&](std::size_t e) { return outcomes[e].discounted; });
    stats.steps_mean = steps_sum / n;
    for (std::size_t i = 0; i < agents; ++i) {
      stats.agent_return_means[i] =
          mean_of(stats.agent_return_means[i], n_episodes,
                  [&](std::size_t e) { return agent_returns[e * agents + i]; });
    }
    if (episodes > 1) {
      const double var = (sum_sq - n * stats.return_mean * stats.return_mean) / (n - 1);
      stats.return_std = std::sqrt(std::max(0.0, var));
      if (!std::isfinite(var) && std::isfinite(stats.return_mean)) {
        // Returns above 1e154 overflow their squares: the spread of the returns scaled to at most
        // 1, then scaled back (two passes; the one above keeps its bits for every other run).
        double scale = 0;
        for (const EpisodeOutcome& o : outcomes) scale = std::max(scale, std::abs(o.total));
        double squares = 0;
        for (const EpisodeOutcome& o : outcomes) {
          const double d = o.total / scale - stats.return_mean / scale;
          squares += d * d;
        }
        stats.return_std = scale * std::sqrt(squares / (n - 1));
      }
    }
  }
  return stats;
}

Rng evaluation_episode_stream(Rng rng, std::uint64_t episode) {
  return substream(rng.next_u64(), episode);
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

ReturnStats evaluate_policy(Environment& env, const GreedyPolicy& policy, int episodes,
                            double gamma, Rng& rng) {
  EvaluationWorker worker{&env, policy.act, policy.episode_start};
  return evaluate_policy(std::span<EvaluationWorker>(&worker, 1), episodes, gamma, rng);
}

}  // namespace marl
