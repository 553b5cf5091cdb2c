#include "marl/policy_gradient.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "marl/policy_heads.hpp"
#include "nn/loss.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/learner_parts.hpp"

namespace marl::team {

namespace {

std::size_t uz(long long v) {
  return static_cast<std::size_t>(v);
}

int flat_size(const std::vector<int>& shape) {
  int size = 1;
  for (int d : shape) size *= d;
  return size;
}

}  // namespace

PolicyGradient::PolicyGradient(const Environment& env, PolicyGradientDef def)
    : def_(std::move(def)), layout_(TeamLayout::of(env)) {
  for (int i = 0; i < env.num_agents(); ++i) actions_.push_back(env.num_actions(i));
  def_.reference = def_.reference.resolve(rl::ExactPolicyValue::available(env));
  const std::vector<int>& image = layout_.state_image;
  const nn::Shape state = image.size() == 3 ? nn::Shape{image[0], image[1], image[2]}
                                            : nn::Shape{layout_.state_size, 1, 1};
  if (def_.decentralized) {
    agents_ = std::make_unique<AgentNetworks>(layout_, actions_, def_.network, true);
    actor_optimizer_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, agents_->net(0).num_params()));
  } else {
    int total = 0;
    for (int a : actions_) {
      offsets_.push_back(total);
      total += a;
    }
    actor_ = std::make_unique<nn::Network<float>>(def_.network, state, total);
    actor_optimizer_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, actor_->num_params()));
    single_.resize(layout_.state_size, 1);
  }
  critic_ = std::make_unique<nn::Network<float>>(def_.network, state, 1);
  critic_optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, critic_->num_params());
  probs_.resize(uz(layout_.max_actions));
}

long long PolicyGradient::num_params() const {
  return (agents_ ? agents_->num_params() : actor_->num_params()) + critic_->num_params();
}

int PolicyGradient::actor_outputs() const {
  return agents_ ? agents_->outputs() : actor_->output_size();
}

JointPolicy PolicyGradient::greedy_policy() {
  if (agents_) {
    // Rng unused by the greedy AgentNetworks; held by the returned function.
    auto rng = std::make_shared<Rng>(0);
    JointPolicy inner = as_joint_policy(*agents_, *rng);
    return [inner, rng](const Environment& env, std::span<int> joint) { inner(env, joint); };
  }
  return [this](const Environment& env, std::span<int> joint) {
    env.state({single_.data(), uz(layout_.state_size)});
    const auto logits = actor_->forward(single_);
    for (int i = 0; i < layout_.agents; ++i) {
      const auto ui = uz(i);
      mask_scratch_.assign(uz(actions_[ui]), 1);
      env.action_mask(i, mask_scratch_);
      std::vector<float> head(logits.data() + offsets_[ui],
                              logits.data() + offsets_[ui] + actions_[ui]);
      joint[ui] = masked_argmax(head, mask_scratch_);
    }
  };
}

PolicyGradient::Rollout PolicyGradient::make_rollout(int T) const {
  const int n = layout_.agents, C = agents_ ? n : 1;
  Rollout r;
  r.steps = T;
  r.columns_per_step = C;
  r.inputs.setZero(agents_ ? agents_->input_size() : layout_.state_size,
                   static_cast<Eigen::Index>(T) * C);
  r.states.setZero(layout_.state_size, T);
  r.actions.assign(uz(T) * uz(n), 0);
  r.masks.assign(uz(T) * uz(n) * uz(layout_.max_actions), 1);
  r.logp_old.assign(agents_ ? uz(T) * uz(n) : uz(T), 0.0);
  for (auto* v : {&r.rewards, &r.values, &r.cut_values, &r.advantages, &r.returns}) {
    v->assign(uz(T), 0.0);
  }
  r.terminated.assign(uz(T), 0);
  r.done.assign(uz(T), 0);
  return r;
}

