#include "marl/team_q_learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "marl/central_value.hpp"
#include "marl/recurrent_team_q_learner.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/n_step.hpp"

namespace marl::team {

namespace {

std::vector<int> actions_of(const Environment& env) {
  std::vector<int> a;
  for (int i = 0; i < env.num_agents(); ++i) a.push_back(env.num_actions(i));
  return a;
}

int observation_size(const Environment& env, int agent) {
  int size = 1;
  for (int d : env.observation_shape(agent)) size *= d;
  return size;
}

}  // namespace

TeamQLearner::TeamQLearner(const Environment& env, TeamQDef def)
    : def_(std::move(def)),
      layout_(TeamLayout::of(env)),
      actions_(actions_of(env)),
      online_(layout_, actions_, def_.network, def_.share_parameters),
      target_(layout_, actions_, def_.network, def_.share_parameters),
      discounts_(rl::discount_powers(def_.gamma)),
      value_norm_(def_.value_normalization) {
  if (!def_.mixer.make) throw std::logic_error("a team Q-learner without a mixer");
  def_.reference = def_.reference.resolve(rl::ExactPolicyValue::available(env));
  mixer_ = def_.mixer.make(layout_);
  target_mixer_ = def_.mixer.make(layout_);
  mixer_nets_ = mixer_->networks();
  target_mixer_nets_ = target_mixer_->networks();
  for (int k = 0; k < online_.num_networks(); ++k) {
    optimizers_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net(k).num_params()));
  }
  for (nn::Network<float>* net : mixer_nets_) {
    optimizers_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, net->num_params()));
  }
}

long long TeamQLearner::num_params() const {
  return online_.num_params() + mixer_->num_params();
}

