#include "rl/nfq.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/evaluation.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/loss.hpp"
#include "nn/serialization.hpp"
#include "rl/collector.hpp"
#include "rl/exact_policy_value.hpp"
#include "rl/learner_parts.hpp"

namespace marl::rl {

Nfq::Nfq(const Environment& env, NfqDef def)
    : def_(std::move(def)), q_(env, def_.network, def_.input) {
  optimizer_ = std::make_unique<nn::Optimizer<float>>(def_.optimizer, q_.net().num_params());
}

void Nfq::Transitions::append(const Transitions& more) {
  states.insert(states.end(), more.states.begin(), more.states.end());
  next_states.insert(next_states.end(), more.next_states.begin(), more.next_states.end());
  rewards.insert(rewards.end(), more.rewards.begin(), more.rewards.end());
  actions.insert(actions.end(), more.actions.begin(), more.actions.end());
  terminals.insert(terminals.end(), more.terminals.begin(), more.terminals.end());
}

void Nfq::collect(VectorEnvironment& copies, int it, Rng& explore_rng, Transitions& set) {
  const int K = copies.size();
  const auto uK = static_cast<std::size_t>(K);
  const auto agents = static_cast<std::size_t>(copies.agents());
  std::vector<int> joints(uK * agents), chosen(uK);
  std::vector<double> rewards(uK * agents);
  std::vector<StepStatus> status(uK);
  std::vector<std::uint8_t> active(uK);
  std::vector<float> obs(static_cast<std::size_t>(q_.input_size()));
  std::vector<Transitions> wave(uK);  // each copy's episode of the wave
  for (int e0 = 0; e0 < def_.episodes_per_iteration; e0 += K) {
    const int m = std::min(K, def_.episodes_per_iteration - e0);
    for (std::size_t k = 0; k < uK; ++k) {
      active[k] = static_cast<int>(k) < m;
      wave[k] = Transitions{};
    }
    for (int running = m; running > 0;) {
      for (std::size_t k = 0; k < uK; ++k) {
        if (!active[k]) continue;
        const Environment& e = copies.env(static_cast<int>(k));
        q_.encode(e, obs);
        wave[k].states.insert(wave[k].states.end(), obs.begin(), obs.end());
        // The first round explores at random: the network knows nothing yet.
        chosen[k] = it == 1 ? random_joint_action(q_, explore_rng)
                            : epsilon_greedy(q_, e, def_.epsilon, explore_rng);
        q_.decode_action(chosen[k], {joints.data() + k * agents, agents});
      }
      copies.step(joints, rewards, status, active);
      for (std::size_t k = 0; k < uK; ++k) {
        if (!active[k]) continue;
        Transitions& ep = wave[k];
        q_.encode(copies.env(static_cast<int>(k)), obs);
        ep.next_states.insert(ep.next_states.end(), obs.begin(), obs.end());
        double team = 0;
        for (std::size_t i = 0; i < agents; ++i) team += rewards[k * agents + i];
        ep.rewards.push_back(static_cast<float>(team));
        ep.actions.push_back(chosen[k]);
        ep.terminals.push_back(status[k].terminated ? 1 : 0);
        if (status[k].terminated || status[k].truncated) {
          active[k] = 0;
          --running;
        }
      }
    }
    for (std::size_t k = 0; k < static_cast<std::size_t>(m); ++k) {
      set.append(wave[k]);
      status[k].truncated = true;  // every copy of the wave ended its episode
    }
    for (std::size_t k = static_cast<std::size_t>(m); k < uK; ++k) status[k] = StepStatus{};
    copies.reset_finished(status);
  }
}

void Nfq::freeze_targets(const Transitions& set, std::vector<float>& targets) {
  const auto d = static_cast<std::size_t>(q_.input_size());
  const auto B = static_cast<std::size_t>(def_.batch_size);
  const std::size_t n = set.actions.size();
  targets.resize(n);
  for (std::size_t i0 = 0; i0 < n; i0 += B) {
    const auto count = static_cast<Eigen::Index>(std::min(B, n - i0));
    nn::Matrix<float> batch(q_.input_size(), count);
    for (Eigen::Index k = 0; k < count; ++k) {
      std::copy_n(set.next_states.data() + (i0 + static_cast<std::size_t>(k)) * d, d,
                  batch.col(k).data());
    }
    const auto q = q_.net().forward(batch);
    for (Eigen::Index k = 0; k < count; ++k) {
      const std::size_t i = i0 + static_cast<std::size_t>(k);
      targets[i] = set.rewards[i] +
                   (set.terminals[i] ? 0.0f : static_cast<float>(def_.gamma) * q.col(k).maxCoeff());
    }
  }
}

double Nfq::fit(const Transitions& set, const std::vector<float>& targets, Rng& shuffle_rng,
                long long& steps) {
  const auto d = static_cast<std::size_t>(q_.input_size());
  const std::size_t n = set.actions.size();
  // Early rounds may hold fewer transitions than a batch: then the whole set is one batch (a
  // batch larger than the set used to fit nothing and report a NaN loss as a divergence).
  const auto B = static_cast<Eigen::Index>(std::min<std::size_t>(def_.batch_size, n));
  nn::Matrix<float> x(q_.input_size(), B), y(1, B), grad(q_.joint_actions(), B);
  std::vector<int> batch_actions(static_cast<std::size_t>(B));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  double loss = 0;
  steps = 0;
  for (int epoch = 0; epoch < def_.fit_epochs; ++epoch) {
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[shuffle_rng.below(i)]);
    for (std::size_t i0 = 0; i0 + static_cast<std::size_t>(B) <= n;
         i0 += static_cast<std::size_t>(B)) {
      for (Eigen::Index k = 0; k < B; ++k) {
        const std::size_t i = order[i0 + static_cast<std::size_t>(k)];
        std::copy_n(set.states.data() + i * d, d, x.col(k).data());
        y(0, k) = targets[i];
        batch_actions[static_cast<std::size_t>(k)] = set.actions[i];
      }
      q_.net().zero_grad();
      loss += nn::loss_and_gradient<float>({}, q_.net().forward(x), y, {}, batch_actions, grad);
      q_.net().backward(grad);
      optimizer_->step(q_.net().params(), q_.net().grads());
      ++steps;
    }
  }
  return loss;
}