void PolicyGradient::update(Rollout& r, Rng& rng, double& policy_loss, double& value_loss,
                            double& entropy, double& clip_fraction) {
  const int T = r.steps, n = layout_.agents, C = r.columns_per_step;
  const auto A = uz(layout_.max_actions);
  if (def_.normalize_advantages && T > 1) {
    const double mean = std::accumulate(r.advantages.begin(), r.advantages.end(), 0.0) / T;
    double var = 0;
    for (double a : r.advantages) var += (a - mean) * (a - mean);
    const double sd = std::sqrt(var / (T - 1));
    for (double& a : r.advantages) a = (a - mean) / (sd + 1e-8);
  }
  std::vector<int> order(uz(T));
  std::iota(order.begin(), order.end(), 0);
  const int per = std::max(1, T / def_.minibatches);
  policy_loss = value_loss = entropy = clip_fraction = 0;
  long long groups_seen = 0, heads_seen = 0, batches = 0;
  nn::Matrix<float> x, s, grad, target, vgrad;
  for (int epoch = 0; epoch < def_.epochs; ++epoch) {
    // Fisher-Yates from the run's own stream.
    for (int k = T - 1; k > 0; --k) {
      std::swap(order[uz(k)], order[uz(rng.below(static_cast<std::uint64_t>(k) + 1))]);
    }
    for (int start = 0; start < T; start += per) {
      const int m = std::min(per, T - start);
      x.resize(r.inputs.rows(), static_cast<Eigen::Index>(m) * C);
      s.resize(layout_.state_size, m);
      target.resize(1, m);
      for (int k = 0; k < m; ++k) {
        const int t = order[uz(start + k)];
        x.middleCols(static_cast<Eigen::Index>(k) * C, C) =
            r.inputs.middleCols(static_cast<Eigen::Index>(t) * C, C);
        s.col(k) = r.states.col(t);
        target(0, k) = static_cast<float>(r.returns[uz(t)]);
      }
      // Actor.
      const nn::Matrix<float>* logits = nullptr;
      nn::Matrix<float> central;
      if (agents_) {
        agents_->zero_grad();
        logits = &agents_->forward(x, m * C);
      } else {
        actor_->zero_grad();
        central = actor_->forward(x);
        logits = &central;
      }
      grad.setZero(logits->rows(), logits->cols());
      const int groups = agents_ ? m * n : m;
      const double weight = 1.0 / groups;
      for (int k = 0; k < m; ++k) {
        const int t = order[uz(start + k)];
        const double adv = r.advantages[uz(t)];
        // A ratio group: one agent (decentralized) or the whole team (centralized).
        for (int g = 0; g < (agents_ ? n : 1); ++g) {
          const int first = agents_ ? g : 0, last = agents_ ? g + 1 : n;
          auto head = [&](int i, float* base) {
            const Eigen::Index col = static_cast<Eigen::Index>(k) * C + (agents_ ? i : 0);
            const std::size_t offset = agents_ ? 0 : uz(offsets_[uz(i)]);
            return std::span<float>(base + col * logits->rows() + static_cast<Eigen::Index>(offset),
                                    uz(actions_[uz(i)]));
          };
          double logp = 0;
          for (int i = first; i < last; ++i) {
            const auto z = head(i, const_cast<float*>(logits->data()));
            const std::span<const std::uint8_t> mask{&r.masks[(uz(t) * uz(n) + uz(i)) * A],
                                                     z.size()};
            logp += head_log_prob(z, mask, r.actions[uz(t) * uz(n) + uz(i)], probs_);
          }
          double loss = 0;
          bool clipped = false;
          const double old = r.logp_old[agents_ ? uz(t) * uz(n) + uz(g) : uz(t)];
          const double dlogp = surrogate_gradient(logp, old, adv, def_.clip, loss, clipped);
          policy_loss += loss * weight;
          clip_fraction += clipped ? 1 : 0;
          ++groups_seen;
          for (int i = first; i < last; ++i) {
            const auto z = head(i, const_cast<float*>(logits->data()));
            const std::span<const std::uint8_t> mask{&r.masks[(uz(t) * uz(n) + uz(i)) * A],
                                                     z.size()};
            entropy += add_head_gradient(z, mask, r.actions[uz(t) * uz(n) + uz(i)], dlogp,
                                         def_.entropy_coef, weight, head(i, grad.data()), probs_);
            ++heads_seen;
          }
        }
      }
      if (agents_) {
        agents_->backward(grad, m * C);
        actor_optimizer_[0]->step(agents_->net(0).params(), agents_->net(0).grads());
      } else {
        actor_->backward(grad);
        actor_optimizer_[0]->step(actor_->params(), actor_->grads());
      }
      // Critic: 0.5 (V(s) - return)^2, mean over the minibatch.
      critic_->zero_grad();
      const auto v = critic_->forward(s);
      vgrad.resize(1, m);
      value_loss += nn::loss_and_gradient<float>(nn::LossDef{}, v, target, {}, {}, vgrad);
      critic_->backward(vgrad);
      critic_optimizer_->step(critic_->params(), critic_->grads());
      ++batches;
    }
  }
  policy_loss /= static_cast<double>(batches);
  value_loss /= static_cast<double>(batches);
  entropy /= static_cast<double>(std::max<long long>(heads_seen, 1));
  clip_fraction /= static_cast<double>(std::max<long long>(groups_seen, 1));
}

