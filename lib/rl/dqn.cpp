#include "rl/dqn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/joint_action_space.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/convergence.hpp"
#include "rl/drqn.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/n_step.hpp"

namespace marl::rl {

Dqn::Dqn(const Environment& env, DqnDef def)
    : def_(std::move(def)), online_(env, def_.network, def_.input) {
  def_.reference = def_.reference.resolve(ExactPolicyValue::available(env));
  target_ = std::make_unique<nn::Network<float>>(def_.network.forward_only(def_.batch_size),
                                                 online_.input_shape(), online_.joint_actions());
  optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net().num_params());
}

Dqn::~Dqn() = default;

namespace {

// What an n-step window keeps of the state a step starts from.
struct DqnFirst {
  std::vector<float> observation;
  int action = 0;
  void state(StateArchive& a) {
    a.vector(observation);
    a.value(action);
  }
};

}  // namespace

struct Dqn::Run {
  Rng explore, replay_rng;
  // Where masked actions are forbidden the TD target maximises over the actions valid in s',
  // so the replay keeps their mask.
  bool masked;
  Replay replay;
  std::vector<std::uint8_t> next_mask;
  std::size_t d;             ///< the network's input size
  std::vector<int> actions;  ///< each copy's joint action of the round
  std::vector<float> obs;    ///< each copy's observation (d values a copy)
  std::vector<float> next_obs;
  TransitionBatch batch;
  nn::Matrix<float> y, grad;
  std::vector<double> td;
  ReplaySample sample;
  TdTarget td_target;
  GreedyReplicas replicas;  ///< the network for the other threads of an evaluation
  UpdateStats stats;        ///< since the last curve row
  // choose(): the copies that act greedily, and their actions.
  std::vector<const Environment*> greedy_envs;
  std::vector<int> greedy_copies, greedy_actions;
  std::unique_ptr<NStepWindow<DqnFirst>> window;  ///< n_step > 1
  ValueNormalizer value_norm{};                   ///< value_normalization
  std::vector<double> targets{};                  ///< a batch's targets in the rewards' units

  std::span<float> obs_of(int k) { return {obs.data() + static_cast<std::size_t>(k) * d, d}; }
};

StepLearner::Loop Dqn::loop() const {
  return {"dqn",           def_.gamma,     def_.total_steps,
          def_.collection, def_.reference, def_.reward_scaling};
}

void Dqn::begin(RunContext& ctx) {
  optimizer_->measure_norm(ctx.training_log_every() > 0);
  Rng init_rng = ctx.rngs().stream("init");
  online_.net().initialize(init_rng);
  target_->copy_params_from(online_.net());
  const bool masked = ctx.env().forbids_masked_actions();
  const int A = online_.joint_actions(), B = def_.batch_size;
  const auto d = static_cast<std::size_t>(online_.input_size());
  const auto K = static_cast<std::size_t>(collector().size());
  run_.reset(new Run{ctx.rngs().stream("exploration"),
                     ctx.rngs().stream("replay"),
                     masked,
                     Replay(def_.replay, online_.input_size(), masked ? A : 0),
                     std::vector<std::uint8_t>(masked ? static_cast<std::size_t>(A) : 0),
                     d,
                     std::vector<int>(K),
                     std::vector<float>(K * d),
                     std::vector<float>(d),
                     TransitionBatch(online_.input_size(), B),
                     nn::Matrix<float>(1, B),
                     nn::Matrix<float>(A, B),
                     std::vector<double>(static_cast<std::size_t>(B)),
                     {},
                     TdTarget(def_.gamma, def_.double_dqn),
                     {},
                     {},
                     {},
                     {},
                     {},
                     {}});
  run_->value_norm = ValueNormalizer(def_.value_normalization);
  if (def_.n_step > 1) {
    run_->window =
        std::make_unique<NStepWindow<DqnFirst>>(def_.n_step, def_.gamma, collector().size());
  }
  if (pipelined()) acting_ = online_.replica();
}

void Dqn::refresh_acting() {
  acting_->net().copy_params_from(online_.net());
}

void Dqn::observe(int copy) {
  online_.encode(collector().copies().env(copy), run_->obs_of(copy));
}

