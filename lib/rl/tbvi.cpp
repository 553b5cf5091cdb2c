#include "rl/tbvi.hpp"

#include "rl/exact_policy_value.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/memory.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "core/text.hpp"
#include "nn/loss.hpp"
#include "nn/serialization.hpp"
#include "rl/learner_parts.hpp"
#include "rl/planner_curve.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {

Tbvi::Tbvi(const TabularModel& model, TbviDef def, bool masked)
    : model_(model), def_(def), masked_(masked), actions_(model.num_actions()) {
  if (def_.representation == TbviDef::Representation::Linear) {
    features_ = std::make_unique<StateFeatures>(model, def_.features);
    const auto F = static_cast<std::size_t>(features_->size());
    theta_.assign(static_cast<std::size_t>(actions_) * F, 0.0);
    if (def_.q_init != 0.0) {
      // Through the bias feature (index 0) when there is one, else through one-hot states.
      if (def_.features.bias && def_.features.kind != FeatureDef::Kind::State) {
        for (int a = 0; a < actions_; ++a) theta_[static_cast<std::size_t>(a) * F] = def_.q_init;
      } else if (def_.features.kind == FeatureDef::Kind::State) {
        std::fill(theta_.begin(), theta_.end(), def_.q_init);
      } else {
        throw std::invalid_argument("q_init needs the bias feature or features: state");
      }
    }
  } else if (def_.representation == TbviDef::Representation::Network) {
    const int S = model.num_states();
    std::vector<std::vector<std::int64_t>> coordinates;
    for (int s = 0; s < S; ++s) coordinates.push_back(model.state_coordinates(s));
    const auto d = static_cast<Eigen::Index>(coordinates.at(0).size());
    inputs_.resize(d, S);
    for (Eigen::Index k = 0; k < d; ++k) {
      std::int64_t lo = coordinates[0][static_cast<std::size_t>(k)], hi = lo;
      for (const auto& c : coordinates) {
        lo = std::min(lo, c[static_cast<std::size_t>(k)]);
        hi = std::max(hi, c[static_cast<std::size_t>(k)]);
      }
      for (int s = 0; s < S; ++s) {
        const auto x = coordinates[static_cast<std::size_t>(s)][static_cast<std::size_t>(k)];
        inputs_(k, s) = hi > lo ? static_cast<float>(x - lo) / static_cast<float>(hi - lo) : 0.0f;
      }
    }
    net_ = std::make_unique<nn::Network<float>>(def_.network, nn::Shape{static_cast<int>(d), 1, 1},
                                                actions_);
    optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, net_->num_params());
  } else {
    theta_.assign(static_cast<std::size_t>(model.num_states()) * actions_, def_.q_init);
  }
}

void Tbvi::max_q_many(std::span<const int> states, std::span<double> out) const {
  if (!net_) {
    for (std::size_t i = 0; i < states.size(); ++i) out[i] = max_q(states[i]);
    return;
  }
  batch_.resize(inputs_.rows(), static_cast<Eigen::Index>(states.size()));
  for (std::size_t i = 0; i < states.size(); ++i) {
    batch_.col(static_cast<Eigen::Index>(i)) = inputs_.col(states[i]);
  }
  const auto q = net_->forward(batch_);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (model_.is_terminal(states[i])) {
      out[i] = 0.0;
    } else if (masked_) {
      out[i] = q(greedy(states[i]), static_cast<Eigen::Index>(i));
    } else {
      out[i] = q.col(static_cast<Eigen::Index>(i)).maxCoeff();
    }
  }
}

void Tbvi::fit_network(std::span<const int> states, std::span<const int> actions,
                       std::span<const double> targets) {
  const auto n = static_cast<Eigen::Index>(states.size());
  nn::Matrix<float> x(inputs_.rows(), n), y(1, n), grad(actions_, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x.col(i) = inputs_.col(states[static_cast<std::size_t>(i)]);
    y(0, i) = static_cast<float>(targets[static_cast<std::size_t>(i)]);
  }
  for (int e = 0; e < def_.epochs; ++e) {
    net_->zero_grad();
    nn::loss_and_gradient<float>({}, net_->forward(x), y, {}, actions, grad);
    net_->backward(grad);
    optimizer_->step(net_->params(), net_->grads());
  }
}