void PolicyGradient::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng init_rng = ctx.rngs().stream("init");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng update_rng = ctx.rngs().stream("replay");
  if (agents_) {
    agents_->initialize(init_rng);
  } else {
    actor_->initialize(init_rng);
  }
  critic_->initialize(init_rng);

  rl::Collector collector(ctx, def_.collection, def_.total_steps);
  VectorEnvironment& copies = collector.copies();
  const int n = layout_.agents, T = def_.rollout_steps, K = collector.size();
  const auto A = uz(layout_.max_actions), d = uz(layout_.observation_size),
             S = uz(layout_.state_size);
  const int C = agents_ ? n : 1;
  const int din = agents_ ? agents_->input_size() : layout_.state_size;
  // A rollout of T rounds: the entry of copy k in round t is t * K + k, so that the run's last
  // round, which may count fewer copies, still leaves the counted entries in front.
  Rollout r = make_rollout(T * K);

  std::vector<float> obs(d);
  std::vector<std::uint8_t> masks(uz(K) * uz(n) * A);
  nn::Matrix<float> act_in(din, static_cast<Eigen::Index>(K) * C), states(S, K), v_in(S, 1);
  std::vector<double> last_value(uz(K), 0.0), gae(uz(K), 0.0);
  auto value_of = [&](const Environment& e) {
    e.state({v_in.data(), S});
    return static_cast<double>(critic_->forward(v_in)(0, 0));
  };

  const std::unique_ptr<rl::ExactPolicyValue> exact = rl::ExactPolicyValue::create(env, def_.gamma);
  rl::ConvergenceJudge judge(
      def_.reference, exact ? exact->optimal_value() : std::numeric_limits<double>::quiet_NaN());
  const JointPolicy greedy = greedy_policy();
  using Col = CurveWriter::Column;
  using CK = CurveWriter::ColumnKind;
  ctx.begin_curve({Col{"step", CK::Int}, Col{"episode", CK::Int}, Col{"eval_return_mean"},
                   Col{"eval_return_std"}, Col{"train_return"}, Col{"policy_loss"},
                   Col{"value_loss"}, Col{"entropy"}, Col{"clip_fraction"}, Col{"policy_value"}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double policy_value = nan;
  double policy_loss = nan, value_loss = nan, entropy = nan, clip_fraction = nan;
  long long updates = 0;
  ReturnStats last_eval;
  auto evaluate = [&](long long at) {
    last_eval = rl::evaluate_greedy(ctx, greedy, def_.gamma);
    if (exact) policy_value = exact->value_of(greedy, ctx.evaluation_env());
    judge.add(at, policy_value, last_eval.return_mean);
    const double row[] = {static_cast<double>(at),
                          static_cast<double>(collector.episodes()),
                          last_eval.return_mean,
                          last_eval.return_std,
                          collector.last_return(),
                          policy_loss,
                          value_loss,
                          entropy,
                          clip_fraction,
                          policy_value};
    ctx.log(row);
    ctx.progress(at, def_.total_steps, last_eval.return_mean);
  };
  // Everything the later rollouts depend on, taken after an update; the copies' episodes, which
  // run on across rollouts, are replayed from their resets.
  const auto networks = [&](auto&& each) {
    if (agents_) {
      for (int k = 0; k < agents_->num_networks(); ++k) {
        each(agents_->net(k), k == 0 ? actor_optimizer_[0].get() : nullptr);
      }
    } else {
      each(*actor_, actor_optimizer_[0].get());
    }
    each(*critic_, critic_optimizer_.get());
  };
  const auto save = [&](StateWriter& w) {
    w.put(collector.steps());
    w.put(updates);
    for (const double v : {policy_value, policy_loss, value_loss, entropy, clip_fraction}) {
      w.put(v);
    }
    collector.save(w);
    w.put(explore_rng);
    w.put(update_rng);
    last_eval.save(w);
    judge.save(w);
    networks(
        [&](nn::Network<float>& net, nn::Optimizer<float>* opt) { nn::save_state(w, net, opt); });
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader rd(restored->learner, restored->file);
    const auto step = rd.get_in<long long>(1, def_.total_steps - 1, "step");
    updates = rd.get_in<long long>(1, step, "update count");
    for (double* v : {&policy_value, &policy_loss, &value_loss, &entropy, &clip_fraction}) {
      *v = rd.get<double>();
    }
    collector.restore(rd, step);
    explore_rng = rd.get<Rng>();
    update_rng = rd.get<Rng>();
    last_eval.load(rd);
    judge.load(rd);
    networks(
        [&](nn::Network<float>& net, nn::Optimizer<float>* opt) { nn::load_state(rd, net, opt); });
    if (!rd.at_end()) rd.fail("holds more than policy_gradient's state");
  } else {
    collector.start();
  }
  while (collector.steps() < def_.total_steps) {
    const long long begin = collector.steps();
    int round = 0, counted = K;
    // Every copy's masks, actor input and state; one forward of the actor and one of the critic
    // for the round; the heads sampled in copy and agent order.
    const auto choose = [&](int counting, std::span<int> joints) {
      counted = counting;
      for (int k = 0; k < K; ++k) {
        const Environment& e = copies.env(k);
        e.state({states.col(k).data(), S});
        for (int i = 0; i < n; ++i) {
          std::span<std::uint8_t> mask{&masks[(uz(k) * uz(n) + uz(i)) * A], A};
          std::fill(mask.begin(), mask.end(), std::uint8_t{0});
          e.action_mask(i, mask.first(uz(actions_[uz(i)])));
          if (agents_) {
            std::fill(obs.begin(), obs.end(), 0.0f);
            e.observe(i, {obs.data(), uz(flat_size(e.observation_shape(i)))});
            agents_->encode(i, obs, {act_in.col(k * C + i).data(), uz(din)});
          }
        }
        if (!agents_) act_in.col(k) = states.col(k);
      }
      const nn::Matrix<float> logits =
          agents_ ? agents_->forward(act_in, K * C) : nn::Matrix<float>(actor_->forward(act_in));
      const nn::Matrix<float> values = critic_->forward(states);
      for (int k = 0; k < K; ++k) {
        const auto e = uz(round) * uz(K) + uz(k);
        const bool kept = k < counted;
        double team_logp = 0;
        for (int i = 0; i < n; ++i) {
          const auto ui = uz(i);
          const Eigen::Index col = static_cast<Eigen::Index>(k) * C + (agents_ ? i : 0);
          const float* base = logits.data() + col * logits.rows() + (agents_ ? 0 : offsets_[ui]);
          const std::span<const float> z{base, uz(actions_[ui])};
          const std::span<const std::uint8_t> mask{&masks[(uz(k) * uz(n) + ui) * A], z.size()};
          const int a = sample_head(z, mask, probs_, explore_rng);
          joints[uz(k) * uz(n) + ui] = a;
          const double logp = head_log_prob(z, mask, a, probs_);
          if (!kept) continue;
          r.actions[e * uz(n) + ui] = a;
          if (agents_) {
            r.logp_old[e * uz(n) + ui] = logp;
          } else {
            team_logp += logp;
          }
        }
        if (!kept) {
          // A copy whose step the run drops: its segment ends in this state.
          last_value[uz(k)] = static_cast<double>(values(0, k));
          continue;
        }
        if (!agents_) r.logp_old[e] = team_logp;
        r.values[e] = static_cast<double>(values(0, k));
        r.states.col(static_cast<Eigen::Index>(e)) = states.col(k);
        r.inputs.middleCols(static_cast<Eigen::Index>(e) * C, C) = act_in.middleCols(k * C, C);
        std::copy_n(&masks[uz(k) * uz(n) * A], uz(n) * A, &r.masks[e * uz(n) * A]);
      }
    };
    const auto store = [&](int k, std::span<const int>, std::span<const double> rewards,
                           StepStatus status) {
      const auto e = uz(round) * uz(K) + uz(k);
      double team = 0;
      for (double x : rewards) team += x;
      r.rewards[e] = team;
      r.terminated[e] = status.terminated;
      r.done[e] = status.terminated || status.truncated;
      // A cut episode bootstraps from V of the state it was cut in (truncation is not
      // termination).
      r.cut_values[e] = status.truncated && !status.terminated ? value_of(copies.env(k)) : 0.0;
    };
    for (; round < T && collector.steps() < def_.total_steps; ++round) {
      const long long before = collector.steps();
      collector.round(choose, store, [](int) {});
      // The last evaluation comes after the last update, so it is of the saved policy.
      for (long long at = before + 1; at <= collector.steps(); ++at) {
        if (at % ctx.evaluation().every == 0 && at != def_.total_steps) evaluate(at);
      }
    }
    const int steps = static_cast<int>(collector.steps() - begin);
    // Copies that took every round bootstrap from V of the state the rollout stopped in.
    for (int k = 0; k < counted; ++k) last_value[uz(k)] = value_of(copies.env(k));
    // GAE(lambda) backwards over each copy's segment of the rollout.
    std::fill(gae.begin(), gae.end(), 0.0);
    for (int t = steps - 1; t >= 0; --t) {
      const auto ut = uz(t), k = uz(t % K);
      const double next_value = r.terminated[ut] ? 0.0
                                : r.done[ut]     ? r.cut_values[ut]
                                : t + K < steps  ? r.values[ut + uz(K)]
                                                 : last_value[k];
      const double delta = r.rewards[ut] + def_.gamma * next_value - r.values[ut];
      gae[k] = delta + (r.done[ut] ? 0.0 : def_.gamma * def_.gae_lambda * gae[k]);
      r.advantages[ut] = gae[k];
      r.returns[ut] = gae[k] + r.values[ut];
    }
    r.steps = steps;
    r.advantages.resize(uz(steps));
    update(r, update_rng, policy_loss, value_loss, entropy, clip_fraction);
    const long long step = collector.steps();
    require_finite(policy_loss, "step", step, "the policy loss");
    require_finite(value_loss, "step", step, "the value loss");
    if (agents_) {
      for (int k = 0; k < agents_->num_networks(); ++k) {
        agents_->net(k).require_finite_params("step", step, "an agent's actor");
      }
    } else {
      actor_->require_finite_params("step", step, "the actor");
    }
    critic_->require_finite_params("step", step, "the critic");
    r.advantages.resize(uz(T) * uz(K));
    ++updates;
    if (step == def_.total_steps) evaluate(step);
    if (step < def_.total_steps && ctx.checkpoint_due(step)) ctx.save_checkpoint(step, save);
  }

  if (agents_) {
    agents_->save(ctx.run_dir(), actor_optimizer_);
  } else {
    nn::save_network(ctx.run_dir() / "model.bin", *actor_, actor_optimizer_[0].get());
  }
  nn::save_network(ctx.run_dir() / "critic.bin", *critic_, critic_optimizer_.get());
  judge.set_metrics(ctx);
  ctx.set_metric("steps", static_cast<std::int64_t>(def_.total_steps));
  ctx.set_metric("episodes", static_cast<std::int64_t>(collector.episodes()));
  ctx.set_metric("updates", static_cast<std::int64_t>(updates));
  set_evaluation_metrics(ctx, last_eval);
  for (std::size_t i = 0; i < last_eval.agent_return_means.size(); ++i) {
    ctx.set_metric("eval_return_mean_agent" + std::to_string(i), last_eval.agent_return_means[i]);
  }
  if (exact) ctx.set_metric("policy_value", policy_value);
  ctx.set_metric("network", agents_ ? agents_->net(0).describe() : actor_->describe());
  ctx.set_metric("critic", critic_->describe());
  ctx.set_metric("parameters", static_cast<std::int64_t>(num_params()));
  std::ostringstream report;
  report << "policy_gradient (" << (agents_ ? "decentralized" : "centralized")
         << "): " << def_.total_steps << " steps, " << collector.episodes() << " episodes, "
         << updates << " updates; greedy return " << last_eval.return_mean << " +- "
         << last_eval.return_std << " over " << last_eval.episodes << " episodes";
  const std::string verdict = judge.report();
  if (!verdict.empty() && exact) report << "; policy value " << policy_value;
  report << verdict << "\nactor "
         << (agents_ ? agents_->net(0).describe() + ", shared by the agents"
                     : actor_->describe() + ", one head per agent");
  ctx.print(report.str());
}

ReturnStats PolicyGradient::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                           const RngStreams& rngs, int episodes) {
  if (agents_) {
    agents_->load(run_dir);
  } else {
    nn::load_network(run_dir / "model.bin", *actor_);
  }
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, greedy_policy(), episodes, def_.gamma, rng);
}

