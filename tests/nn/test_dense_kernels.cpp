// The dense-layer kernels against the definitions, summed naively in long double, on every
// path they have: results of fewer rows than a packet, of whole packets and of packets plus a
// remainder; strided operands (a minibatch that is the left columns of a larger buffer); each
// activation; float and double; and sizes past the threshold where Eigen takes over.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "nn/dense_kernels.hpp"
#include "test_support.hpp"

namespace marl::nn::kernels {
namespace {

template <class T>
Matrix<T> random_matrix(Index rows, Index cols, Rng& rng) {
  Matrix<T> m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<T>(2 * rng.uniform() - 1);
  return m;
}

long double activate(Activation f, long double v, long double slope) {
  switch (f) {
    case Activation::Linear:
      return v;
    case Activation::Relu:
      return v > 0 ? v : 0;
    case Activation::LeakyRelu:
      return v > 0 ? v : slope * v;
    case Activation::Tanh:
      return std::tanh(v);
    case Activation::Sigmoid:
      return 1 / (1 + std::exp(-v));
  }
  return v;
}

template <class T>
double tolerance(Index depth) {
  return testing::sum_tolerance<T>(depth);
}

struct Case {
  Index m, k, n;
};

// 1, 3, 5: fewer rows than a packet at every level; 16, 64: whole packets (SSE to AVX-512);
// 20, 37, 67: whole packets plus a remainder; 128 x 80: Eigen at 16 vector registers, the
// kernels at 32; 300 x 300: Eigen at every level.
const Case kCases[] = {{1, 1, 1},   {2, 64, 32}, {3, 5, 7},    {5, 37, 9},   {16, 4, 33},
                       {20, 20, 3}, {37, 67, 5}, {64, 64, 32}, {67, 2, 64},  {64, 4, 1},
                       {8, 1, 12},  {2, 3, 1},   {1, 70, 70},  {128, 80, 3}, {300, 300, 6}};

template <class T>
void check_forward(const Case& c, Activation f, Rng& rng) {
  SCOPED_TRACE(std::to_string(c.m) + " x " + std::to_string(c.k) + " by " + std::to_string(c.n) +
               " " + activation_name(f));
  const T slope = T(0.1);
  // W then its bias, as a dense layer stores them.
  const Matrix<T> params = random_matrix<T>(c.m * c.k + c.m, 1, rng);
  // The operands are the left columns of wider buffers with more rows, as a minibatch is.
  const Matrix<T> x_buffer = random_matrix<T>(c.k + 3, c.n + 2, rng);
  Matrix<T> y_buffer = Matrix<T>::Constant(c.m + 2, c.n + 1, T(7));
  Scratch<T> scratch;
  dense_forward<T>(params.data(), c.m, c.k, x_buffer.data(), x_buffer.rows(), c.n, y_buffer.data(),
                   y_buffer.rows(), f, slope, scratch);
  for (Index j = 0; j < c.n; ++j) {
    for (Index i = 0; i < c.m; ++i) {
      long double z = params(c.m * c.k + i), scale = std::fabs(z);
      for (Index p = 0; p < c.k; ++p) {
        const long double term = static_cast<long double>(params(i + p * c.m)) * x_buffer(p, j);
        z += term;
        scale += std::fabs(term);
      }
      ASSERT_NEAR(y_buffer(i, j), static_cast<double>(activate(f, z, slope)),
                  tolerance<T>(c.k + 1) * static_cast<double>(scale) + 1e-30)
          << "element " << i << ", " << j;
    }
  }
  // Nothing outside the result is written.
  EXPECT_TRUE((y_buffer.bottomRows(2).array() == T(7)).all());
  EXPECT_TRUE((y_buffer.rightCols(1).array() == T(7)).all());
}

template <class T>
void check_backward(const Case& c, Rng& rng) {
  SCOPED_TRACE(std::to_string(c.m) + " x " + std::to_string(c.k) + " by " + std::to_string(c.n));
  const Matrix<T> w = random_matrix<T>(c.m, c.k, rng);
  const Matrix<T> dy_buffer = random_matrix<T>(c.m + 1, c.n + 3, rng);
  const Matrix<T> x_buffer = random_matrix<T>(c.k + 2, c.n + 1, rng);
  const Matrix<T> dw0 = random_matrix<T>(c.m, c.k, rng);
  Matrix<T> dw = dw0;
  add_outer_products<T>(dy_buffer.data(), dy_buffer.rows(), c.m, x_buffer.data(), x_buffer.rows(),
                        c.k, c.n, dw.data());
  for (Index i = 0; i < c.m; ++i) {
    for (Index p = 0; p < c.k; ++p) {
      long double s = dw0(i, p), scale = std::fabs(s);
      for (Index j = 0; j < c.n; ++j) {
        const long double term = static_cast<long double>(dy_buffer(i, j)) * x_buffer(p, j);
        s += term;
        scale += std::fabs(term);
      }
      ASSERT_NEAR(dw(i, p), static_cast<double>(s),
                  tolerance<T>(c.n + 1) * static_cast<double>(scale))
          << "dw element " << i << ", " << p;
    }
  }
  Matrix<T> dx_buffer = Matrix<T>::Constant(c.k + 1, c.n + 1, T(7));
  Scratch<T> scratch;
  transposed_product<T>(w.data(), c.m, c.k, dy_buffer.data(), dy_buffer.rows(), c.n,
                        dx_buffer.data(), dx_buffer.rows(), scratch);
  for (Index p = 0; p < c.k; ++p) {
    for (Index j = 0; j < c.n; ++j) {
      long double s = 0, scale = 0;
      for (Index i = 0; i < c.m; ++i) {
        const long double term = static_cast<long double>(w(i, p)) * dy_buffer(i, j);
        s += term;
        scale += std::fabs(term);
      }
      ASSERT_NEAR(dx_buffer(p, j), static_cast<double>(s),
                  tolerance<T>(c.m) * static_cast<double>(scale) + 1e-30)
          << "dx element " << p << ", " << j;
    }
  }
  EXPECT_TRUE((dx_buffer.bottomRows(1).array() == T(7)).all());
  EXPECT_TRUE((dx_buffer.rightCols(1).array() == T(7)).all());
}

TEST(DenseKernels, ForwardIsTheBiasedProductThroughTheActivation) {
  Rng rng(11);
  for (const Case& c : kCases) {
    for (const Activation f : {Activation::Linear, Activation::Relu, Activation::LeakyRelu,
                               Activation::Tanh, Activation::Sigmoid}) {
      check_forward<float>(c, f, rng);
      check_forward<double>(c, f, rng);
    }
  }
}

TEST(DenseKernels, GradientProductsAreTheOuterAndTransposedProducts) {
  Rng rng(12);
  for (const Case& c : kCases) {
    check_backward<float>(c, rng);
    check_backward<double>(c, rng);
  }
}

// A NaN reaching a ReLU stays NaN, so the learner's divergence checks see it.
TEST(DenseKernels, ANanPassesThroughTheRectifiers) {
  for (const Index m : {Index{2}, Index{64}}) {
    Matrix<float> params = Matrix<float>::Zero(m * 3 + m, 1);
    params(0) = std::numeric_limits<float>::quiet_NaN();
    const Matrix<float> x = Matrix<float>::Ones(3, 5);
    Matrix<float> y(m, 5);
    Scratch<float> scratch;
    for (const Activation f : {Activation::Relu, Activation::LeakyRelu}) {
      dense_forward<float>(params.data(), m, 3, x.data(), 3, 5, y.data(), m, f, 0.01f, scratch);
      EXPECT_TRUE(std::isnan(y(0, 0))) << "rows " << m << " " << activation_name(f);
      EXPECT_EQ(y(1, 0), 0.0f);
    }
  }
}

}  // namespace
}  // namespace marl::nn::kernels
