#include "core/foreign_names.hpp"

#include <algorithm>
#include <cctype>

namespace marl {

namespace {

struct ForeignKey {
  const char* name;
  const char* here;
  const char* whose;
};

// Keys of the frameworks this project's users come from, and this project's key for the same
// thing. Names that are this project's own keys somewhere (gamma, batch_size, tau, ...) are not
// here: the section's own did-you-mean finds those.
constexpr ForeignKey kForeignKeys[] = {
    {"lr", "optimizer.learning_rate", "EPyMARL's and CleanRL's lr"},
    {"learning_rate", "optimizer.learning_rate", "Stable-Baselines3's learning_rate"},
    {"t_max", "algorithm.total_steps", "EPyMARL's t_max"},
    {"total_timesteps", "algorithm.total_steps",
     "CleanRL's and Stable-Baselines3's total_timesteps"},
    {"n_timesteps", "algorithm.total_steps", "rl-zoo3's n_timesteps"},
    {"num_env_steps", "algorithm.total_steps", "MAPPO's num_env_steps"},
    {"buffer_size", "replay.capacity", "EPyMARL's and Stable-Baselines3's buffer_size"},
    {"epsilon_anneal_time", "algorithm.epsilon_decay_steps", "EPyMARL's epsilon_anneal_time"},
    {"exploration_fraction", "algorithm.epsilon_decay_steps",
     "Stable-Baselines3's exploration_fraction, here in steps"},
    {"epsilon_finish", "algorithm.epsilon_end", "EPyMARL's epsilon_finish"},
    {"exploration_final_eps", "algorithm.epsilon_end", "Stable-Baselines3's exploration_final_eps"},
    {"target_update_interval", "algorithm.target_update",
     "EPyMARL's and Stable-Baselines3's target_update_interval"},
    {"double_q", "algorithm.double_dqn", "EPyMARL's double_q"},
    {"grad_norm_clip", "optimizer.clip_norm", "EPyMARL's grad_norm_clip"},
    {"max_grad_norm", "optimizer.clip_norm",
     "Stable-Baselines3's, CleanRL's and MAPPO's max_grad_norm"},
    {"ent_coef", "algorithm.entropy_coef", "Stable-Baselines3's and CleanRL's ent_coef"},
    {"clip_range", "algorithm.clip", "Stable-Baselines3's clip_range"},
    {"clip_coef", "algorithm.clip", "CleanRL's clip_coef"},
    {"clip_param", "algorithm.clip", "MAPPO's clip_param"},
    {"n_epochs", "algorithm.epochs", "Stable-Baselines3's n_epochs"},
    {"update_epochs", "algorithm.epochs", "CleanRL's update_epochs"},
    {"ppo_epoch", "algorithm.epochs", "MAPPO's ppo_epoch"},
    {"n_steps", "algorithm.rollout_steps", "Stable-Baselines3's n_steps"},
    {"num_steps", "algorithm.rollout_steps", "CleanRL's num_steps"},
    {"episode_length", "algorithm.rollout_steps", "MAPPO's episode_length"},
    {"num_minibatches", "algorithm.minibatches", "CleanRL's num_minibatches"},
    {"num_mini_batch", "algorithm.minibatches", "MAPPO's num_mini_batch"},
    {"n_envs", "algorithm.envs", "Stable-Baselines3's n_envs"},
    {"num_envs", "algorithm.envs", "CleanRL's num_envs"},
    {"batch_size_run", "algorithm.envs", "EPyMARL's batch_size_run"},
    {"n_rollout_threads", "algorithm.envs", "MAPPO's n_rollout_threads"},
    {"standardise_rewards", "algorithm.reward_scaling", "EPyMARL's standardise_rewards"},
    {"standardise_returns", "algorithm.value_normalization", "EPyMARL's standardise_returns"},
    {"use_popart", "algorithm.value_normalization", "MAPPO's use_popart"},
    {"test_nepisode", "evaluation.episodes", "EPyMARL's test_nepisode"},
    {"n_eval_episodes", "evaluation.episodes", "Stable-Baselines3's n_eval_episodes"},
    {"test_interval", "evaluation.every", "EPyMARL's test_interval"},
    {"eval_freq", "evaluation.every", "Stable-Baselines3's eval_freq"},
    {"mixer", "algorithm.type", "EPyMARL's mixer: vdn, qmix"},
    {"env", "environment.type", "EPyMARL's and rl-zoo3's env"},
    {"env_id", "environment.type", "CleanRL's env_id"},
    {"seed", "experiment.seed", "the run's seed, also --seed N"},
    {"hidden_dim", "network.layers", "EPyMARL's hidden_dim"},
    {"net_arch", "network.layers", "Stable-Baselines3's net_arch"},
};

struct ForeignAlgorithm {
  const char* name;
  const char* here;
};

constexpr ForeignAlgorithm kForeignAlgorithms[] = {
    {"mappo",
     "MAPPO is policy_gradient: PPO clipping, GAE and a critic on the global state (execution: "
     "decentralized, the default, for a shared actor on each agent's own observation)"},
    {"ippo",
     "the nearest is policy_gradient with execution: decentralized (a shared actor on each "
     "agent's observation; its critic reads the global state, as MAPPO's does: IPPO's critics "
     "on each agent's own observation are not built)"},
    {"ppo", "PPO is policy_gradient (clip 0.2 by default), for one agent as for a team"},
    {"a2c", "A2C is policy_gradient with clip: 0 (the plain advantage actor-critic)"},
    {"maa2c", "MAA2C is policy_gradient with clip: 0 (the critic on the global state)"},
    {"qplex", "not built; for payoffs QMIX cannot represent, cw_qmix and ow_qmix (Weighted QMIX)"},
    {"qtran", "not built; for payoffs QMIX cannot represent, cw_qmix and ow_qmix (Weighted QMIX)"},
    {"wqmix", "Weighted QMIX is cw_qmix (centrally weighted) or ow_qmix (optimistically weighted)"},
    {"coma", "not built; the actor-critic with a centralized critic is policy_gradient"},
    {"maddpg", "not built (continuous actions); the actor-critic is policy_gradient"},
    {"ia2c", "the nearest is policy_gradient with clip: 0 and execution: decentralized"},
    {"idqn", "independent DQN on each agent's observation is iql"},
    {"q_learning",
     "tabular Q-learning is not built; value_iteration and tbvi plan on the model, iql learns"},
};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

std::string did_you_mean(std::string_view key, const std::string& guess) {
  const std::string k = lower(key);
  const ForeignKey* foreign = nullptr;
  for (const ForeignKey& f : kForeignKeys) {
    if (k == f.name) foreign = &f;
  }
  if (!foreign) return guess.empty() ? "" : "; did you mean '" + guess + "'?";
  if (guess.empty() || foreign->here == guess || foreign->here == "algorithm." + guess) {
    return "; did you mean '" + std::string(foreign->here) + "'? (" + foreign->whose + ")";
  }
  return "; did you mean '" + guess + "'? (" + foreign->whose + " is " + foreign->here + ")";
}

std::vector<std::string> foreign_key_targets() {
  std::vector<std::string> out;
  for (const ForeignKey& f : kForeignKeys) out.emplace_back(f.here);
  return out;
}

std::string foreign_algorithm_hint(std::string_view type) {
  const std::string t = lower(type);
  for (const ForeignAlgorithm& f : kForeignAlgorithms) {
    if (t == f.name) return f.here;
  }
  return {};
}

}  // namespace marl