double TeamQLearner::update(const TeamReplay& replay, std::span<const std::size_t> indices,
                            std::span<const float> weights, rl::UpdateStats& stats) {
  const int B = def_.batch_size, n = layout_.agents;
  const Eigen::Index nB = static_cast<Eigen::Index>(n) * B;
  const auto uB = static_cast<std::size_t>(B);
  // The next observations go straight into the online networks' input buffers (no copy into
  // them); the target networks take them from there.
  online_.prepare_inputs(B);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      online_.encode(i, replay.next_observation(slot, i), online_.input(i, k));
    }
  }
  if (mixer_->reads_state()) {
    s_.resize(layout_.state_size, B);
    s_next_.resize(layout_.state_size, B);
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const auto s = replay.state(slot), s2 = replay.next_state(slot);
      std::copy(s.begin(), s.end(), s_.col(k).data());
      std::copy(s2.begin(), s2.end(), s_next_.col(k).data());
    }
  }

  // Bootstrap utilities: the target networks at the next state's best valid action (the online
  // networks' choice for double Q), 0 after termination.
  best_.assign(static_cast<std::size_t>(nB), -1);
  if (def_.double_dqn) {
    const nn::Matrix<float>& q = online_.forward_inputs();
    for (int i = 0; i < n; ++i) {
      const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(i)]);
      for (int k = 0; k < B; ++k) {
        const std::size_t slot = indices[static_cast<std::size_t>(k)];
        if (replay.terminated(slot)) continue;
        const Eigen::Index col = static_cast<Eigen::Index>(i) * B + k;
        best_[static_cast<std::size_t>(col)] =
            masked_argmax({q.col(col).data(), own}, replay.next_mask(slot, i).first(own));
      }
    }
  }
  const nn::Matrix<float>& qt = target_.forward_inputs_of(online_);
  q_next_.resize(n, B);
  for (int i = 0; i < n; ++i) {
    const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const Eigen::Index col = static_cast<Eigen::Index>(i) * B + k;
      float v = 0;
      if (!replay.terminated(slot)) {
        int a = best_[static_cast<std::size_t>(col)];
        if (a < 0) {
          a = masked_argmax({qt.col(col).data(), own}, replay.next_mask(slot, i).first(own));
          best_[static_cast<std::size_t>(col)] = a;
        }
        v = qt(a, col);
      }
      q_next_(i, k) = v;
    }
  }
  // The targets: each value's reward plus the discounted mix of the bootstrap utilities (the
  // target mixer's; Weighted QMIX's target Q*^ at the greedy joint action), the reward alone
  // after termination.
  const bool per_agent = mixer_->per_agent();
  const int V = per_agent ? n : 1;  // values trained per transition
  const bool own_rewards = mixer_->own_rewards();
  const double scale = reward_scale();
  CentralValue* const central = mixer_->central();
  const nn::Matrix<float>& next = central ? target_mixer_->central()->forward(s_next_, best_)
                                          : target_mixer_->forward(q_next_, s_next_);
  y_.resize(1, static_cast<Eigen::Index>(V) * B);
  for (int i = 0; i < V; ++i) {
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const double r = scale * (own_rewards ? replay.reward(slot, i) : replay.team_reward(slot));
      const Eigen::Index c = static_cast<Eigen::Index>(i) * B + k;
      const double discount = discounts_[static_cast<std::size_t>(replay.steps(slot))];
      const double bootstrap =
          value_norm_.enabled() ? value_norm_.denormalize(next(0, c)) : next(0, c);
      y_(0, c) = static_cast<float>(r + (replay.terminated(slot) ? 0.0 : discount * bootstrap));
    }
  }
  if (value_norm_.enabled()) {
    // PopArt: the statistics take the targets, every value keeps its meaning in the rewards'
    // units, and the loss is on the standardised targets (the online forward below is after).
    targets_.assign(y_.data(), y_.data() + y_.size());
    rescale_team_values(value_norm_.observe(targets_), online_, *mixer_, target_, *target_mixer_);
    for (Eigen::Index c = 0; c < y_.cols(); ++c) {
      y_(0, c) = static_cast<float>(value_norm_.normalize(y_(0, c)));
    }
  }

  // The online utilities of the actions taken, mixed, against the targets.
  online_.zero_grad();
  for (nn::Network<float>* net : mixer_nets_) net->zero_grad();
  online_.prepare_inputs(B);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < B; ++k) {
      online_.encode(i, replay.observation(indices[static_cast<std::size_t>(k)], i),
                     online_.input(i, k));
    }
  }
  const nn::Matrix<float>& q = online_.forward_inputs();
  q_chosen_.resize(n, B);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      q_chosen_(i, k) = q(replay.action(slot, i), static_cast<Eigen::Index>(i) * B + k);
    }
  }
  const nn::Matrix<float>& values = mixer_->forward(q_chosen_, s_);
  // Every agent's value of a transition weighs as the transition.
  if (per_agent) {
    value_weights_.resize(weights.size() * static_cast<std::size_t>(V));
    for (int i = 0; i < V; ++i) {
      std::copy(weights.begin(), weights.end(),
                value_weights_.begin() + static_cast<std::ptrdiff_t>(i) * B);
    }
  }
  g_tot_.resize(1, values.cols());
  double loss = 0;
  if (central) {
    loss = train_central(*central, replay, indices, weights, q, values);
    weights = value_weights_;
  }
  loss += nn::loss_and_gradient<float>(def_.loss, values, y_,
                                       per_agent ? std::span<const float>(value_weights_) : weights,
                                       {}, g_tot_);
  // A transition's TD error: the team value's, or the mean of the agents' own.
  td_.assign(uB, 0.0);
  for (int i = 0; i < V; ++i) {
    for (int k = 0; k < B; ++k) {
      const Eigen::Index c = static_cast<Eigen::Index>(i) * B + k;
      if (per_agent) {
        td_[static_cast<std::size_t>(k)] += (y_(0, c) - static_cast<double>(values(0, c))) / n;
      } else {
        td_[static_cast<std::size_t>(k)] = y_(0, c) - values(0, c);
      }
    }
  }
  const nn::Matrix<float>& dq = mixer_->backward(g_tot_);
  grad_.setZero(online_.outputs(), nB);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      grad_(replay.action(slot, i), static_cast<Eigen::Index>(i) * B + k) = dq(i, k);
    }
  }
  // The curve's TD errors and Q values in the rewards' units: an agent's utility stands for
  // sd Q_i + mean of its own value (iql), or the sum's share of the team's (a shift of the sum).
  const bool normalized = value_norm_.enabled();
  const double sd = value_norm_.sd();
  const double mean = per_agent ? n * value_norm_.mean() : value_norm_.mean();
  for (int k = 0; k < B; ++k) {
    const double td = td_[static_cast<std::size_t>(k)], q_sum = q_chosen_.col(k).sum();
    stats.add_sample(normalized ? sd * td : td, normalized ? sd * q_sum + mean : q_sum);
  }
  online_.backward(grad_, B);
  networks([](nn::Network<float>& net, nn::Network<float>&, nn::Optimizer<float>* optimizer) {
    optimizer->step(net.params(), net.grads());
  });
  stats.add_grad_norm(rl::joint_grad_norm(optimizers_));
  return loss;
}

