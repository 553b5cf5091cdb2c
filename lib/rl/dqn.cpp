#include "rl/dqn.hpp"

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
#include "rl/exact_policy_value.hpp"

namespace marl::rl {

Dqn::Dqn(const Environment& env, DqnDef def)
    : def_(std::move(def)), online_(env, def_.network, def_.one_hot_input) {
  def_.reference = def_.reference.resolve(ExactPolicyValue::available(env));
  target_ = std::make_unique<nn::Network<float>>(def_.network, online_.input_shape(),
                                                 online_.joint_actions());
  optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, online_.net().num_params());
}

void Dqn::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng init_rng = ctx.rngs().stream("init");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng replay_rng = ctx.rngs().stream("replay");
  online_.net().initialize(init_rng);
  target_->copy_params_from(online_.net());
  // Where masked actions are forbidden the TD target maximises over the actions valid in s',
  // so the replay keeps their mask.
  const bool masked = env.forbids_masked_actions();
  Replay replay(def_.replay, online_.input_size(), masked ? online_.joint_actions() : 0);
  std::vector<std::uint8_t> next_mask(masked ? static_cast<std::size_t>(online_.joint_actions())
                                             : 0);

  Collector collector(ctx, def_.collection, def_.total_steps);
  VectorEnvironment& copies = collector.copies();
  const auto K = static_cast<std::size_t>(collector.size());
  const auto agents = static_cast<std::size_t>(env.num_agents());
  const auto d = static_cast<std::size_t>(online_.input_size());
  const int B = def_.batch_size;
  std::vector<int> actions(K);
  std::vector<float> obs(K * d), next_obs(d);
  const auto obs_of = [&](int k) {
    return std::span<float>(obs.data() + static_cast<std::size_t>(k) * d, d);
  };
  TransitionBatch batch(online_.input_size(), B);
  nn::Matrix<float> y(1, B), grad(online_.joint_actions(), B);
  std::vector<double> td(static_cast<std::size_t>(B));
  ReplaySample sample;
  const TdTarget td_target(def_.gamma, def_.double_dqn);
  GreedyReplicas replicas;  // the network for the other threads of an evaluation

  // The exact value of the greedy policy where the model allows; convergence is judged on it
  // (reference: optimum) or on the Monte-Carlo return (reference: value).
  const std::unique_ptr<ExactPolicyValue> exact = ExactPolicyValue::create(env, def_.gamma);
  ConvergenceJudge judge(def_.reference,
                         exact ? exact->optimal_value() : std::numeric_limits<double>::quiet_NaN());

  ctx.begin_curve(QCurve::columns());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  UpdateStats stats;
  ReturnStats last_eval;
  double policy_value = nan;
  // Everything the rest of the run depends on; the copies' episodes are replayed from their
  // resets.
  const auto save = [&](StateWriter& w, long long step) {
    w.put(step);
    collector.save(w);
    w.put(explore_rng);
    w.put(replay_rng);
    w.put(stats);
    w.put(policy_value);
    last_eval.save(w);
    judge.save(w);
    nn::save_state(w, online_.net(), optimizer_.get());
    nn::save_state(w, *target_);
    replay.save(w);
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    collector.restore(r, r.get_in<long long>(1, def_.total_steps - 1, "step"));
    explore_rng = r.get<Rng>();
    replay_rng = r.get<Rng>();
    stats = r.get<UpdateStats>();
    policy_value = r.get<double>();
    last_eval.load(r);
    judge.load(r);
    nn::load_state(r, online_.net(), optimizer_.get());
    nn::load_state(r, *target_);
    replay.load(r, online_.joint_actions());
    if (!r.at_end()) r.fail("holds more than dqn's state");
  } else {
    collector.start();
  }
  // What follows environment step `step` (epsilon `eps`): an update when one is due, the
  // target's tick, and an evaluation with its curve row when one is due.
  const auto learn = [&](long long step, double eps) {
    if (step >= def_.learning_starts && step % def_.train_frequency == 0 && replay.size() > 0) {
      replay.sample(static_cast<std::size_t>(B), replay_rng, sample);
      batch.gather(replay, sample.indices);
      // Double DQN: one forward of s and s' serves the loss and the target's argmax.
      const auto q_both = td_target.double_q() ? online_.net().forward(batch.states)
                                               : online_.net().forward(batch.observations());
      td_target.compute(q_both.rightCols(B), *target_, batch, y);
      for (int e = 0; e < def_.epochs; ++e) {
        online_.net().zero_grad();
        const nn::ConstRef<float> q = e == 0 ? nn::ConstRef<float>(q_both.leftCols(B))
                                             : online_.net().forward(batch.observations());
        if (e == 0) {
          for (Eigen::Index k = 0; k < B; ++k) {
            const double qa = q(batch.actions[static_cast<std::size_t>(k)], k);
            td[static_cast<std::size_t>(k)] = y(0, k) - qa;
            stats.add_sample(td[static_cast<std::size_t>(k)], qa);
          }
        }
        const double loss =
            nn::loss_and_gradient<float>(def_.loss, q, y, sample.weights, batch.actions, grad);
        // Before the step, so the parameters (and the priorities below) stay finite.
        require_finite(loss, "step", step, "the TD loss");
        stats.add_loss(loss / def_.epochs);
        online_.net().backward(grad);
        optimizer_->step(online_.net().params(), online_.net().grads());
      }
      online_.net().require_finite_params("step", step, "the Q-network");
      replay.update_priorities(sample.indices, td);
      stats.count_update();
      def_.target.after_update(online_.net(), *target_);
    }
    def_.target.after_tick(step, online_.net(), *target_);

    if (step % ctx.evaluation().every == 0 || step == def_.total_steps) {
      // Evaluations run on their own instance of the environment, so the training episode
      // goes on where it was.
      last_eval = evaluate_greedy(ctx, online_, replicas, def_.gamma);
      if (exact) policy_value = exact->greedy_value(online_, ctx.evaluation_env());
      judge.add(step, policy_value, last_eval.return_mean);
      QCurve::Point point;
      point.step = step;
      point.episode = collector.episodes();
      point.evaluation = last_eval;
      point.train_return = collector.last_return();
      point.epsilon = eps;
      point.beta = def_.replay.prioritized ? replay.beta() : nan;
      point.policy_value = policy_value;
      const auto row = QCurve::row(point, stats, B);
      ctx.log(row);
      ctx.progress(step, def_.total_steps, last_eval.return_mean);
      stats.reset();
    }
  };

  // A round's K actions are chosen in copy order from the one exploration stream, its
  // transitions enter the replay in copy order, and then each of its environment steps gets its
  // turn to learn, as if they had come one after another.
  for (int k = 0; k < collector.size(); ++k) online_.encode(copies.env(k), obs_of(k));
  while (collector.steps() < def_.total_steps) {
    const long long first = collector.steps();
    const auto choose = [&](int counted, std::span<int> joints) {
      for (int k = 0; k < collector.size(); ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const double eps = def_.epsilon.at(first + 1 + std::min(k, counted - 1));
        actions[uk] = epsilon_greedy(online_, copies.env(k), eps, explore_rng);
        online_.decode_action(actions[uk], joints.subspan(uk * agents, agents));
      }
    };
    const auto store = [&](int k, std::span<const int>, std::span<const double> rewards,
                           StepStatus status) {
      double team = 0;
      for (double r : rewards) team += r;
      online_.encode(copies.env(k), next_obs);
      // Truncation is not termination: the target still bootstraps from s'.
      if (masked) online_.joint_mask(copies.env(k), next_mask);
      replay.add(obs_of(k), actions[static_cast<std::size_t>(k)], static_cast<float>(team),
                 next_obs, status.terminated, next_mask);
      std::copy(next_obs.begin(), next_obs.end(), obs_of(k).begin());
    };
    const int counted =
        collector.round(choose, store, [&](int k) { online_.encode(copies.env(k), obs_of(k)); });
    for (int k = 1; k <= counted; ++k) learn(first + k, def_.epsilon.at(first + k));
    const long long step = collector.steps();
    if (step < def_.total_steps && ctx.checkpoint_due(step)) {
      ctx.save_checkpoint(step, [&](StateWriter& w) { save(w, step); });
    }
  }

  nn::save_network(ctx.run_dir() / "model.bin", online_.net(), optimizer_.get());
  judge.set_metrics(ctx);
  ctx.set_metric("steps", static_cast<std::int64_t>(def_.total_steps));
  ctx.set_metric("episodes", static_cast<std::int64_t>(collector.episodes()));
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
  report << "dqn: " << def_.total_steps << " steps, " << collector.episodes()
         << " episodes; greedy return " << last_eval.return_mean << " +- " << last_eval.return_std
         << " over " << last_eval.episodes << " episodes";
  const std::string verdict = judge.report();
  if (!verdict.empty() && exact) report << "; policy value " << policy_value;
  report << verdict;
  report << "\nnetwork " << online_.net().describe();
  ctx.print(report.str());
}