namespace {

const Fields<PolicyGradientDef>& policy_gradient_fields() {
  static const Fields<PolicyGradientDef> fields = [] {
    using D = PolicyGradientDef;
    Fields<D> f;
    f.add("gamma", &D::gamma, "discount factor").in_range(0, 1);
    f.add("total_steps", &D::total_steps, "environment steps to train").in_range(1, 1e10);
    f.add("rollout_steps", &D::rollout_steps,
          "steps of each environment copy per update (n-step rollouts)")
        .in_range(1, 1e6);
    f.add("gae_lambda", &D::gae_lambda, "GAE lambda: 1 Monte-Carlo returns, 0 one-step TD")
        .in_range(0, 1);
    f.add("entropy_coef", &D::entropy_coef, "weight of the heads' entropy bonus").at_least(0);
    f.add("clip", &D::clip, "PPO ratio clipping; 0 is the plain advantage actor-critic")
        .in_range(0, 1);
    f.add("epochs", &D::epochs, "passes over each rollout").in_range(1, 1000);
    f.add("minibatches", &D::minibatches, "minibatches per pass").in_range(1, 1e6);
    f.add("normalize_advantages", &D::normalize_advantages,
          "standardize the advantages of each rollout");
    f.choice("execution", &D::decentralized, {{"decentralized", true}, {"centralized", false}},
             "decentralized: one actor shared by the agents on their own observation and id "
             "(MAPPO); centralized: one actor on the global state with a softmax head per "
             "agent. The critic sees the global state either way");
    rl::add_collection_keys(f, &D::collection);
    rl::add_reference_keys(f, &D::reference);
    f.check([](const D& d, const Params& p) {
      if (d.minibatches > d.rollout_steps) {
        p.fail("minibatches", "more minibatches than rollout_steps");
      }
      if (d.clip == 0 && d.epochs > 1) {
        p.fail("epochs",
               "several passes over a rollout need PPO clipping (clip > 0): the plain "
               "advantage actor-critic is on-policy for one pass only");
      }
    });
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_policy_gradient(PolicyGradientDef def, const Params& p,
                                                 const AlgorithmContext& context) {
  const Environment& env = context.env;
  if (def.reference.kind == rl::ReferenceDef::Kind::Optimum &&
      !rl::ExactPolicyValue::available(env)) {
    p.fail("reference", rl::ExactPolicyValue::kWhenUnavailable);
  }
  const TeamLayout layout = TeamLayout::of(env);
  for (int i = 0; def.decentralized && i < env.num_agents(); ++i) {
    if (env.observation_shape(i).size() != 1 && layout.observation_image.empty()) {
      p.fail("execution",
             "decentralized actors take flat observations or one image shape for every agent; "
             "agent " +
                 std::to_string(i) + "'s is neither");
    }
  }
  if (env.state_shape().size() != 1 && layout.state_image.empty()) {
    p.fail_section(
        "the critic takes a flat global state or an image; this environment's is "
        "neither");
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.optimizer = nn::optimizer_section(context.sections);
  return std::make_unique<PolicyGradient>(env, def);
}

[[maybe_unused]] const bool registered =
    AlgorithmRegistry::global().add(AlgorithmRegistry::component(
        "policy_gradient",
        "factorized actor-critic (A2C or PPO, GAE): one softmax head per agent, sum_i |A_i| "
        "outputs",
        policy_gradient_fields(), &build_policy_gradient));

}  // namespace
}  // namespace marl::team