double Tbvi::q(int state, int action) const {
  if (net_) return net_->forward(inputs_.col(state))(action, 0);
  if (!features_) {
    return theta_[static_cast<std::size_t>(state) * actions_ + static_cast<std::size_t>(action)];
  }
  const std::size_t base = static_cast<std::size_t>(action) * features_->size();
  double value = 0;
  for (const auto& [index, x] : features_->of(state)) value += theta_[base + index] * x;
  return value;
}

int Tbvi::greedy(int state) const {
  return greedy_on(net_.get(), state);
}

int Tbvi::greedy_on(nn::Network<float>* net, int state) const {
  if (masked_) {
    int best = -1;
    double best_q = 0;
    nn::Matrix<float> qs;
    if (net) qs = net->forward(inputs_.col(state));
    for (int a = 0; a < actions_; ++a) {
      if (!model_.action_valid(state, a)) continue;
      const double v = net ? static_cast<double>(qs(a, 0)) : q(state, a);
      if (best < 0 || v > best_q) {
        best_q = v;
        best = a;
      }
    }
    return std::max(best, 0);  // a terminal state may have no valid action
  }
  if (net) {
    const auto q = net->forward(inputs_.col(state));
    Eigen::Index best = 0;
    q.col(0).maxCoeff(&best);
    return static_cast<int>(best);
  }
  int best = 0;
  double best_q = q(state, 0);
  for (int a = 1; a < actions_; ++a) {
    const double v = q(state, a);
    if (v > best_q) {
      best_q = v;
      best = a;
    }
  }
  return best;
}

double Tbvi::max_q(int state) const {
  if (model_.is_terminal(state)) return 0.0;
  return q(state, greedy(state));
}

void Tbvi::update(int state, int action, double step) {
  if (!features_) {
    theta_[static_cast<std::size_t>(state) * actions_ + static_cast<std::size_t>(action)] += step;
    return;
  }
  const std::size_t base = static_cast<std::size_t>(action) * features_->size();
  for (const auto& [index, x] : features_->of(state)) theta_[base + index] += step * x;
}

std::vector<EvaluationWorker> Tbvi::evaluation_workers(
    RunContext& ctx, std::vector<std::unique_ptr<nn::Network<float>>>& replicas) const {
  std::vector<EvaluationWorker> workers;
  for (Environment* env : ctx.evaluation_envs(ctx.env())) {
    nn::Network<float>* net = net_.get();
    if (net_ && !workers.empty()) {
      const std::size_t k = workers.size() - 1;
      if (replicas.size() <= k) {
        replicas.push_back(std::make_unique<nn::Network<float>>(
            def_.network, nn::Shape{static_cast<int>(inputs_.rows()), 1, 1}, actions_));
      }
      replicas[k]->copy_params_from(*net_);
      net = replicas[k].get();
    }
    workers.push_back({env, [this, net](const Environment& e, std::span<int> action) {
                         model_.joint_action(greedy_on(net, e.tabular_state()), action);
                       }});
  }
  return workers;
}

int Tbvi::explore(int s, Rng& explore_rng) {
  if (!explore_rng.bernoulli(def_.epsilon)) return greedy(s);
  if (!masked_) return static_cast<int>(explore_rng.below(static_cast<std::uint64_t>(actions_)));
  valid_.clear();
  for (int b = 0; b < actions_; ++b) {
    if (model_.action_valid(s, b)) valid_.push_back(b);
  }
  return valid_[explore_rng.below(valid_.size())];
}

double Tbvi::backup_target(int s, int a, Rng& model_rng, long long& model_calls) {
  model_.transitions(s, a, out_);
  // The next states whose values the target needs, with their weights.
  next_states_.clear();
  weights_.clear();
  if (def_.samples == 0) {
    // The expectation itself (the limit of many samples), from the transitions just read.
    for (const auto& t : out_) {
      next_states_.push_back(t.next_state);
      weights_.push_back(t.probability);
    }
    model_calls += static_cast<long long>(out_.size());
  } else {
    probabilities_.resize(out_.size());
    for (std::size_t i = 0; i < out_.size(); ++i) probabilities_[i] = out_[i].probability;
    sampled_.assign(out_.size(), 0);
    for (int j = 0; j < def_.samples; ++j) {
      ++sampled_[out_.size() == 1
                     ? 0
                     : static_cast<std::size_t>(model_rng.categorical(probabilities_))];
    }
    for (std::size_t i = 0; i < out_.size(); ++i) {
      if (sampled_[i] == 0) continue;
      next_states_.push_back(out_[i].next_state);
      weights_.push_back(static_cast<double>(sampled_[i]) / def_.samples);
    }
    model_calls += def_.samples;
  }
  next_values_.resize(next_states_.size());
  max_q_many(next_states_, next_values_);
  double target = 0;
  for (std::size_t i = 0, k = 0; i < out_.size() && k < next_states_.size(); ++i) {
    if (out_[i].next_state != next_states_[k]) continue;
    target += weights_[k] * (out_[i].reward + def_.gamma * next_values_[k]);
    ++k;
  }
  return target;
}