void Nfq::run(RunContext& ctx) {
  Environment& env = ctx.env();
  Rng init_rng = ctx.rngs().stream("init");
  Rng explore_rng = ctx.rngs().stream("exploration");
  Rng shuffle_rng = ctx.rngs().stream("replay");
  q_.net().initialize(init_rng);
  const std::unique_ptr<VectorEnvironment> copies = make_copies(ctx, def_.collection);
  const auto d = static_cast<std::size_t>(q_.input_size());
  Transitions set;
  std::vector<float> targets;
  const JointPolicy greedy_policy = q_.greedy_policy();

  using Col = CurveWriter::Column;
  using CK = CurveWriter::ColumnKind;
  ctx.begin_curve({Col{"iteration", CK::Int}, Col{"transitions", CK::Int}, Col{"loss"},
                   Col{"eval_return_mean"}, Col{"eval_return_std"}, Col{"policy_value"}});
  // Where the model allows, the exact value of each round's greedy policy (see ExactPolicyValue).
  const std::unique_ptr<ExactPolicyValue> exact = ExactPolicyValue::create(env, def_.gamma);
  double policy_value = std::numeric_limits<double>::quiet_NaN();
  ReturnStats last_eval;
  // A copy is reset as soon as its episode ends, so between two rounds every copy stands at the
  // start of an episode: a checkpoint holds the transition set, the network, the streams and
  // the copies' resets.
  const auto state_of_run = [&](StateArchive& a, int& it) {
    a.counter(it, 1, def_.iterations - 1, "iteration");
    a.part(*copies);
    a.values(explore_rng, shuffle_rng, policy_value);
    a.part(last_eval);
    a.vector(set.states);
    a.vector(set.next_states);
    a.vector(set.rewards);
    a.vector(set.actions);
    a.vector(set.terminals);
    if (!a.saving()) {
      const std::size_t n = set.actions.size();
      a.require(set.states.size() == n * d && set.next_states.size() == n * d &&
                    set.rewards.size() == n && set.terminals.size() == n,
                "holds transition arrays of different lengths");
      for (const int action : set.actions) {
        a.require(action >= 0 && action < q_.joint_actions(),
                  "holds an action outside this run's actions");
      }
    }
    nn::state(a, q_.net(), optimizer_.get());
    a.finish("nfq");
  };
  int first = 1;
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    StateArchive a(r);
    state_of_run(a, first);
    ++first;
  } else {
    copies->reset();
  }
  for (int it = first; it <= def_.iterations; ++it) {
    collect(*copies, it, explore_rng, set);
    freeze_targets(set, targets);
    long long steps = 0;
    const double loss = fit(set, targets, shuffle_rng, steps);
    Rng eval_rng = ctx.rngs().stream("evaluation");
    // On the evaluation instance: the copies stand at their next episodes' starts.
    Environment& eval_env = ctx.evaluation_env();
    last_eval =
        evaluate_policy(eval_env, greedy_policy, ctx.evaluation().episodes, def_.gamma, eval_rng);
    if (exact) policy_value = exact->greedy_value(q_, eval_env);
    const double row[] = {
        static_cast<double>(it),
        static_cast<double>(set.actions.size()),
        steps > 0 ? loss / static_cast<double>(steps) : std::numeric_limits<double>::quiet_NaN(),
        last_eval.return_mean,
        last_eval.return_std,
        policy_value};
    ctx.log(row);
    // The curve keeps this iteration's row; the run stops here as diverged.
    require_finite(row[2], "iteration", it, "the fitted Q iteration's loss");
    q_.net().require_finite_params("iteration", it, "the Q-network");
    ctx.progress(it, def_.iterations, last_eval.return_mean);
    if (it < def_.iterations && ctx.checkpoint_due(it)) {
      ctx.save_checkpoint(it, [&](StateWriter& w) {
        StateArchive a(w);
        int done = it;
        state_of_run(a, done);
      });
    }
  }
  nn::save_network(ctx.run_dir() / "model.bin", q_.net(), optimizer_.get());
  ctx.set_metric("iterations", static_cast<std::int64_t>(def_.iterations));
  ctx.set_metric("transitions", static_cast<std::int64_t>(set.actions.size()));
  set_evaluation_metrics(ctx, last_eval);
  if (exact) {
    ctx.set_metric("policy_value", policy_value);
    ctx.set_metric("optimal_value", exact->optimal_value());
  }
  ctx.set_metric("network", q_.net().describe());
  ctx.set_metric("parameters", static_cast<std::int64_t>(q_.net().num_params()));
  std::ostringstream report;
  report << "nfq: " << def_.iterations << " rounds, " << set.actions.size()
         << " transitions; greedy return " << last_eval.return_mean << " +- "
         << last_eval.return_std << " over " << last_eval.episodes << " episodes";
  ctx.print(report.str());
}