// A round's actions are chosen in copy order from the one exploration stream (a greedy action
// draws nothing), the greedy ones in one forward.
void Dqn::choose(long long first, int counted, std::span<int> joints) {
  QNetwork& q = pipelined() ? *acting_ : online_;
  Run& r = *run_;
  const auto agents = static_cast<std::size_t>(collector().copies().agents());
  r.greedy_envs.clear();
  r.greedy_copies.clear();
  for (int k = 0; k < collector().size(); ++k) {
    const double eps = def_.epsilon.at(first + 1 + std::min(k, counted - 1));
    const Environment& env = collector().copies().env(k);
    if (r.explore.bernoulli(eps)) {
      r.actions[static_cast<std::size_t>(k)] = exploring_action(q, env, r.explore);
    } else {
      r.greedy_envs.push_back(&env);
      r.greedy_copies.push_back(k);
    }
  }
  r.greedy_actions.resize(r.greedy_envs.size());
  q.greedy_all(r.greedy_envs, r.greedy_actions);
  for (std::size_t g = 0; g < r.greedy_copies.size(); ++g) {
    r.actions[static_cast<std::size_t>(r.greedy_copies[g])] = r.greedy_actions[g];
  }
  for (int k = 0; k < collector().size(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    q.decode_action(r.actions[uk], joints.subspan(uk * agents, agents));
  }
}

void Dqn::store(int copy, std::span<const int>, std::span<const double> rewards,
                StepStatus status) {
  Run& r = *run_;
  double team = 0;
  for (double x : rewards) team += x;
  count_reward(copy, team, status);
  const Environment& env = collector().copies().env(copy);
  online_.encode(env, r.next_obs);
  // Truncation is not termination: the target still bootstraps from s'.
  if (r.masked) online_.joint_mask(env, r.next_mask);
  const int action = r.actions[static_cast<std::size_t>(copy)];
  if (!r.window) {
    r.replay.add(r.obs_of(copy), action, static_cast<float>(team), r.next_obs, status.terminated,
                 r.next_mask);
  } else {
    const auto obs = r.obs_of(copy);
    r.window->add(copy, {{obs.begin(), obs.end()}, action}, std::span<const double>(&team, 1),
                  status, [&](const NStepWindow<DqnFirst>::Pending& p, StepStatus end) {
                    r.replay.add(p.first.observation, p.first.action,
                                 static_cast<float>(p.rewards[0]), r.next_obs, end.terminated,
                                 r.next_mask, p.steps);
                  });
  }
  std::copy(r.next_obs.begin(), r.next_obs.end(), r.obs_of(copy).begin());
}

void Dqn::learn(long long step) {
  if (step >= def_.learning_starts && step % def_.train_frequency == 0 && run_->replay.size() > 0) {
    update(step);
  }
  def_.target.after_tick(step, online_.net(), *target_);
}

void Dqn::update(long long step) {
  Run& r = *run_;
  const int B = def_.batch_size;
  r.replay.sample(static_cast<std::size_t>(B), r.replay_rng, r.sample);
  r.batch.gather(r.replay, r.sample.indices);
  if (const auto scale = static_cast<float>(reward_scale()); scale != 1.0f) {
    for (float& reward : r.batch.rewards) reward *= scale;
  }
  // Double DQN: one forward of s and s' serves the loss and the target's argmax.
  const auto q_both = r.td_target.double_q() ? online_.net().forward(r.batch.states)
                                             : online_.net().forward(r.batch.observations());
  r.td_target.compute(q_both.rightCols(B), *target_, r.batch, r.y, &r.value_norm);
  const bool normalized = r.value_norm.enabled();
  if (normalized) {
    // PopArt: the statistics take the targets, both networks keep their values in the rewards'
    // units, and the loss is on the standardised targets.
    r.targets.assign(r.y.data(), r.y.data() + B);
    r.value_norm.update(r.targets, online_.net(), target_.get());
    for (Eigen::Index k = 0; k < B; ++k) {
      r.y(0, k) = static_cast<float>(r.value_norm.normalize(r.y(0, k)));
    }
  }
  for (int e = 0; e < def_.epochs; ++e) {
    online_.net().zero_grad();
    // The first pass reuses the forward of s, unless a rescaled output layer made it stale.
    const nn::ConstRef<float> q = e == 0 && !normalized
                                      ? nn::ConstRef<float>(q_both.leftCols(B))
                                      : online_.net().forward(r.batch.observations());
    if (e == 0) {
      for (Eigen::Index k = 0; k < B; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const double qa = q(r.batch.actions[uk], k);
        r.td[uk] = r.y(0, k) - qa;
        r.stats.add_sample(r.td[uk], qa);
      }
    }
    const double loss =
        nn::loss_and_gradient<float>(def_.loss, q, r.y, r.sample.weights, r.batch.actions, r.grad);
    // Before the step, so the parameters (and the priorities below) stay finite.
    require_finite(loss, "step", step, "the TD loss");
    r.stats.add_loss(loss / def_.epochs);
    online_.net().backward(r.grad);
    optimizer_->step(online_.net().params(), online_.net().grads());
    r.stats.add_grad_norm(optimizer_->last_norm());
  }
  online_.net().require_finite_params("step", step, "the Q-network");
  r.replay.update_priorities(r.sample.indices, r.td);
  r.stats.count_update();
  def_.target.after_update(online_.net(), *target_);
}

ReturnStats Dqn::evaluate(RunContext& ctx) {
  return evaluate_greedy(ctx, online_, run_->replicas, def_.gamma);
}

double Dqn::exact_value(ExactPolicyValue& exact, Environment& env) {
  return exact.greedy_value(online_, env);
}

std::vector<double> Dqn::curve_row(const StepEvaluation& e) {
  return q_curve_row(
      e, def_.epsilon.at(e.step),
      def_.replay.prioritized ? run_->replay.beta() : std::numeric_limits<double>::quiet_NaN(),
      run_->stats, def_.batch_size);
}

void Dqn::training_row(long long step, std::vector<double>& row) {
  q_training_row(run_->stats, def_.batch_size, optimizer_->learning_rate(), def_.epsilon.at(step),
                 row);
}

void Dqn::state(StateArchive& a) {
  Run& r = *run_;
  a.values(r.explore, r.replay_rng, r.stats);
  nn::state(a, online_.net(), optimizer_.get());
  nn::state(a, *target_);
  a.part(r.replay, online_.joint_actions());
  if (r.window) r.window->state(a);
  if (r.value_norm.enabled()) r.value_norm.state(a);
}

void Dqn::finish(RunContext& ctx) {
  nn::save_network(ctx.run_dir() / "model.bin", online_.net(), optimizer_.get());
  ctx.set_metric("network", online_.net().describe());
  ctx.set_metric("network_input", online_.net().input_shape().to_string());
  ctx.set_metric("parameters", static_cast<std::int64_t>(online_.net().num_params()));
  if (const TabularModel* m = ctx.env().tabular_model()) {
    ctx.set_metric("tabular_parameters",
                   static_cast<std::int64_t>(m->num_states()) * m->num_actions());
  }
}

std::string Dqn::describe() const {
  return "network " + online_.net().describe();
}

ReturnStats Dqn::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                const RngStreams& rngs, int episodes) {
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
}

