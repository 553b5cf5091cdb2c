#include "marl/recurrent_team_q_learner.hpp"

#include <cmath>
#include <limits>

#include "core/evaluation.hpp"
#include "core/sections.hpp"
#include "marl/decentralized_policy.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/exact_policy_value.hpp"

namespace marl::team {
namespace {

std::size_t uz(long long v) {
  return static_cast<std::size_t>(v);
}

// The greedy team of a recurrent utility network on one evaluation: every agent's state, zero at
// each episode's start.
class RecurrentTeamGreedy {
 public:
  RecurrentTeamGreedy(AgentNetworks& agents, const TeamLayout& layout, std::vector<int> actions)
      : agents_(&agents),
        layout_(layout),
        actions_(std::move(actions)),
        state_(nn::Matrix<float>::Zero(agents.net(0).state_size(), layout.agents)),
        in_(agents.input_size(), layout.agents),
        obs_(uz(layout.observation_size)),
        mask_(uz(layout.max_actions)) {}
  void start() { state_.setZero(); }
  void act(const Environment& env, std::span<int> joint) {
    const int n = layout_.agents;
    for (int i = 0; i < n; ++i) {
      std::fill(obs_.begin(), obs_.end(), 0.0f);
      int size = 1;
      for (int d : env.observation_shape(i)) size *= d;
      env.observe(i, {obs_.data(), uz(size)});
      agents_->encode(i, obs_, {in_.col(i).data(), uz(in_.rows())});
    }
    // The state is copied out before the outputs are read: final_state() refers to the forward.
    const nn::ConstRef<float> q = agents_->net(0).forward_sequences(in_, n, state_.data());
    state_ = agents_->net(0).final_state();
    for (int i = 0; i < n; ++i) {
      const auto ui = uz(i);
      const std::span<std::uint8_t> mask{mask_.data(), uz(actions_[ui])};
      env.action_mask(i, mask);
      joint[ui] = masked_argmax({q.col(i).data(), mask.size()}, mask);
    }
  }

 private:
  AgentNetworks* agents_;
  TeamLayout layout_;
  std::vector<int> actions_;
  nn::Matrix<float> state_, in_;
  std::vector<float> obs_;
  std::vector<std::uint8_t> mask_;
};

// The greedy team as a GreedyPolicy, its memory held by the functions.
GreedyPolicy recurrent_team_greedy(AgentNetworks& agents, const TeamLayout& layout,
                                   std::vector<int> actions) {
  auto greedy = std::make_shared<RecurrentTeamGreedy>(agents, layout, std::move(actions));
  return {[greedy](const Environment& e, std::span<int> joint) { greedy->act(e, joint); },
          [greedy] { greedy->start(); }};
}

class RecurrentTeamQLearner final : public rl::StepLearner {
 public:
  RecurrentTeamQLearner(const Environment& env, TeamQDef def)
      : def_(std::move(def)),
        layout_(TeamLayout::of(env)),
        online_(layout_, actions_of(env), def_.network, true),
        target_(layout_, actions_of(env), def_.network, true),
        targets_(def_.gamma),
        value_norm_(def_.value_normalization) {
    actions_ = actions_of(env);
    if (def_.sequence.length == 0) def_.sequence.length = env.step_limit();
    // A feed-forward team's greedy policy is a function of the observations, so its exact
    // value can be judged against the optimum; a recurrent one's depends on the history.
    def_.reference =
        def_.reference.resolve(!def_.network.recurrent() && rl::ExactPolicyValue::available(env));
    mixer_ = def_.mixer.make(layout_);
    target_mixer_ = def_.mixer.make(layout_);
    mixer_nets_ = mixer_->networks();
    target_mixer_nets_ = target_mixer_->networks();
    optimizers_.push_back(
        std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net(0).num_params()));
    for (nn::Network<float>* net : mixer_nets_) {
      optimizers_.push_back(
          std::make_unique<nn::Optimizer<float>>(def_.optimizer, net->num_params()));
    }
  }

  bool reads_state() const override { return mixer_->reads_state(); }
  bool reads_observations() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                             const RngStreams& rngs, int episodes) override {
    Rng rng = rngs.stream("evaluation");
    return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
  }
  GreedyPolicy load_policy(const std::filesystem::path& run_dir, const RngStreams&) override {
    online_.load(run_dir);
    return recurrent_team_greedy(online_, layout_, actions_);
  }
  /// The bytes of the replay memory for `env`'s team (checked before it is built).
  static double replay_bytes(const TeamQDef& def, const TeamLayout& layout) {
    const int n = layout.agents;
    return rl::SequenceReplay::bytes(def.replay.capacity,
                                     n * layout.observation_size + layout.state_size,
                                     n * layout.max_actions, n, n);
  }

