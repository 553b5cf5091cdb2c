// The library learns: known optimizer steps, a smooth regression and XOR.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"

namespace marl::nn {
namespace {

TEST(Optimizer, FirstStepsFollowTheirFormulas) {
  const Vector<double> g = (Vector<double>(3) << 0.5, -2.0, 1e-3).finished();
  {
    // Adam's bias correction makes the first step lr * g / (|g| + eps): nearly lr * sign(g).
    OptimizerDef def;
    def.kind = OptimizerKind::Adam;
    def.learning_rate = 0.1;
    Optimizer<double> opt(def, 3);
    Vector<double> p = Vector<double>::Zero(3), grads = g;
    opt.step(p, grads);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(p[i], -0.1 * g[i] / (std::abs(g[i]) + 1e-8), 1e-15);
    }
  }
  {
    // RMSProp: s = (1 - rho) g^2, step lr g / (sqrt(s) + eps).
    OptimizerDef def;
    def.kind = OptimizerKind::RmsProp;
    def.learning_rate = 0.01;
    def.rho = 0.9;
    Optimizer<double> opt(def, 3);
    Vector<double> p = Vector<double>::Zero(3), grads = g;
    opt.step(p, grads);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(p[i], -0.01 * g[i] / (std::sqrt(0.1 * g[i] * g[i]) + 1e-8), 1e-15);
    }
  }
  {
    // SGD with momentum 0.9, the same gradient twice: v1 = g, v2 = 1.9 g; p = -lr (v1 + v2).
    OptimizerDef def;
    def.kind = OptimizerKind::Sgd;
    def.learning_rate = 0.5;
    def.momentum = 0.9;
    Optimizer<double> opt(def, 3);
    Vector<double> p = Vector<double>::Zero(3), grads = g;
    opt.step(p, grads);
    grads = g;
    opt.step(p, grads);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], -0.5 * 2.9 * g[i], 1e-15);
  }
}