GreedyPolicy Dqn::load_policy(const std::filesystem::path& run_dir, const RngStreams&) {
  return online_.load_greedy(run_dir);
}

namespace {

const Fields<DqnDef>& dqn_fields() {
  static const Fields<DqnDef> fields = [] {
    Fields<DqnDef> f;
    add_replay_step_keys(f, "transitions per minibatch");
    f.add("epochs", &DqnDef::epochs, "gradient passes over each sampled minibatch")
        .in_range(1, 1e4);
    add_target_keys(f, &DqnDef::target);
    f.add("double_dqn", &DqnDef::double_dqn, "double DQN targets");
    f.add("value_normalization", &DqnDef::value_normalization,
          "PopArt: the network learns its targets standardised by the running mean and sd of "
          "every target seen, its output layer (and the target network's) rescaled as those "
          "change so that its values stay (van Hasselt et al. 2016); the curve's loss, "
          "td_error_abs_mean and q_mean are then in standardised units");
    add_epsilon_keys(f, &DqnDef::epsilon);
    add_loss_keys(f, &DqnDef::loss);
    add_q_input_key(f, &DqnDef::input);
    add_collection_keys(f, &DqnDef::collection);
    add_pipeline_key(f, &DqnDef::collection);
    f.add("max_joint_actions", &DqnDef::max_joint_actions,
          "refuse environments whose joint action space prod_i |A_i| is larger (the network has "
          "one output per joint action)")
        .in_range(1, 1e9);
    add_sequence_keys(f, &DqnDef::sequence, &DqnDef::td_lambda,
                      {"td_lambda > 0: ", "(no gru: must stay 0) ",
                       "; above 0 dqn trains on chunks of episodes (sequence_length)"});
    f.check([](const DqnDef& d, const Params& p) {
      if (d.td_lambda > 0 && d.n_step > 1) {
        p.fail("td_lambda", "lambda-returns and n_step returns are two targets: set one");
      }
      if (d.td_lambda == 0 && d.sequence.length != 0) {
        p.fail("sequence_length", "applies to lambda-returns only (td_lambda > 0)");
      }
    });
    add_reference_keys(f, &DqnDef::reference);
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_dqn(DqnDef def, const Params& p, const AlgorithmContext& context) {
  const Environment& env = context.env;
  check_joint_actions(env, def.max_joint_actions, "dqn", p);
  if (def.input == QInput::OneHot && !env.tabular_model()) {
    p.fail("input", "one_hot needs an environment with a tabular model");
  }
  check_reference(def.reference, env, p);
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.network.refuse_recurrent("dqn");
  if (def.td_lambda > 0) return build_dqn_on_chunks(def, p, context);
  if (def.sequence.burn_in != 0) p.fail("burn_in", "applies to recurrent networks only (drqn)");
  def.network.batch = 2 * def.batch_size;  // s and s' of a minibatch in one pass
  def.optimizer = nn::optimizer_section(context.sections);
  fit_learning_rate_decay(def.optimizer, def.training_steps() * def.epochs, context.sections);
  def.replay = replay_section(context.sections, def.batch_size, p);
  auto dqn = std::make_unique<Dqn>(env, def);  // the network's memory is checked as it is built
  const bool masked = env.forbids_masked_actions();
  require_replay_memory(
      Replay::bytes(def.replay, dqn->input_size(), masked ? dqn->joint_actions() : 0),
      context.sections);
  return dqn;
}

[[maybe_unused]] const bool registered =
    AlgorithmRegistry::global().add(AlgorithmRegistry::component(
        "dqn", "deep Q-learning with target network and uniform or prioritized replay",
        dqn_fields(), &build_dqn));

}  // namespace
}  // namespace marl::rl