 private:
  static std::vector<int> actions_of(const Environment& env) {
    std::vector<int> a;
    for (int i = 0; i < env.num_agents(); ++i) a.push_back(env.num_actions(i));
    return a;
  }

  // What a copy stands in, packed as the replay keeps a step: every agent's observation, then
  // the global state; and every agent's valid actions.
  void read(const Environment& e, std::span<float> packed, std::span<std::uint8_t> masks) const {
    const auto d = uz(layout_.observation_size), A = uz(layout_.max_actions);
    std::fill(packed.begin(), packed.end(), 0.0f);
    std::fill(masks.begin(), masks.end(), std::uint8_t{0});
    for (int i = 0; i < layout_.agents; ++i) {
      int size = 1;
      for (int dim : e.observation_shape(i)) size *= dim;
      e.observe(i, packed.subspan(uz(i) * d, uz(size)));
      e.action_mask(i, masks.subspan(uz(i) * A, uz(actions_[uz(i)])));
    }
    e.state(packed.subspan(uz(layout_.agents) * d));
  }
  std::size_t packed_size() const {
    return uz(layout_.agents) * uz(layout_.observation_size) + uz(layout_.state_size);
  }
  // Agent i's input column of every packed column of `packed`, into `in` at column c * n + i.
  void encode_all(const nn::Matrix<float>& packed, nn::Matrix<float>& in) const {
    const int n = layout_.agents;
    const auto d = uz(layout_.observation_size);
    in.resize(online_.input_size(), packed.cols() * n);
    for (Eigen::Index c = 0; c < packed.cols(); ++c) {
      for (int i = 0; i < n; ++i) {
        online_.encode(i, {packed.col(c).data() + uz(i) * d, d},
                       {in.col(c * n + i).data(), uz(in.rows())});
      }
    }
  }
  // A team column's reset flag for each of its agents' columns.
  void per_agent(std::span<const std::uint8_t> resets, std::vector<std::uint8_t>& out) const {
    out.assign(resets.size() * uz(layout_.agents), 0);
    for (std::size_t c = 0; c < resets.size(); ++c) {
      std::fill_n(out.begin() + static_cast<std::ptrdiff_t>(c * uz(layout_.agents)), layout_.agents,
                  resets[c]);
    }
  }

  ReturnStats evaluate_on(Environment& env, int episodes, Rng& rng) {
    return evaluate_policy(env, recurrent_team_greedy(online_, layout_, actions_), episodes,
                           def_.gamma, rng);
  }

  Loop loop() const override {
    return {def_.mixer.name, def_.gamma,     def_.total_steps,
            def_.collection, def_.reference, def_.reward_scaling};
  }

