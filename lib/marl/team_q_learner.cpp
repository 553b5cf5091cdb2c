#include "marl/team_q_learner.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/exact_policy_value.hpp"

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

const char* mixing_name(Mixing m) {
  switch (m) {
    case Mixing::Independent:
      return "iql";
    case Mixing::Sum:
      return "vdn";
    case Mixing::Monotonic:
      return "qmix";
  }
  return "?";
}

}  // namespace

TeamQLearner::TeamQLearner(const Environment& env, TeamQDef def)
    : def_(std::move(def)),
      layout_(TeamLayout::of(env)),
      actions_(actions_of(env)),
      online_(layout_, actions_, def_.network, def_.share_parameters),
      target_(layout_, actions_, def_.network, def_.share_parameters) {
  def_.reference = def_.reference.resolve(rl::ExactPolicyValue::available(env));
  if (def_.mixing == Mixing::Monotonic) {
    mixer_ = std::make_unique<QMixer<float>>(def_.mixer, layout_.agents, layout_.state_size);
    target_mixer_ = std::make_unique<QMixer<float>>(def_.mixer, layout_.agents, layout_.state_size);
  }
  for (int k = 0; k < online_.num_networks(); ++k) {
    optimizers_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net(k).num_params()));
  }
  for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
    optimizers_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, mixer_->net(k).num_params()));
  }
}

long long TeamQLearner::num_params() const {
  return online_.num_params() + (mixer_ ? mixer_->num_params() : 0);
}

double TeamQLearner::update(const TeamReplay& replay, std::span<const std::size_t> indices,
                            std::span<const float> weights, rl::UpdateStats& stats) {
  const int B = def_.batch_size, n = layout_.agents;
  const Eigen::Index nB = static_cast<Eigen::Index>(n) * B;
  const auto uB = static_cast<std::size_t>(B);
  const auto din = static_cast<std::size_t>(online_.input_size());
  x_.resize(online_.input_size(), nB);
  x_next_.resize(online_.input_size(), nB);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const Eigen::Index col = static_cast<Eigen::Index>(i) * B + k;
      online_.encode(i, replay.observation(slot, i), {x_.col(col).data(), din});
      online_.encode(i, replay.next_observation(slot, i), {x_next_.col(col).data(), din});
    }
  }
  if (mixer_) {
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
    const nn::Matrix<float>& q = online_.forward(x_next_, B);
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
  const nn::Matrix<float>& qt = target_.forward(x_next_, B);
  q_next_.resize(n, B);
  for (int i = 0; i < n; ++i) {
    const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      const Eigen::Index col = static_cast<Eigen::Index>(i) * B + k;
      float v = 0;
      if (!replay.terminated(slot)) {
        int a = best_[static_cast<std::size_t>(col)];
        if (a < 0)
          a = masked_argmax({qt.col(col).data(), own}, replay.next_mask(slot, i).first(own));
        v = qt(a, col);
      }
      q_next_(i, k) = v;
    }
  }
  const double gamma = def_.gamma;
  const bool independent = def_.mixing == Mixing::Independent;
  if (independent) {
    y_.resize(1, nB);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < B; ++k) {
        const std::size_t slot = indices[static_cast<std::size_t>(k)];
        const double r = def_.own_reward ? replay.reward(slot, i) : replay.team_reward(slot);
        y_(0, static_cast<Eigen::Index>(i) * B + k) = static_cast<float>(r + gamma * q_next_(i, k));
      }
    }
  } else {
    y_.resize(1, B);
    if (mixer_) {
      y_ = target_mixer_->forward(q_next_, s_next_);
    } else {
      y_ = q_next_.colwise().sum();
    }
    for (int k = 0; k < B; ++k) {
      const std::size_t slot = indices[static_cast<std::size_t>(k)];
      y_(0, k) = static_cast<float>(replay.team_reward(slot) +
                                    (replay.terminated(slot) ? 0.0 : gamma * y_(0, k)));
    }
  }

  // The online utilities of the actions taken, mixed, against the targets.
  online_.zero_grad();
  if (mixer_) mixer_->zero_grad();
  const nn::Matrix<float>& q = online_.forward(x_, B);
  q_chosen_.resize(n, B);
  grad_.setZero(online_.outputs(), nB);
  td_.assign(uB, 0.0);
  double loss = 0;
  if (independent) {
    std::vector<int> taken(static_cast<std::size_t>(nB));
    std::vector<float> w(static_cast<std::size_t>(nB));
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < B; ++k) {
        const std::size_t slot = indices[static_cast<std::size_t>(k)];
        const auto col = static_cast<std::size_t>(i * B + k);
        taken[col] = replay.action(slot, i);
        w[col] = weights[static_cast<std::size_t>(k)];
        const double qa = q(taken[col], static_cast<Eigen::Index>(col));
        td_[static_cast<std::size_t>(k)] += (y_(0, static_cast<Eigen::Index>(col)) - qa) / n;
        q_chosen_(i, k) = static_cast<float>(qa);
      }
    }
    loss = nn::loss_and_gradient<float>(def_.loss, q, y_, w, taken, grad_);
  } else {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < B; ++k) {
        const std::size_t slot = indices[static_cast<std::size_t>(k)];
        q_chosen_(i, k) = q(replay.action(slot, i), static_cast<Eigen::Index>(i) * B + k);
      }
    }
    nn::Matrix<float> q_tot = mixer_ ? mixer_->forward(q_chosen_, s_) : q_chosen_.colwise().sum();
    g_tot_.resize(1, B);
    loss = nn::loss_and_gradient<float>(def_.loss, q_tot, y_, weights, {}, g_tot_);
    for (int k = 0; k < B; ++k) td_[static_cast<std::size_t>(k)] = y_(0, k) - q_tot(0, k);
    if (mixer_) {
      const nn::Matrix<float>& dq = mixer_->backward(g_tot_);
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < B; ++k) {
          const std::size_t slot = indices[static_cast<std::size_t>(k)];
          grad_(replay.action(slot, i), static_cast<Eigen::Index>(i) * B + k) = dq(i, k);
        }
      }
    } else {
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < B; ++k) {
          const std::size_t slot = indices[static_cast<std::size_t>(k)];
          grad_(replay.action(slot, i), static_cast<Eigen::Index>(i) * B + k) = g_tot_(0, k);
        }
      }
    }
  }
  for (int k = 0; k < B; ++k) {
    stats.add_sample(td_[static_cast<std::size_t>(k)], q_chosen_.col(k).sum());
  }
  online_.backward(grad_, B);
  std::size_t o = 0;
  for (int k = 0; k < online_.num_networks(); ++k) {
    optimizers_[o++]->step(online_.net(k).params(), online_.net(k).grads());
  }
  for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
    optimizers_[o++]->step(mixer_->net(k).params(), mixer_->net(k).grads());
  }
  return loss;
}

