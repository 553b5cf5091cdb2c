#include "rl/convergence.hpp"
#include "rl/learner_parts.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/sections.hpp"
#include "nn/topology.hpp"

namespace marl::rl {
namespace {

TEST(EpsilonSchedule, LinearAndExponentialFollowTheirFormulas) {
  const EpsilonSchedule linear{1.0, 0.1, 100, false};
  EXPECT_DOUBLE_EQ(linear.at(0), 1.0);
  EXPECT_DOUBLE_EQ(linear.at(50), 0.55);
  EXPECT_DOUBLE_EQ(linear.at(100), 0.1);
  EXPECT_DOUBLE_EQ(linear.at(1000), 0.1);
  const EpsilonSchedule exponential{1.0, 0.01, 100, true};
  EXPECT_NEAR(exponential.at(50), 0.1, 1e-12);  // the geometric midpoint of 1 and 0.01
  EXPECT_NEAR(exponential.at(100), 0.01, 1e-12);
  const EpsilonSchedule constant{0.3, 0.3, 0, false};
  EXPECT_DOUBLE_EQ(constant.at(7), 0.3);
}

// A decay given as a fraction spans that share of the updates the learner counts, rounded, and
// the rate reaches its final value there; a decay in updates is kept as given.
TEST(LearningRateDecay, AFractionSpansThatShareOfTheRunsUpdates) {
  const SectionValues sections;
  nn::OptimizerDef half;
  half.learning_rate = 1e-3;
  half.final_learning_rate = 1e-5;
  half.decay_fraction = 0.5;
  fit_learning_rate_decay(half, 1001, sections);
  EXPECT_EQ(half.decay_steps, 501);  // 500.5 rounds to the nearest, away from zero
  EXPECT_NEAR(half.learning_rate_at(501), 1e-5, 1e-15);
  EXPECT_GT(half.learning_rate_at(500), 1e-5);
  nn::OptimizerDef tiny = half;
  tiny.decay_fraction = 1e-6;
  fit_learning_rate_decay(tiny, 1000, sections);
  EXPECT_EQ(tiny.decay_steps, 1);  // never a zero-length (constant) schedule
  nn::OptimizerDef steps;
  steps.learning_rate = 1e-3;
  steps.final_learning_rate = 1e-5;
  steps.decay_steps = 800;
  fit_learning_rate_decay(steps, 1000, sections);
  EXPECT_EQ(steps.decay_steps, 800);
  EXPECT_EQ(fraction_of(0.375, 4000), 1500);
}

// A linear network (no hidden layer) on a 1-number input: Q_a(x) = w_a x + b_a.
std::unique_ptr<nn::Network<float>> linear_q(std::vector<float> weights, std::vector<float> bias) {
  auto net = std::make_unique<nn::Network<float>>(nn::NetworkDef{}, nn::Shape{1, 1, 1},
                                                  static_cast<int>(weights.size()));
  auto& p = net->params();
  for (std::size_t a = 0; a < weights.size(); ++a) {
    p[static_cast<Eigen::Index>(a)] = weights[a];
    p[static_cast<Eigen::Index>(weights.size() + a)] = bias[a];
  }
  return net;
}

TransitionBatch two_transitions() {
  TransitionBatch batch(1, 2);
  batch.next_observations()(0, 0) = 1.0f;
  batch.next_observations()(0, 1) = 2.0f;
  batch.rewards = {0.5f, -1.0f};
  batch.terminal = {0, 1};
  batch.actions = {0, 1};
  return batch;
}

// Targets by hand: online Q(s') = (x, -x + 3), target Q(s') = (2x, x).
TEST(TdTarget, PlainAndDoubleTargetsMatchTheirDefinitions) {
  auto online = linear_q({1.0f, -1.0f}, {0.0f, 3.0f});
  auto target = linear_q({2.0f, 1.0f}, {0.0f, 0.0f});
  const TransitionBatch batch = two_transitions();
  nn::Matrix<float> y(1, 2);
  TdTarget(0.9, false).compute(*online, *target, batch, y);
  EXPECT_FLOAT_EQ(y(0, 0), 0.5f + 0.9f * 2.0f);  // max(2, 1)
  EXPECT_FLOAT_EQ(y(0, 1), -1.0f);               // terminal: no bootstrap
  // Double DQN: a* = argmax online = action 1 (-1 + 3 = 2 > 1), valued by the target: 1.
  TdTarget(0.9, true).compute(*online, *target, batch, y);
  EXPECT_FLOAT_EQ(y(0, 0), 0.5f + 0.9f * 1.0f);
  EXPECT_FLOAT_EQ(y(0, 1), -1.0f);
}

// A transition summing three rewards bootstraps with gamma^3 (n-step returns), the others with
// gamma: the one-step target of the first transition above, at 0.9^3.
TEST(TdTarget, AnNStepTransitionBootstrapsWithGammaToTheN) {
  auto online = linear_q({1.0f, -1.0f}, {0.0f, 3.0f});
  auto target = linear_q({2.0f, 1.0f}, {0.0f, 0.0f});
  TransitionBatch batch = two_transitions();
  batch.steps = {3, 1};
  batch.terminal = {0, 0};
  nn::Matrix<float> y(1, 2);
  TdTarget(0.9, false).compute(*online, *target, batch, y);
  EXPECT_FLOAT_EQ(y(0, 0), static_cast<float>(0.5 + 0.9 * 0.9 * 0.9 * 2.0));
  EXPECT_FLOAT_EQ(y(0, 1), static_cast<float>(-1.0 + 0.9 * 4.0));  // max(4, 2) at s' = 2
}

// With the masks of s' the bootstrap maximises over the valid actions only: action 0 (Q 2, the
// larger) forbidden in the first s' leaves action 1 (Q 1), for both target kinds.
TEST(TdTarget, MaximisesOverTheActionsValidInTheNextState) {
  auto online = linear_q({1.0f, -1.0f}, {0.0f, 3.0f});
  auto target = linear_q({2.0f, 1.0f}, {0.0f, 0.0f});
  TransitionBatch batch = two_transitions();
  batch.mask_size = 2;
  batch.next_masks = {0, 1, 0, 0};  // s'_0: only action 1; s'_1 (terminal): none
  nn::Matrix<float> y(1, 2);
  TdTarget(0.9, false).compute(*online, *target, batch, y);
  EXPECT_FLOAT_EQ(y(0, 0), 0.5f + 0.9f * 1.0f);
  EXPECT_FLOAT_EQ(y(0, 1), -1.0f);
  // Double DQN: online argmax among the valid ones; here online prefers 1 anyway, so make it
  // prefer the forbidden one: online Q(s') = (x + 5, x).
  auto online0 = linear_q({1.0f, 1.0f}, {5.0f, 0.0f});
  TdTarget(0.9, true).compute(*online0, *target, batch, y);
  EXPECT_FLOAT_EQ(y(0, 0), 0.5f + 0.9f * 1.0f);
}

TEST(TargetUpdater, HardCopiesOnTheTickAndPolyakAveragesPerUpdate) {
  auto online = linear_q({1.0f, 1.0f}, {1.0f, 1.0f});
  auto target = linear_q({0.0f, 0.0f}, {0.0f, 0.0f});
  const TargetUpdater hard{0.0, 10};
  hard.after_update(*online, *target);
  hard.after_tick(9, *online, *target);
  EXPECT_FLOAT_EQ(target->params()[0], 0.0f);
  hard.after_tick(10, *online, *target);
  EXPECT_FLOAT_EQ(target->params()[0], 1.0f);

  auto soft_target = linear_q({0.0f, 0.0f}, {0.0f, 0.0f});
  const TargetUpdater polyak{0.25, 10};
  polyak.after_tick(10, *online, *soft_target);  // no hard copies with tau > 0
  EXPECT_FLOAT_EQ(soft_target->params()[0], 0.0f);
  polyak.after_update(*online, *soft_target);
  polyak.after_update(*online, *soft_target);
  EXPECT_FLOAT_EQ(soft_target->params()[0], 1.0f - 0.75f * 0.75f);
}

TEST(TransitionBatch, GathersTheSampledTransitions) {
  ReplayDef def;
  def.capacity = 4;
  Replay replay(def, 2, 2);
  for (int i = 0; i < 4; ++i) {
    const float o[] = {static_cast<float>(i), 10.0f + i}, n[] = {-1.0f * i, 0.5f};
    const std::uint8_t mask[] = {i == 2 ? std::uint8_t{1} : std::uint8_t{0},
                                 i == 0 ? std::uint8_t{1} : std::uint8_t{0}};
    replay.add(o, i, 0.25f * i, n, i == 2, mask);
  }
  TransitionBatch batch(2, 2);
  const std::size_t indices[] = {2, 0};
  batch.gather(replay, indices);
  EXPECT_EQ(batch.observations()(1, 0), 12.0f);
  EXPECT_EQ(batch.next_observations()(0, 0), -2.0f);
  EXPECT_EQ(batch.actions, (std::vector<int>{2, 0}));
  EXPECT_EQ(batch.rewards, (std::vector<float>{0.5f, 0.0f}));
  EXPECT_EQ(batch.terminal, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(batch.mask_size, 2u);
  EXPECT_EQ(batch.next_masks, (std::vector<std::uint8_t>{1, 0, 0, 1}));
}

TEST(UpdateStats, MeansPerUpdateAndPerSample) {
  UpdateStats stats;
  EXPECT_TRUE(std::isnan(stats.mean_loss()));
  stats.add_loss(1.0);
  stats.add_sample(-2.0, 4.0);
  stats.add_sample(1.0, 2.0);
  stats.count_update();
  stats.add_loss(3.0);
  stats.count_update();
  EXPECT_DOUBLE_EQ(stats.mean_loss(), 2.0);
  EXPECT_DOUBLE_EQ(stats.mean_td_error(2), 3.0 / 2 / 2);
  EXPECT_DOUBLE_EQ(stats.mean_q(2), 6.0 / 2 / 2);
  stats.reset();
  EXPECT_EQ(stats.updates(), 0);
}

// The curve's window and train.csv's are apart: each starts afresh at its own rows.
TEST(UpdateStats, TheCurvesAndTheTrainingWindowsStartAfreshApart) {
  UpdateStats stats;
  stats.add_loss(1.0);
  stats.add_sample(-2.0, 4.0);
  stats.add_grad_norm(3.0);
  stats.add_grad_norm(std::nan(""));  // not measured: not counted
  stats.count_update();
  stats.reset();  // a curve row
  stats.add_loss(3.0);
  stats.add_sample(1.0, 2.0);
  stats.add_grad_norm(5.0);
  stats.count_update();
  EXPECT_DOUBLE_EQ(stats.mean_loss(), 3.0);
  std::vector<double> row;
  stats.take_training(1, row);
  ASSERT_EQ(row.size(), UpdateStats::training_columns().size());
  EXPECT_EQ(row, (std::vector<double>{2, 2.0, 1.5, 3.0, 4.0}));
  EXPECT_DOUBLE_EQ(stats.mean_loss(), 3.0);  // the curve's window is untouched
  row.clear();
  stats.take_training(1, row);
  EXPECT_EQ(row[0], 0);
  for (std::size_t k = 1; k < row.size(); ++k) EXPECT_TRUE(std::isnan(row[k])) << k;
}

TEST(QCurve, RowsFollowTheColumns) {
  const auto columns = QCurve::columns();
  ASSERT_EQ(columns.size(), static_cast<std::size_t>(QCurve::kColumns));
  EXPECT_EQ(columns[0].name, "step");
  EXPECT_EQ(columns[5].name, "loss");
  EXPECT_EQ(columns[10].name, "policy_value");
  UpdateStats stats;
  stats.add_loss(0.5);
  stats.add_sample(-1.0, 3.0);
  stats.count_update();
  QCurve::Point point;
  point.step = 100;
  point.episode = 4;
  point.evaluation.return_mean = 0.25;
  point.epsilon = 0.1;
  const auto row = QCurve::row(point, stats, 1);
  EXPECT_EQ(row[0], 100.0);
  EXPECT_EQ(row[1], 4.0);
  EXPECT_EQ(row[2], 0.25);
  EXPECT_TRUE(std::isnan(row[4]));  // no training episode finished
  EXPECT_EQ(row[5], 0.5);
  EXPECT_EQ(row[6], 0.1);
  EXPECT_EQ(row[7], 1.0);
  EXPECT_EQ(row[8], 3.0);
  EXPECT_TRUE(std::isnan(row[9]));  // uniform replay has no beta
}

}  // namespace
}  // namespace marl::rl

namespace marl::rl {
namespace {

// Converged from the first evaluation after which every one stays within the tolerance; a
// relative tolerance is a fraction of |reference|.
// Welford's running moments against the two-pass formula.
TEST(RunningMoments, MatchTheTwoPassMeanAndVariance) {
  const std::vector<double> xs = {3, -1, 4, 1e6 + 1, 5, -9, 2.5};
  RunningMoments m;
  for (double x : xs) m.add(x);
  double mean = 0;
  for (double x : xs) mean += x / static_cast<double>(xs.size());
  double var = 0;
  for (double x : xs) var += (x - mean) * (x - mean) / static_cast<double>(xs.size());
  EXPECT_EQ(m.count, 7);
  EXPECT_NEAR(m.mean, mean, 1e-9);
  EXPECT_NEAR(m.variance(), var, 1e-9 * var);
}

// The scale is 1 / sd of every copy's discounted returns, each copy's return its own and reset
// at its episode's end (by hand: gamma 0.5, copy 0 earning 1, 2, 3 | 4, copy 1 earning 10, 10).
TEST(RewardScaler, DividesByTheSdOfEachCopysDiscountedReturn) {
  RewardScaler scaler(true, 0.5, 2);
  EXPECT_EQ(scaler.scale(), 1.0);  // nothing seen yet
  scaler.observe(0, 1, false);     // R0 = 1
  scaler.observe(1, 10, false);    // R1 = 10
  scaler.observe(0, 2, false);     // R0 = 2.5
  scaler.observe(1, 10, true);     // R1 = 15, then the episode ends
  scaler.observe(0, 3, true);      // R0 = 4.25, then the episode ends
  scaler.observe(0, 4, false);     // R0 = 4 (a new episode)
  const std::vector<double> returns = {1, 10, 2.5, 15, 4.25, 4};
  double mean = 0, var = 0;
  for (double x : returns) mean += x / 6;
  for (double x : returns) var += (x - mean) * (x - mean) / 6;
  EXPECT_NEAR(scaler.scale(), 1 / std::sqrt(var), 1e-12);
  // Saved and restored, it goes on as if never stopped.
  StateWriter w;
  StateArchive save(w);
  scaler.state(save);
  RewardScaler restored(true, 0.5, 2);
  StateReader r(w.bytes(), "test");
  StateArchive load(r);
  restored.state(load);
  scaler.observe(0, 1, false);
  restored.observe(0, 1, false);
  EXPECT_EQ(restored.scale(), scaler.scale());
}

// Rewards 100 times larger give the same scaled rewards; off, or with every return the same,
// the scale is 1.
TEST(RewardScaler, MakesTheScaledRewardsIndependentOfTheRewardsUnits) {
  RewardScaler small(true, 0.9, 1), large(true, 0.9, 1), off(false, 0.9, 1), flat(true, 0.9, 1);
  for (int t = 0; t < 50; ++t) {
    const double r = std::sin(t) - 0.3;
    small.observe(0, r, t % 7 == 6);
    large.observe(0, 100 * r, t % 7 == 6);
    off.observe(0, 100 * r, false);
    flat.observe(0, 0, false);
    if (t > 0) {  // two returns
      EXPECT_NEAR(100 * r * large.scale(), r * small.scale(), 1e-9);
    }
  }
  EXPECT_EQ(off.scale(), 1.0);
  EXPECT_EQ(flat.scale(), 1.0);
}

// PopArt: the statistics are the targets' mean and sd, and an update of them leaves the critic's
// values in the targets' units as they were (van Hasselt et al. 2016, "preserving outputs").
TEST(ValueNormalizer, StandardisesTheTargetsAndPreservesTheCriticsValues) {
  nn::Network<float> critic(nn::parse_network_def("{layers: [{dense: 8, activation: relu}]}"),
                            nn::Shape{2, 1, 1}, 1);
  Rng rng(5);
  critic.initialize(rng);
  nn::Matrix<float> s(2, 4);
  for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = static_cast<float>(rng.uniform());
  ValueNormalizer norm(true), off(false);
  EXPECT_EQ(norm.denormalize(0.5), 0.5);  // nothing seen: mean 0, sd 1
  const nn::Matrix<float> raw = critic.forward(s);
  std::vector<double> values(4);
  for (int k = 0; k < 4; ++k) values[static_cast<std::size_t>(k)] = norm.denormalize(raw(0, k));
  const std::vector<double> targets = {-50, 20, 3, 61};  // mean 8.5, population sd by hand
  norm.update(targets, critic);
  const double sd = std::sqrt((58.5 * 58.5 + 11.5 * 11.5 + 5.5 * 5.5 + 52.5 * 52.5) / 4);
  EXPECT_NEAR(norm.mean(), 8.5, 1e-12);
  EXPECT_NEAR(norm.sd(), sd, 1e-12);
  EXPECT_NEAR(norm.normalize(61), 52.5 / sd, 1e-12);
  const nn::Matrix<float> rescaled = critic.forward(s);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(norm.denormalize(rescaled(0, k)), values[static_cast<std::size_t>(k)], 1e-4) << k;
  }
  // Off, values pass through and the critic is left alone.
  const nn::Vector<float> params = critic.params();
  off.update(targets, critic);
  EXPECT_EQ(critic.params(), params);
  EXPECT_EQ(off.normalize(61), 61);
}

TEST(ConvergenceJudge, AbsoluteAndRelativeTolerances) {
  ReferenceDef def;
  def.kind = ReferenceDef::Kind::Optimum;
  def.tolerance = 1.0;
  ConvergenceJudge absolute(def, 60.0);
  def.relative_tolerance = 0.05;  // 3.0 of 60
  ConvergenceJudge relative(def, 60.0);
  const std::pair<long long, double> evaluations[] = {{100, 50.0}, {200, 58.0}, {300, 59.5},
                                                      {400, 56.0}, {500, 57.5}, {600, 59.2}};
  for (const auto& [step, value] : evaluations) {
    absolute.add(step, value, 0.0);
    relative.add(step, value, 0.0);
  }
  EXPECT_EQ(absolute.converged_at(), 600);
  EXPECT_EQ(relative.converged_at(), 500);  // 56 at step 400 is 4 below: outside 5%
  EXPECT_DOUBLE_EQ(def.absolute(-80.0), 4.0);
}

}  // namespace
}  // namespace marl::rl