void Tbvi::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng env_rng = ctx.rngs().stream("environment");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng model_rng = ctx.rngs().stream("planning");
  const auto agents = static_cast<std::size_t>(env.num_agents());
  std::vector<int> joint(agents);
  std::vector<double> rewards(agents);
  std::vector<double> targets;
  std::vector<int> visited_states, visited_actions;
  const auto initial = model_.initial_distribution();
  if (net_) {
    Rng init_rng = ctx.rngs().stream("init");
    net_->initialize(init_rng);
  }
  // The network's copies for the other threads of an evaluation (the table and the linear
  // weights are only read, so those threads share them).
  std::vector<std::unique_ptr<nn::Network<float>>> replicas;

  const PlannerCurve curve{"trajectory", "max_delta", "the largest |delta| of the trajectory"};
  ctx.begin_curve(curve.columns());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Progress at;
  at.max_delta = nan;
  // Trajectories start with a reset, so a checkpoint between two holds no environment state.
  const auto state_of_run = [&](StateArchive& a) {
    a.counter(at.trajectory, 1, def_.max_trajectories - 1, "trajectory");
    a.counter(at.quiet_trajectories, 0, at.trajectory, "quiet trajectory count");
    a.counter(at.backups, 0LL, std::numeric_limits<long long>::max(), "backup count");
    a.counter(at.model_calls, 0LL, std::numeric_limits<long long>::max(), "model calls");
    a.values(at.max_delta, at.q_start, env_rng, explore_rng, model_rng);
    a.part(at.last_eval);
    if (net_) {
      nn::state(a, *net_, optimizer_.get());
    } else {
      a.array(std::span<double>(theta_));
    }
    a.finish("tbvi");
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    StateArchive a(r);
    state_of_run(a);
  }
  while (at.trajectory < def_.max_trajectories && !at.converged) {
    ++at.trajectory;
    at.max_delta = 0;
    env.reset(env_rng);
    StepStatus status;
    do {
      const int s = env.tabular_state();
      const int a = explore(s, explore_rng);
      const double target = backup_target(s, a, model_rng, at.model_calls);
      const double delta = target - q(s, a);
      if (net_) {
        visited_states.push_back(s);
        visited_actions.push_back(a);
        targets.push_back(target);
      } else {
        update(s, a, def_.alpha * delta);
      }
      ++at.backups;
      // NaN-propagating: a diverged value must never read as a quiet trajectory.
      if (!(std::fabs(delta) <= at.max_delta)) at.max_delta = std::fabs(delta);
      model_.joint_action(a, joint);
      status = env.step(joint, rewards, env_rng);
      ++at.model_calls;
    } while (!status.terminated && !status.truncated);
    if (net_) {
      fit_network(visited_states, visited_actions, targets);
      visited_states.clear();
      visited_actions.clear();
      targets.clear();
    }
    at.quiet_trajectories = at.max_delta < def_.threshold ? at.quiet_trajectories + 1 : 0;
    at.converged = at.quiet_trajectories >= def_.consecutive;

    at.q_start = 0;
    for (const auto& [s, p] : initial) at.q_start += p * max_q(s);
    ReturnStats eval{0, nan, nan, nan, nan, {}};
    const bool diverged = !std::isfinite(at.max_delta) || !std::isfinite(at.q_start);
    const bool last = at.converged || diverged || at.trajectory == def_.max_trajectories;
    if (at.trajectory % ctx.evaluation().every == 0 || last) {
      Rng rng = ctx.rngs().stream("evaluation");
      std::vector<EvaluationWorker> workers = evaluation_workers(ctx, replicas);
      eval = evaluate_policy(workers, ctx.evaluation().episodes, def_.gamma, rng);
      at.last_eval = eval;
    }
    curve.log(ctx, at.trajectory, static_cast<double>(at.backups),
              static_cast<double>(at.model_calls), at.max_delta, at.q_start, eval,
              at.converged ? at.trajectory : def_.max_trajectories, at.last_eval.return_mean);
    if (!at.converged && at.trajectory < def_.max_trajectories &&
        ctx.checkpoint_due(at.trajectory)) {
      ctx.save_checkpoint(at.trajectory, [&](StateWriter& w) {
        StateArchive a(w);
        state_of_run(a);
      });
    }
  }
  finish(ctx, at);
}

