#include "rl/drqn.hpp"

#include <algorithm>
#include <limits>

#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/serialization.hpp"
#include "rl/dqn.hpp"
#include "rl/exact_policy_value.hpp"

namespace marl::rl {

Drqn::Drqn(const Environment& env, DrqnDef def)
    : def_(std::move(def)), online_(env, def_.network, def_.input) {
  // A feed-forward network's greedy policy is a function of the state, so it has an exact
  // value; a recurrent one's depends on the history.
  def_.reference =
      def_.reference.resolve(!def_.network.recurrent() && ExactPolicyValue::available(env));
  target_ = std::make_unique<nn::Network<float>>(def_.network.forward_only(def_.network.batch),
                                                 online_.input_shape(), online_.joint_actions());
  optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net().num_params());
}

Drqn::~Drqn() = default;

namespace {

// The greedy policy of a recurrent Q-network on one evaluation thread: its own state, zero at
// each episode's start.
class RecurrentGreedy {
 public:
  explicit RecurrentGreedy(QNetwork& q)
      : q_(&q), state_(nn::Matrix<float>::Zero(q.net().state_size(), 1)), x_(q.input_size(), 1) {}
  void start() { state_.setZero(); }
  void act(const Environment& env, std::span<int> action) {
    q_->encode(env, {x_.data(), static_cast<std::size_t>(x_.rows())});
    const auto q = q_->net().forward_sequences(x_, 1, state_.data());
    state_ = q_->net().final_state();
    q_->decode_action(q_->best_of(q, 0, env), action);
  }

 private:
  QNetwork* q_;
  nn::Matrix<float> state_, x_;
};

ReturnStats evaluate_recurrent(std::span<QNetwork* const> qs, std::span<Environment* const> envs,
                               int episodes, double gamma, Rng& rng) {
  std::vector<std::unique_ptr<RecurrentGreedy>> policies;
  std::vector<EvaluationWorker> workers;
  for (std::size_t w = 0; w < envs.size(); ++w) {
    RecurrentGreedy* p = policies.emplace_back(std::make_unique<RecurrentGreedy>(*qs[w])).get();
    workers.push_back({envs[w], [p](const Environment& e, std::span<int> a) { p->act(e, a); },
                       [p] { p->start(); }});
  }
  return evaluate_policy(workers, episodes, gamma, rng);
}

}  // namespace

struct Drqn::Run {
  Rng explore, replay_rng;
  bool masked;
  SequenceReplay replay;
  std::size_t d;
  int A;
  nn::Matrix<float> obs;     ///< each copy's current input (a column each)
  nn::Matrix<float> hidden;  ///< each copy's recurrent state
  std::vector<float> next_obs;
  std::vector<std::uint8_t> next_mask;
  std::vector<int> actions;  ///< each copy's joint action of the round
  SequenceBatch batch;
  nn::Matrix<float> online_start, target_start;  ///< the states after the burn-in
  nn::Matrix<float> target_q, y, grad;
  std::vector<float> weights;
  SequenceTargets targets;
  UpdateStats stats;
  std::vector<std::unique_ptr<QNetwork>> replicas;  ///< the other threads of an evaluation
};

StepLearner::Loop Drqn::loop() const {
  return {def_.name,       def_.gamma,     def_.total_steps,
          def_.collection, def_.reference, def_.reward_scaling};
}

void Drqn::begin(RunContext& ctx) {
  optimizer_->measure_norm(ctx.training_log_every() > 0);
  Rng init_rng = ctx.rngs().stream("init");
  online_.net().initialize(init_rng);
  target_->copy_params_from(online_.net());
  const bool masked = ctx.env().forbids_masked_actions();
  const int A = online_.joint_actions();
  const int K = collector().size();
  run_.reset(new Run{ctx.rngs().stream("exploration"),
                     ctx.rngs().stream("replay"),
                     masked,
                     SequenceReplay(def_.replay.capacity, K, online_.input_size(), masked ? A : 0),
                     static_cast<std::size_t>(online_.input_size()),
                     A,
                     nn::Matrix<float>::Zero(online_.input_size(), K),
                     nn::Matrix<float>::Zero(online_.net().state_size(), K),
                     std::vector<float>(static_cast<std::size_t>(online_.input_size())),
                     std::vector<std::uint8_t>(masked ? static_cast<std::size_t>(A) : 0),
                     std::vector<int>(static_cast<std::size_t>(K)),
                     {},
                     {},
                     {},
                     {},
                     {},
                     {},
                     {},
                     SequenceTargets(def_.gamma),
                     {},
                     {}});
}

