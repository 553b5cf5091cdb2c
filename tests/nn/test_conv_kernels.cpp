// The convolution and pooling kernels, and the layers built on them, against the definitions
// summed in long double: filter counts of whole packets and not (at every instruction-set
// level: 16 and 32 fill AVX-512's float packets, 5 and 20 fill none), strides 1 and 2, padding,
// kernels of 1 to 5, float and double; images with constant channels (an agent's index as a
// plane of ones), which the layer folds into the bias.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/rng.hpp"
#include "nn/conv2d.hpp"
#include "nn/conv_kernels.hpp"
#include "nn/pooling.hpp"
#include "test_support.hpp"

namespace marl::nn {
namespace {

template <class T>
T uniform(Rng& rng) {
  return static_cast<T>(2 * rng.uniform() - 1);
}

template <class T>
double tolerance(long terms) {
  return testing::sum_tolerance<T>(terms);
}

struct Geometry {
  int channels, height, width, kernel, stride, filters;
};

const Geometry kKernelCases[] = {{1, 5, 5, 3, 1, 1},  {9, 12, 12, 3, 1, 16}, {16, 5, 5, 3, 1, 16},
                                 {3, 7, 6, 2, 2, 5},  {2, 9, 9, 5, 1, 20},   {4, 6, 8, 1, 1, 32},
                                 {3, 11, 7, 3, 2, 17}};

template <class T>
void check_kernels(const Geometry& g, Rng& rng) {
  SCOPED_TRACE(std::to_string(g.channels) + "x" + std::to_string(g.height) + "x" +
               std::to_string(g.width) + " kernel " + std::to_string(g.kernel) + " stride " +
               std::to_string(g.stride) + " filters " + std::to_string(g.filters));
  const auto index = kernels::ConvIndex::of(g.channels, g.height, g.width, g.kernel, g.stride);
  const int out_h = (g.height - g.kernel) / g.stride + 1;
  const int out_w = (g.width - g.kernel) / g.stride + 1;
  ASSERT_EQ(index.positions(), out_h * out_w);
  ASSERT_EQ(index.patch(), g.channels * g.kernel * g.kernel);
  const Eigen::Index fp = kernels::whole_packets<T>(g.filters);
  std::vector<T> image(static_cast<std::size_t>(g.channels * g.height * g.width));
  for (auto& v : image) v = uniform<T>(rng);
  std::vector<T> wt(static_cast<std::size_t>(index.patch() * fp)),
      bias(static_cast<std::size_t>(fp));
  for (auto& v : wt) v = uniform<T>(rng);
  for (auto& v : bias) v = uniform<T>(rng);
  std::vector<T> out(static_cast<std::size_t>(index.positions() * fp));
  kernels::correlate(index, image.data(), wt.data(), bias.data(), fp, out.data());
  std::vector<T> dz(out.size()), dwt(wt.size()), dwt0(wt.size());
  for (auto& v : dz) v = uniform<T>(rng);
  for (auto& v : dwt0) v = uniform<T>(rng);
  dwt = dwt0;
  kernels::add_weight_gradient(index, image.data(), dz.data(), fp, dwt.data());
  const int K = g.kernel;
  auto pixel = [&](int c, int h, int w) -> long double {
    return image[static_cast<std::size_t>((c * g.height + h) * g.width + w)];
  };
  for (int oh = 0; oh < out_h; ++oh) {
    for (int ow = 0; ow < out_w; ++ow) {
      const int p = oh * out_w + ow;
      for (Eigen::Index f = 0; f < fp; ++f) {
        long double sum = bias[static_cast<std::size_t>(f)];
        for (int c = 0; c < g.channels; ++c) {
          for (int i = 0; i < K; ++i) {
            for (int j = 0; j < K; ++j) {
              const int r = (c * K + i) * K + j;
              sum += pixel(c, oh * g.stride + i, ow * g.stride + j) * wt[r * fp + f];
            }
          }
        }
        EXPECT_NEAR(out[p * fp + f], static_cast<double>(sum), tolerance<T>(index.patch() + 1));
      }
    }
  }
  for (int r = 0; r < index.patch(); ++r) {
    const int c = r / (K * K), i = r / K % K, j = r % K;
    for (Eigen::Index f = 0; f < fp; ++f) {
      long double sum = dwt0[r * fp + f];
      for (int oh = 0; oh < out_h; ++oh) {
        for (int ow = 0; ow < out_w; ++ow) {
          sum += pixel(c, oh * g.stride + i, ow * g.stride + j) * dz[(oh * out_w + ow) * fp + f];
        }
      }
      EXPECT_NEAR(dwt[r * fp + f], static_cast<double>(sum), tolerance<T>(index.positions() + 1));
    }
  }
}

TEST(ConvKernels, CorrelationAndWeightGradientAreTheSums) {
  Rng rng(11);
  for (const Geometry& g : kKernelCases) {
    check_kernels<float>(g, rng);
    check_kernels<double>(g, rng);
  }
}

template <class T>
void check_pool(int size, int stride, Rng& rng) {
  const int H = 7, W = 6, C = 5;
  const Eigen::Index cp = kernels::whole_packets<T>(C);
  std::vector<T> in(static_cast<std::size_t>(H * W * cp));
  // Few distinct values, so windows have ties; one NaN first in a window, one later in another.
  for (auto& v : in) v = static_cast<T>(rng.below(3));
  in[0] = std::numeric_limits<T>::quiet_NaN();
  in[static_cast<std::size_t>((1 * W + 1) * cp + 2)] = std::numeric_limits<T>::quiet_NaN();
  const int out_h = (H - size) / stride + 1, out_w = (W - size) / stride + 1;
  std::vector<T> out(static_cast<std::size_t>(out_h * out_w * cp)), first(out.size());
  kernels::max_pool(in.data(), cp, H, W, size, stride, out.data(), first.data());
  for (int o = 0; o < out_h * out_w; ++o) {
    for (Eigen::Index c = 0; c < cp; ++c) {
      const int corner = (o / out_w) * stride * W + (o % out_w) * stride;
      // The reference: the first element, replaced by any strictly larger one after it.
      T best = in[static_cast<std::size_t>(corner * cp + c)];
      int at = 0;
      for (int e = 1; e < size * size; ++e) {
        const T v = in[static_cast<std::size_t>((corner + e / size * W + e % size) * cp + c)];
        if (best < v) {
          best = v;
          at = e;
        }
      }
      const T got = out[static_cast<std::size_t>(o * cp + c)];
      if (std::isnan(best)) {
        EXPECT_TRUE(std::isnan(got));
      } else {
        EXPECT_EQ(got, best);
      }
      EXPECT_EQ(first[static_cast<std::size_t>(o * cp + c)], static_cast<T>(at));
    }
  }
}

TEST(ConvKernels, MaxPoolTakesTheFirstMaximumOfEachWindow) {
  Rng rng(12);
  for (int trial = 0; trial < 3; ++trial) {
    check_pool<float>(2, 2, rng);
    check_pool<double>(2, 2, rng);
    check_pool<float>(3, 1, rng);
    check_pool<double>(3, 2, rng);
  }
}

TEST(ConvKernels, AllEqualTellsConstantPlanes) {
  std::vector<float> plane(150, 0.25f);
  EXPECT_TRUE(kernels::all_equal(plane.data(), 150));
  plane[149] = 0.5f;
  EXPECT_FALSE(kernels::all_equal(plane.data(), 150));
  EXPECT_TRUE(kernels::all_equal(plane.data(), 149));
  plane[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(kernels::all_equal(plane.data(), 149));
}

struct LayerCase {
  int channels, height, width, kernel, stride, padding, filters;
  std::vector<int> constant;  // channels that are one value over the image
};

template <class T>
using M = Matrix<T>;

// A batch of channel-major images (channels x positions each) in the position-major layout
// (positions x channels) where `position_major`, and back.
template <class T>
M<T> to_layout(const M<T>& chw, int channels, bool position_major) {
  if (!position_major) return chw;
  M<T> out(chw.rows(), chw.cols());
  const auto P = chw.rows() / channels;
  for (Eigen::Index s = 0; s < chw.cols(); ++s) {
    for (int c = 0; c < channels; ++c) {
      for (Eigen::Index p = 0; p < P; ++p) out(p * channels + c, s) = chw(c * P + p, s);
    }
  }
  return out;
}
template <class T>
M<T> from_layout(const M<T>& x, int channels, bool position_major) {
  if (!position_major) return x;
  M<T> out(x.rows(), x.cols());
  const auto P = x.rows() / channels;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    for (int c = 0; c < channels; ++c) {
      for (Eigen::Index p = 0; p < P; ++p) out(c * P + p, s) = x(p * channels + c, s);
    }
  }
  return out;
}

// The layer's forward and both gradients against the definitions, for a batch whose samples
// have their own constant channels (as an agent's index plane differs between agents), with its
// input and output channel-major or position-major (between two layers that both work so).
template <class T>
void check_layer(const LayerCase& lc, Rng& rng, bool input_pm = false, bool output_pm = false) {
  SCOPED_TRACE(std::to_string(lc.channels) + "x" + std::to_string(lc.height) + "x" +
               std::to_string(lc.width) + " kernel " + std::to_string(lc.kernel) + " stride " +
               std::to_string(lc.stride) + " padding " + std::to_string(lc.padding) + " filters " +
               std::to_string(lc.filters) + (input_pm ? ", input position-major" : "") +
               (output_pm ? ", output position-major" : ""));
  ConvDef def;
  def.filters = lc.filters;
  def.kernel = lc.kernel;
  def.stride = lc.stride;
  def.padding = lc.padding;
  const int C = lc.channels, H = lc.height, W = lc.width, K = lc.kernel, F = lc.filters;
  Conv2D<T> conv(def, {C, H, W});
  if (input_pm || output_pm) conv.set_layouts(input_pm, output_pm);
  const Shape out = conv.output_shape();
  Vector<T> params(conv.num_params()), grads(conv.num_params());
  for (auto& v : params) v = uniform<T>(rng);
  const Vector<T> grads0 =
      Vector<T>::NullaryExpr(conv.num_params(), [&] { return uniform<T>(rng); });
  grads = grads0;
  conv.bind(params.data(), grads.data());
  const int batch = 4;
  M<T> x(C * H * W, batch);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform<T>(rng);
  for (int s = 0; s < batch; ++s) {
    for (std::size_t k = 0; k < lc.constant.size(); ++k) {
      // Sample s has the listed channels constant, but the last sample none and sample 1 one
      // fewer: the layer meets several sets of constant channels in one batch.
      if (s == batch - 1 || (s == 1 && k == 0)) continue;
      x.col(s).segment(lc.constant[k] * H * W, H * W).setConstant(s % 2 ? T(1) : uniform<T>(rng));
    }
  }
  M<T> y_fed(out.size(), batch);
  conv.forward(to_layout(x, C, input_pm), y_fed);
  const M<T> y = from_layout(y_fed, F, output_pm);
  auto weight = [&](int f, int c, int i, int j) -> long double {
    return params[((c * K + i) * K + j) * F + f];
  };
  auto input = [&](int s, int c, int ih, int iw) -> long double {
    if (ih < 0 || ih >= H || iw < 0 || iw >= W) return 0;
    return x(c * H * W + ih * W + iw, s);
  };
  const long terms = C * K * K + 1;
  for (int s = 0; s < batch; ++s) {
    for (int f = 0; f < F; ++f) {
      for (int oh = 0; oh < out.height; ++oh) {
        for (int ow = 0; ow < out.width; ++ow) {
          long double sum = params[F * C * K * K + f];
          for (int c = 0; c < C; ++c) {
            for (int i = 0; i < K; ++i) {
              for (int j = 0; j < K; ++j) {
                sum += weight(f, c, i, j) * input(s, c, oh * lc.stride - lc.padding + i,
                                                  ow * lc.stride - lc.padding + j);
              }
            }
          }
          EXPECT_NEAR(y((f * out.height + oh) * out.width + ow, s), static_cast<double>(sum),
                      tolerance<T>(terms));
        }
      }
    }
  }
  M<T> dy0(out.size(), batch), dx_fed(C * H * W, batch);
  for (Eigen::Index i = 0; i < dy0.size(); ++i) dy0.data()[i] = uniform<T>(rng);
  M<T> dy = to_layout(dy0, F, output_pm);
  conv.backward(to_layout(x, C, input_pm), y_fed, dy, dx_fed, true);
  const M<T> dx = from_layout(dx_fed, C, input_pm);
  auto grad_out = [&](int s, int f, int oh, int ow) -> long double {
    return dy0((f * out.height + oh) * out.width + ow, s);
  };
  const long positions = static_cast<long>(batch) * out.height * out.width;
  for (int f = 0; f < F; ++f) {
    long double db = grads0[F * C * K * K + f];
    for (int s = 0; s < batch; ++s) {
      for (int p = 0; p < out.height * out.width; ++p) db += dy0(f * out.height * out.width + p, s);
    }
    EXPECT_NEAR(grads[F * C * K * K + f], static_cast<double>(db), tolerance<T>(positions + 1));
    for (int c = 0; c < C; ++c) {
      for (int i = 0; i < K; ++i) {
        for (int j = 0; j < K; ++j) {
          long double dw = grads0[((c * K + i) * K + j) * F + f];
          for (int s = 0; s < batch; ++s) {
            for (int oh = 0; oh < out.height; ++oh) {
              for (int ow = 0; ow < out.width; ++ow) {
                dw += grad_out(s, f, oh, ow) *
                      input(s, c, oh * lc.stride - lc.padding + i, ow * lc.stride - lc.padding + j);
              }
            }
          }
          EXPECT_NEAR(grads[((c * K + i) * K + j) * F + f], static_cast<double>(dw),
                      tolerance<T>(positions + 1));
        }
      }
    }
  }
  for (int s = 0; s < batch; ++s) {
    for (int c = 0; c < C; ++c) {
      for (int ih = 0; ih < H; ++ih) {
        for (int iw = 0; iw < W; ++iw) {
          long double sum = 0;
          for (int f = 0; f < F; ++f) {
            for (int oh = 0; oh < out.height; ++oh) {
              for (int ow = 0; ow < out.width; ++ow) {
                const int i = ih + lc.padding - oh * lc.stride,
                          j = iw + lc.padding - ow * lc.stride;
                if (i >= 0 && i < K && j >= 0 && j < K)
                  sum += grad_out(s, f, oh, ow) * weight(f, c, i, j);
              }
            }
          }
          EXPECT_NEAR(dx((c * H + ih) * W + iw, s), static_cast<double>(sum),
                      tolerance<T>(F * K * K));
        }
      }
    }
  }
}

const LayerCase kLayerCases[] = {
    {9, 12, 12, 3, 1, 0, 16, {5, 6, 7, 8}},  // configs/uav_area10_cnn.yaml's first layer, n = 4
    {16, 5, 5, 3, 1, 0, 16, {}},             // its second
    {3, 8, 7, 3, 1, 1, 5, {1}},              // padding: constant channels are not folded
    {4, 9, 9, 3, 2, 0, 20, {0, 3}},          // stride 2: the input gradient by scatter
    {2, 6, 6, 2, 2, 1, 3, {}},
    {5, 7, 7, 1, 1, 0, 32, {0, 1, 2, 3, 4}},  // every channel constant
    {1, 6, 5, 4, 1, 2, 17, {}}};

TEST(Conv2DLayer, ForwardAndBothGradientsAreTheSums) {
  Rng rng(13);
  for (const LayerCase& lc : kLayerCases) {
    check_layer<float>(lc, rng);
    check_layer<double>(lc, rng);
  }
}

// Between position-major neighbours (stride 1): the same sums, read and written in that layout.
TEST(Conv2DLayer, PositionMajorInputsAndOutputsGiveTheSums) {
  Rng rng(16);
  for (const LayerCase& lc : kLayerCases) {
    if (lc.stride != 1) continue;
    for (const auto& [in, out] : {std::pair{true, false}, {false, true}, {true, true}}) {
      check_layer<float>(lc, rng, in, out);
      check_layer<double>(lc, rng, in, out);
    }
  }
}

// ReLU and leaky ReLU are applied as the kernel stores: the same bytes as the linear layer's
// output put through apply_activation, constant channels and position-major outputs included.
TEST(Conv2DLayer, FusedActivationsAreTheLayersActivationAfterwards) {
  Rng rng(17);
  for (const Activation a : {Activation::Relu, Activation::LeakyRelu}) {
    for (const bool pm : {false, true}) {
      ConvDef def;
      def.filters = 16;
      def.activation = Activation::Linear;
      def.leaky_slope = 0.1;
      Conv2D<float> linear(def, {6, 10, 10});
      def.activation = a;
      Conv2D<float> fused(def, {6, 10, 10});
      if (pm) {
        linear.set_layouts(false, true);
        fused.set_layouts(false, true);
      }
      Vector<float> params(linear.num_params()), grads = Vector<float>::Zero(linear.num_params());
      for (auto& v : params) v = uniform<float>(rng);
      linear.bind(params.data(), grads.data());
      fused.bind(params.data(), grads.data());
      M<float> x(600, 3);
      for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform<float>(rng);
      x.col(1).segment(200, 100).setConstant(1.0f);
      M<float> expected(linear.output_shape().size(), 3), got(expected.rows(), 3);
      linear.forward(x, expected);
      apply_activation<float>(a, 0.1f, expected);
      fused.forward(x, got);
      EXPECT_EQ(std::memcmp(expected.data(), got.data(), sizeof(float) * expected.size()), 0)
          << (a == Activation::Relu ? "relu" : "leaky relu") << (pm ? ", position-major" : "");
    }
  }
}

// A sample's outputs do not depend on the batch it is in (acting takes one sample, the update
// a batch of samples with other constant channels): the same bytes.
TEST(Conv2DLayer, ASampleGivesTheSameBytesAloneAndInABatch) {
  Rng rng(14);
  ConvDef def;
  def.filters = 16;
  Conv2D<float> conv(def, {6, 10, 10});
  Vector<float> params(conv.num_params()), grads = Vector<float>::Zero(conv.num_params());
  for (auto& v : params) v = uniform<float>(rng);
  conv.bind(params.data(), grads.data());
  M<float> batch(600, 5);
  for (Eigen::Index i = 0; i < batch.size(); ++i) batch.data()[i] = uniform<float>(rng);
  for (int s = 0; s < 5; ++s) batch.col(s).segment((s % 3) * 100, 100).setConstant(1.0f);
  M<float> together(conv.output_shape().size(), 5), alone(conv.output_shape().size(), 1);
  conv.forward(batch, together);
  for (int s = 0; s < 5; ++s) {
    conv.forward(batch.col(s), alone);
    EXPECT_TRUE((alone.col(0).array() == together.col(s).array()).all()) << "sample " << s;
  }
}

// The pooling layer's gradient goes to each window's first maximum, whichever layouts its
// neighbours have, with channels that fill whole packets (one vectorised pass between
// position-major neighbours) and channels that do not.
template <class T>
void check_pool_layer(int channels) {
  const int C = channels;
  for (const auto& [in, out] :
       {std::pair{false, false}, {true, false}, {false, true}, {true, true}}) {
    SCOPED_TRACE(std::to_string(C) + " channels, input " + (in ? "position" : "channel") +
                 "-major, output " + (out ? "position" : "channel") + "-major");
    MaxPool<T> pool(2, 2, {C, 4, 4});
    if (in || out) pool.set_layouts(in, out);
    M<T> x(16 * C, 2);
    Rng rng(15);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<T>(rng.below(2));
    // Every output its own gradient, so each window's is seen to reach its own maximum.
    M<T> dy0(4 * C, 2);
    for (Eigen::Index i = 0; i < dy0.size(); ++i) dy0.data()[i] = static_cast<T>(i + 1);
    M<T> y_fed(4 * C, 2), dy = to_layout(dy0, C, out), dx_fed(16 * C, 2);
    pool.forward(to_layout(x, C, in), y_fed);
    pool.backward(to_layout(x, C, in), y_fed, dy, dx_fed, true);
    const M<T> y = from_layout(y_fed, C, out), dx = from_layout(dx_fed, C, in);
    for (int s = 0; s < 2; ++s) {
      for (int c = 0; c < C; ++c) {
        for (int o = 0; o < 4; ++o) {
          const int corner = c * 16 + (o / 2) * 8 + (o % 2) * 2;
          const int window[] = {corner, corner + 1, corner + 4, corner + 5};
          int first = window[0];
          for (int e : window) {
            if (x(e, s) > x(first, s)) first = e;
          }
          EXPECT_EQ(y(c * 4 + o, s), x(first, s));
          for (int e : window) EXPECT_EQ(dx(e, s), e == first ? dy0(c * 4 + o, s) : T(0));
        }
      }
    }
  }
}

TEST(MaxPoolLayer, TheGradientGoesToTheFirstMaximum) {
  for (int channels : {2, 16}) {
    check_pool_layer<float>(channels);
    check_pool_layer<double>(channels);
  }
}

}  // namespace
}  // namespace marl::nn
