#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "core/algorithm.hpp"
#include "core/checkpoint.hpp"
#include "core/evaluation.hpp"
#include "core/fields.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"
#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"
#include "rl/q_network.hpp"
#include "rl/replay.hpp"
#include "rl/sequence_replay.hpp"

namespace marl::rl {

// The parts a value-based deep learner is composed of, each with its state in plain sight, so
// that a new learner (independent or factorized agents) reuses them instead of copying a loop:
// an exploration schedule, epsilon-greedy action choice, a batch gatherer, the TD target, the
// target-network updater and the learning-curve statistics.

/// `fraction` of `budget` steps, rounded to the nearest and at least one: a schedule's length.
inline long long fraction_of(double fraction, long long budget) {
  return std::max(1LL, std::llround(fraction * static_cast<double>(budget)));
}

/// Epsilon from `start` to `end` over `decay_steps` steps, linearly or geometrically, then held.
struct EpsilonSchedule {
  double start = 1.0, end = 0.05;
  long long decay_steps = 10000;
  bool exponential = false;
  /// Above 0: decay_steps is this share of the run's algorithm.total_steps (SB3's
  /// exploration_fraction), so that a shortened budget keeps the schedule's shape.
  double decay_fraction = 0;

  double at(long long step) const;
};

/// The keys of a value learner's exploration (epsilon_start, epsilon_end, epsilon_decay_steps,
/// epsilon_schedule) bound to its EpsilonSchedule member, with the check that an exponential
/// schedule starts and ends above 0.
template <class Def>
void add_epsilon_keys(Fields<Def>& f, std::type_identity_t<EpsilonSchedule Def::*> member) {
  f.add("epsilon_start", nested(member, &EpsilonSchedule::start), "exploration at the first step")
      .in_range(0, 1);
  f.add("epsilon_end", nested(member, &EpsilonSchedule::end), "exploration after the decay")
      .in_range(0, 1);
  f.add("epsilon_decay_steps", nested(member, &EpsilonSchedule::decay_steps),
        "steps from epsilon_start to epsilon_end (set by epsilon_decay_fraction where that is "
        "above 0)")
      .in_range(0, 1e10);
  f.choice("epsilon_schedule", nested(member, &EpsilonSchedule::exponential),
           {{"linear", false}, {"exponential", true}}, "shape of the decay");
  if constexpr (requires(Def d) { d.total_steps; }) {
    f.add("epsilon_decay_fraction", nested(member, &EpsilonSchedule::decay_fraction),
          "share of algorithm.total_steps from epsilon_start to epsilon_end, the decay's "
          "length following the budget; 0: epsilon_decay_steps as given")
        .in_range(0, 1);
    f.derive([member](Def& d) {
      EpsilonSchedule& e = d.*member;
      if (e.decay_fraction > 0) e.decay_steps = fraction_of(e.decay_fraction, d.total_steps);
    });
  }
  f.check([member](const Def& d, const Params& p) {
    const EpsilonSchedule& e = d.*member;
    if (e.exponential && (e.start <= 0 || e.end <= 0)) {
      p.fail("epsilon_schedule", "an exponential schedule needs epsilon_start and epsilon_end > 0");
    }
    // The resolved config writes both, agreeing; a length given against the fraction is not
    // silently overruled.
    if (e.decay_fraction > 0 && p.given("epsilon_decay_steps") &&
        p.integer("epsilon_decay_steps") != e.decay_steps) {
      p.fail("epsilon_decay_steps",
             std::to_string(p.integer("epsilon_decay_steps")) +
                 " contradicts epsilon_decay_fraction " + format_real(e.decay_fraction) + " (" +
                 std::to_string(e.decay_steps) + " steps of this run); keep one");
    }
    // A budget cut short (a sweep, a smoke run) keeps the long schedule: say what it leaves.
    if constexpr (requires { d.total_steps; }) {
      if (e.decay_fraction == 0 && e.decay_steps > d.total_steps && e.start != e.end) {
        p.warn("epsilon_decay_steps",
               std::to_string(e.decay_steps) + " is longer than the run (algorithm.total_steps " +
                   std::to_string(d.total_steps) + "): epsilon ends at " +
                   format_real(e.at(d.total_steps)) + ", not at epsilon_end " + format_real(e.end));
      }
    }
  });
}

/// The key credit bound to a bool member: train on each agent's credit (Environment::credit) in
/// place of its reward; `what` says what the learner makes of the credits.
template <class Def>
void add_credit_key(Fields<Def>& f, std::type_identity_t<bool Def::*> member,
                    const std::string& what) {
  f.add("credit", member,
        "train on each agent's credit (environments that work one out: uav_team) in place of "
        "its reward" +
            what + "; evaluation still uses the rewards");
}
/// Refuses credit: true (an InputError on the credit key) where `env` works out no credit.
void check_credit(bool credit, const Environment& env, const Params& p);

/// The learning-rate decay of a run that makes about `planned` updates (the learner's count):
/// optimizer.decay_fraction of them where that is above 0; otherwise decay_steps as given, with
/// a warning at the optimizer section where the run makes fewer than nine tenths of them (a
/// budget cut short keeps the config's long decay), saying the rate it then ends at.
void fit_learning_rate_decay(nn::OptimizerDef& optimizer, long long planned,
                             const SectionValues& sections);
/// Refuses optimizer.decay_fraction for a learner whose number of updates depends on what it
/// collects (`learner` names it), so cannot be counted from the budget.
void refuse_learning_rate_fraction(const nn::OptimizerDef& optimizer, const std::string& learner,
                                   const SectionValues& sections);

/// Running mean and variance of a stream of numbers (Welford's update, in double).
struct RunningMoments {
  long long count = 0;
  double mean = 0, m2 = 0;  ///< m2: the sum of squared deviations from the mean