ReturnStats Nfq::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                const RngStreams& rngs, int episodes) {
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, load_policy(run_dir, rngs), episodes, def_.gamma, rng);
}

GreedyPolicy Nfq::load_policy(const std::filesystem::path& run_dir, const RngStreams&) {
  return q_.load_greedy(run_dir);
}

namespace {

const Fields<NfqDef>& nfq_fields() {
  static const Fields<NfqDef> fields = [] {
    Fields<NfqDef> f;
    f.add("gamma", &NfqDef::gamma, "discount factor").in_range(0, 1);
    f.add("iterations", &NfqDef::iterations, "collect-then-refit rounds").in_range(1, 1e6);
    f.add("episodes_per_iteration", &NfqDef::episodes_per_iteration, "episodes collected per round")
        .in_range(1, 1e6);
    f.add("epsilon", &NfqDef::epsilon, "exploration while collecting; the first round is random")
        .in_range(0, 1);
    f.add("fit_epochs", &NfqDef::fit_epochs, "passes over the whole transition set per round")
        .in_range(1, 1e6);
    f.add("batch_size", &NfqDef::batch_size, "minibatch size of the fit").in_range(1, 1e6);
    f.choice("input", &NfqDef::input, {{"state", QInput::State}, {"one_hot", QInput::OneHot}},
             "the environment's global state, or a one-hot of its tabular state");
    add_collection_keys(f, &NfqDef::collection);
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_nfq(NfqDef def, const Params& p, const AlgorithmContext& context) {
  if (def.input == QInput::OneHot && !context.env.tabular_model()) {
    p.fail("input", "one_hot needs an environment with a tabular model");
  }
  if (context.env.forbids_masked_actions()) {
    throw InputError(p.section_where(), p.section() + ".type",
                     "nfq's targets maximise over every action, and this environment forbids "
                     "masked ones; use dqn, which keeps the masks of s'");
  }
  def.network = context.sections.get<nn::NetworkDef>("network");
  def.network.refuse_recurrent("nfq");
  def.network.batch = def.batch_size;
  def.optimizer = nn::optimizer_section(context.sections);
  refuse_learning_rate_fraction(def.optimizer, "nfq", context.sections);
  return std::make_unique<Nfq>(context.env, def);
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component("nfq", "neural fitted Q iteration over a growing transition set",
                                 nfq_fields(), &build_nfq)
        .refusing({traits::kForbidsMaskedActions}));

}  // namespace
}  // namespace marl::rl