void Tbvi::finish(RunContext& ctx, const Progress& at) const {
  const int S = model_.num_states();
  std::vector<int> policy(static_cast<std::size_t>(S), -1);
  std::vector<double> values(static_cast<std::size_t>(S), 0.0);
  for (int s = 0; s < S; ++s) {
    if (!model_.is_terminal(s)) policy[static_cast<std::size_t>(s)] = greedy(s);
    values[static_cast<std::size_t>(s)] = max_q(s);
  }
  std::string picture;
  if (S <= kMaxListedStates) {
    picture = write_tabular_results(ctx, model_, policy, values);
  } else {
    const std::string whole = model_.render_policy(policy, values);
    ctx.write_artifact("policy.txt", whole);
    picture = console_picture(whole);
  }
  // The exact value of the greedy policy against the optimum, where the model allows.
  if (const auto exact = ExactPolicyValue::create(ctx.env(), def_.gamma)) {
    ctx.set_metric("policy_value", exact->value(policy));
    ctx.set_metric("optimal_value", exact->optimal_value());
  }

  ctx.set_metric("converged", at.converged);
  ctx.set_metric("trajectories", static_cast<std::int64_t>(at.trajectory));
  ctx.set_metric("backups", static_cast<std::int64_t>(at.backups));
  ctx.set_metric("model_calls", static_cast<std::int64_t>(at.model_calls));
  ctx.set_metric("max_delta", at.max_delta);
  ctx.set_metric("q_start", at.q_start);
  set_evaluation_metrics(ctx, at.last_eval);
  if (net_) {
    ctx.set_metric("network", net_->describe());
    ctx.set_metric("network_input", net_->input_shape().to_string());
    ctx.set_metric("parameters", static_cast<std::int64_t>(net_->num_params()));
    nn::save_network(ctx.run_dir() / "model.bin", *net_, optimizer_.get());
  } else {
    ctx.set_metric("parameters", static_cast<std::int64_t>(theta_.size()));
  }

  std::ostringstream report;
  report << "tbvi: " << (at.converged ? "converged" : "NOT converged") << " after " << at.trajectory
         << " trajectories (" << at.backups << " backups, " << at.model_calls
         << " model calls; last max |delta| " << at.max_delta << ")\nvalue of the start state "
         << at.q_start << "; greedy policy return " << at.last_eval.return_mean << " +- "
         << at.last_eval.return_std << " (std) over " << at.last_eval.episodes << " episodes\n"
         << picture;
  ctx.print(report.str());
}