double TeamQLearner::train_central(CentralValue& central, const TeamReplay& replay,
                                   std::span<const std::size_t> indices,
                                   std::span<const float> weights, const nn::Matrix<float>& q,
                                   const nn::Matrix<float>& q_tot) {
  const int B = def_.batch_size, n = layout_.agents;
  // Every agent's action taken and greedy one (the online utilities' masked argmax in s).
  taken_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(B));
  greedy_joint_.resize(taken_.size());
  for (int i = 0; i < n; ++i) {
    const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const Eigen::Index col = static_cast<Eigen::Index>(i) * B + k;
      taken_[static_cast<std::size_t>(col)] = replay.action(slot, i);
      greedy_joint_[static_cast<std::size_t>(col)] =
          masked_argmax({q.col(col).data(), own}, replay.mask(slot, i).first(own));
    }
  }
  // CW compares each target with Q*^ at the greedy joint action: a forward before the one the
  // gradient is taken of.
  if (central.weighting() == CentralValue::Weighting::Central) {
    central_at_greedy_ = central.forward(s_, greedy_joint_);
  } else {
    central_at_greedy_.setZero(1, B);
  }
  value_weights_.resize(static_cast<std::size_t>(B));
  for (int k = 0; k < B; ++k) {
    bool greedy = true;
    for (int i = 0; i < n; ++i) {
      const std::size_t c =
          static_cast<std::size_t>(i) * static_cast<std::size_t>(B) + static_cast<std::size_t>(k);
      greedy = greedy && taken_[c] == greedy_joint_[c];
    }
    const auto uk = static_cast<std::size_t>(k);
    value_weights_[uk] = (weights.empty() ? 1.0f : weights[uk]) *
                         central.weight(greedy, y_(0, k), q_tot(0, k), central_at_greedy_(0, k));
  }
  // Q*^ learns the targets unweighted (but for the replay's importance weights).
  const nn::Matrix<float>& values = central.forward(s_, taken_);
  g_central_.resize(1, B);
  const double loss = nn::loss_and_gradient<float>(def_.loss, values, y_, weights, {}, g_central_);
  central.backward(g_central_);
  return loss;
}

void rescale_team_values(rl::ValueNormalizer::Rescale r, AgentNetworks& online, Mixer& mixer,
                         AgentNetworks& target, Mixer& target_mixer) {
  const auto rescale = [r](AgentNetworks& agents, Mixer& m) {
    std::vector<nn::Network<float>*> utilities;
    for (int k = 0; k < agents.num_networks(); ++k) utilities.push_back(&agents.net(k));
    m.rescale_values(r.scale, r.shift, utilities);
  };
  rescale(online, mixer);
  rescale(target, target_mixer);
}

void TeamQLearner::require_finite_parameters(long long step) const {
  for (int k = 0; k < online_.num_networks(); ++k) {
    online_.net(k).require_finite_params("step", step, "an agent network");
  }
  for (const nn::Network<float>* net : mixer_nets_) {
    net->require_finite_params("step", step, "the mixer");
  }
}

TeamQLearner::~TeamQLearner() = default;

namespace {

// What an n-step window keeps of the team state a step starts from.
struct TeamFirst {
  std::vector<float> observations, global;
  std::vector<std::uint8_t> masks;
  std::vector<int> actions;
  void state(StateArchive& a) {
    a.vector(observations);
    a.vector(global);
    a.vector(masks);
    a.vector(actions);
  }
};

}  // namespace