  void add(double x) {
    ++count;
    const double d = x - mean;
    mean += d / static_cast<double>(count);
    m2 += d * (x - mean);
  }
  /// The population variance of what was added (0 before two values).
  double variance() const { return count > 1 ? m2 / static_cast<double>(count) : 0.0; }
  /// The standard deviation, or 1 where there is none to divide by (fewer than two values, or
  /// all equal): what a standardisation divides by.
  double sd_or_one() const {
    const double sd = std::sqrt(variance());
    return sd > 1e-8 ? sd : 1.0;
  }
};

/// Reward scaling (Engstrom et al. 2020, "Implementation matters in deep policy gradients"; the
/// reward normalisation of SB3's VecNormalize): every reward a learner trains on is divided by the
/// running standard deviation of the discounted return R <- gamma R + r of the environment copy
/// it came from (R starts at 0 with each episode), so that values and TD errors are of order one
/// whatever the reward's units. A positive constant scale leaves every policy's ranking as it is.
/// The rewards are not centred (that would change the value of ending an episode).
class RewardScaler {
 public:
  RewardScaler() = default;
  RewardScaler(bool enabled, double gamma, int copies)
      : enabled_(enabled), gamma_(gamma), returns_(static_cast<std::size_t>(copies), 0.0) {}

  bool enabled() const { return enabled_; }
  /// Counts copy `copy`'s reward `reward` of a step that ended its episode or not.
  void observe(int copy, double reward, bool episode_end);
  /// The factor the rewards are multiplied by now: 1 / sd of the returns seen (1 while scaling
  /// is off, before two returns, or while they are all the same).
  double scale() const;
  /// The returns' statistics and each copy's return so far.
  void state(StateArchive& a);

 private:
  bool enabled_ = false;
  double gamma_ = 0.99;
  std::vector<double> returns_;  ///< each copy's discounted return so far in its episode
  RunningMoments moments_;
};

/// Value normalisation by PopArt (van Hasselt et al. 2016, "Learning values across many orders
/// of magnitude"): a critic learns its targets standardised by the running mean and sd of every
/// target seen, and whenever those change its output layer is rescaled so that its values in the
/// targets' units stay what they were ("preserving outputs precisely"). Off, it passes values
/// through. A copy of a critic (a pipeline's acting one) keeps a copy of its normalizer.
class ValueNormalizer {
 public:
  explicit ValueNormalizer(bool enabled = false) : enabled_(enabled) {}

  bool enabled() const { return enabled_; }
  double mean() const { return enabled_ ? moments_.mean : 0.0; }
  /// The sd of the targets seen (1 while off, before two targets, or while they are equal).
  double sd() const;
  /// A critic's output in the targets' units, and a target in the critic's.
  double denormalize(double output) const { return sd() * output + mean(); }
  double normalize(double target) const { return (target - mean()) / sd(); }
  /// What keeps a value's meaning when the moments move: v' = scale v + shift.
  struct Rescale {
    float scale = 1, shift = 0;
  };
  /// Counts `targets` into the moments; returns how every normalized value must change for its
  /// denormalized one to stay what it was (scale 1, shift 0 while off).
  Rescale observe(std::span<const double> targets);
  /// observe() and that rescaling of `critic`'s output layer (and `other`'s, a target network of
  /// it, where given), so that their denormalized outputs do not change.
  void update(std::span<const double> targets, nn::Network<float>& critic,
              nn::Network<float>* other = nullptr);
  void state(StateArchive& a);