  void begin(RunContext& ctx) override {
    for (auto& optimizer : optimizers_) optimizer->measure_norm(ctx.training_log_every() > 0);
    Rng init_rng = ctx.rngs().stream("init");
    online_.initialize(init_rng);
    target_.copy_params_from(online_);
    mixer_->initialize(init_rng);
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      target_mixer_nets_[k]->copy_params_from(*mixer_nets_[k]);
    }
    const int K = collector().size(), n = layout_.agents;
    const auto P = packed_size(), M = uz(n) * uz(layout_.max_actions);
    run_ = std::make_unique<Run>(Run{
        ctx.rngs().stream("exploration"),
        ctx.rngs().stream("replay"),
        rl::SequenceReplay(def_.replay.capacity, K, static_cast<int>(P), static_cast<int>(M), n, n),
        nn::Matrix<float>::Zero(static_cast<Eigen::Index>(P), K),
        std::vector<std::uint8_t>(uz(K) * M),
        nn::Matrix<float>::Zero(online_.net(0).state_size(), static_cast<Eigen::Index>(K) * n),
        std::vector<float>(P),
        std::vector<std::uint8_t>(M),
        std::vector<double>(uz(n)),
        std::vector<float>(uz(n)),
        {},
        {},
        {}});
  }

  std::vector<CurveWriter::Column> curve_columns() const override { return rl::QCurve::columns(); }

  void observe(int copy) override {
    Run& r = *run_;
    read(collector().copies().env(copy), {r.obs.col(copy).data(), packed_size()},
         {r.masks.data() + uz(copy) * uz(layout_.agents) * uz(layout_.max_actions),
          uz(layout_.agents) * uz(layout_.max_actions)});
  }

  // Every agent of every copy steps its network in one forward, exploring or not, so its state
  // follows its episode; then each draws from the exploration stream in copy and agent order.
  void choose(long long first, int counted, std::span<int> joints) override {
    Run& r = *run_;
    const int K = collector().size(), n = layout_.agents;
    const auto A = uz(layout_.max_actions);
    encode_all(r.obs, r.act_in);
    const nn::ConstRef<float> q =
        online_.net(0).forward_sequences(r.act_in, K * n, r.hidden.data());
    r.hidden = online_.net(0).final_state();
    for (int k = 0; k < K; ++k) {
      const double eps = def_.epsilon.at(first + 1 + std::min(k, counted - 1));
      for (int i = 0; i < n; ++i) {
        const auto ki = uz(k) * uz(n) + uz(i);
        const std::span<const std::uint8_t> mask{r.masks.data() + ki * A, uz(actions_[uz(i)])};
        joints[ki] =
            r.explore.bernoulli(eps)
                ? random_valid_action(mask, r.explore)
                : masked_argmax({q.col(static_cast<Eigen::Index>(ki)).data(), mask.size()}, mask);
      }
    }
  }

  void store(int copy, std::span<const int> joint, std::span<const double> rewards,
             StepStatus status) override {
    Run& r = *run_;
    const int n = layout_.agents;
    const Environment& env = collector().copies().env(copy);
    read(env, r.next_obs, r.next_masks);
    if (def_.credit) {
      env.credit(r.credit);
      rewards = r.credit;
    }
    double team = 0;
    for (std::size_t i = 0; i < rewards.size(); ++i) {
      team += rewards[i];
      r.rewards[i] = static_cast<float>(rewards[i]);
    }
    count_reward(copy, team, status);
    const bool ended = status.terminated || status.truncated;
    r.replay.add(copy, {r.obs.col(copy).data(), packed_size()}, joint, r.rewards, r.next_obs,
                 status.terminated, ended, r.next_masks);
    std::copy(r.next_obs.begin(), r.next_obs.end(), r.obs.col(copy).data());
    const auto M = uz(n) * uz(layout_.max_actions);
    std::copy(r.next_masks.begin(), r.next_masks.end(),
              r.masks.begin() + static_cast<std::ptrdiff_t>(uz(copy) * M));
    if (ended) r.hidden.middleCols(static_cast<Eigen::Index>(copy) * n, n).setZero();
  }

  void learn(long long step) override {
    if (step >= def_.learning_starts && step % def_.train_frequency == 0 &&
        run_->replay.size() > 0) {
      update(step);
    }
    each_network([&](nn::Network<float>& online, nn::Network<float>& target) {
      def_.target.after_tick(step, online, target);
    });
  }

  template <class Each>
  void each_network(Each&& each) {
    each(online_.net(0), target_.net(0));
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      each(*mixer_nets_[k], *target_mixer_nets_[k]);
    }
  }

  void update(long long step) {
    Run& r = *run_;
    Update& u = r.scratch;
    rl::SequenceBatch& b = u.batch;
    const int B = def_.batch_size, L = def_.sequence.length, n = layout_.agents;
    const Eigen::Index LB = static_cast<Eigen::Index>(L) * B;
    const auto d = uz(layout_.observation_size), S = uz(layout_.state_size);
    const auto A = uz(layout_.max_actions);
    r.replay.sample(B, def_.sequence, r.replay_rng, b);
    nn::Network<float>& online = online_.net(0);
    nn::Network<float>& target = target_.net(0);
    // The burn-in only rebuilds the agents' states: a forward of each network, no gradient.
    const float* online_start = nullptr;
    const float* target_start = nullptr;
    if (def_.sequence.burn_in > 0) {
      encode_all(b.burn, u.in);
      per_agent(b.burn_resets, u.resets);
      online.forward_sequences(u.in, B * n, nullptr, u.resets);
      u.online_start = online.final_state();
      target.forward_sequences(u.in, B * n, nullptr, u.resets);
      u.target_start = target.final_state();
      online_start = u.online_start.data();
      target_start = u.target_start.data();
    }
    encode_all(b.inputs, u.in);
    per_agent(b.input_resets, u.resets);
    u.target_q = target.forward_sequences(u.in, B * n, target_start, u.resets);
    const nn::ConstRef<float> q = online.forward_sequences(u.in, B * n, online_start, u.resets);
    // The online utilities of the actions taken, from the online forward `online_q`.
    const auto choose_taken = [&](nn::ConstRef<float> online_q) {
      for (Eigen::Index i = 0; i < LB; ++i) {
        if (!b.valid[uz(i)]) continue;
        for (int a = 0; a < n; ++a) {
          u.q_chosen(a, i) = online_q(b.actions[uz(i) * uz(n) + uz(a)], i * n + a);
        }
      }
    };

    // Per trained step i (t * B + b): the utilities of the actions taken, each agent's bootstrap
    // utility in the state after (the target's at its argmax, the online one's choice for double
    // Q, among the actions valid there), and the global states before and after.
    u.q_chosen.setZero(n, LB);
    u.q_next.setZero(n, LB);
    u.s.setZero(static_cast<Eigen::Index>(S), LB);
    u.s_next.setZero(static_cast<Eigen::Index>(S), LB);
    const auto& chooser = def_.double_dqn ? q : nn::ConstRef<float>(u.target_q);
    for (Eigen::Index i = 0; i < LB; ++i) {
      if (!b.valid[uz(i)]) continue;
      std::copy_n(b.inputs.col(i).data() + uz(n) * d, S, u.s.col(i).data());
      std::copy_n(b.inputs.col(i + B).data() + uz(n) * d, S, u.s_next.col(i).data());
      for (int a = 0; a < n; ++a) {
        const Eigen::Index col = i * n + a;
        if (b.terminated[uz(i)]) continue;
        const std::span<const std::uint8_t> mask{b.next_masks.data() + (uz(i) * uz(n) + uz(a)) * A,
                                                 uz(actions_[uz(a)])};
        const Eigen::Index next = col + static_cast<Eigen::Index>(B) * n;
        const int best = masked_argmax({chooser.col(next).data(), mask.size()}, mask);
        u.q_next(a, i) = u.target_q(best, next);
      }
    }
    choose_taken(q);
    // The targets: each trained value's return within its chunk from the target mixer's value
    // of the state after each step (own rewards for independent learners, else the team's).
    const bool values_per_agent = mixer_->per_agent();
    const int V = values_per_agent ? n : 1;
    const double scale = reward_scale();
    const nn::Matrix<float>& next = target_mixer_->forward(u.q_next, u.s_next);
    targets_.count(b);
    int valid = 0;
    for (int s = 0; s < B; ++s) valid += targets_.length(s);
    u.y.resize(1, V * LB);
    u.weights.assign(uz(V * LB), 0.0f);
    u.step_rewards.assign(uz(LB), 0.0);
    u.bootstrap.assign(uz(LB), 0.0);
    for (int v = 0; v < V; ++v) {
      for (Eigen::Index i = 0; i < LB; ++i) {
        double reward = 0;
        for (int a = 0; a < n; ++a) {
          if (!values_per_agent || !mixer_->own_rewards() || a == v) {
            reward += b.rewards[uz(i) * uz(n) + uz(a)];
          }
        }
        u.step_rewards[uz(i)] = scale * reward;
        const float bootstrap = next(0, v * LB + i);
        u.bootstrap[uz(i)] = value_norm_.enabled() ? value_norm_.denormalize(bootstrap) : bootstrap;
      }
      targets_.returns(b, u.step_rewards, u.bootstrap, def_.n_step, def_.td_lambda,
                       u.y.data() + v * LB);
    }
    if (value_norm_.enabled()) {
      // PopArt, as in the feed-forward learner (TeamQLearner::update): the statistics take the
      // valid steps' targets, every value keeps its meaning, the loss is on the standardised
      // targets, and the online utilities are those of the rescaled networks.
      u.targets.clear();
      for (int v = 0; v < V; ++v) {
        for (Eigen::Index i = 0; i < LB; ++i) {
          if (b.valid[uz(i)]) u.targets.push_back(u.y(0, v * LB + i));
        }
      }
      rescale_team_values(value_norm_.observe(u.targets), online_, *mixer_, target_,
                          *target_mixer_);
      for (Eigen::Index c = 0; c < u.y.cols(); ++c) {
        u.y(0, c) = static_cast<float>(value_norm_.normalize(u.y(0, c)));
      }
      choose_taken(online.forward_sequences(u.in, B * n, online_start, u.resets));
    }
    const nn::Matrix<float>& values = mixer_->forward(u.q_chosen, u.s);
    for (int v = 0; v < V; ++v) {
      for (Eigen::Index i = 0; i < LB; ++i) {
        const Eigen::Index c = v * LB + i;
        if (b.valid[uz(i)]) {
          u.weights[uz(c)] = static_cast<float>(LB) / static_cast<float>(valid);
        } else {
          u.y(0, c) = values(0, c);  // padding: no error, no gradient
        }
      }
    }
    each_network([](nn::Network<float>& net, nn::Network<float>&) { net.zero_grad(); });
    u.g_tot.resize(1, values.cols());
    const double loss =
        nn::loss_and_gradient<float>(def_.loss, values, u.y, u.weights, {}, u.g_tot);
    require_finite(loss, "step", step, "the TD loss");
    const nn::Matrix<float>& dq = mixer_->backward(u.g_tot);
    u.grad.setZero(online.output_size(), q.cols());
    double td_sum = 0, q_sum = 0;
    for (Eigen::Index i = 0; i < LB; ++i) {
      if (!b.valid[uz(i)]) continue;
      for (int a = 0; a < n; ++a) {
        u.grad(b.actions[uz(i) * uz(n) + uz(a)], i * n + a) = dq(a, i);
        q_sum += u.q_chosen(a, i);
      }
      for (int v = 0; v < V; ++v) {
        td_sum += std::abs(static_cast<double>(u.y(0, v * LB + i)) - values(0, v * LB + i)) / V;
      }
    }
    if (value_norm_.enabled()) {
      // The curve's in the rewards' units (the feed-forward learner's convention).
      td_sum *= value_norm_.sd();
      q_sum = value_norm_.sd() * q_sum +
              (values_per_agent ? n : 1) * value_norm_.mean() * static_cast<double>(valid);
    }
    online.backward(u.grad);
    optimizers_[0]->step(online.params(), online.grads());
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      optimizers_[k + 1]->step(mixer_nets_[k]->params(), mixer_nets_[k]->grads());
    }
    online.require_finite_params("step", step, "an agent network");
    for (const nn::Network<float>* net : mixer_nets_) {
      net->require_finite_params("step", step, "the mixer");
    }
    r.stats.add_grad_norm(rl::joint_grad_norm(optimizers_));
    r.stats.add_loss(loss);
    r.stats.add_sample(td_sum / valid, q_sum / valid);
    r.stats.count_update();
    each_network(
        [&](nn::Network<float>& o, nn::Network<float>& t) { def_.target.after_update(o, t); });
  }

  ReturnStats evaluate(RunContext& ctx) override {
    Rng rng = ctx.rngs().stream("evaluation");
    return evaluate_on(ctx.evaluation_env(), ctx.evaluation().episodes, rng);
  }
  double exact_value(rl::ExactPolicyValue& exact, Environment& env) override {
    if (def_.network.recurrent()) return std::numeric_limits<double>::quiet_NaN();
    RecurrentTeamGreedy greedy(online_, layout_, actions_);  // no state: the observations alone
    return exact.value_of([&greedy](const Environment& e, std::span<int> a) { greedy.act(e, a); },
                          env);
  }
  std::vector<double> curve_row(const rl::StepEvaluation& e) override {
    return rl::q_curve_row(e, def_.epsilon.at(e.step), std::numeric_limits<double>::quiet_NaN(),
                           run_->stats, 1);
  }
  std::vector<CurveWriter::Column> training_columns() const override {
    return rl::q_training_columns();
  }
  void training_row(long long step, std::vector<double>& row) override {
    // A chunk's statistics are already means per valid step: a batch of one.
    rl::q_training_row(run_->stats, 1, optimizers_.front()->learning_rate(), def_.epsilon.at(step),
                       row);
  }

  void state(StateArchive& a) override {
    Run& r = *run_;
    a.values(r.explore, r.replay_rng, r.stats);
    nn::state(a, online_.net(0), optimizers_[0].get());
    nn::state(a, target_.net(0));
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      nn::state(a, *mixer_nets_[k], optimizers_[k + 1].get());
      nn::state(a, *target_mixer_nets_[k]);
    }
    a.part(r.replay, layout_.max_actions);
    a.array(std::span<float>(r.hidden.data(), uz(r.hidden.size())));
    if (value_norm_.enabled()) value_norm_.state(a);
  }

  void finish(RunContext& ctx) override {
    online_.save(ctx.run_dir(), optimizers_);
    for (std::size_t k = 0; k < mixer_nets_.size(); ++k) {
      nn::save_network(ctx.run_dir() / ("mixer" + std::to_string(k) + ".bin"), *mixer_nets_[k],
                       optimizers_[k + 1].get());
    }
    ctx.set_metric("network", online_.net(0).describe());
    ctx.set_metric("parameters",
                   static_cast<std::int64_t>(online_.num_params() + mixer_->num_params()));
    if (!mixer_nets_.empty()) {
      ctx.set_metric("mixer_parameters", static_cast<std::int64_t>(mixer_->num_params()));
    }
  }
  std::string describe() const override {
    return "utility network " + online_.net(0).describe() + ", shared by " +
           std::to_string(layout_.agents) + " agents";
  }

  /// An update's scratch.
  struct Update {
    rl::SequenceBatch batch;
    nn::Matrix<float> in, online_start, target_start, target_q, q_chosen, q_next, s, s_next, y,
        g_tot, grad;
    std::vector<std::uint8_t> resets;
    std::vector<float> weights;
    std::vector<double> step_rewards, bootstrap;
    std::vector<double> targets;  ///< value_normalization: the valid steps' targets
  };
  struct Run {
    Rng explore, replay_rng;
    rl::SequenceReplay replay;
    nn::Matrix<float> obs;            ///< each copy's packed observations and state, a column
    std::vector<std::uint8_t> masks;  ///< each copy's agents' valid actions
    nn::Matrix<float> hidden;         ///< each copy's agents' states, a column each
    std::vector<float> next_obs;      ///< packed, of the step being stored
    std::vector<std::uint8_t> next_masks;
    std::vector<double> credit;
    std::vector<float> rewards;
    nn::Matrix<float> act_in;  ///< choose()'s network inputs
    rl::UpdateStats stats;
    Update scratch;
  };

  TeamQDef def_;
  TeamLayout layout_;
  std::vector<int> actions_;
  AgentNetworks online_, target_;
  std::unique_ptr<Mixer> mixer_, target_mixer_;
  std::vector<nn::Network<float>*> mixer_nets_, target_mixer_nets_;
  std::vector<std::unique_ptr<nn::Optimizer<float>>> optimizers_;  ///< the agents', the mixer's
  rl::SequenceTargets targets_;
  rl::ValueNormalizer value_norm_;  ///< value_normalization
  std::unique_ptr<Run> run_;
};

}  // namespace