struct TeamQLearner::Run {
  Rng explore, replay_rng, policy_rng;
  TeamReplay replay;
  // Each copy's observations, masks and state, and the s' of the transition being stored.
  std::vector<std::vector<float>> obs, state;
  std::vector<std::vector<std::uint8_t>> masks;
  std::vector<float> next_obs, next_state;
  std::vector<std::uint8_t> next_masks;
  std::vector<double> credit;  ///< credit: true, each agent's for the step being stored
  rl::ReplaySample sample;
  rl::UpdateStats stats;  ///< since the last curve row
  JointPolicy greedy;     ///< every agent's greedy action, on policy_rng
  // choose(): the greedy queries of one decision, where their actions go, and the actions.
  std::vector<AgentNetworks::Query> queries;
  std::vector<std::size_t> greedy_slots;
  std::vector<int> greedy_actions;
  std::unique_ptr<rl::NStepWindow<TeamFirst>> window;  ///< n_step > 1
};

rl::StepLearner::Loop TeamQLearner::loop() const {
  return {def_.mixer.name, def_.gamma,     def_.total_steps,
          def_.collection, def_.reference, def_.reward_scaling};
}

void TeamQLearner::begin(RunContext& ctx) {
  for (auto& optimizer : optimizers_) optimizer->measure_norm(ctx.training_log_every() > 0);
  Rng init_rng = ctx.rngs().stream("init");
  online_.initialize(init_rng);
  target_.copy_params_from(online_);
  mixer_->initialize(init_rng);
  networks([](nn::Network<float>& online, nn::Network<float>& target, nn::Optimizer<float>*) {
    target.copy_params_from(online);
  });
  const auto K = static_cast<std::size_t>(collector().size());
  const auto n = static_cast<std::size_t>(layout_.agents);
  const auto d = static_cast<std::size_t>(layout_.observation_size);
  const auto A = static_cast<std::size_t>(layout_.max_actions);
  const auto S = static_cast<std::size_t>(layout_.state_size);
  run_.reset(new Run{ctx.rngs().stream("exploration"),
                     ctx.rngs().stream("replay"),
                     ctx.rngs().stream("policy"),
                     TeamReplay(def_.replay, layout_),
                     std::vector<std::vector<float>>(K, std::vector<float>(n * d)),
                     std::vector<std::vector<float>>(K, std::vector<float>(S)),
                     std::vector<std::vector<std::uint8_t>>(K, std::vector<std::uint8_t>(n * A)),
                     std::vector<float>(n * d),
                     std::vector<float>(S),
                     std::vector<std::uint8_t>(n * A),
                     std::vector<double>(n),
                     {},
                     {},
                     {},
                     {},
                     {},
                     {},
                     {}});
  if (def_.n_step > 1) {
    run_->window =
        std::make_unique<rl::NStepWindow<TeamFirst>>(def_.n_step, def_.gamma, collector().size());
  }
  run_->greedy = as_joint_policy(online_, run_->policy_rng);
  if (pipelined()) {
    acting_ =
        std::make_unique<AgentNetworks>(layout_, actions_, def_.network, def_.share_parameters);
  }
}

void TeamQLearner::refresh_acting() {
  acting_->copy_params_from(online_);
}

void TeamQLearner::read(const Environment& e, std::vector<float>& o, std::vector<std::uint8_t>& m,
                        std::vector<float>& s) const {
  const auto d = static_cast<std::size_t>(layout_.observation_size);
  const auto A = static_cast<std::size_t>(layout_.max_actions);
  std::fill(o.begin(), o.end(), 0.0f);
  std::fill(m.begin(), m.end(), std::uint8_t{0});
  for (int i = 0; i < layout_.agents; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    e.observe(i, {o.data() + ui * d, static_cast<std::size_t>(observation_size(e, i))});
    e.action_mask(i, {m.data() + ui * A, static_cast<std::size_t>(actions_[ui])});
  }
  e.state(s);
}

void TeamQLearner::observe(int copy) {
  const auto k = static_cast<std::size_t>(copy);
  read(collector().copies().env(copy), run_->obs[k], run_->masks[k], run_->state[k]);
}