namespace {

const Fields<TbviDef>& tbvi_fields() {
  static const Fields<TbviDef> fields = [] {
    using Representation = TbviDef::Representation;
    using Kind = FeatureDef::Kind;
    Fields<TbviDef> f;
    f.add("gamma", &TbviDef::gamma, "discount factor").in_range(0, 1);
    f.add("epsilon", &TbviDef::epsilon, "probability of a random action in the trajectories")
        .in_range(0, 1);
    f.add("alpha", &TbviDef::alpha, "step size; 1 is exact for the tabular representation")
        .greater_than(0);
    f.add("samples", &TbviDef::samples,
          "L1: next states sampled from the model per visited (s, a); 0 takes the exact "
          "expectation over the model instead (the limit of many samples)")
        .in_range(0, 1e7);
    f.add("threshold", &TbviDef::threshold,
          "a trajectory is quiet when its max |delta| is below this")
        .greater_than(0);
    f.add("consecutive", &TbviDef::consecutive,
          "stop after this many quiet trajectories in a row (RLPy uses 5, which can stop on a "
          "path before the states around it are right)")
        .in_range(1, 1e6);
    f.add("max_trajectories", &TbviDef::max_trajectories,
          "trajectory budget; reaching it is not converged")
        .in_range(1, 1e9);
    f.choice("representation", &TbviDef::representation,
             {{"tabular", Representation::Tabular},
              {"linear", Representation::Linear},
              {"network", Representation::Network}},
             "Q as a table, linear in state features (one weight block per action), or a network "
             "(the network: and optimizer: sections) on the state coordinates");
    f.add("epochs", &TbviDef::epochs, "network: gradient steps on each trajectory's targets")
        .in_range(1, 1e6);
    f.choice("features", nested(&TbviDef::features, &FeatureDef::kind),
             {{"state", Kind::State},
              {"variables", Kind::Variables},
              {"tiles", Kind::Tiles},
              {"rbf", Kind::Rbf}},
             "linear: one-hot of the state, one-hot per state variable, tile coding or RBFs");
    f.add("tilings", nested(&TbviDef::features, &FeatureDef::tilings),
          "tiles: number of offset tilings")
        .in_range(1, 64);
    f.add("tile_width", nested(&TbviDef::features, &FeatureDef::tile_width),
          "tiles: tile size in cells")
        .greater_than(0);
    f.add("rbf_per_variable", nested(&TbviDef::features, &FeatureDef::rbf_per_variable),
          "rbf: centres along each state variable")
        .in_range(1, 100);
    f.add("bias", nested(&TbviDef::features, &FeatureDef::bias), "linear: add a constant feature");
    f.add("q_init", &TbviDef::q_init,
          "initial Q; optimistic values (at least the best return, as 1 is for the shipped "
          "domains) make the trajectories explore, while 0 can settle on a poor path");
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_tbvi(TbviDef def, const Params& p,
                                      const AlgorithmContext& context) {
  const Environment& env = context.env;
  const TabularModel* model = env.tabular_model();
  if (!model) {
    throw InputError(p.section_where(), p.section() + ".type",
                     "tbvi samples from an explicit model, which this environment does not have");
  }
  if (def.representation == TbviDef::Representation::Network) {
    def.network = context.sections.get<nn::NetworkDef>("network");
    def.network.refuse_recurrent("tbvi");
    def.optimizer = nn::optimizer_section(context.sections);
    refuse_learning_rate_fraction(def.optimizer, "tbvi", context.sections);
  }
  const double S = model->num_states();
  const auto* representation = p.find("representation");
  const SourceLocation& where = representation ? representation->where : p.section_where();
  const std::string key = p.section() + ".representation";
  if (def.representation == TbviDef::Representation::Tabular) {
    MemoryBudget::current().require(
        S * model->num_actions() * sizeof(double),
        "tbvi's table of " + std::to_string(model->num_states()) + " x " +
            std::to_string(model->num_actions()) + " Q-values",
        where, key, "use representation: linear, which stores one weight per feature");
  } else if (def.representation == TbviDef::Representation::Network) {
    // Every state's coordinates, and the network's scaled inputs.
    const double d = static_cast<double>(model->state_coordinates(0).size());
    MemoryBudget::current().require(
        S * (sizeof(std::vector<std::int64_t>) + d * (sizeof(std::int64_t) + sizeof(float))),
        "the network inputs of tbvi's " + std::to_string(model->num_states()) + " states", where,
        key, "use representation: linear, which stores one weight per feature");
  } else {
    // The sparse features of every state and one weight per (action, feature).
    FeatureCount count;
    try {
      count = StateFeatures::count(*model, def.features);
    } catch (const std::invalid_argument& e) {
      p.fail("features", e.what());
    }
    std::ostringstream what;
    what << "tbvi's linear features (" << model->num_states() << " states x " << count.per_state
         << " features, " << count.features << " weights per action)";
    MemoryBudget::current().require(count.bytes(S, model->num_actions()), what.str(), where, key,
                                    "use fewer tilings, a wider tile_width or fewer RBF centres");
  }
  try {
    return std::make_unique<Tbvi>(*model, def, env.forbids_masked_actions());
  } catch (const std::invalid_argument& e) {
    p.fail("features", e.what());
  }
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component(
        "tbvi", "trajectory-based value iteration, tabular or linear (Algorithm 2)", tbvi_fields(),
        &build_tbvi)
        .needing({traits::kTabularModel}));

}  // namespace
}  // namespace marl::rl