void Drqn::observe(int copy) {
  online_.encode(collector().copies().env(copy), {run_->obs.col(copy).data(), run_->d});
}

// Every copy's network steps in one forward, exploring or not, so its state follows the
// episode; then the copies draw from the exploration stream in copy order, as dqn's do.
void Drqn::choose(long long first, int counted, std::span<int> joints) {
  Run& r = *run_;
  const int K = collector().size();
  const auto q = online_.net().forward_sequences(r.obs, K, r.hidden.data());
  r.hidden = online_.net().final_state();
  const auto agents = static_cast<std::size_t>(collector().copies().agents());
  for (int k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const double eps = def_.epsilon.at(first + 1 + std::min(k, counted - 1));
    const Environment& env = collector().copies().env(k);
    r.actions[uk] = r.explore.bernoulli(eps) ? exploring_action(online_, env, r.explore)
                                             : online_.best_of(q, k, env);
    online_.decode_action(r.actions[uk], joints.subspan(uk * agents, agents));
  }
}

void Drqn::store(int copy, std::span<const int>, std::span<const double> rewards,
                 StepStatus status) {
  Run& r = *run_;
  double team = 0;
  for (double x : rewards) team += x;
  count_reward(copy, team, status);
  const Environment& env = collector().copies().env(copy);
  online_.encode(env, r.next_obs);
  if (r.masked) online_.joint_mask(env, r.next_mask);
  const bool ended = status.terminated || status.truncated;
  const float reward = static_cast<float>(team);
  r.replay.add(copy, {r.obs.col(copy).data(), r.d}, {&r.actions[static_cast<std::size_t>(copy)], 1},
               {&reward, 1}, r.next_obs, status.terminated, ended, r.next_mask);
  std::copy(r.next_obs.begin(), r.next_obs.end(), r.obs.col(copy).data());
  if (ended) r.hidden.col(copy).setZero();  // the copy's next step starts an episode
}

void Drqn::learn(long long step) {
  if (step >= def_.learning_starts && step % def_.train_frequency == 0 && run_->replay.size() > 0) {
    update(step);
  }
  def_.target.after_tick(step, online_.net(), *target_);
}

void Drqn::update(long long step) {
  Run& r = *run_;
  SequenceBatch& b = r.batch;
  const int B = def_.batch_size, L = def_.sequence.length;
  r.replay.sample(B, def_.sequence, r.replay_rng, b);
  if (const auto scale = static_cast<float>(reward_scale()); scale != 1.0f) {
    for (float& reward : b.rewards) reward *= scale;
  }
  nn::Network<float>& online = online_.net();
  // The burn-in only rebuilds each sequence's state: a forward of each network, no gradient.
  const float* online_start = nullptr;
  const float* target_start = nullptr;
  if (def_.sequence.burn_in > 0) {
    online.forward_sequences(b.burn, B, nullptr, b.burn_resets);
    r.online_start = online.final_state();
    target_->forward_sequences(b.burn, B, nullptr, b.burn_resets);
    r.target_start = target_->final_state();
    online_start = r.online_start.data();
    target_start = r.target_start.data();
  }
  r.target_q = target_->forward_sequences(b.inputs, B, target_start, b.input_resets);
  const auto q = online.forward_sequences(b.inputs, B, online_start, b.input_resets);

  const auto steps = static_cast<std::size_t>(L * B);
  const SequenceTargets::Sums sums = r.targets.compute(
      b, q, r.target_q, def_.n_step, def_.double_dqn, r.y, r.weights, def_.td_lambda);
  r.grad.setZero(r.A, static_cast<Eigen::Index>(steps) + B);
  online.zero_grad();
  const double loss = nn::loss_and_gradient<float>(
      def_.loss, q.leftCols(static_cast<Eigen::Index>(steps)), r.y, r.weights,
      {b.actions.data(), steps}, r.grad.leftCols(static_cast<Eigen::Index>(steps)));
  require_finite(loss, "step", step, "the TD loss");
  online.backward(r.grad);
  optimizer_->step(online.params(), online.grads());
  online.require_finite_params("step", step, "the Q-network");
  r.stats.add_grad_norm(optimizer_->last_norm());
  r.stats.add_loss(loss);
  r.stats.add_sample(sums.abs_td / sums.valid, sums.q / sums.valid);
  r.stats.count_update();
  def_.target.after_update(online, *target_);
}