// Each agent's epsilon-greedy action over its valid actions, in copy and agent order from the one
// exploration stream (a greedy action draws nothing), the greedy ones in one forward.
void TeamQLearner::choose(long long first, int counted, std::span<int> joints) {
  Run& r = *run_;
  const auto n = static_cast<std::size_t>(layout_.agents);
  const auto d = static_cast<std::size_t>(layout_.observation_size);
  const auto A = static_cast<std::size_t>(layout_.max_actions);
  r.queries.clear();
  r.greedy_slots.clear();
  for (std::size_t k = 0; k < r.obs.size(); ++k) {
    const long long at = first + 1 + std::min<long long>(static_cast<long long>(k), counted - 1);
    const double eps = def_.epsilon.at(at);
    for (std::size_t i = 0; i < n; ++i) {
      const std::span<const std::uint8_t> mask{r.masks[k].data() + i * A,
                                               static_cast<std::size_t>(actions_[i])};
      if (r.explore.bernoulli(eps)) {
        joints[k * n + i] = random_valid_action(mask, r.explore);
      } else {
        r.queries.push_back({static_cast<int>(i), {r.obs[k].data() + i * d, d}, mask});
        r.greedy_slots.push_back(k * n + i);
      }
    }
  }
  r.greedy_actions.resize(r.queries.size());
  (pipelined() ? *acting_ : online_).act_all(r.queries, r.greedy_actions);
  for (std::size_t q = 0; q < r.queries.size(); ++q)
    joints[r.greedy_slots[q]] = r.greedy_actions[q];
}

void TeamQLearner::store(int copy, std::span<const int> joint, std::span<const double> rewards,
                         StepStatus status) {
  Run& r = *run_;
  const auto k = static_cast<std::size_t>(copy);
  const Environment& env = collector().copies().env(copy);
  read(env, r.next_obs, r.next_masks, r.next_state);
  if (def_.credit) {
    env.credit(r.credit);
    rewards = r.credit;
  }
  double team = 0;
  for (double x : rewards) team += x;
  count_reward(copy, team, status);
  // Truncation is not termination: the target still bootstraps from s'.
  if (!r.window) {
    r.replay.add({r.obs[k], r.next_obs, r.state[k], r.next_state, joint, rewards, r.masks[k],
                  r.next_masks, status});
  } else {
    r.window->add(
        copy, {r.obs[k], r.state[k], r.masks[k], {joint.begin(), joint.end()}}, rewards, status,
        [&](const rl::NStepWindow<TeamFirst>::Pending& p, StepStatus end) {
          r.replay.add({p.first.observations, r.next_obs, p.first.global, r.next_state,
                        p.first.actions, p.rewards, p.first.masks, r.next_masks, end, p.steps});
        });
  }
  r.obs[k].swap(r.next_obs);
  r.masks[k].swap(r.next_masks);
  r.state[k].swap(r.next_state);
}

void TeamQLearner::learn(long long step) {
  Run& r = *run_;
  if (step >= def_.learning_starts && step % def_.train_frequency == 0 && r.replay.size() > 0) {
    r.replay.sample(static_cast<std::size_t>(def_.batch_size), r.replay_rng, r.sample);
    const double loss = update(r.replay, r.sample.indices, r.sample.weights, r.stats);
    // Before the priorities: a NaN priority would corrupt the sum tree.
    require_finite(loss, "step", step, "the TD loss");
    require_finite_parameters(step);
    r.stats.add_loss(loss);
    r.replay.update_priorities(r.sample.indices, td_);
    r.stats.count_update();
    networks([&](nn::Network<float>& online, nn::Network<float>& target, nn::Optimizer<float>*) {
      def_.target.after_update(online, target);
    });
  }
  networks([&](nn::Network<float>& online, nn::Network<float>& target, nn::Optimizer<float>*) {
    def_.target.after_tick(step, online, target);
  });
}

ReturnStats TeamQLearner::evaluate(RunContext& ctx) {
  return rl::evaluate_greedy(ctx, run_->greedy, def_.gamma);
}

double TeamQLearner::exact_value(rl::ExactPolicyValue& exact, Environment& env) {
  return exact.value_of(run_->greedy, env);
}

std::vector<double> TeamQLearner::curve_row(const rl::StepEvaluation& e) {
  return rl::q_curve_row(
      e, def_.epsilon.at(e.step),
      def_.replay.prioritized ? run_->replay.beta() : std::numeric_limits<double>::quiet_NaN(),
      run_->stats, def_.batch_size);
}

void TeamQLearner::training_row(long long step, std::vector<double>& row) {
  rl::q_training_row(run_->stats, def_.batch_size, optimizers_.front()->learning_rate(),
                     def_.epsilon.at(step), row);
}

