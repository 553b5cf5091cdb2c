// The gru layer: its equations against a scalar transcription of them, backpropagation through
// time against central differences (initial states and episode starts included), and a sequence
// run in one forward against the same steps one at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nn/loss.hpp"
#include "nn/network.hpp"

namespace marl::nn {
namespace {

using M = Matrix<double>;

M random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  M m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = (2 * rng.uniform() - 1) * scale;
  return m;
}

std::unique_ptr<Network<double>> gru_net(const std::string& topology, int inputs, int outputs,
                                         std::uint64_t seed) {
  auto net =
      std::make_unique<Network<double>>(parse_network_def(topology), Shape{inputs, 1, 1}, outputs);
  Rng rng(seed);
  net->initialize(rng);
  for (Eigen::Index i = 0; i < net->params().size(); ++i) {
    net->params()[i] += 0.2 * (2 * rng.uniform() - 1);  // non-zero biases too
  }
  return net;
}

double sigmoid(double a) {
  return 1 / (1 + std::exp(-a));
}

// PyTorch's GRU, one unit at a time, from the parameter layout: W_i (3H x I, column-major),
// W_h (3H x H), b_i (3H), b_h (3H), gate order r, z, n.
std::vector<double> reference_step(const double* p, int in, int H, const double* x,
                                   const std::vector<double>& h) {
  const double* wi = p;
  const double* wh = p + 3 * H * in;
  const double* bi = wh + 3 * H * H;
  const double* bh = bi + 3 * H;
  auto gi = [&](int row) {
    double s = bi[row];
    for (int j = 0; j < in; ++j) s += wi[row + 3 * H * j] * x[j];
    return s;
  };
  auto gh = [&](int row) {
    double s = bh[row];
    for (int j = 0; j < H; ++j) s += wh[row + 3 * H * j] * h[static_cast<std::size_t>(j)];
    return s;
  };
  std::vector<double> out(static_cast<std::size_t>(H));
  for (int u = 0; u < H; ++u) {
    const double r = sigmoid(gi(u) + gh(u));
    const double z = sigmoid(gi(H + u) + gh(H + u));
    const double n = std::tanh(gi(2 * H + u) + r * gh(2 * H + u));
    out[static_cast<std::size_t>(u)] = (1 - z) * n + z * h[static_cast<std::size_t>(u)];
  }
  return out;
}

TEST(Gru, StepsAreTheGatedRecurrentUnitsEquations) {
  // A gru as the only hidden layer: its state is the input of the output layer, so the state
  // after each step is what final_state() reports for a one-step forward.
  const int in = 3, H = 4;
  const auto owned = gru_net("{layers: [{gru: 4}]}", in, 2, 7);
  Network<double>& net = *owned;
  Rng rng(8);
  const M xs = random_matrix(in, 5, rng);
  std::vector<double> h(H, 0.0);
  M state = M::Zero(H, 1);
  for (Eigen::Index t = 0; t < xs.cols(); ++t) {
    h = reference_step(net.params().data(), in, H, xs.col(t).data(), h);
    net.forward_sequences(xs.col(t), 1, state.data());
    state = net.final_state();
    for (int u = 0; u < H; ++u) EXPECT_NEAR(state(u, 0), h[static_cast<std::size_t>(u)], 1e-12);
  }
}

TEST(Gru, ASequenceInOneForwardIsItsStepsOneAtATime) {
  const int in = 2, B = 3, steps = 4;
  const auto owned = gru_net("{layers: [{dense: 5, activation: tanh}, {gru: 6}]}", in, 3, 9);
  Network<double>& net = *owned;
  Rng rng(10);
  const M x = random_matrix(in, B * steps, rng);
  const M h0 = random_matrix(6, B, rng);
  const M whole = net.forward_sequences(x, B, h0.data());
  M state = h0;
  for (int t = 0; t < steps; ++t) {
    const M out = net.forward_sequences(x.middleCols(t * B, B), B, state.data());
    state = net.final_state();
    EXPECT_LT((out - whole.middleCols(t * B, B)).cwiseAbs().maxCoeff(), 1e-12) << "step " << t;
  }
}

TEST(Gru, AnEpisodeStartRestartsFromZero) {
  const int in = 2, B = 2, steps = 3;
  const auto owned = gru_net("{layers: [{gru: 3}]}", in, 2, 11);
  Network<double>& net = *owned;
  Rng rng(12);
  const M x = random_matrix(in, B * steps, rng);
  const M h0 = random_matrix(3, B, rng);
  // Sequence 1 starts an episode at step 1: from there it is a fresh sequence of two steps.
  std::vector<std::uint8_t> resets(B * steps, 0);
  resets[1 * B + 1] = 1;
  const M with_reset = net.forward_sequences(x, B, h0.data(), resets);
  M fresh_x(in, 2);
  fresh_x << x.col(1 * B + 1), x.col(2 * B + 1);
  const M fresh = net.forward_sequences(fresh_x, 1, nullptr);
  EXPECT_LT((fresh.col(0) - with_reset.col(1 * B + 1)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((fresh.col(1) - with_reset.col(2 * B + 1)).cwiseAbs().maxCoeff(), 1e-12);
}

// Backpropagation through time against central differences of the loss over every step of
// every sequence, from given initial states (not differentiated) with an episode start inside.
void check_sequence_gradients(const std::string& topology, int in, int outputs, int B, int steps,
                              std::uint64_t seed) {
  SCOPED_TRACE(topology);
  const auto owned = gru_net(topology, in, outputs, seed);
  Network<double>& net = *owned;
  Rng rng(seed + 1);
  const M x = random_matrix(in, B * steps, rng);
  const M target = random_matrix(outputs, B * steps, rng);
  const M h0 = random_matrix(net.state_size(), B, rng, 0.8);
  std::vector<std::uint8_t> resets(static_cast<std::size_t>(B * steps), 0);
  resets[static_cast<std::size_t>(2 * B)] = 1;  // sequence 0 starts an episode at step 2
  const LossDef loss{};
  auto loss_value = [&](const M& input) {
    M grad(outputs, B * steps);
    return loss_and_gradient<double>(loss, net.forward_sequences(input, B, h0.data(), resets),
                                     target, {}, {}, grad);
  };
  net.zero_grad();
  M grad(outputs, B * steps);
  loss_and_gradient<double>(loss, net.forward_sequences(x, B, h0.data(), resets), target, {}, {},
                            grad);
  net.backward(grad, true);
  const Vector<double> analytic = net.grads();
  const M analytic_input = net.input_gradient();
  const double h = 1e-6;
  Vector<double> numeric(net.num_params());
  for (Eigen::Index i = 0; i < net.num_params(); ++i) {
    const double keep = net.params()[i];
    net.params()[i] = keep + h;
    const double up = loss_value(x);
    net.params()[i] = keep - h;
    const double down = loss_value(x);
    net.params()[i] = keep;
    numeric[i] = (up - down) / (2 * h);
  }
  EXPECT_LT((analytic - numeric).norm() / (analytic.norm() + numeric.norm()), 1e-6);
  M xp = x;
  M numeric_input(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double keep = xp.data()[i];
    xp.data()[i] = keep + h;
    const double up = loss_value(xp);
    xp.data()[i] = keep - h;
    const double down = loss_value(xp);
    xp.data()[i] = keep;
    numeric_input.data()[i] = (up - down) / (2 * h);
  }
  EXPECT_LT(
      (analytic_input - numeric_input).norm() / (analytic_input.norm() + numeric_input.norm()),
      1e-6);
}

TEST(Gru, BackpropagationThroughTimeMatchesFiniteDifferences) {
  check_sequence_gradients("{layers: [{gru: 4}]}", 3, 2, 2, 5, 20);
  check_sequence_gradients("{layers: [{dense: 4, activation: relu}, {gru: 3}, {dense: 4}]}", 2, 3,
                           3, 4, 21);
}

TEST(Gru, ANetworkTakesOneRecurrentLayer) {
  EXPECT_THROW(Network<double>(parse_network_def("{layers: [{gru: 3}, {gru: 3}]}"), {2, 1, 1}, 2),
               InputError);
  Network<double> net(parse_network_def("{layers: [{dense: 3}]}"), {2, 1, 1}, 2);
  EXPECT_FALSE(net.recurrent());
  EXPECT_EQ(net.state_size(), 0);
}

}  // namespace
}  // namespace marl::nn