void TeamQLearner::require_finite_parameters(long long step) const {
  for (int k = 0; k < online_.num_networks(); ++k) {
    online_.net(k).require_finite_params("step", step, "an agent network");
  }
  for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
    mixer_->net(k).require_finite_params("step", step, "the mixer");
  }
}

void TeamQLearner::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng init_rng = ctx.rngs().stream("init");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng replay_rng = ctx.rngs().stream("replay");
  Rng policy_rng = ctx.rngs().stream("policy");
  online_.initialize(init_rng);
  target_.copy_params_from(online_);
  if (mixer_) {
    mixer_->initialize(init_rng);
    target_mixer_->copy_params_from(*mixer_);
  }
  TeamReplay replay(def_.replay, layout_);

  const int n = layout_.agents;
  const auto d = static_cast<std::size_t>(layout_.observation_size);
  const auto A = static_cast<std::size_t>(layout_.max_actions);
  const auto un = static_cast<std::size_t>(n);
  rl::Collector collector(ctx, def_.collection, def_.total_steps);
  VectorEnvironment& copies = collector.copies();
  const auto K = static_cast<std::size_t>(collector.size());
  // Each copy's observations, masks and state, and the s' of the transition being stored.
  std::vector<std::vector<float>> obs(K, std::vector<float>(un * d)),
      state(K, std::vector<float>(static_cast<std::size_t>(layout_.state_size)));
  std::vector<std::vector<std::uint8_t>> masks(K, std::vector<std::uint8_t>(un * A));
  std::vector<float> next_obs(un * d), next_state(state[0].size());
  std::vector<std::uint8_t> next_masks(un * A);
  auto observe = [&](const Environment& e, std::vector<float>& o, std::vector<std::uint8_t>& m,
                     std::vector<float>& s) {
    std::fill(o.begin(), o.end(), 0.0f);
    std::fill(m.begin(), m.end(), std::uint8_t{0});
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      e.observe(i, {o.data() + ui * d, static_cast<std::size_t>(observation_size(e, i))});
      e.action_mask(i, {m.data() + ui * A, static_cast<std::size_t>(actions_[ui])});
    }
    e.state(s);
  };
  // Each agent's epsilon-greedy action over its valid actions, from `o` and `m`.
  auto choose_joint = [&](double eps, const std::vector<float>& o,
                          const std::vector<std::uint8_t>& m, std::span<int> out) {
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const std::span<const std::uint8_t> mask{m.data() + ui * A,
                                               static_cast<std::size_t>(actions_[ui])};
      out[ui] = explore_rng.bernoulli(eps)
                    ? random_valid_action(mask, explore_rng)
                    : online_.act(i, {o.data() + ui * d, d}, mask, explore_rng);
    }
  };

  const std::unique_ptr<rl::ExactPolicyValue> exact = rl::ExactPolicyValue::create(env, def_.gamma);
  rl::ConvergenceJudge judge(
      def_.reference, exact ? exact->optimal_value() : std::numeric_limits<double>::quiet_NaN());
  const JointPolicy greedy = as_joint_policy(online_, policy_rng);

  ctx.begin_curve(rl::QCurve::columns());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double policy_value = nan;
  rl::UpdateStats stats;
  ReturnStats last_eval;
  rl::ReplaySample sample;
  // Everything the rest of the run depends on; the copies' episodes are replayed from their
  // resets.
  const auto save = [&](StateWriter& w, long long step) {
    w.put(step);
    collector.save(w);
    w.put(policy_value);
    w.put(explore_rng);
    w.put(replay_rng);
    w.put(policy_rng);
    w.put(stats);
    last_eval.save(w);
    judge.save(w);
    for (int k = 0; k < online_.num_networks(); ++k) {
      nn::save_state(w, online_.net(k), optimizers_[static_cast<std::size_t>(k)].get());
      nn::save_state(w, target_.net(k));
    }
    for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
      nn::save_state(w, mixer_->net(k),
                     optimizers_[static_cast<std::size_t>(online_.num_networks() + k)].get());
      nn::save_state(w, target_mixer_->net(k));
    }
    replay.save(w);
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    collector.restore(r, r.get_in<long long>(1, def_.total_steps - 1, "step"));
    policy_value = r.get<double>();
    explore_rng = r.get<Rng>();
    replay_rng = r.get<Rng>();
    policy_rng = r.get<Rng>();
    stats = r.get<rl::UpdateStats>();
    last_eval.load(r);
    judge.load(r);
    for (int k = 0; k < online_.num_networks(); ++k) {
      nn::load_state(r, online_.net(k), optimizers_[static_cast<std::size_t>(k)].get());
      nn::load_state(r, target_.net(k));
    }
    for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
      nn::load_state(r, mixer_->net(k),
                     optimizers_[static_cast<std::size_t>(online_.num_networks() + k)].get());
      nn::load_state(r, target_mixer_->net(k));
    }
    replay.load(r);
    if (!r.at_end()) r.fail("holds more than the team learner's state");
  } else {
    collector.start();
  }
  // What follows environment step `step` (epsilon `eps`): an update when one is due, the
  // targets' tick, and an evaluation with its curve row when one is due.
  const auto learn = [&](long long step, double eps) {
    if (step >= def_.learning_starts && step % def_.train_frequency == 0 && replay.size() > 0) {
      replay.sample(static_cast<std::size_t>(def_.batch_size), replay_rng, sample);
      const double loss = update(replay, sample.indices, sample.weights, stats);
      // Before the priorities: a NaN priority would corrupt the sum tree.
      require_finite(loss, "step", step, "the TD loss");
      require_finite_parameters(step);
      stats.add_loss(loss);
      replay.update_priorities(sample.indices, td_);
      stats.count_update();
      for (int k = 0; k < online_.num_networks(); ++k) {
        def_.target.after_update(online_.net(k), target_.net(k));
      }
      for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
        def_.target.after_update(mixer_->net(k), target_mixer_->net(k));
      }
    }
    for (int k = 0; k < online_.num_networks(); ++k) {
      def_.target.after_tick(step, online_.net(k), target_.net(k));
    }
    for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
      def_.target.after_tick(step, mixer_->net(k), target_mixer_->net(k));
    }

    if (step % ctx.evaluation().every == 0 || step == def_.total_steps) {
      last_eval = rl::evaluate_greedy(ctx, greedy, def_.gamma);
      if (exact) policy_value = exact->value_of(greedy, ctx.evaluation_env());
      judge.add(step, policy_value, last_eval.return_mean);
      rl::QCurve::Point point;
      point.step = step;
      point.episode = collector.episodes();
      point.evaluation = last_eval;
      point.train_return = collector.last_return();
      point.epsilon = eps;
      point.beta = def_.replay.prioritized ? replay.beta() : nan;
      point.policy_value = policy_value;
      ctx.log(rl::QCurve::row(point, stats, def_.batch_size));
      ctx.progress(step, def_.total_steps, last_eval.return_mean);
      stats.reset();
    }
  };

  // A round's actions are chosen in copy order from the one exploration stream, its transitions
  // stored in copy order, and then each of its environment steps gets its turn to learn, as if
  // they had come one after another.
  for (std::size_t k = 0; k < K; ++k) {
    observe(copies.env(static_cast<int>(k)), obs[k], masks[k], state[k]);
  }
  while (collector.steps() < def_.total_steps) {
    const long long first = collector.steps();
    const auto choose = [&](int counted, std::span<int> joints) {
      for (std::size_t k = 0; k < K; ++k) {
        const long long at =
            first + 1 + std::min<long long>(static_cast<long long>(k), counted - 1);
        choose_joint(def_.epsilon.at(at), obs[k], masks[k], joints.subspan(k * un, un));
      }
    };
    const auto store = [&](int copy, std::span<const int> joint, std::span<const double> rewards,
                           StepStatus status) {
      const auto k = static_cast<std::size_t>(copy);
      observe(copies.env(copy), next_obs, next_masks, next_state);
      // Truncation is not termination: the target still bootstraps from s'.
      replay.add(
          {obs[k], next_obs, state[k], next_state, joint, rewards, masks[k], next_masks, status});
      obs[k].swap(next_obs);
      masks[k].swap(next_masks);
      state[k].swap(next_state);
    };
    const auto restart = [&](int copy) {
      const auto k = static_cast<std::size_t>(copy);
      observe(copies.env(copy), obs[k], masks[k], state[k]);
    };
    const int counted = collector.round(choose, store, restart);
    for (int k = 1; k <= counted; ++k) learn(first + k, def_.epsilon.at(first + k));
    const long long step = collector.steps();
    if (step < def_.total_steps && ctx.checkpoint_due(step)) {
      ctx.save_checkpoint(step, [&](StateWriter& w) { save(w, step); });
    }
  }

  online_.save(ctx.run_dir(), optimizers_);
  for (int k = 0; mixer_ && k < QMixer<float>::kNetworks; ++k) {
    nn::save_network(ctx.run_dir() / ("mixer" + std::to_string(k) + ".bin"), mixer_->net(k),
                     optimizers_[static_cast<std::size_t>(online_.num_networks() + k)].get());
  }
  judge.set_metrics(ctx);
  ctx.set_metric("steps", static_cast<std::int64_t>(def_.total_steps));
  ctx.set_metric("episodes", static_cast<std::int64_t>(collector.episodes()));
  set_evaluation_metrics(ctx, last_eval);
  for (std::size_t i = 0; i < last_eval.agent_return_means.size(); ++i) {
    ctx.set_metric("eval_return_mean_agent" + std::to_string(i), last_eval.agent_return_means[i]);
  }
  if (exact) ctx.set_metric("policy_value", policy_value);
  ctx.set_metric("network", online_.net(0).describe());
  ctx.set_metric("parameters", static_cast<std::int64_t>(num_params()));
  if (mixer_) ctx.set_metric("mixer_parameters", static_cast<std::int64_t>(mixer_->num_params()));
  std::ostringstream report;
  report << mixing_name(def_.mixing) << ": " << def_.total_steps << " steps, "
         << collector.episodes() << " episodes; greedy return " << last_eval.return_mean << " +- "
         << last_eval.return_std << " over " << last_eval.episodes << " episodes";
  const std::string verdict = judge.report();
  if (!verdict.empty() && exact) report << "; policy value " << policy_value;
  report << verdict << "\nutility network " << online_.net(0).describe()
         << (online_.shared() ? ", shared by " : ", one per agent of ") << n << " agents";
  ctx.print(report.str());
}