 private:
  bool enabled_;
  RunningMoments moments_;
};

/// The key reward_scaling bound to a bool member.
template <class Def>
void add_reward_scaling_key(Fields<Def>& f, std::type_identity_t<bool Def::*> member) {
  f.add("reward_scaling", member,
        "divide the rewards trained on by the running standard deviation of the discounted "
        "return (values and losses in those units; evaluation and the curve's returns still "
        "in the rewards'); the scale reached is the summary's reward_scale");
}

/// The `input` key of a Q-network (QInput) bound to a QInput member.
template <class Def>
void add_q_input_key(Fields<Def>& f, std::type_identity_t<QInput Def::*> member) {
  f.choice("input", member,
           {{"state", QInput::State},
            {"one_hot", QInput::OneHot},
            {"observations", QInput::Observations}},
           "what the network reads: the environment's global state, a one-hot of its tabular "
           "state, or the agents' own observations one after another (a partially observed "
           "task; observation.history stacks them)");
}

/// What makes a learner that also trains single transitions train chunks of episodes: the doc
/// lines of its sequence keys start with these (empty for a learner that only trains chunks).
struct SequenceKeysWhen {
  std::string chunks;     ///< sequence_length
  std::string burn_in;    ///< burn_in
  std::string td_lambda;  ///< td_lambda, after its own doc
};

/// The keys of training on chunks of episodes, sequence_length, burn_in and td_lambda
/// (rl::SequenceDef, rl::SequenceTargets), bound to a SequenceDef member and a lambda member.
template <class Def>
void add_sequence_keys(Fields<Def>& f, std::type_identity_t<SequenceDef Def::*> sequence,
                       std::type_identity_t<double Def::*> lambda,
                       const SequenceKeysWhen& when = {}) {
  f.add("sequence_length", nested(sequence, &SequenceDef::length),
        when.chunks +
            "steps of the chunks trained (by backpropagation through time with a gru), cut "
            "from each episode's start; 0: whole episodes (the environment's step limit)")
      .in_range(0, 10000);
  f.add("burn_in", nested(sequence, &SequenceDef::burn_in),
        when.burn_in +
            "earlier steps of the episode run before a chunk to rebuild the recurrent "
            "states, without gradient (0: each chunk starts from a zero state)")
      .in_range(0, 10000);
  f.add("td_lambda", lambda,
        "lambda of TD(lambda) targets within each chunk (uncorrected lambda-returns from "
        "the chunk's end; 1: the chunk's whole return); 0: n_step returns" +
            when.td_lambda)
      .in_range(0, 1);
}

/// The keys of the TD loss (loss, huber_delta) bound to a LossDef member.
template <class Def>
void add_loss_keys(Fields<Def>& f, std::type_identity_t<nn::LossDef Def::*> member) {
  f.choice("loss", nested(member, &nn::LossDef::kind),
           {{"mse", nn::LossKind::SquaredError}, {"huber", nn::LossKind::Huber}},
           "squared error (eq. 4.14) or Huber");
  f.add("huber_delta", nested(member, &nn::LossDef::huber_delta),
        "huber: where the loss turns linear")
      .greater_than(0);
}

/// gamma^k for k in [0, kMaxSteps], each the previous times gamma (so [1] is gamma itself and
/// an n-step window's running discounts are the same doubles).
std::vector<double> discount_powers(double gamma);

/// Refuses (InputError on max_joint_actions) an environment whose joint action space is larger
/// than `max_joint_actions`, for a `learner` with one output per joint action.
void check_joint_actions(const Environment& env, double max_joint_actions, const char* learner,
                         const Params& p);
/// A uniformly random joint action of the network's output.
int random_joint_action(const QNetwork& q, Rng& rng);
/// A uniformly random joint action among those valid in `env`'s state where it forbids masked
/// actions, else among all (epsilon_greedy's exploring draw).
int exploring_action(const QNetwork& q, const Environment& env, Rng& rng);
/// With probability epsilon a random joint action, else the greedy one.
int epsilon_greedy(QNetwork& q, const Environment& env, double epsilon, Rng& rng);

/// One evaluation during training: the greedy policy's returns over evaluation.episodes episodes
/// on the run's evaluation instance (RunContext::evaluation_env), from the start of the
/// "evaluation" stream, so every evaluation sees the same episodes and the curve moves with the
/// policy rather than with evaluation noise.
ReturnStats evaluate_greedy(RunContext& ctx, const JointPolicy& greedy, double gamma);

/// Replicas of a Q-network for the other threads of an evaluation, kept between evaluations
/// (their parameters are refreshed from the network each time).
class GreedyReplicas {
 public:
  /// The greedy policy of each of `count` workers: `q` itself for the first, replicas with its
  /// current parameters for the others.
  std::vector<JointPolicy> policies(QNetwork& q, std::size_t count);