ReturnStats Drqn::evaluate(RunContext& ctx) {
  const std::vector<Environment*> envs = ctx.evaluation_envs(ctx.evaluation_env());
  Run& r = *run_;
  std::vector<QNetwork*> qs{&online_};
  for (std::size_t w = 1; w < envs.size(); ++w) {
    if (r.replicas.size() < w) {
      r.replicas.push_back(online_.replica());
    } else {
      r.replicas[w - 1]->net().copy_params_from(online_.net());
    }
    qs.push_back(r.replicas[w - 1].get());
  }
  Rng rng = ctx.rngs().stream("evaluation");
  return evaluate_recurrent(qs, envs, ctx.evaluation().episodes, def_.gamma, rng);
}

double Drqn::exact_value(ExactPolicyValue& exact, Environment& env) {
  if (def_.network.recurrent()) return std::numeric_limits<double>::quiet_NaN();
  return exact.greedy_value(online_, env);
}

std::vector<double> Drqn::curve_row(const StepEvaluation& e) {
  return q_curve_row(e, def_.epsilon.at(e.step), std::numeric_limits<double>::quiet_NaN(),
                     run_->stats, 1);
}

void Drqn::training_row(long long step, std::vector<double>& row) {
  // A chunk's statistics are already means per valid step: a batch of one.
  q_training_row(run_->stats, 1, optimizer_->learning_rate(), def_.epsilon.at(step), row);
}

void Drqn::state(StateArchive& a) {
  Run& r = *run_;
  a.values(r.explore, r.replay_rng, r.stats);
  nn::state(a, online_.net(), optimizer_.get());
  nn::state(a, *target_);
  a.part(r.replay, online_.joint_actions());
  a.array(std::span<float>(r.hidden.data(), static_cast<std::size_t>(r.hidden.size())));
}

void Drqn::finish(RunContext& ctx) {
  nn::save_network(ctx.run_dir() / "model.bin", online_.net(), optimizer_.get());
  ctx.set_metric("network", online_.net().describe());
  ctx.set_metric("network_input", online_.net().input_shape().to_string());
  ctx.set_metric("parameters", static_cast<std::int64_t>(online_.net().num_params()));
}

std::string Drqn::describe() const {
  return "network " + online_.net().describe();
}

ReturnStats Drqn::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                 const RngStreams& rngs, int episodes) {
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
}

GreedyPolicy Drqn::load_policy(const std::filesystem::path& run_dir, const RngStreams&) {
  nn::load_network(run_dir / "model.bin", online_.net());
  auto greedy = std::make_shared<RecurrentGreedy>(online_);
  return {[greedy](const Environment& e, std::span<int> a) { greedy->act(e, a); },
          [greedy] { greedy->start(); }, def_.input == QInput::State, def_.input == QInput::OneHot};
}