ReturnStats TeamQLearner::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                         const RngStreams& rngs, int episodes) {
  online_.load(run_dir);
  Rng rng = rngs.stream("evaluation");
  Rng policy_rng = rngs.stream("policy");
  return evaluate_policy(env, as_joint_policy(online_, policy_rng), episodes, def_.gamma, rng);
}

namespace {

Fields<TeamQDef> team_q_fields(Mixing mixing) {
  Fields<TeamQDef> f;
  f.add("gamma", &TeamQDef::gamma, "discount factor").in_range(0, 1);
  f.add("total_steps", &TeamQDef::total_steps, "environment steps to train").in_range(1, 1e10);
  f.add("learning_starts", &TeamQDef::learning_starts, "steps before the first update")
      .in_range(0, 1e10);
  f.add("train_frequency", &TeamQDef::train_frequency, "environment steps per update")
      .in_range(1, 1e6);
  f.add("batch_size", &TeamQDef::batch_size, "team transitions per minibatch").in_range(1, 1e5);
  rl::add_collection_keys(f, &TeamQDef::collection);
  rl::add_target_keys(f, &TeamQDef::target);
  f.add("double_dqn", &TeamQDef::double_dqn,
        "double Q targets: the online utilities pick each agent's next action");
  rl::add_epsilon_keys(f, &TeamQDef::epsilon);
  rl::add_loss_keys(f, &TeamQDef::loss);
  f.add("share_parameters", &TeamQDef::share_parameters,
        "one utility network for all agents, with the one-hot agent id appended to the input");
  if (mixing == Mixing::Independent) {
    f.choice("reward", &TeamQDef::own_reward, {{"team", false}, {"own", true}},
             "each agent's target uses the team reward or the agent's own");
  }
  if (mixing == Mixing::Monotonic) {
    f.add("mixing_embed", nested(&TeamQDef::mixer, &QMixer<float>::Def::embed),
          "width of the mixing network's hidden layer")
        .in_range(1, 4096);
    f.add("hypernet_hidden", nested(&TeamQDef::mixer, &QMixer<float>::Def::hypernet_hidden),
          "hidden ReLU units of the weight hypernetworks; 0 makes them linear")
        .in_range(0, 4096);
  }
  rl::add_reference_keys(f, &TeamQDef::reference);
  return f;
}

template <Mixing M>
const Fields<TeamQDef>& fields_of() {
  static const Fields<TeamQDef> fields = team_q_fields(M);
  return fields;
}

template <Mixing M>
std::unique_ptr<Algorithm> build(TeamQDef def, const Params& p, const AlgorithmContext& context) {
  const Environment& env = context.env;
  def.mixing = M;
  if (def.reference.kind == rl::ReferenceDef::Kind::Optimum &&
      !rl::ExactPolicyValue::available(env)) {
    p.fail("reference", rl::ExactPolicyValue::kWhenUnavailable);
  }
  const TeamLayout layout = TeamLayout::of(env);
  for (int i = 0; i < env.num_agents(); ++i) {
    if (env.observation_shape(i).size() != 1 && layout.observation_image.empty()) {
      p.fail_section("agent " + std::to_string(i) +
                     "'s observation is neither a flat vector nor the same image as every "
                     "other agent's; the team learners' utility networks take one of those");
    }
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.optimizer = nn::optimizer_section(context.sections);
  def.replay = rl::replay_section(context.sections);
  rl::require_replay_memory(TeamReplay::bytes(def.replay, TeamLayout::of(env)), context.sections);
  return std::make_unique<TeamQLearner>(env, def);
}

[[maybe_unused]] const bool registered_iql = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("iql",
                                 "independent Q-learners, one utility per agent on its own "
                                 "observation (decentralized execution)",
                                 fields_of<Mixing::Independent>(), &build<Mixing::Independent>));
[[maybe_unused]] const bool registered_vdn = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("vdn",
                                 "value decomposition: Q_tot = sum of per-agent utilities "
                                 "(Sunehag et al. 2018)",
                                 fields_of<Mixing::Sum>(), &build<Mixing::Sum>));
[[maybe_unused]] const bool registered_qmix = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("qmix",
                                 "monotonic mixing of per-agent utilities by state-conditioned "
                                 "hypernetworks (Rashid et al. 2018)",
                                 fields_of<Mixing::Monotonic>(), &build<Mixing::Monotonic>));

}  // namespace
}  // namespace marl::team