TEST(Optimizer, ClipsTheGlobalGradientNorm) {
  Vector<double> g = (Vector<double>(2) << 3.0, 4.0).finished();
  EXPECT_DOUBLE_EQ(clip_gradient_norm(g, 1.0), 5.0);
  EXPECT_NEAR(g.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(g[0] / g[1], 0.75);
  Vector<double> small = (Vector<double>(2) << 0.3, 0.4).finished();
  clip_gradient_norm(small, 1.0);
  EXPECT_DOUBLE_EQ(small[0], 0.3);
  // Through the optimizer: plain SGD with clip_norm 1 moves by exactly lr along -g / |g|.
  OptimizerDef def;
  def.kind = OptimizerKind::Sgd;
  def.learning_rate = 0.1;
  def.clip_norm = 1.0;
  Optimizer<double> opt(def, 2);
  Vector<double> p = Vector<double>::Zero(2), grads = (Vector<double>(2) << 30.0, 40.0).finished();
  EXPECT_DOUBLE_EQ(opt.step(p, grads), 50.0);
  EXPECT_NEAR(p[0], -0.06, 1e-15);
  EXPECT_NEAR(p[1], -0.08, 1e-15);
}

// The training statistics' gradient norm: measured without clipping it is |g| and the step is
// the one an unmeasured optimizer takes; unmeasured, it costs nothing and is NaN.
TEST(Optimizer, MeasuresTheGradientNormWithoutChangingTheStep) {
  OptimizerDef def;
  def.kind = OptimizerKind::Adam;
  Optimizer<double> measured(def, 2), plain(def, 2);
  measured.measure_norm(true);
  Vector<double> p = Vector<double>::Zero(2), q = Vector<double>::Zero(2);
  for (int t = 1; t <= 3; ++t) {
    Vector<double> g = (Vector<double>(2) << 3.0 * t, 4.0 * t).finished(), h = g;
    EXPECT_DOUBLE_EQ(measured.step(p, g), 5.0 * t);
    EXPECT_DOUBLE_EQ(measured.last_norm(), 5.0 * t);
    EXPECT_TRUE(std::isnan(plain.step(q, h)));
    EXPECT_TRUE(std::isnan(plain.last_norm()));
    EXPECT_EQ(p, q);
  }
  EXPECT_DOUBLE_EQ(measured.learning_rate(), def.learning_rate);
}

TEST(Optimizer, DecaysTheRateLinearlyThenHoldsIt) {
  // The rate of update t is lr + (final - lr) min(1, t / decay_steps); SGD on a constant
  // gradient 1 moves by exactly that rate each update.
  OptimizerDef def;
  def.kind = OptimizerKind::Sgd;
  def.learning_rate = 1.0;
  def.decay_steps = 4;
  def.final_learning_rate = 0.0;
  EXPECT_DOUBLE_EQ(def.learning_rate_at(1), 0.75);
  EXPECT_DOUBLE_EQ(def.learning_rate_at(2), 0.5);
  EXPECT_DOUBLE_EQ(def.learning_rate_at(4), 0.0);
  def.final_learning_rate = 0.2;
  EXPECT_DOUBLE_EQ(def.learning_rate_at(100), 0.2);
  Optimizer<double> opt(def, 1);
  Vector<double> p = Vector<double>::Zero(1);
  double expected = 0;
  for (long long t = 1; t <= 6; ++t) {
    Vector<double> g = Vector<double>::Ones(1);
    opt.step(p, g);
    expected -= def.learning_rate_at(t);
    EXPECT_NEAR(p[0], expected, 1e-15) << "update " << t;
  }
  EXPECT_NEAR(p[0], -(0.8 + 0.6 + 0.4 + 0.2 + 0.2 + 0.2), 1e-15);
  def.decay_steps = 0;
  EXPECT_DOUBLE_EQ(def.learning_rate_at(10), 1.0);
}

// y = sin(x) on [-3, 3] with a 1-32-32-1 tanh network and Adam, minibatches of 64.
TEST(Training, FitsSinToSmallError) {
  Network<float> net(parse_network_def("{layers: [{dense: 32, activation: tanh}, "
                                       "{dense: 32, activation: tanh}]}"),
                     {1, 1, 1}, 1);
  Rng rng(7);
  net.initialize(rng);
  OptimizerDef def;
  def.learning_rate = 3e-3;
  Optimizer<float> opt(def, net.num_params());
  Matrix<float> x(1, 64), y(1, 64), grad(1, 64);
  for (int step = 0; step < 4000; ++step) {
    for (int i = 0; i < 64; ++i) {
      x(0, i) = static_cast<float>(6 * rng.uniform() - 3);
      y(0, i) = std::sin(x(0, i));
    }
    net.zero_grad();
    loss_and_gradient<float>({}, net.forward(x), y, {}, {}, grad);
    net.backward(grad);
    opt.step(net.params(), net.grads());
  }
  Matrix<float> grid(1, 301), truth(1, 301);
  for (int i = 0; i <= 300; ++i) {
    grid(0, i) = -3.0f + 0.02f * static_cast<float>(i);
    truth(0, i) = std::sin(grid(0, i));
  }
  const Matrix<float> prediction = net.forward(grid);
  const double mse = (prediction - truth).array().square().mean();
  EXPECT_LT(mse, 1e-3) << "mean squared error on a 301-point grid";
}

// XOR with a 2-8-1 tanh network and SGD with momentum, full batch.
TEST(Training, LearnsXor) {
  Network<double> net(parse_network_def("{layers: [{dense: 8, activation: tanh}]}"), {2, 1, 1}, 1);
  Rng rng(8);
  net.initialize(rng);
  OptimizerDef def;
  def.kind = OptimizerKind::Sgd;
  def.learning_rate = 0.1;
  def.momentum = 0.9;
  Optimizer<double> opt(def, net.num_params());
  const Matrix<double> x = (Matrix<double>(2, 4) << 0, 0, 1, 1, 0, 1, 0, 1).finished();
  const Matrix<double> y = (Matrix<double>(1, 4) << 0, 1, 1, 0).finished();
  Matrix<double> grad(1, 4);
  double loss = 1;
  for (int step = 0; step < 2000; ++step) {
    net.zero_grad();
    loss = loss_and_gradient<double>({}, net.forward(x), y, {}, {}, grad);
    net.backward(grad);
    opt.step(net.params(), net.grads());
  }
  EXPECT_LT(loss, 1e-4);
  const Matrix<double> out = net.forward(x);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out(0, i), y(0, i), 0.05);
}

}  // namespace
}  // namespace marl::nn