namespace {

const Fields<DrqnDef>& drqn_fields() {
  static const Fields<DrqnDef> fields = [] {
    Fields<DrqnDef> f;
    add_replay_step_keys(f, "sequences per minibatch");
    add_target_keys(f, &DrqnDef::target);
    f.add("double_dqn", &DrqnDef::double_dqn, "double DQN targets");
    add_epsilon_keys(f, &DrqnDef::epsilon);
    add_loss_keys(f, &DrqnDef::loss);
    add_q_input_key(f, &DrqnDef::input);
    add_sequence_keys(f, &DrqnDef::sequence, &DrqnDef::td_lambda);
    f.check([](const DrqnDef& d, const Params& p) {
      if (d.td_lambda > 0 && d.n_step > 1) {
        p.fail("td_lambda", "lambda-returns and n_step returns are two targets: set one");
      }
    });
    add_collection_keys(f, &DrqnDef::collection);
    f.add("max_joint_actions", &DrqnDef::max_joint_actions,
          "refuse environments whose joint action space prod_i |A_i| is larger (the network has "
          "one output per joint action)")
        .in_range(1, 1e9);
    add_reference_keys(f, &DrqnDef::reference);
    return f;
  }();
  return fields;
}

// The learner on chunks of episodes, with a gru (drqn) or without (dqn's td_lambda).
std::unique_ptr<Algorithm> build_chunks(DrqnDef def, const Params& p,
                                        const AlgorithmContext& context) {
  const Environment& env = context.env;
  if (def.sequence.length == 0) {
    if (env.step_limit() == 0) {
      p.fail("sequence_length",
             "0 trains whole episodes, and this environment's have no step limit: give a length");
    }
    def.sequence.length = env.step_limit();
  }
  def.network.batch = 2 * def.batch_size;  // s and s' of a minibatch of chunks, step by step
  def.optimizer = nn::optimizer_section(context.sections);
  fit_learning_rate_decay(def.optimizer, def.training_steps(), context.sections);
  def.replay = replay_section(context.sections, def.batch_size, p);
  if (def.replay.prioritized) {
    throw InputError(context.sections.where("replay"), "replay.prioritized",
                     def.name == "drqn" ? "drqn samples its sequences uniformly"
                                        : "dqn with td_lambda samples its chunks uniformly");
  }
  if (def.replay.capacity < static_cast<std::size_t>(def.collection.copies)) {
    p.fail("envs", "replay.capacity must hold at least one step of each environment copy");
  }
  auto drqn = std::make_unique<Drqn>(env, def);
  const bool masked = env.forbids_masked_actions();
  require_replay_memory(SequenceReplay::bytes(def.replay.capacity, drqn->input_size(),
                                              masked ? drqn->joint_actions() : 0),
                        context.sections);
  return drqn;
}

std::unique_ptr<Algorithm> build_drqn(DrqnDef def, const Params& p,
                                      const AlgorithmContext& context) {
  check_joint_actions(context.env, def.max_joint_actions, "drqn", p);
  if (def.input == QInput::OneHot && !context.env.tabular_model()) {
    p.fail("input", "one_hot needs an environment with a tabular model");
  }
  if (def.reference.kind == ReferenceDef::Kind::Optimum) {
    p.fail("reference",
           "a recurrent policy acts on the history, not the state, so it has no exact value "
           "to judge against the optimum; use reference: value");
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  if (!def.network.recurrent()) {
    throw InputError(def.network.where, "network.layers",
                     "drqn's network needs a gru layer (without one it is dqn on chunks: use "
                     "dqn with td_lambda)");
  }
  return build_chunks(std::move(def), p, context);
}

}  // namespace

std::unique_ptr<Algorithm> build_dqn_on_chunks(const DqnDef& dqn, const Params& p,
                                               const AlgorithmContext& context) {
  // dqn's own checks (joint actions, one_hot, the reference, no gru) are done; these are what
  // chunks do not have.
  if (dqn.epochs != 1) p.fail("epochs", "lambda-returns (td_lambda > 0) train each chunk once");
  if (dqn.value_normalization) {
    p.fail("value_normalization", "is for dqn on single transitions, not with td_lambda > 0");
  }
  if (dqn.sequence.burn_in != 0) {
    p.fail("burn_in", "a feed-forward network has no recurrent state for a burn-in to rebuild");
  }
  DrqnDef def;
  static_cast<ReplayStepKeys&>(def) = dqn;
  def.target = dqn.target;
  def.double_dqn = dqn.double_dqn;
  def.epsilon = dqn.epsilon;
  def.loss = dqn.loss;
  def.input = dqn.input;
  def.max_joint_actions = dqn.max_joint_actions;
  def.sequence = dqn.sequence;
  def.td_lambda = dqn.td_lambda;
  def.collection = dqn.collection;
  def.reference = dqn.reference;
  def.network = dqn.network;
  def.name = "dqn";
  return build_chunks(std::move(def), p, context);
}

namespace {

[[maybe_unused]] const bool registered =
    AlgorithmRegistry::global().add(AlgorithmRegistry::component(
        "drqn",
        "deep recurrent Q-learning: a gru network trained on replayed chunks of episodes, its "
        "state carried through each episode",
        drqn_fields(), &build_drqn));

}  // namespace
}  // namespace marl::rl
