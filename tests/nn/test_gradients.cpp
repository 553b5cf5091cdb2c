// Finite-difference checks of every layer type and loss, in double precision, on random shapes.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/conv2d.hpp"
#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/pooling.hpp"

namespace marl::nn {
namespace {

using M = Matrix<double>;

M random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  M m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = (2 * rng.uniform() - 1) * scale;
  return m;
}

double relative_error(const Vector<double>& a, const Vector<double>& b) {
  const double denom = a.norm() + b.norm();
  return denom == 0 ? 0 : (a - b).norm() / denom;
}

double loss_value(Network<double>& net, const M& x, const M& target, const LossDef& loss) {
  M grad(target.rows(), target.cols());
  return loss_and_gradient<double>(loss, net.forward(x), target, {}, {}, grad);
}

// Analytic gradients of the parameters and of the input against central differences.
void check_network_gradients(const std::string& topology, Shape input, int outputs, int batch,
                             std::uint64_t seed, LossDef loss = {}) {
  SCOPED_TRACE(topology + " input " + input.to_string() + " batch " + std::to_string(batch));
  Network<double> net(parse_network_def(topology), input, outputs);
  Rng rng(seed);
  net.initialize(rng);
  // Non-zero biases, so every term of the gradient is exercised.
  for (Eigen::Index i = 0; i < net.params().size(); ++i) {
    net.params()[i] += 0.1 * (2 * rng.uniform() - 1);
  }
  const M x = random_matrix(input.size(), batch, rng);
  const M target = random_matrix(outputs, batch, rng);

  net.zero_grad();
  M grad(outputs, batch);
  loss_and_gradient<double>(loss, net.forward(x), target, {}, {}, grad);
  net.backward(grad, true);
  const Vector<double> analytic = net.grads();
  const M analytic_input = net.input_gradient();

  const double h = 1e-6;
  Vector<double> numeric(net.num_params());
  for (Eigen::Index i = 0; i < net.num_params(); ++i) {
    const double keep = net.params()[i];
    net.params()[i] = keep + h;
    const double up = loss_value(net, x, target, loss);
    net.params()[i] = keep - h;
    const double down = loss_value(net, x, target, loss);
    net.params()[i] = keep;
    numeric[i] = (up - down) / (2 * h);
  }
  EXPECT_LT(relative_error(analytic, numeric), 1e-6);

  M xp = x;
  Vector<double> numeric_input(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double keep = xp.data()[i];
    xp.data()[i] = keep + h;
    const double up = loss_value(net, xp, target, loss);
    xp.data()[i] = keep - h;
    const double down = loss_value(net, xp, target, loss);
    xp.data()[i] = keep;
    numeric_input[i] = (up - down) / (2 * h);
  }
  const Vector<double> flat_input =
      Eigen::Map<const Vector<double>>(analytic_input.data(), x.size());
  EXPECT_LT(relative_error(flat_input, numeric_input), 1e-6);
}

TEST(NetworkGradients, DenseWithEveryActivation) {
  Rng shapes(1);
  for (const char* act : {"linear", "relu", "leaky_relu", "tanh", "sigmoid"}) {
    for (int trial = 0; trial < 3; ++trial) {
      const int in = 1 + static_cast<int>(shapes.below(7));
      const int hidden = 1 + static_cast<int>(shapes.below(8));
      const int out = 1 + static_cast<int>(shapes.below(5));
      const int batch = 1 + static_cast<int>(shapes.below(6));
      const std::string topology = "{layers: [{dense: " + std::to_string(hidden) +
                                   ", activation: " + act + "}, {dense: 3, activation: " + act +
                                   "}], output_activation: " + act + "}";
      check_network_gradients(topology, {in, 1, 1}, out, batch, 100 + trial);
    }
  }
}

TEST(NetworkGradients, ConvolutionWithStrideAndPadding) {
  Rng shapes(2);
  for (int trial = 0; trial < 8; ++trial) {
    const int c = 1 + static_cast<int>(shapes.below(3));
    const int h = 4 + static_cast<int>(shapes.below(4));
    const int w = 4 + static_cast<int>(shapes.below(4));
    const int kernel = 1 + static_cast<int>(shapes.below(3));
    const int stride = 1 + static_cast<int>(shapes.below(2));
    const int padding = static_cast<int>(shapes.below(2));
    const int filters = 1 + static_cast<int>(shapes.below(3));
    const char* act = trial % 2 ? "tanh" : "leaky_relu";
    const std::string topology =
        "{layers: [{conv: " + std::to_string(filters) + ", kernel: " + std::to_string(kernel) +
        ", stride: " + std::to_string(stride) + ", padding: " + std::to_string(padding) +
        ", activation: " + act + "}]}";
    check_network_gradients(topology, {c, h, w}, 2, 1 + static_cast<int>(shapes.below(3)),
                            200 + trial);
  }
}

TEST(NetworkGradients, MaxPoolAndFlatten) {
  check_network_gradients("{layers: [{maxpool: 2}, flatten]}", {2, 6, 5}, 3, 2, 300);
  check_network_gradients("{layers: [{maxpool: 3, stride: 1}]}", {1, 5, 5}, 2, 3, 301);
  check_network_gradients(
      "{layers: [{conv: 3, kernel: 3, padding: 1, activation: tanh}, {maxpool: 2}, flatten, "
      "{dense: 4, activation: sigmoid}]}",
      {2, 6, 6}, 3, 2, 302);
}

// Stride-1 convolutions and pools pass their activations to each other position-major
// (layer.hpp): the chains of configs/uav_area10_cnn.yaml and others, with filter counts that fill
// whole packets and others that do not, padding included.
TEST(NetworkGradients, PositionMajorChainsOfConvolutionsAndPools) {
  check_network_gradients(
      "{layers: [{conv: 16, kernel: 3, activation: relu}, {maxpool: 2}, {conv: 16, kernel: 3, "
      "activation: tanh}, {dense: 8, activation: tanh}]}",
      {3, 12, 12}, 2, 3, 310);
  check_network_gradients(
      "{layers: [{conv: 5, kernel: 3, padding: 1, activation: tanh}, {conv: 3, kernel: 2, "
      "activation: leaky_relu}, {maxpool: 2, stride: 1}, {conv: 6, kernel: 2, padding: 1}, "
      "{maxpool: 2}, flatten]}",
      {2, 7, 6}, 3, 2, 311);
}

// One forward of s and s' serves double DQN's loss (over s) and its target (over s'): the
// backward of the first columns of a forward equals the backward of a forward of those alone.
TEST(NetworkGradients, TheFirstColumnsOfAForwardAreDifferentiatedAlone) {
  const std::string topology =
      "{layers: [{conv: 3, kernel: 3, padding: 1, activation: relu}, {maxpool: 2}, flatten, "
      "{dense: 20, activation: leaky_relu}]}";
  Rng rng(7);
  Network<double> net(parse_network_def(topology), {2, 6, 6}, 3);
  net.initialize(rng);
  const M x = random_matrix(72, 5, rng), dy = random_matrix(3, 2, rng);
  net.zero_grad();
  net.forward(x.leftCols(2));
  net.backward(dy, true);
  const Vector<double> alone = net.grads();
  const M alone_input = net.input_gradient();
  net.zero_grad();
  net.forward(x);
  net.backward(dy, true);
  EXPECT_LT(relative_error(net.grads(), alone), 1e-14);
  ASSERT_EQ(net.input_gradient().cols(), 2);
  EXPECT_LT((net.input_gradient() - alone_input).norm(), 1e-14 * alone_input.norm());
  EXPECT_THROW(net.backward(random_matrix(3, 6, rng)), std::invalid_argument);
}

TEST(NetworkGradients, HuberLoss) {
  LossDef huber;
  huber.kind = LossKind::Huber;
  huber.huber_delta = 0.3;  // small, so both branches occur
  check_network_gradients("{layers: [{dense: 5, activation: tanh}]}", {3, 1, 1}, 4, 5, 400, huber);
}

// The loss gradient itself, with importance weights and with the action mask, against central
// differences of the loss in the outputs.
TEST(LossGradients, WeightedAndMaskedMatchFiniteDifferences) {
  Rng rng(5);
  for (LossKind kind : {LossKind::SquaredError, LossKind::Huber}) {
    LossDef loss{kind, 0.5};
    const M output = random_matrix(4, 6, rng, 2.0);
    const std::vector<double> weights = {0.5, 1.0, 0.2, 0.9, 1.0, 0.1};
    const std::vector<int> actions = {0, 3, 1, 1, 2, 0};
    for (bool masked : {false, true}) {
      const M target = random_matrix(masked ? 1 : 4, 6, rng, 2.0);
      std::span<const int> mask = masked ? std::span<const int>(actions) : std::span<const int>();
      M grad(4, 6), scratch(4, 6);
      loss_and_gradient<double>(loss, output, target, weights, mask, grad);
      M numeric(4, 6);
      const double h = 1e-6;
      for (Eigen::Index i = 0; i < output.size(); ++i) {
        M up = output, down = output;
        up.data()[i] += h;
        down.data()[i] -= h;
        numeric.data()[i] =
            (loss_and_gradient<double>(loss, up, target, weights, mask, scratch) -
             loss_and_gradient<double>(loss, down, target, weights, mask, scratch)) /
            (2 * h);
      }
      EXPECT_LT((grad - numeric).norm() / (grad.norm() + numeric.norm()), 1e-7);
    }
  }
}

TEST(LossValues, MatchTheDefinitions) {
  const M output = (M(2, 2) << 1.0, 0.0, 3.0, -2.0).finished();
  const M target = M::Zero(2, 2);
  M grad(2, 2);
  // Squared error, eq. 4.14 averaged over the batch: ((1 + 9) / 2 + (0 + 4) / 2) / 2 = 3.5.
  EXPECT_DOUBLE_EQ(loss_and_gradient<double>({}, output, target, {}, {}, grad), 3.5);
  EXPECT_DOUBLE_EQ(grad(1, 0), 3.0 / 2);
  // Huber with delta 1: (0.5 + 2.5 + 0 + 1.5) / 2 = 2.25; the gradient saturates at delta / B.
  LossDef huber{LossKind::Huber, 1.0};
  EXPECT_DOUBLE_EQ(loss_and_gradient<double>(huber, output, target, {}, {}, grad), 2.25);
  EXPECT_DOUBLE_EQ(grad(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(grad(1, 1), -0.5);
}

// The im2col convolution against a direct, loop-by-loop cross-correlation.
TEST(Conv2D, MatchesANaiveReference) {
  Rng rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    Conv2D<double>::Def def;
    const int C = 1 + static_cast<int>(rng.below(3)), H = 3 + static_cast<int>(rng.below(6)),
              W = 3 + static_cast<int>(rng.below(6));
    def.filters = 1 + static_cast<int>(rng.below(4));
    def.kernel = 1 + static_cast<int>(rng.below(3));
    def.stride = 1 + static_cast<int>(rng.below(3));
    def.padding = static_cast<int>(rng.below(3));
    Conv2D<double> conv(def, {C, H, W});
    Vector<double> params = Vector<double>::Random(conv.num_params());
    Vector<double> grads = Vector<double>::Zero(conv.num_params());
    conv.bind(params.data(), grads.data());
    const Shape out = conv.output_shape();
    const int batch = 2;
    const M x = random_matrix(C * H * W, batch, rng);
    M y(out.size(), batch);
    conv.forward(x, y);
    const int K = def.kernel;
    for (int s = 0; s < batch; ++s) {
      for (int f = 0; f < def.filters; ++f) {
        for (int oh = 0; oh < out.height; ++oh) {
          for (int ow = 0; ow < out.width; ++ow) {
            double sum = params[def.filters * C * K * K + f];  // bias
            for (int c = 0; c < C; ++c) {
              for (int i = 0; i < K; ++i) {
                for (int j = 0; j < K; ++j) {
                  const int ih = oh * def.stride - def.padding + i;
                  const int iw = ow * def.stride - def.padding + j;
                  if (ih < 0 || ih >= H || iw < 0 || iw >= W) continue;
                  // Weight (f, c, i, j) sits at row f, column (c * K + i) * K + j.
                  const double weight = params[((c * K + i) * K + j) * def.filters + f];
                  sum += weight * x(c * H * W + ih * W + iw, s);
                }
              }
            }
            EXPECT_NEAR(y(f * out.height * out.width + oh * out.width + ow, s), sum, 1e-12);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace marl::nn