std::unique_ptr<Algorithm> make_recurrent_team_q_learner(const Environment& env, TeamQDef def,
                                                         const Params& p,
                                                         const SectionValues& sections) {
  // Built for recurrent agents, and for lambda-returns of feed-forward ones: name the one asked.
  const bool gru = def.network.recurrent();
  const std::string who = gru ? "recurrent agents" : "lambda-returns (td_lambda > 0)";
  if (def.sequence.length == 0 && env.step_limit() == 0) {
    p.fail("sequence_length",
           "0 trains whole episodes, and this environment's have no step limit: give a length");
  }
  if (!gru && def.sequence.burn_in != 0) {
    p.fail("burn_in", "a feed-forward network has no recurrent state for a burn-in to rebuild");
  }
  if (!def.share_parameters) {
    p.fail("share_parameters", who + " train one shared utility network on chunks of episodes");
  }
  if (def.collection.pipeline) p.fail("pipeline", who + " act unpipelined");
  if (def.replay.prioritized) {
    p.fail_section(who + " sample their chunks uniformly (replay.prioritized: false)");
  }
  if (def.td_lambda > 0 && def.n_step > 1) {
    p.fail("td_lambda", "lambda-returns and n_step returns are two targets: set one");
  }
  if (gru && def.reference.kind == rl::ReferenceDef::Kind::Optimum) {
    p.fail("reference",
           "a recurrent policy acts on the history, not the state, so it has no exact value "
           "to judge against the optimum; use reference: value");
  }
  if (def.mixer.make(TeamLayout::of(env))->central() != nullptr) {
    p.fail_section("Weighted QMIX's unrestricted Q*^ takes single transitions: no " +
                   std::string(gru ? "gru" : "td_lambda") + " for " + def.mixer.name);
  }
  const TeamLayout layout = TeamLayout::of(env);
  rl::require_replay_memory(RecurrentTeamQLearner::replay_bytes(def, layout), sections);
  return std::make_unique<RecurrentTeamQLearner>(env, def);
}

}  // namespace marl::team