void TeamQLearner::state(StateArchive& a) {
  Run& r = *run_;
  a.values(r.explore, r.replay_rng, r.policy_rng, r.stats);
  networks([&](nn::Network<float>& online, nn::Network<float>& target, nn::Optimizer<float>* opt) {
    nn::state(a, online, opt);
    nn::state(a, target);
  });
  a.part(r.replay);
  if (r.window) r.window->state(a);
  if (value_norm_.enabled()) value_norm_.state(a);
}

void TeamQLearner::finish(RunContext& ctx) {
  online_.save(ctx.run_dir(), optimizers_);
  for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
    nn::save_network(ctx.run_dir() / ("mixer" + std::to_string(k) + ".bin"), *mixer_nets_[k],
                     optimizers_[static_cast<std::size_t>(online_.num_networks()) + k].get());
  }
  ctx.set_metric("network", online_.net(0).describe());
  ctx.set_metric("parameters", static_cast<std::int64_t>(num_params()));
  if (!mixer_nets_.empty()) {
    ctx.set_metric("mixer_parameters", static_cast<std::int64_t>(mixer_->num_params()));
  }
}

std::string TeamQLearner::describe() const {
  return "utility network " + online_.net(0).describe() +
         (online_.shared() ? ", shared by " : ", one per agent of ") +
         std::to_string(layout_.agents) + " agents";
}

ReturnStats TeamQLearner::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                         const RngStreams& rngs, int episodes) {
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
}

GreedyPolicy TeamQLearner::load_policy(const std::filesystem::path& run_dir,
                                       const RngStreams& rngs) {
  online_.load(run_dir);
  // The greedy agent networks never draw; the stream lives as long as the policy.
  auto policy_rng = std::make_shared<Rng>(rngs.stream("policy"));
  JointPolicy act = as_joint_policy(online_, *policy_rng);
  return {[act, policy_rng](const Environment& env, std::span<int> joint) { act(env, joint); }};
}

std::unique_ptr<Algorithm> build_team_q_learner(TeamQDef def, const Params& p,
                                                const AlgorithmContext& context) {
  const Environment& env = context.env;
  rl::check_reference(def.reference, env, p);
  const TeamLayout layout = TeamLayout::of(env);
  rl::check_credit(def.credit, env, p);
  for (int i = 0; i < env.num_agents(); ++i) {
    if (env.observation_shape(i).size() != 1 && layout.observation_image.empty()) {
      p.fail_section("agent " + std::to_string(i) +
                     "'s observation is neither a flat vector nor the same image as every "
                     "other agent's; the team learners' utility networks take one of those");
    }
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.network.batch = 2 * def.batch_size * env.num_agents();  // every agent's s and s' at once
  def.optimizer = nn::optimizer_section(context.sections);
  rl::fit_learning_rate_decay(def.optimizer, def.training_steps(), context.sections);
  def.replay = rl::replay_section(context.sections, def.batch_size, p);
  // Lambda-returns need the steps after each one: they train on chunks of episodes, as
  // recurrent agents do, whatever the network.
  if (def.network.recurrent() || def.td_lambda > 0) {
    return make_recurrent_team_q_learner(env, def, p, context.sections);
  }
  const char* const chunks_only =
      "applies to training on chunks of episodes only (a gru in network.layers, or td_lambda "
      "> 0)";
  if (def.sequence.length != 0) p.fail("sequence_length", chunks_only);
  if (def.sequence.burn_in != 0) {
    p.fail("burn_in", "applies to recurrent agents only (a gru in network.layers)");
  }
  rl::require_replay_memory(TeamReplay::bytes(def.replay, layout), context.sections);
  return std::make_unique<TeamQLearner>(env, def);
}

namespace {

std::vector<MixerSpec>& mixer_specs() {
  static std::vector<MixerSpec> specs;
  return specs;
}

}  // namespace

bool add_mixer_spec(MixerSpec spec) {
  mixer_specs().push_back(std::move(spec));
  return true;
}

MixerSpec mixer_spec(const std::string& name) {
  std::string known;
  for (const MixerSpec& spec : mixer_specs()) {
    if (spec.name == name) return spec;
    known += (known.empty() ? "" : ", ") + spec.name;
  }
  throw std::invalid_argument("no mixer '" + name + "' (registered: " + known + ")");
}

}  // namespace marl::team