ReturnStats Dqn::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                const RngStreams& rngs, int episodes) {
  return online_.evaluate_saved(run_dir, env, rngs, episodes, def_.gamma);
}

namespace {

const Fields<DqnDef>& dqn_fields() {
  static const Fields<DqnDef> fields = [] {
    Fields<DqnDef> f;
    f.add("gamma", &DqnDef::gamma, "discount factor").in_range(0, 1);
    f.add("total_steps", &DqnDef::total_steps, "environment steps to train").in_range(1, 1e10);
    f.add("learning_starts", &DqnDef::learning_starts, "steps before the first update")
        .in_range(0, 1e10);
    f.add("train_frequency", &DqnDef::train_frequency, "environment steps per update")
        .in_range(1, 1e6);
    f.add("batch_size", &DqnDef::batch_size, "transitions per minibatch").in_range(1, 1e5);
    f.add("epochs", &DqnDef::epochs, "gradient passes over each sampled minibatch")
        .in_range(1, 1e4);
    add_target_keys(f, &DqnDef::target);
    f.add("double_dqn", &DqnDef::double_dqn, "double DQN targets");
    add_epsilon_keys(f, &DqnDef::epsilon);
    add_loss_keys(f, &DqnDef::loss);
    f.choice("input", &DqnDef::one_hot_input, {{"state", false}, {"one_hot", true}},
             "the environment's global state, or a one-hot of its tabular state");
    add_collection_keys(f, &DqnDef::collection);
    f.add("max_joint_actions", &DqnDef::max_joint_actions,
          "refuse environments whose joint action space prod_i |A_i| is larger (the network has "
          "one output per joint action)")
        .in_range(1, 1e9);
    add_reference_keys(f, &DqnDef::reference);
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_dqn(DqnDef def, const Params& p, const AlgorithmContext& context) {
  const Environment& env = context.env;
  const JointActionSpace space = JointActionSpace::of(env);
  if (space.size() > def.max_joint_actions) {
    char size[32];
    std::snprintf(size, sizeof size, "%.6g", space.size());
    p.fail("max_joint_actions",
           "the " + std::to_string(space.agents()) + " agents have " + size +
               " joint actions, more than max_joint_actions (" +
               std::to_string(static_cast<long long>(def.max_joint_actions)) +
               "); dqn learns one output per joint action. The team learners iql, vdn, qmix "
               "and policy_gradient learn one output per agent action instead");
  }
  if (def.one_hot_input && !env.tabular_model()) {
    p.fail("input", "one_hot needs an environment with a tabular model");
  }
  if (def.reference.kind == ReferenceDef::Kind::Optimum && !ExactPolicyValue::available(env)) {
    p.fail("reference", ExactPolicyValue::kWhenUnavailable);
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.optimizer = nn::optimizer_section(context.sections);
  def.replay = replay_section(context.sections);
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
