#include "rl/learner_parts.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/sections.hpp"
#include "rl/convergence.hpp"

namespace marl::rl {

double EpsilonSchedule::at(long long step) const {
  const double progress =
      decay_steps > 0 ? std::min(1.0, static_cast<double>(step) / static_cast<double>(decay_steps))
                      : 1.0;
  if (exponential) return start * std::pow(end / start, progress);
  return start + (end - start) * progress;
}

int random_joint_action(const QNetwork& q, Rng& rng) {
  return static_cast<int>(rng.below(static_cast<std::uint64_t>(q.joint_actions())));
}

void check_joint_actions(const Environment& env, double max_joint_actions, const char* learner,
                         const Params& p) {
  const JointActionSpace space = JointActionSpace::of(env);
  if (space.size() > max_joint_actions) {
    char size[32];
    std::snprintf(size, sizeof size, "%.6g", space.size());
    p.fail("max_joint_actions",
           "the " + std::to_string(space.agents()) + " agents have " + size +
               " joint actions, more than max_joint_actions (" +
               std::to_string(static_cast<long long>(max_joint_actions)) + "); " + learner +
               " learns one output per joint action. The team learners iql, vdn, qmix and "
               "policy_gradient learn one output per agent action instead");
  }
}

int exploring_action(const QNetwork& q, const Environment& env, Rng& rng) {
  return env.forbids_masked_actions() ? q.random_valid(env, rng) : random_joint_action(q, rng);
}

int epsilon_greedy(QNetwork& q, const Environment& env, double epsilon, Rng& rng) {
  if (!rng.bernoulli(epsilon)) return q.greedy(env);
  return exploring_action(q, env, rng);
}

ReturnStats evaluate_greedy(RunContext& ctx, const JointPolicy& greedy, double gamma) {
  Rng rng = ctx.rngs().stream("evaluation");
  return evaluate_policy(ctx.evaluation_env(), greedy, ctx.evaluation().episodes, gamma, rng);
}

std::vector<JointPolicy> GreedyReplicas::policies(QNetwork& q, std::size_t count) {
  std::vector<JointPolicy> out{q.greedy_policy()};
  for (std::size_t w = 1; w < count; ++w) {
    if (replicas_.size() < w) {
      replicas_.push_back(q.replica());
    } else {
      replicas_[w - 1]->net().copy_params_from(q.net());
    }
    out.push_back(replicas_[w - 1]->greedy_policy());
  }
  return out;
}

ReturnStats evaluate_greedy(RunContext& ctx, QNetwork& q, GreedyReplicas& replicas, double gamma) {
  const std::vector<Environment*> envs = ctx.evaluation_envs(ctx.evaluation_env());
  const std::vector<JointPolicy> policies = replicas.policies(q, envs.size());
  std::vector<EvaluationWorker> workers;
  for (std::size_t w = 0; w < envs.size(); ++w) workers.push_back({envs[w], policies[w]});
  Rng rng = ctx.rngs().stream("evaluation");
  return evaluate_policy(workers, ctx.evaluation().episodes, gamma, rng);
}

void check_credit(bool credit, const Environment& env, const Params& p) {
  if (credit && !env.has_credit()) {
    p.fail("credit", "needs an environment that works out each agent's credit (uav_team)");
  }
}

void fit_learning_rate_decay(nn::OptimizerDef& optimizer, long long planned,
                             const SectionValues& sections) {
  if (optimizer.decay_fraction > 0) {
    optimizer.decay_steps = fraction_of(optimizer.decay_fraction, planned);
    return;
  }
  // A run a few updates short of its decay (learning_starts not subtracted by the config's
  // author) ends within a tenth of the decay from its final rate: not worth a warning.
  if (10 * planned >= 9 * optimizer.decay_steps ||
      optimizer.learning_rate == optimizer.final_learning_rate) {
    return;
  }
  warn(sections.where("optimizer"), "optimizer.decay_steps",
       std::to_string(optimizer.decay_steps) + " updates is more than the run makes (about " +
           std::to_string(planned) + "): the learning rate ends at " +
           format_real(optimizer.learning_rate_at(planned)) + ", not at final_learning_rate " +
           format_real(optimizer.final_learning_rate));
}

void refuse_learning_rate_fraction(const nn::OptimizerDef& optimizer, const std::string& learner,
                                   const SectionValues& sections) {
  if (optimizer.decay_fraction > 0) {
    throw InputError(sections.where("optimizer"), "optimizer.decay_fraction",
                     learner +
                         "'s number of updates follows the data it gathers, not its "
                         "budget; give the decay as decay_steps");
  }
}

TransitionBatch::TransitionBatch(int observation_size, int batch_size)
    : states(observation_size, 2 * batch_size),
      actions(static_cast<std::size_t>(batch_size)),
      rewards(static_cast<std::size_t>(batch_size)),
      terminal(static_cast<std::size_t>(batch_size)),
      steps(static_cast<std::size_t>(batch_size), 1) {}

std::vector<double> discount_powers(double gamma) {
  std::vector<double> powers(static_cast<std::size_t>(kMaxSteps) + 1, 1.0);
  for (std::size_t k = 1; k < powers.size(); ++k) powers[k] = powers[k - 1] * gamma;
  return powers;
}

void TransitionBatch::gather(const Replay& replay, std::span<const std::size_t> indices) {
  for (Eigen::Index k = 0; k < size(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const std::size_t i = indices[uk];
    const auto o = replay.observation(i), n = replay.next_observation(i);
    std::copy(o.begin(), o.end(), states.col(k).data());
    std::copy(n.begin(), n.end(), states.col(size() + k).data());
    actions[uk] = replay.action(i);
    rewards[uk] = replay.reward(i);
    terminal[uk] = replay.terminal(i) ? 1 : 0;
    steps[uk] = static_cast<std::uint8_t>(replay.steps(i));
  }
  mask_size = replay.mask_size();
  if (mask_size > 0) {
    next_masks.resize(mask_size * static_cast<std::size_t>(size()));
    for (std::size_t k = 0; k < static_cast<std::size_t>(size()); ++k) {
      const auto m = replay.next_mask(indices[k]);
      std::copy(m.begin(), m.end(),
                next_masks.begin() + static_cast<std::ptrdiff_t>(k * mask_size));
    }
  }
}

namespace {

// The row of the largest entry of column k among the valid rows (all rows without a mask).
template <typename M>
Eigen::Index column_argmax(const M& q, Eigen::Index k, const std::uint8_t* mask) {
  Eigen::Index best = -1;
  for (Eigen::Index a = 0; a < q.rows(); ++a) {
    if (mask && !mask[a]) continue;
    if (best < 0 || q(a, k) > q(best, k)) best = a;
  }
  return best;
}

}  // namespace

void TdTarget::compute(nn::Network<float>& online, nn::Network<float>& target,
                       const TransitionBatch& batch, nn::Matrix<float>& y) const {
  if (!double_q_) return compute(nn::ConstRef<float>(batch.states.leftCols(0)), target, batch, y);
  compute(online.forward(batch.next_observations()), target, batch, y);
}

void TdTarget::compute(nn::ConstRef<float> q_online, nn::Network<float>& target,
                       const TransitionBatch& batch, nn::Matrix<float>& y,
                       const ValueNormalizer* norm) const {
  const Eigen::Index B = batch.size();
  online_best_.resize(static_cast<std::size_t>(B));
  const auto mask_of = [&](Eigen::Index k) -> const std::uint8_t* {
    return batch.mask_size > 0
               ? batch.next_masks.data() + static_cast<std::size_t>(k) * batch.mask_size
               : nullptr;
  };
  if (double_q_) {
    for (Eigen::Index k = 0; k < B; ++k) {
      Eigen::Index best = 0;
      if (batch.mask_size > 0) {
        best = std::max<Eigen::Index>(0, column_argmax(q_online, k, mask_of(k)));
      } else {
        q_online.col(k).maxCoeff(&best);
      }
      online_best_[static_cast<std::size_t>(k)] = static_cast<int>(best);
    }
  }
  const auto q_next = target.forward(batch.next_observations());
  for (Eigen::Index k = 0; k < B; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    double bootstrap = 0;
    if (double_q_) {
      bootstrap = q_next(online_best_[uk], k);
    } else if (batch.mask_size > 0) {
      // A terminal s' may have no valid action; its bootstrap is not used.
      const Eigen::Index best = column_argmax(q_next, k, mask_of(k));
      bootstrap = best < 0 ? 0.0 : q_next(best, k);
    } else {
      bootstrap = q_next.col(k).maxCoeff();
    }
    if (norm != nullptr && norm->enabled()) bootstrap = norm->denormalize(bootstrap);
    const double discount = discounts_[batch.steps[uk]];
    y(0, k) =
        static_cast<float>(batch.rewards[uk] + (batch.terminal[uk] ? 0.0 : discount * bootstrap));
  }
}

void TargetUpdater::after_update(const nn::Network<float>& online,
                                 nn::Network<float>& target) const {
  if (tau > 0) target.soft_update_from(online, static_cast<float>(tau));
}

void TargetUpdater::after_tick(long long tick, const nn::Network<float>& online,
                               nn::Network<float>& target) const {
  if (tau <= 0 && hard_every > 0 && tick % hard_every == 0) target.copy_params_from(online);
}

double UpdateStats::Window::mean_loss() const {
  if (updates == 0) return std::numeric_limits<double>::quiet_NaN();
  return loss * (1.0 / static_cast<double>(updates));
}

double UpdateStats::Window::mean_td(int batch_size) const {
  if (updates == 0) return std::numeric_limits<double>::quiet_NaN();
  return td * (1.0 / static_cast<double>(updates)) / static_cast<double>(batch_size);
}

double UpdateStats::Window::mean_q(int batch_size) const {
  if (updates == 0) return std::numeric_limits<double>::quiet_NaN();
  return q * (1.0 / static_cast<double>(updates)) / static_cast<double>(batch_size);
}

std::vector<CurveWriter::Column> UpdateStats::training_columns() {
  using Col = CurveWriter::Column;
  return {Col{"updates", CurveWriter::ColumnKind::Int}, Col{"loss"}, Col{"td_error_abs_mean"},
          Col{"q_mean"}, Col{"grad_norm"}};
}

void UpdateStats::take_training(int batch_size, std::vector<double>& row) {
  const Window& w = training_;
  row.insert(row.end(), {static_cast<double>(w.updates), w.mean_loss(), w.mean_td(batch_size),
                         w.mean_q(batch_size),
                         w.grad_norms > 0 ? w.grad_norm / static_cast<double>(w.grad_norms)
                                          : std::numeric_limits<double>::quiet_NaN()});
  training_ = Window();
}

std::vector<CurveWriter::Column> QCurve::columns() {
  using Col = CurveWriter::Column;
  using K = CurveWriter::ColumnKind;
  return {Col{"step", K::Int},     Col{"episode", K::Int},
          Col{"eval_return_mean"}, Col{"eval_return_std"},
          Col{"train_return"},     Col{"loss"},
          Col{"epsilon"},          Col{"td_error_abs_mean"},
          Col{"q_mean"},           Col{"beta"},
          Col{"policy_value"}};
}

std::array<double, QCurve::kColumns> QCurve::row(const Point& p, const UpdateStats& stats,
                                                 int batch_size) {
  return {static_cast<double>(p.step),
          static_cast<double>(p.episode),
          p.evaluation.return_mean,
          p.evaluation.return_std,
          p.train_return,
          stats.mean_loss(),
          p.epsilon,
          stats.mean_td_error(batch_size),
          stats.mean_q(batch_size),
          p.beta,
          p.policy_value};
}

}  // namespace marl::rl

namespace marl::rl {

ReferenceDef ReferenceDef::resolve(bool exact_available) const {
  ReferenceDef r = *this;
  if (r.kind == Kind::Auto) r.kind = exact_available ? Kind::Optimum : Kind::None;
  return r;
}

ConvergenceJudge::ConvergenceJudge(ReferenceDef reference, double optimal_value)
    : def_(reference), reference_(std::numeric_limits<double>::quiet_NaN()) {
  if (def_.kind == ReferenceDef::Kind::Auto) {
    throw std::logic_error("ConvergenceJudge: resolve the reference first");
  }
  if (def_.kind == ReferenceDef::Kind::Optimum) {
    if (!std::isfinite(optimal_value)) {
      throw std::logic_error("reference optimum without an exact model");
    }
    reference_ = optimal_value;
  } else if (def_.kind == ReferenceDef::Kind::Value) {
    reference_ = def_.value;
  }
}

void ConvergenceJudge::add(long long step, double policy_value, double eval_return) {
  record_.add(step, def_.kind == ReferenceDef::Kind::Optimum ? policy_value : eval_return);
}

long long ConvergenceJudge::converged_at() const {
  return std::isfinite(reference_)
             ? record_.steps_to_convergence(reference_, def_.absolute(reference_))
             : -1;
}

void ConvergenceJudge::set_metrics(RunContext& ctx) const {
  // With nothing to judge against (a UAV mission, a scripted baseline) the run is neither
  // converged nor not: both keys are left out. A judged run that did not converge has
  // converged false and no steps_to_convergence (a number where there is one, never a string).
  if (!std::isfinite(reference_)) return;
  const long long at = converged_at();
  ctx.set_metric(def_.kind == ReferenceDef::Kind::Optimum ? "optimal_value" : "reference_return",
                 reference_);
  if (at >= 0) ctx.set_metric("steps_to_convergence", static_cast<std::int64_t>(at));
  ctx.set_metric("converged", at >= 0);
}

std::string ConvergenceJudge::report() const {
  if (!std::isfinite(reference_)) return " (no reference: convergence not judged)";
  const long long at = converged_at();
  std::ostringstream out;
  out << " (reference " << reference_ << "; "
      << (at >= 0 ? "within " + std::to_string(def_.absolute(reference_)) + " from step " +
                        std::to_string(at)
                  : std::string("not converged"))
      << ")";
  return out.str();
}

void RewardScaler::observe(int copy, double reward, bool episode_end) {
  if (!enabled_) return;
  double& ret = returns_[static_cast<std::size_t>(copy)];
  ret = gamma_ * ret + reward;
  moments_.add(ret);
  if (episode_end) ret = 0;
}

double RewardScaler::scale() const {
  return enabled_ ? 1.0 / moments_.sd_or_one() : 1.0;
}

void RewardScaler::state(StateArchive& a) {
  a.vector(returns_);
  a.values(moments_.count, moments_.mean, moments_.m2);
}

double ValueNormalizer::sd() const {
  return enabled_ ? moments_.sd_or_one() : 1.0;
}

ValueNormalizer::Rescale ValueNormalizer::observe(std::span<const double> targets) {
  if (!enabled_) return {};
  const double mean_before = mean(), sd_before = sd();
  for (double y : targets) moments_.add(y);
  // sd' v' + mu' = sd v + mu for every v: v' = (sd / sd') v + (mu - mu') / sd'.
  return {static_cast<float>(sd_before / sd()), static_cast<float>((mean_before - mean()) / sd())};
}

void ValueNormalizer::update(std::span<const double> targets, nn::Network<float>& critic,
                             nn::Network<float>* other) {
  if (!enabled_) return;
  const Rescale r = observe(targets);
  critic.rescale_output(r.scale, r.shift);
  if (other != nullptr) other->rescale_output(r.scale, r.shift);
}

void ValueNormalizer::state(StateArchive& a) {
  a.values(moments_.count, moments_.mean, moments_.m2);
}

}  // namespace marl::rl
