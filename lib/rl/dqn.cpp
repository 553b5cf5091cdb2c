#include "rl/dqn.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/serialization.hpp"
#include "rl/convergence.hpp"
#include "rl/exact_policy_value.hpp"

namespace marl {

Dqn::Dqn(const Environment& env, DqnDef def)
    : def_(std::move(def)), online_(env, def_.network, def_.one_hot_input) {
  def_.replay.observation_size = online_.input_size();
  target_ = std::make_unique<nn::Network<float>>(def_.network, online_.input_shape(),
                                                 online_.joint_actions());
  optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net().num_params());
}

double Dqn::epsilon(long long step) const {
  const double progress =
      def_.epsilon_decay_steps > 0
          ? std::min(1.0, static_cast<double>(step) / static_cast<double>(def_.epsilon_decay_steps))
          : 1.0;
  if (def_.exponential_epsilon) {
    return def_.epsilon_start * std::pow(def_.epsilon_end / def_.epsilon_start, progress);
  }
  return def_.epsilon_start + (def_.epsilon_end - def_.epsilon_start) * progress;
}

void Dqn::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng init_rng = ctx.rngs().stream("init");
  Rng env_rng = ctx.rngs().stream("environment");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng replay_rng = ctx.rngs().stream("replay");
  online_.net().initialize(init_rng);
  target_->copy_params_from(online_.net());
  Replay replay(def_.replay);

  const auto agents = static_cast<std::size_t>(env.num_agents());
  const auto d = static_cast<std::size_t>(online_.input_size());
  const auto B = static_cast<Eigen::Index>(def_.batch_size);
  std::vector<int> joint(agents);
  std::vector<double> rewards(agents);
  std::vector<float> obs(d), next_obs(d);
  nn::Matrix<float> s_batch(online_.input_size(), B), next_batch(online_.input_size(), B), y(1, B),
      grad(online_.joint_actions(), B);
  std::vector<int> batch_actions(static_cast<std::size_t>(B)),
      online_best(static_cast<std::size_t>(B));
  std::vector<double> td(static_cast<std::size_t>(B));
  ReplaySample sample;
  const JointPolicy greedy_policy = online_.greedy_policy();

  // The exact value of the greedy policy where the model allows; convergence is judged on it
  // (reference: optimum) or on the Monte-Carlo return (reference: value).
  const std::unique_ptr<ExactPolicyValue> exact = ExactPolicyValue::create(env, def_.gamma);
  double reference = std::numeric_limits<double>::quiet_NaN();
  if (def_.reference == DqnDef::Reference::Optimum) {
    if (!exact) throw std::logic_error("dqn: reference optimum without an exact model");
    reference = exact->optimal_value();
  } else if (def_.reference == DqnDef::Reference::Value) {
    reference = def_.reference_value;
  }

  using Col = CurveWriter::Column;
  using K = CurveWriter::ColumnKind;
  ctx.begin_curve({Col{"step", K::Int}, Col{"episode", K::Int}, Col{"eval_return_mean"},
                   Col{"eval_return_std"}, Col{"train_return"}, Col{"loss"}, Col{"epsilon"},
                   Col{"td_error_abs_mean"}, Col{"q_mean"}, Col{"beta"}, Col{"policy_value"}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long long episode = 0, updates_since = 0;
  double loss_sum = 0, td_sum = 0, q_sum = 0, train_return = nan, episode_return = 0;
  ConvergenceRecord evaluations;
  ReturnStats last_eval;
  double policy_value = nan;
  env.reset(env_rng);
  online_.encode(env, obs);
  for (long long step = 1; step <= def_.total_steps; ++step) {
    const double eps = epsilon(step);
    const int a = explore_rng.bernoulli(eps)
                      ? static_cast<int>(
                            explore_rng.below(static_cast<std::uint64_t>(online_.joint_actions())))
                      : online_.greedy(env);
    online_.decode_action(a, joint);
    const StepStatus status = env.step(joint, rewards, env_rng);
    double team = 0;
    for (double r : rewards) team += r;
    episode_return += team;
    online_.encode(env, next_obs);
    // Truncation is not termination: the target still bootstraps from s'.
    replay.add(obs, a, static_cast<float>(team), next_obs, status.terminated);
    if (status.terminated || status.truncated) {
      train_return = episode_return;
      episode_return = 0;
      ++episode;
      env.reset(env_rng);
      online_.encode(env, obs);
    } else {
      obs.swap(next_obs);
    }

    if (step >= def_.learning_starts && step % def_.train_frequency == 0 && replay.size() > 0) {
      replay.sample(static_cast<std::size_t>(B), replay_rng, sample);
      for (Eigen::Index k = 0; k < B; ++k) {
        const std::size_t i = sample.indices[static_cast<std::size_t>(k)];
        const auto o = replay.observation(i), n = replay.next_observation(i);
        std::copy(o.begin(), o.end(), s_batch.col(k).data());
        std::copy(n.begin(), n.end(), next_batch.col(k).data());
        batch_actions[static_cast<std::size_t>(k)] = replay.action(i);
      }
      if (def_.double_dqn) {
        const auto q_online = online_.net().forward(next_batch);
        for (Eigen::Index k = 0; k < B; ++k) {
          Eigen::Index best = 0;
          q_online.col(k).maxCoeff(&best);
          online_best[static_cast<std::size_t>(k)] = static_cast<int>(best);
        }
      }
      const auto q_next = target_->forward(next_batch);
      for (Eigen::Index k = 0; k < B; ++k) {
        const std::size_t i = sample.indices[static_cast<std::size_t>(k)];
        const double bootstrap = def_.double_dqn
                                     ? q_next(online_best[static_cast<std::size_t>(k)], k)
                                     : q_next.col(k).maxCoeff();
        y(0, k) = static_cast<float>(replay.reward(i) +
                                     (replay.terminal(i) ? 0.0 : def_.gamma * bootstrap));
      }
      for (int e = 0; e < def_.epochs; ++e) {
        online_.net().zero_grad();
        const auto q = online_.net().forward(s_batch);
        if (e == 0) {
          for (Eigen::Index k = 0; k < B; ++k) {
            const double qa = q(batch_actions[static_cast<std::size_t>(k)], k);
            td[static_cast<std::size_t>(k)] = y(0, k) - qa;
            td_sum += std::abs(td[static_cast<std::size_t>(k)]);
            q_sum += qa;
          }
        }
        loss_sum +=
            nn::loss_and_gradient<float>(def_.loss, q, y, sample.weights, batch_actions, grad) /
            def_.epochs;
        online_.net().backward(grad);
        optimizer_->step(online_.net().params(), online_.net().grads());
      }
      replay.update_priorities(sample.indices, td);
      ++updates_since;
      if (def_.tau > 0) {
        target_->soft_update_from(online_.net(), static_cast<float>(def_.tau));
      }
    }
    if (def_.tau <= 0 && def_.target_update > 0 && step % def_.target_update == 0) {
      target_->copy_params_from(online_.net());
    }

    if (step % ctx.evaluation().every == 0 || step == def_.total_steps) {
      Rng eval_rng = ctx.rngs().stream("evaluation");
      // Evaluate on a separate episode, then continue training where it was: the environment
      // holds one episode, so save and restore is done by replaying nothing; evaluation resets
      // it, and training restarts a fresh episode afterwards.
      last_eval =
          evaluate_policy(env, greedy_policy, ctx.evaluation().episodes, def_.gamma, eval_rng);
      if (exact) {
        policy_value = exact->greedy_value(online_, env);
      }
      evaluations.add(step, def_.reference == DqnDef::Reference::Optimum ? policy_value
                                                                         : last_eval.return_mean);
      env.reset(env_rng);
      online_.encode(env, obs);
      episode_return = 0;
      const double per_update = updates_since > 0 ? 1.0 / static_cast<double>(updates_since) : nan;
      const double row[] = {static_cast<double>(step),
                            static_cast<double>(episode),
                            last_eval.return_mean,
                            last_eval.return_std,
                            train_return,
                            loss_sum * per_update,
                            eps,
                            td_sum * per_update / static_cast<double>(B),
                            q_sum * per_update / static_cast<double>(B),
                            def_.replay.prioritized ? replay.beta() : nan,
                            policy_value};
      ctx.log(row);
      ctx.progress(step, def_.total_steps, last_eval.return_mean);
      loss_sum = td_sum = q_sum = 0;
      updates_since = 0;
    }
  }

  // The first evaluation after which every evaluation stays within tolerance of the reference.
  const long long converged_at =
      std::isfinite(reference) ? evaluations.steps_to_convergence(reference, def_.tolerance) : -1;
  nn::save_network(ctx.run_dir() / "model.bin", online_.net(), optimizer_.get());
  if (std::isfinite(reference)) {
    ctx.set_metric(
        def_.reference == DqnDef::Reference::Optimum ? "optimal_value" : "reference_return",
        reference);
    if (converged_at >= 0) {
      ctx.set_metric("steps_to_convergence", static_cast<std::int64_t>(converged_at));
    } else {
      ctx.set_metric("steps_to_convergence", std::string("not converged"));
    }
  }
  ctx.set_metric("converged", converged_at >= 0);
  ctx.set_metric("steps", static_cast<std::int64_t>(def_.total_steps));
  ctx.set_metric("episodes", static_cast<std::int64_t>(episode));
  set_evaluation_metrics(ctx, last_eval);
  if (exact) ctx.set_metric("policy_value", policy_value);
  ctx.set_metric("network", online_.net().describe());
  ctx.set_metric("network_input", online_.net().input_shape().to_string());
  ctx.set_metric("parameters", static_cast<std::int64_t>(online_.net().num_params()));
  if (const TabularModel* m = env.tabular_model()) {
    ctx.set_metric("tabular_parameters",
                   static_cast<std::int64_t>(m->num_states()) * m->num_actions());
  }
  std::ostringstream report;
  report << "dqn: " << def_.total_steps << " steps, " << episode << " episodes; greedy return "
         << last_eval.return_mean << " +- " << last_eval.return_std << " over "
         << last_eval.episodes << " episodes";
  if (std::isfinite(reference)) {
    if (exact) report << "; policy value " << policy_value;
    report << " (reference " << reference << "; "
           << (converged_at >= 0 ? "within " + std::to_string(def_.tolerance) + " from step " +
                                       std::to_string(converged_at)
                                 : std::string("not converged"))
           << ")";
  }
  report << "\nnetwork " << online_.net().describe();
  ctx.print(report.str());
}

ReturnStats Dqn::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                const RngStreams& rngs, int episodes) {
  return online_.evaluate_saved(run_dir, env, rngs, episodes, def_.gamma);
}

