#include "marl/policy_gradient.hpp"

#include <algorithm>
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

}  // namespace

PolicyGradient::PolicyGradient(const Environment& env, PolicyGradientDef def)
    : def_(std::move(def)),
      entropy_coef_(def_.entropy_coef),
      value_norm_(def_.value_normalization),
      acting_value_norm_(def_.value_normalization),
      layout_(TeamLayout::of(env)) {
  for (int i = 0; i < env.num_agents(); ++i) actions_.push_back(env.num_actions(i));
  // A recurrent actor acts on the history: no exact value per state to judge it by.
  def_.reference =
      def_.reference.resolve(!def_.network.recurrent() && rl::ExactPolicyValue::available(env));
  const std::vector<int>& image = layout_.state_image;
  const nn::Shape state = image.size() == 3 ? nn::Shape{image[0], image[1], image[2]}
                                            : nn::Shape{layout_.state_size, 1, 1};
  actor_ = make_policy_actor(def_.decentralized, layout_, actions_, def_.network, state);
  actor_->networks([&](nn::Network<float>& net, bool first) {
    if (first) {
      actor_optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, net.num_params());
    }
  });
  // The critic reads the global state, which is Markov: it needs no memory.
  critic_ = std::make_unique<nn::Network<float>>(def_.network.without_recurrent(), state, 1);
  critic_optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, critic_->num_params());
  probs_.resize(uz(layout_.max_actions));
}

long long PolicyGradient::num_params() const {
  return actor_->num_params() + critic_->num_params();
}

int PolicyGradient::actor_outputs() const {
  return actor_->outputs();
}

PolicyGradient::Rollout PolicyGradient::make_rollout(int T) const {
  const int n = layout_.agents, C = actor_->columns();
  Rollout r;
  r.steps = T;
  r.columns_per_step = C;
  r.inputs.setZero(actor_->input_size(), static_cast<Eigen::Index>(T) * C);
  r.states.setZero(layout_.state_size, T);
  r.actions.assign(uz(T) * uz(n), 0);
  r.masks.assign(uz(T) * uz(n) * uz(layout_.max_actions), 1);
  r.logp_old.assign(actor_->ratio_per_agent() ? uz(T) * uz(n) : uz(T), 0.0);
  for (auto* v : {&r.rewards, &r.values, &r.cut_values, &r.advantages, &r.returns}) {
    v->assign(uz(T), 0.0);
  }
  r.terminated.assign(uz(T), 0);
  r.done.assign(uz(T), 0);
  r.hidden.setZero(actor_->state_size(), static_cast<Eigen::Index>(T) * C);
  return r;
}