 private:
  std::vector<std::unique_ptr<QNetwork>> replicas_;
};

/// evaluate_greedy of a Q-network's greedy policy on RunContext::threads() threads (the
/// network and its replicas), the same numbers for any thread count.
ReturnStats evaluate_greedy(RunContext& ctx, QNetwork& q, GreedyReplicas& replicas, double gamma);

/// A minibatch of transitions copied out of a replay memory: one column per transition.
struct TransitionBatch {
  /// s in the first size() columns, s' in the next size(): the online network of double DQN
  /// takes both in one forward, for the loss and for the argmax of the target.
  nn::Matrix<float> states;
  std::vector<int> actions;
  std::vector<float> rewards;
  std::vector<std::uint8_t> terminal;
  std::vector<std::uint8_t> steps;  ///< the rewards each reward sums (n-step returns)
  /// The actions valid in each s' (mask_size x batch, column-major), when the replay keeps them.
  std::vector<std::uint8_t> next_masks;
  std::size_t mask_size = 0;

  TransitionBatch(int observation_size, int batch_size);
  Eigen::Index size() const { return states.cols() / 2; }
  auto observations() { return states.leftCols(size()); }
  auto observations() const { return states.leftCols(size()); }
  auto next_observations() { return states.rightCols(size()); }
  auto next_observations() const { return states.rightCols(size()); }
  /// Copies the transitions `indices` of `replay` (as many as the batch holds).
  void gather(const Replay& replay, std::span<const std::size_t> indices);
};

/// The TD target y = r + gamma^k * Q_target(s', a*) (0 at termination) of a transition summing
/// k rewards (k = 1 but for n-step returns, rl/n_step.hpp), with a* the target's argmax or, for
/// double DQN, the online network's (van Hasselt et al. 2016), over the actions valid in s' when
/// the batch has their masks.
class TdTarget {
 public:
  TdTarget(double gamma, bool double_q) : discounts_(discount_powers(gamma)), double_q_(double_q) {}

  /// Writes y (1 x batch). Truncation is not termination: the batch's `terminal` flags only
  /// stop the bootstrap of transitions that really ended.
  void compute(nn::Network<float>& online, nn::Network<float>& target, const TransitionBatch& batch,
               nn::Matrix<float>& y) const;
  /// The same with the online network's Q(s', .) (actions x batch) already computed, as the
  /// right half of its forward of `batch.states`; read only for double DQN. Where the networks
  /// learn PopArt-normalised values, `norm` turns the target's output into the rewards' units.
  void compute(nn::ConstRef<float> online_next, nn::Network<float>& target,
               const TransitionBatch& batch, nn::Matrix<float>& y,
               const ValueNormalizer* norm = nullptr) const;
  bool double_q() const { return double_q_; }

 private:
  std::vector<double> discounts_;  ///< [k]: gamma^k
  bool double_q_;
  mutable std::vector<int> online_best_;  ///< scratch of double_q
};

/// Keeps a target network behind the online one: Polyak averaging after every update when tau
/// > 0, else a hard copy every `hard_every` ticks of the caller's clock (DQN: environment steps).
struct TargetUpdater {
  double tau = 0.0;
  long long hard_every = 500;