namespace {

Schema dqn_schema() {
  Schema s;
  s.real("gamma", 0.99, "discount factor").in_range(0, 1);
  s.integer("total_steps", 50000, "environment steps to train").in_range(1, 1e10);
  s.integer("learning_starts", 1000, "steps before the first update").in_range(0, 1e10);
  s.integer("train_frequency", 1, "environment steps per update").in_range(1, 1e6);
  s.integer("batch_size", 32, "transitions per minibatch").in_range(1, 1e5);
  s.integer("epochs", 1, "gradient passes over each sampled minibatch").in_range(1, 1e4);
  s.integer("target_update", 500, "hard target copy every this many steps (tau 0)")
      .in_range(0, 1e10);
  s.real("tau", 0.0, "Polyak averaging of the target per update instead, when > 0").in_range(0, 1);
  s.boolean("double_dqn", false, "double DQN targets");
  s.real("epsilon_start", 1.0, "exploration at the first step").in_range(0, 1);
  s.real("epsilon_end", 0.05, "exploration after the decay").in_range(0, 1);
  s.integer("epsilon_decay_steps", 10000, "steps from epsilon_start to epsilon_end")
      .in_range(0, 1e10);
  s.choice("epsilon_schedule", "linear", {"linear", "exponential"}, "shape of the decay");
  s.choice("loss", "mse", {"mse", "huber"}, "squared error (eq. 4.14) or Huber");
  s.real("huber_delta", 1.0, "huber: where the loss turns linear").greater_than(0);
  s.choice("input", "state", {"state", "one_hot"},
           "the environment's global state, or a one-hot of its tabular state");
  s.choice("reference", "auto", {"auto", "optimum", "value", "none"},
           "what steps_to_convergence judges: optimum compares the exact discounted value of "
           "the greedy policy from the start with V*(start) of value iteration; value compares "
           "eval_return_mean with reference_value; auto is optimum where the environment has a "
           "tabular model of at most 5e6 (state, action) pairs, else none");
  s.real("reference_value", 0.0, "reference: value, the return to reach");
  s.real("tolerance", 0.01, "converged while |judged value - reference| <= tolerance").at_least(0);
  return s;
}

const Schema& replay_schema() {
  static const Schema schema = [] {
    Schema s;
    s.integer("capacity", 10000, "memory size (FIFO)").in_range(1, 1e8);
    s.boolean("prioritized", false, "proportional prioritized replay on a sum tree");
    s.real("alpha", 0.6, "priority exponent; 0 is uniform").in_range(0, 10);
    s.real("beta0", 0.4, "initial importance-sampling exponent, annealed to 1").in_range(0, 1);
    s.integer("beta_steps", 100000, "updates over which beta grows to 1").in_range(0, 1e10);
    s.real("eps", 1e-6, "added to |delta| so no transition is never replayed").greater_than(0);
    s.choice("normalize", "memory", {"memory", "batch"},
             "divide the weights by the largest possible over the memory, or in the batch");
    return s;
  }();
  return schema;
}

struct ReplaySection {
  ReplayDef def;
  Params params;
};

[[maybe_unused]] const bool registered_replay = SectionRegistry::global().add(
    {"replay", "experience replay memory",
     [](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) -> std::any {
       Params p = doc.validate_section(node, path, replay_schema());
       ReplayDef d;
       d.capacity = static_cast<std::size_t>(p.integer("capacity"));
       d.prioritized = p.boolean("prioritized");
       d.alpha = p.real("alpha");
       d.beta0 = p.real("beta0");
       d.beta_steps = p.integer("beta_steps");
       d.eps = p.real("eps");
       d.normalize = p.string("normalize") == "batch" ? ReplayDef::Normalize::Batch
                                                      : ReplayDef::Normalize::Memory;
       return ReplaySection{d, p};
     },
     [](YAML::Emitter& out, const std::any& value) {
       const auto& section = std::any_cast<const ReplaySection&>(value);
       out << YAML::BeginMap;
       for (const auto& e : section.params.entries()) {
         out << YAML::Key << e.name << YAML::Value << value_to_string(e.value);
       }
       out << YAML::EndMap;
     },
     [](std::ostream& out) {
       out << "replay (for algorithms with a replay memory):\n";
       print_schema(out, replay_schema(), "    ");
     }});

std::unique_ptr<Algorithm> build_dqn(const Params& p, const AlgorithmContext& context) {
  const Environment& env = context.env;
  DqnDef def;
  def.gamma = p.real("gamma");
  def.total_steps = p.integer("total_steps");
  def.learning_starts = p.integer("learning_starts");
  def.train_frequency = static_cast<int>(p.integer("train_frequency"));
  def.batch_size = static_cast<int>(p.integer("batch_size"));
  def.epochs = static_cast<int>(p.integer("epochs"));
  def.target_update = p.integer("target_update");
  def.tau = p.real("tau");
  def.double_dqn = p.boolean("double_dqn");
  def.epsilon_start = p.real("epsilon_start");
  def.epsilon_end = p.real("epsilon_end");
  def.epsilon_decay_steps = p.integer("epsilon_decay_steps");
  def.exponential_epsilon = p.string("epsilon_schedule") == "exponential";
  if (def.exponential_epsilon && (def.epsilon_start <= 0 || def.epsilon_end <= 0)) {
    p.fail("epsilon_schedule", "an exponential schedule needs epsilon_start and epsilon_end > 0");
  }
  def.loss.kind = p.string("loss") == "huber" ? nn::LossKind::Huber : nn::LossKind::SquaredError;
  def.loss.huber_delta = p.real("huber_delta");
  def.one_hot_input = p.string("input") == "one_hot";
  if (def.one_hot_input && !env.tabular_model()) {
    p.fail("input", "one_hot needs an environment with a tabular model");
  }
  const std::string& reference = p.string("reference");
  const TabularModel* model = env.tabular_model();
  const bool tabular =
      model != nullptr &&
      static_cast<double>(model->num_states()) * model->num_actions() <= ExactPolicyValue::kMaxRows;
  if (reference == "optimum" && !tabular) {
    p.fail("reference",
           "the optimum needs an environment with a tabular model of at most 5e6 (state, "
           "action) pairs");
  }
  def.reference = reference == "value"     ? DqnDef::Reference::Value
                  : reference == "none"    ? DqnDef::Reference::None
                  : reference == "optimum" ? DqnDef::Reference::Optimum
                  : tabular                ? DqnDef::Reference::Optimum
                                           : DqnDef::Reference::None;
  def.reference_value = p.real("reference_value");
  def.tolerance = p.real("tolerance");
  def.network = context.sections.get<nn::NetworkSpec>("network");
  def.optimizer = nn::optimizer_section(context.sections);
  def.replay = context.sections.get<ReplaySection>("replay").def;
  return std::make_unique<Dqn>(env, def);
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    {"dqn", "deep Q-learning with target network and uniform or prioritized replay", dqn_schema(),
     &build_dqn});

}  // namespace
}  // namespace marl