struct PolicyGradient::Run {
  Rng explore, update_rng;
  // A rollout of T rounds: the entry of copy k in round t is t * K + k, so that the run's last
  // round, which may count fewer copies, still leaves the counted entries in front.
  Rollout r;
  // The latest round as chosen, per copy: masks, actor inputs, states, actions, their log
  // probabilities (per ratio group) and V(s), moved into the rollout as the round is stored.
  std::vector<std::uint8_t> masks;
  nn::Matrix<float> act_in, states, v_in;
  std::vector<int> actions;
  std::vector<double> logp, values;
  std::vector<double> probs;  ///< the heads' scratch while choosing
  std::vector<double> last_value, gae;
  GreedyPolicy greedy;
  int round = 0;    ///< rounds of the rollout stored so far, less the one stored last
  int counted = 0;  ///< copies the latest round counts
  long long updates = 0;
  double policy_loss = std::numeric_limits<double>::quiet_NaN(), value_loss = policy_loss,
         entropy = policy_loss, clip_fraction = policy_loss;
  std::vector<double> credit{};  ///< credit: the agents' credits of the step being stored
  /// A recurrent actor's state per copy and column as it acts, and before the latest round's
  /// forward (what store() keeps in the rollout).
  nn::Matrix<float> acting_state{}, chosen_state{};
};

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
  // A feed-forward actor's minibatches are shuffled steps. A recurrent one's are shuffled
  // chunks: each copy's rollout cut into `minibatches` chunks of consecutive rounds (entry
  // t * K + k is round t of copy k), each replayed as one sequence from the state the actor had
  // at its first step (recurrent MAPPO's chunks), so a minibatch holds as many steps as the
  // feed-forward one.
  const bool recurrent = actor_->state_size() > 0;
  const int K = recurrent ? collector().size() : 1;
  const int rounds = (T + K - 1) / K;
  const int chunk = recurrent ? std::max(1, (rounds + def_.minibatches - 1) / def_.minibatches) : 1;
  const int chunks = (rounds + chunk - 1) / chunk;
  std::vector<int> order(uz(recurrent ? chunks * K : T));
  std::iota(order.begin(), order.end(), 0);
  const int units = static_cast<int>(order.size());
  const int per = std::max(1, units / def_.minibatches);
  policy_loss = value_loss = entropy = clip_fraction = 0;
  long long groups_seen = 0, heads_seen = 0, batches = 0;
  nn::Matrix<float> x, s, grad, target, vgrad, start_state;
  std::vector<int> entries, valid;  ///< the rollout entry of each forward step (-1: none)
  std::vector<std::uint8_t> resets;
  for (int epoch = 0; epoch < def_.epochs; ++epoch) {
    // Fisher-Yates from the run's own stream.
    for (int k = units - 1; k > 0; --k) {
      std::swap(order[uz(k)], order[uz(rng.below(static_cast<std::uint64_t>(k) + 1))]);
    }
    for (int start = 0; start < units; start += per) {
      const int group = std::min(per, units - start);
      entries.clear();
      if (recurrent) {
        // Unit u is chunk u / K of copy u % K; past the rollout's end, padding.
        for (int t = 0; t < chunk; ++t) {
          for (int j = 0; j < group; ++j) {
            const int u = order[uz(start + j)], round = u / K * chunk + t;
            const int e = round * K + u % K;
            entries.push_back(round < rounds && e < T ? e : -1);
          }
        }
      } else {
        entries.assign(order.begin() + start, order.begin() + start + group);
      }
      const int m = static_cast<int>(entries.size());
      x.setZero(r.inputs.rows(), static_cast<Eigen::Index>(m) * C);
      valid.clear();
      for (int k = 0; k < m; ++k) {
        const int t = entries[uz(k)];
        if (t < 0) continue;
        valid.push_back(t);
        x.middleCols(static_cast<Eigen::Index>(k) * C, C) =
            r.inputs.middleCols(static_cast<Eigen::Index>(t) * C, C);
      }
      const int mv = static_cast<int>(valid.size());
      s.resize(layout_.state_size, mv);
      target.resize(1, mv);
      for (int k = 0; k < mv; ++k) {
        s.col(k) = r.states.col(valid[uz(k)]);
        target(0, k) = static_cast<float>(value_norm_.normalize(r.returns[uz(valid[uz(k)])]));
      }
      if (recurrent) {
        // A copy's state restarts at zero where its previous round ended an episode.
        start_state.resize(actor_->state_size(), static_cast<Eigen::Index>(group) * C);
        resets.assign(uz(m) * uz(C), 0);
        for (int j = 0; j < group; ++j) {
          const int u = order[uz(start + j)];
          start_state.middleCols(static_cast<Eigen::Index>(j) * C, C) =
              r.hidden.middleCols(static_cast<Eigen::Index>(u / K * chunk * K + u % K) * C, C);
          for (int t = 1; t < chunk; ++t) {
            const int previous = entries[uz((t - 1) * group + j)];
            if (previous >= 0 && r.done[uz(previous)]) {
              std::fill_n(resets.begin() + (t * group + j) * C, C, std::uint8_t{1});
            }
          }
        }
      }
      // Actor.
      actor_->zero_grad();
      const nn::ConstRef<float> logits =
          recurrent ? actor_->forward_sequences(x, m, group, start_state.data(), resets)
                    : actor_->forward(x, m);
      grad.setZero(logits.rows(), logits.cols());
      const bool per_agent = actor_->ratio_per_agent();
      const int groups = per_agent ? mv * n : mv;
      const double weight = 1.0 / groups;
      for (int k = 0; k < m; ++k) {
        const int t = entries[uz(k)];
        if (t < 0) continue;
        const double adv = r.advantages[uz(t)];
        // A ratio group: one agent (decentralized) or the whole team (centralized).
        for (int g = 0; g < (per_agent ? n : 1); ++g) {
          const int first = per_agent ? g : 0, last = per_agent ? g + 1 : n;
          double logp = 0;
          for (int i = first; i < last; ++i) {
            const auto z = actor_->head(const_cast<float*>(logits.data()), logits.rows(), k, i);
            const std::span<const std::uint8_t> mask{&r.masks[(uz(t) * uz(n) + uz(i)) * A],
                                                     z.size()};
            logp += head_log_prob(z, mask, r.actions[uz(t) * uz(n) + uz(i)], probs_);
          }
          double loss = 0;
          bool clipped = false;
          const double old = r.logp_old[per_agent ? uz(t) * uz(n) + uz(g) : uz(t)];
          const double dlogp = surrogate_gradient(logp, old, adv, def_.clip, loss, clipped);
          policy_loss += loss * weight;
          clip_fraction += clipped ? 1 : 0;
          ++groups_seen;
          for (int i = first; i < last; ++i) {
            const auto z = actor_->head(const_cast<float*>(logits.data()), logits.rows(), k, i);
            const std::span<const std::uint8_t> mask{&r.masks[(uz(t) * uz(n) + uz(i)) * A],
                                                     z.size()};
            entropy +=
                add_head_gradient(z, mask, r.actions[uz(t) * uz(n) + uz(i)], dlogp, entropy_coef_,
                                  weight, actor_->head(grad.data(), grad.rows(), k, i), probs_);
            ++heads_seen;
          }
        }
      }
      actor_->learn(grad, m, *actor_optimizer_);
      if (const double norm = actor_optimizer_->last_norm(); !std::isnan(norm)) {
        training_.actor_norm += norm;
        ++training_.actor_norms;
      }
      // Critic: 0.5 (V(s) - return)^2, mean over the minibatch.
      critic_->zero_grad();
      const auto v = critic_->forward(s);
      vgrad.resize(1, mv);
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

PolicyGradient::~PolicyGradient() = default;

rl::StepLearner::Loop PolicyGradient::loop() const {
  return {"policy_gradient (" + actor_->name() + ")",
          def_.gamma,
          def_.total_steps,
          def_.collection,
          def_.reference,
          def_.reward_scaling};
}

void PolicyGradient::begin(RunContext& ctx) {
  actor_optimizer_->measure_norm(ctx.training_log_every() > 0);
  Rng init_rng = ctx.rngs().stream("init");
  actor_->networks([&](nn::Network<float>& net, bool) { net.initialize(init_rng); });
  critic_->initialize(init_rng);
  const int K = collector().size(), T = def_.rollout_steps, C = actor_->columns();
  const int din = actor_->input_size();
  const auto S = static_cast<Eigen::Index>(layout_.state_size);
  run_.reset(new Run{
      ctx.rngs().stream("exploration"), ctx.rngs().stream("replay"), make_rollout(T * K),
      std::vector<std::uint8_t>(uz(K) * uz(layout_.agents) * uz(layout_.max_actions)),
      nn::Matrix<float>(din, static_cast<Eigen::Index>(K) * C), nn::Matrix<float>(S, K),
      nn::Matrix<float>(S, 1), std::vector<int>(uz(K) * uz(layout_.agents)),
      std::vector<double>(actor_->ratio_per_agent() ? uz(K) * uz(layout_.agents) : uz(K)),
      std::vector<double>(uz(K)), std::vector<double>(uz(layout_.max_actions)),
      std::vector<double>(uz(K), 0.0), std::vector<double>(uz(K), 0.0), actor_->greedy_policy()});
  run_->counted = K;
  if (const int H = actor_->state_size(); H > 0) {
    run_->acting_state.setZero(H, static_cast<Eigen::Index>(K) * C);
    run_->chosen_state.setZero(H, static_cast<Eigen::Index>(K) * C);
  }
  if (pipelined()) {
    acting_actor_ = make_policy_actor(def_.decentralized, layout_, actions_, def_.network,
                                      critic_->input_shape());
    acting_critic_ = std::make_unique<nn::Network<float>>(def_.network.without_recurrent(),
                                                          critic_->input_shape(), 1);
    std::vector<nn::Network<float>*> to;
    acting_actor_->networks([&](nn::Network<float>& net, bool) { to.push_back(&net); });
    std::size_t k = 0;
    actor_->networks([&](nn::Network<float>& net, bool) {
      acting_pairs_.push_back({&net, to[k++]});
    });
    acting_pairs_.push_back({critic_.get(), acting_critic_.get()});
  }
}

void PolicyGradient::refresh_acting() {
  for (const auto& [online, acting] : acting_pairs_) acting->copy_params_from(*online);
  acting_value_norm_ = value_norm_;
}

double PolicyGradient::value_of(const Environment& e) {
  Run& r = *run_;
  e.state({r.v_in.data(), uz(layout_.state_size)});
  return value_norm_.denormalize(static_cast<double>(critic_->forward(r.v_in)(0, 0)));
}

// Every copy's masks, actor input and state; one forward of the actor and one of the critic for
// the round; the heads sampled in copy and agent order. Only the round's own buffers are written
// (store() moves them into the rollout), so a pipelined update may run meanwhile.
void PolicyGradient::choose(long long first, int, std::span<int> joints) {
  Run& run = *run_;
  PolicyActor& actor = pipelined() ? *acting_actor_ : *actor_;
  nn::Network<float>& critic = pipelined() ? *acting_critic_ : *critic_;
  const VectorEnvironment& copies = collector().copies();
  const int n = layout_.agents, K = collector().size();
  const auto A = uz(layout_.max_actions), S = uz(layout_.state_size);
  for (int k = 0; k < K; ++k) {
    const Environment& e = copies.env(k);
    e.state({run.states.col(k).data(), S});
    for (int i = 0; i < n; ++i) {
      std::span<std::uint8_t> mask{&run.masks[(uz(k) * uz(n) + uz(i)) * A], A};
      std::fill(mask.begin(), mask.end(), std::uint8_t{0});
      e.action_mask(i, mask.first(uz(actions_[uz(i)])));
    }
    actor.encode(e, run.states.col(k), run.act_in, k);
  }
  nn::Matrix<float> logits;
  if (actor.state_size() > 0) {
    // Each copy's sequence goes on from its state, which the rollout keeps for the update.
    run.chosen_state = run.acting_state;
    logits = actor.forward_sequences(run.act_in, K, K, run.acting_state.data(), {});
    run.acting_state = actor.final_state();
  } else {
    logits = actor.forward(run.act_in, K);
  }
  const nn::Matrix<float> values = critic.forward(run.states);
  const bool per_agent = actor.ratio_per_agent();
  for (int k = 0; k < K; ++k) {
    double team_logp = 0;
    for (int i = 0; i < n; ++i) {
      const auto ui = uz(i);
      const std::span<const float> z = actor.head(logits.data(), logits.rows(), k, i);
      const std::span<const std::uint8_t> mask{&run.masks[(uz(k) * uz(n) + ui) * A], z.size()};
      int a = 0;
      try {
        a = sample_head(z, mask, run.probs, run.explore);
      } catch (const NonFiniteLogits&) {
        // Parameters that are still finite can give logits that are not (a learning rate of
        // 1e12): the same divergence as a non-finite parameter.
        throw Divergence("step", first + 1, "a logit of the actor",
                         std::numeric_limits<double>::quiet_NaN());
      }
      joints[uz(k) * uz(n) + ui] = a;
      run.actions[uz(k) * uz(n) + ui] = a;
      const double logp = head_log_prob(z, mask, a, run.probs);
      if (per_agent) {
        run.logp[uz(k) * uz(n) + ui] = logp;
      } else {
        team_logp += logp;
      }
    }
    if (!per_agent) run.logp[uz(k)] = team_logp;
    run.values[uz(k)] = (pipelined() ? acting_value_norm_ : value_norm_)
                            .denormalize(static_cast<double>(values(0, k)));
  }
}

void PolicyGradient::store(int k, std::span<const int>, std::span<const double> rewards,
                           StepStatus status) {
  Run& run = *run_;
  Rollout& r = run.r;
  const int n = layout_.agents, C = actor_->columns();
  const auto A = uz(layout_.max_actions);
  const auto e = uz(run.round) * uz(collector().size()) + uz(k);
  const auto uk = uz(k);
  std::copy_n(&run.actions[uk * uz(n)], uz(n), &r.actions[e * uz(n)]);
  if (actor_->ratio_per_agent()) {
    std::copy_n(&run.logp[uk * uz(n)], uz(n), &r.logp_old[e * uz(n)]);
  } else {
    r.logp_old[e] = run.logp[uk];
  }
  r.values[e] = run.values[uk];
  r.states.col(static_cast<Eigen::Index>(e)) = run.states.col(k);
  r.inputs.middleCols(static_cast<Eigen::Index>(e) * C, C) = run.act_in.middleCols(k * C, C);
  std::copy_n(&run.masks[uk * uz(n) * A], uz(n) * A, &r.masks[e * uz(n) * A]);
  if (def_.credit) {
    run.credit.resize(uz(n));
    collector().copies().env(k).credit(run.credit);
    rewards = run.credit;
  }
  double team = 0;
  for (double x : rewards) team += x;
  count_reward(k, team, status);
  r.rewards[e] = team;
  r.terminated[e] = status.terminated;
  r.done[e] = status.terminated || status.truncated;
  if (r.hidden.size() > 0) {
    r.hidden.middleCols(static_cast<Eigen::Index>(e) * C, C) =
        run.chosen_state.middleCols(static_cast<Eigen::Index>(k) * C, C);
  }
  if (r.done[e] && run.acting_state.size() > 0) {
    run.acting_state.middleCols(static_cast<Eigen::Index>(k) * C, C).setZero();
  }
  // A cut episode bootstraps from V of the state it was cut in (truncation is not termination).
  r.cut_values[e] =
      status.truncated && !status.terminated ? value_of(collector().copies().env(k)) : 0.0;
}

// Where the rollout ends with this round, the copies bootstrap from V of the states they stand
// in, by the critic that acted (before the update); a copy whose step the run drops ends its
// segment in the state it chose in.
void PolicyGradient::stored(int counted) {
  Run& run = *run_;
  const int K = collector().size();
  run.counted = counted;
  for (int k = counted; k < K; ++k) run.last_value[uz(k)] = run.values[uz(k)];
  if (run.round + 1 < def_.rollout_steps && collector().steps() < def_.total_steps) return;
  for (int k = 0; k < counted; ++k) run.last_value[uz(k)] = value_of(collector().copies().env(k));
}

// The rollout ends after rollout_steps rounds or with the run: GAE(lambda) advantages, then the
// update.
void PolicyGradient::after_round(long long step) {
  Run& run = *run_;
  Rollout& r = run.r;
  const int K = collector().size();
  if (++run.round < def_.rollout_steps && step < def_.total_steps) return;
  // Every round but the run's last counts every copy.
  const int steps = (run.round - 1) * K + run.counted;
  // The whole rollout in the units of the scale reached at its end.
  if (const double scale = reward_scale(); scale != 1.0) {
    for (int t = 0; t < steps; ++t) r.rewards[uz(t)] *= scale;
  }
  // GAE(lambda) backwards over each copy's segment of the rollout.
  std::fill(run.gae.begin(), run.gae.end(), 0.0);
  for (int t = steps - 1; t >= 0; --t) {
    const auto ut = uz(t), k = uz(t % K);
    const double next_value = r.terminated[ut] ? 0.0
                              : r.done[ut]     ? r.cut_values[ut]
                              : t + K < steps  ? r.values[ut + uz(K)]
                                               : run.last_value[k];
    const double delta = r.rewards[ut] + def_.gamma * next_value - r.values[ut];
    run.gae[k] = delta + (r.done[ut] ? 0.0 : def_.gamma * def_.gae_lambda * run.gae[k]);
    r.advantages[ut] = run.gae[k];
    r.returns[ut] = run.gae[k] + r.values[ut];
  }
  r.steps = steps;
  r.advantages.resize(uz(steps));
  entropy_coef_ = def_.entropy_coef_at(step);
  value_norm_.update({r.returns.data(), uz(steps)}, *critic_);
  try {
    update(r, run.update_rng, run.policy_loss, run.value_loss, run.entropy, run.clip_fraction);
  } catch (const NonFiniteLogits&) {
    // A minibatch after the first can meet the logits an earlier one's step made infinite.
    throw Divergence("step", step, "a logit of the actor",
                     std::numeric_limits<double>::quiet_NaN());
  }
  require_finite(run.policy_loss, "step", step, "the policy loss");
  require_finite(run.value_loss, "step", step, "the value loss");
  actor_->networks([&](nn::Network<float>& net, bool) {
    net.require_finite_params("step", step,
                              actor_->ratio_per_agent() ? "an agent's actor" : "the actor");
  });
  critic_->require_finite_params("step", step, "the critic");
  r.advantages.resize(uz(def_.rollout_steps) * uz(K));
  ++run.updates;
  ++training_.updates;
  training_.policy_loss += run.policy_loss;
  training_.value_loss += run.value_loss;
  training_.entropy += run.entropy;
  training_.clip_fraction += run.clip_fraction;
  run.round = 0;
}

ReturnStats PolicyGradient::evaluate(RunContext& ctx) {
  EvaluationWorker worker{&ctx.evaluation_env(), run_->greedy.act, run_->greedy.episode_start};
  Rng rng = ctx.rngs().stream("evaluation");
  return evaluate_policy(std::span<EvaluationWorker>(&worker, 1), ctx.evaluation().episodes,
                         def_.gamma, rng);
}

double PolicyGradient::exact_value(rl::ExactPolicyValue& exact, Environment& env) {
  if (actor_->state_size() > 0) return std::numeric_limits<double>::quiet_NaN();
  return exact.value_of(run_->greedy.act, env);
}

std::vector<CurveWriter::Column> PolicyGradient::curve_columns() const {
  using Col = CurveWriter::Column;
  using CK = CurveWriter::ColumnKind;
  return {Col{"step", CK::Int},   Col{"episode", CK::Int}, Col{"eval_return_mean"},
          Col{"eval_return_std"}, Col{"train_return"},     Col{"policy_loss"},
          Col{"value_loss"},      Col{"entropy"},          Col{"clip_fraction"},
          Col{"policy_value"}};
}

std::vector<double> PolicyGradient::curve_row(const rl::StepEvaluation& e) {
  const Run& r = *run_;
  return {static_cast<double>(e.step),
          static_cast<double>(e.episodes),
          e.evaluation->return_mean,
          e.evaluation->return_std,
          e.train_return,
          r.policy_loss,
          r.value_loss,
          r.entropy,
          r.clip_fraction,
          e.policy_value};
}

std::vector<CurveWriter::Column> PolicyGradient::training_columns() const {
  using Col = CurveWriter::Column;
  return {Col{"updates", CurveWriter::ColumnKind::Int},
          Col{"policy_loss"},
          Col{"value_loss"},
          Col{"entropy"},
          Col{"clip_fraction"},
          Col{"grad_norm"},
          Col{"learning_rate"},
          Col{"entropy_coef"}};
}

void PolicyGradient::training_row(long long step, std::vector<double>& row) {
  const TrainingWindow& w = training_;
  const double none = std::numeric_limits<double>::quiet_NaN();
  const auto mean = [&](double sum, long long count) {
    return count > 0 ? sum / static_cast<double>(count) : none;
  };
  row.insert(row.end(), {static_cast<double>(w.updates), mean(w.policy_loss, w.updates),
                         mean(w.value_loss, w.updates), mean(w.entropy, w.updates),
                         mean(w.clip_fraction, w.updates), mean(w.actor_norm, w.actor_norms),
                         actor_optimizer_->learning_rate(), def_.entropy_coef_at(step)});
  training_ = TrainingWindow();
}

// Everything the later rollouts depend on: the counts, the streams, the networks with their
// optimizers, and the rollout so far (a checkpoint may fall inside one).
void PolicyGradient::state(StateArchive& a) {
  Run& r = *run_;
  a.counter(r.updates, 0LL, collector().steps(), "update count");
  a.counter(r.round, 0, def_.rollout_steps - 1, "rollout round");
  a.counter(r.counted, 1, collector().size(), "copies counted");
  a.values(r.policy_loss, r.value_loss, r.entropy, r.clip_fraction, r.explore, r.update_rng,
           training_);
  networks([&](nn::Network<float>& net, nn::Optimizer<float>* opt) { nn::state(a, net, opt); });
  value_norm_.state(a);
  Rollout& o = r.r;
  a.array(std::span<float>(o.inputs.data(), static_cast<std::size_t>(o.inputs.size())));
  a.array(std::span<float>(o.states.data(), static_cast<std::size_t>(o.states.size())));
  a.array(std::span<int>(o.actions));
  a.array(std::span<std::uint8_t>(o.masks));
  a.array(std::span<std::uint8_t>(o.terminated));
  a.array(std::span<std::uint8_t>(o.done));
  for (auto* v : {&o.logp_old, &o.rewards, &o.values, &o.cut_values, &r.last_value}) {
    a.array(std::span<double>(*v));
  }
  for (auto* m : {&r.acting_state, &o.hidden}) {
    if (m->size() > 0) a.array(std::span<float>(m->data(), static_cast<std::size_t>(m->size())));
  }
}

void PolicyGradient::finish(RunContext& ctx) {
  actor_->save(ctx.run_dir(), actor_optimizer_.get());
  nn::save_network(ctx.run_dir() / "critic.bin", *critic_, critic_optimizer_.get());
  ctx.set_metric("updates", static_cast<std::int64_t>(run_->updates));
  actor_->networks([&](nn::Network<float>& net, bool first) {
    if (first) ctx.set_metric("network", net.describe());
  });
  ctx.set_metric("critic", critic_->describe());
  ctx.set_metric("parameters", static_cast<std::int64_t>(num_params()));
}

std::string PolicyGradient::report_counts() const {
  return ", " + std::to_string(run_->updates) + " updates";
}

std::string PolicyGradient::describe() const {
  return "actor " + actor_->describe();
}

ReturnStats PolicyGradient::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                           const RngStreams& rngs, int episodes) {
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
}

GreedyPolicy PolicyGradient::load_policy(const std::filesystem::path& run_dir, const RngStreams&) {
  actor_->load(run_dir);
  return actor_->greedy_policy();
}

namespace {

const Fields<PolicyGradientDef>& policy_gradient_fields() {
  static const Fields<PolicyGradientDef> fields = [] {
    using D = PolicyGradientDef;
    Fields<D> f;
    rl::add_step_keys(f);
    f.add("rollout_steps", &D::rollout_steps,
          "steps of each environment copy per update (n-step rollouts)")
        .in_range(1, 1e6);
    f.add("gae_lambda", &D::gae_lambda, "GAE lambda: 1 Monte-Carlo returns, 0 one-step TD")
        .in_range(0, 1);
    f.add("entropy_coef", &D::entropy_coef, "weight of the heads' entropy bonus").at_least(0);
    f.add("entropy_coef_end", &D::entropy_coef_end,
          "the entropy bonus after entropy_decay_steps, reached linearly from entropy_coef "
          "(-1: entropy_coef throughout)")
        .at_least(-1);
    f.add("entropy_decay_steps", &D::entropy_decay_steps,
          "environment steps from entropy_coef to entropy_coef_end")
        .in_range(0, 1e10);
    f.add("clip", &D::clip, "PPO ratio clipping; 0 is the plain advantage actor-critic")
        .in_range(0, 1);
    f.add("epochs", &D::epochs, "passes over each rollout").in_range(1, 1000);
    f.add("minibatches", &D::minibatches,
          "minibatches per pass (a gru actor: each copy's rollout cut into this many chunks of "
          "consecutive rounds, a minibatch one chunk of every copy)")
        .in_range(1, 1e6);
    f.add("normalize_advantages", &D::normalize_advantages,
          "standardize the advantages of each rollout");
    f.add("value_normalization", &D::value_normalization,
          "PopArt: the critic learns the returns standardised by the running mean and sd of all "
          "returns seen, its output layer rescaled as those change so that its values stay "
          "(van Hasselt et al. 2016); the curve's value_loss is then in standardised units");
    f.choice("execution", &D::decentralized, {{"decentralized", true}, {"centralized", false}},
             "decentralized: one actor shared by the agents on their own observation and id "
             "(MAPPO); centralized: one actor on the global state with a softmax head per "
             "agent. The critic sees the global state either way");
    rl::add_credit_key(f, &D::credit,
                       " (the team's reward, which the critic values, is their sum)");
    rl::add_collection_keys(f, &D::collection);
    rl::add_pipeline_key(f, &D::collection);
    rl::add_reference_keys(f, &D::reference);
    f.check([](const D& d, const Params& p) {
      if ((d.entropy_coef_end >= 0) != (d.entropy_decay_steps > 0)) {
        p.fail(d.entropy_coef_end >= 0 ? "entropy_coef_end" : "entropy_decay_steps",
               "an entropy schedule needs both entropy_coef_end and entropy_decay_steps");
      }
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
  rl::check_reference(def.reference, env, p);
  rl::check_credit(def.credit, env, p);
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
  if (def.network.recurrent()) {
    if (def.collection.pipeline) {
      p.fail("pipeline", "a recurrent actor (a gru in network.layers) acts unpipelined");
    }
    if (def.reference.kind == rl::ReferenceDef::Kind::Optimum) {
      p.fail("reference",
             "a recurrent policy acts on the history, not the state, so it has no exact value "
             "to judge against the optimum; use reference: value");
    }
  }
  def.optimizer = nn::optimizer_section(context.sections);
  // A rollout is rollout_steps rounds of every copy, then epochs x minibatches updates.
  const long long rollout = static_cast<long long>(def.rollout_steps) * def.collection.copies;
  rl::fit_learning_rate_decay(
      def.optimizer, (def.total_steps + rollout - 1) / rollout * def.epochs * def.minibatches,
      context.sections);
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