  void after_update(const nn::Network<float>& online, nn::Network<float>& target) const;
  void after_tick(long long tick, const nn::Network<float>& online,
                  nn::Network<float>& target) const;
};

/// The keys target_update and tau bound to a TargetUpdater member.
template <class Def>
void add_target_keys(Fields<Def>& f, std::type_identity_t<TargetUpdater Def::*> member) {
  f.add("target_update", nested(member, &TargetUpdater::hard_every),
        "hard target copy every this many steps (tau 0)")
      .in_range(0, 1e10);
  f.add("tau", nested(member, &TargetUpdater::tau),
        "Polyak averaging of the target per update instead, when > 0")
      .in_range(0, 1);
}

/// How a learner collects its transitions: from the run's own environment (copies = 1), or from
/// `copies` of it stepped together by `threads` threads (rl/collector.hpp), each copy on its own
/// stream, the run the same for any thread count.
struct CollectionDef {
  int copies = 1;
  int threads = 1;        ///< 0: one per core
  bool pipeline = false;  ///< a step learner's collection overlapped with its learning
};

/// The keys envs and env_threads bound to a CollectionDef member.
template <class Def>
void add_collection_keys(Fields<Def>& f, std::type_identity_t<CollectionDef Def::*> member) {
  f.add("envs", nested(member, &CollectionDef::copies), "environment copies stepped together")
      .in_range(1, 1024);
  f.add("env_threads", nested(member, &CollectionDef::threads),
        "threads stepping the copies (0: one per core; the results do not change)")
      .in_range(0, 1024);
}

/// The key pipeline bound to a CollectionDef member (the learners stepped by rl::StepLearner).
template <class Def>
void add_pipeline_key(Fields<Def>& f, std::type_identity_t<CollectionDef Def::*> member) {
  f.add("pipeline", nested(member, &CollectionDef::pipeline),
        "collect round k + 1 while learning from round k, on the policy one round old (two "
        "threads where experiment.threads allows; the results do not depend on it)");
}

/// The training statistics of a Q-learner in two windows: since the last curve row (curves.csv)
/// and since the last row of train.csv; each is a mean loss per update and mean |TD error| and
/// Q(s, a) per sampled transition, and train.csv's also the mean gradient norm per optimizer step.
class UpdateStats {
 public:
  /// Losses are added as they come (one per gradient pass, already divided by the passes).
  void add_loss(double loss) {
    curve_.loss += loss;
    training_.loss += loss;
  }
  void count_update() {
    ++curve_.updates;
    ++training_.updates;
  }
  void add_sample(double td_error, double q) {
    for (Window* w : {&curve_, &training_}) {
      w->td += std::abs(td_error);
      w->q += q;
    }
  }
  /// The L2 norm of one optimizer step's gradient (all the learner's networks together); NaN
  /// (not measured) is not counted.
  void add_grad_norm(double norm) {
    if (std::isnan(norm)) return;
    training_.grad_norm += norm;
    ++training_.grad_norms;
  }
  /// Updates since the last curve row.
  long long updates() const { return curve_.updates; }
  /// Means since the last curve row; NaN when no update happened since.
  double mean_loss() const { return curve_.mean_loss(); }
  double mean_td_error(int batch_size) const { return curve_.mean_td(batch_size); }
  double mean_q(int batch_size) const { return curve_.mean_q(batch_size); }
  /// Starts the curve's window afresh.
  void reset() { curve_ = Window(); }

  /// train.csv's columns of these statistics: updates, loss, td_error_abs_mean, q_mean,
  /// grad_norm.
  static std::vector<CurveWriter::Column> training_columns();
  /// Appends the training window's values in those columns and starts it afresh.
  void take_training(int batch_size, std::vector<double>& row);

 private:
  struct Window {
    double loss = 0, td = 0, q = 0, grad_norm = 0;
    long long updates = 0, grad_norms = 0;
    double mean_loss() const;
    double mean_td(int batch_size) const;
    double mean_q(int batch_size) const;
  };
  Window curve_, training_;
};

/// The L2 norm of the gradients of several optimizers' last steps taken together (NaN where one
/// was not measured).
template <class Optimizers>
double joint_grad_norm(const Optimizers& optimizers) {
  double squares = 0;
  for (const auto& optimizer : optimizers) {
    const double norm = optimizer->last_norm();
    squares += norm * norm;
  }
  return std::sqrt(squares);
}

/// The learning curve of a value-based learner (curves.csv): the columns, and one row per
/// evaluation from the update statistics and the evaluation.
struct QCurve {
  /// What one row reports besides the update statistics.
  struct Point {
    long long step = 0;      ///< environment steps so far
    long long episode = 0;   ///< training episodes finished
    ReturnStats evaluation;  ///< the greedy policy's evaluation
    double train_return = std::numeric_limits<double>::quiet_NaN();  ///< last training episode
    double epsilon = 0;                                              ///< exploration now
    double beta = std::numeric_limits<double>::quiet_NaN();          ///< IS exponent (prioritized)
    double policy_value = std::numeric_limits<double>::quiet_NaN();  ///< exact, where known
  };
  static constexpr int kColumns = 11;

  /// step, episode, eval_return_mean, eval_return_std, train_return, loss, epsilon,
  /// td_error_abs_mean, q_mean, beta, policy_value.
  static std::vector<CurveWriter::Column> columns();
  /// The row of `point`, with the means of `stats` over batches of `batch_size`.
  static std::array<double, kColumns> row(const Point& point, const UpdateStats& stats,
                                          int batch_size);
};

}  // namespace marl::rl
