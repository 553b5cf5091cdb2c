#include "core/evaluation.hpp"

#include <cmath>
#include <vector>

namespace marl {

void ReturnStats::save(StateWriter& w) const {
  w.put(episodes);
  w.put(return_mean);
  w.put(return_std);
  w.put(discounted_return_mean);
  w.put(steps_mean);
  w.put_vector(agent_return_means);
}

void ReturnStats::load(StateReader& r) {
  episodes = r.get<int>();
  return_mean = r.get<double>();
  return_std = r.get<double>();
  discounted_return_mean = r.get<double>();
  steps_mean = r.get<double>();
  r.get_vector(agent_return_means);
}

ReturnStats evaluate_policy(Environment& env, const JointPolicy& policy, int episodes, double gamma,
                            Rng& rng) {
  const auto agents = static_cast<std::size_t>(env.num_agents());
  std::vector<int> action(agents);
  std::vector<double> rewards(agents);
  ReturnStats stats;
  stats.episodes = episodes;
  stats.agent_return_means.assign(agents, 0.0);
  double sum = 0, sum_sq = 0, discounted_sum = 0, steps_sum = 0;
  for (int e = 0; e < episodes; ++e) {
    env.reset(rng);
    double total = 0, discounted = 0, discount = 1;
    long steps = 0;
    StepStatus status;
    do {
      policy(env, action);
      status = env.step(action, rewards, rng);
      double team = 0;
      for (std::size_t i = 0; i < agents; ++i) {
        team += rewards[i];
        stats.agent_return_means[i] += rewards[i];
      }
      total += team;
      discounted += discount * team;
      discount *= gamma;
      ++steps;
    } while (!status.terminated && !status.truncated);
    sum += total;
    sum_sq += total * total;
    discounted_sum += discounted;
    steps_sum += static_cast<double>(steps);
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

}  // namespace marl
