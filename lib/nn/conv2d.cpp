#include "nn/conv2d.hpp"

#include <algorithm>

namespace marl::nn {

namespace {
int conv_extent(int size, int kernel, int stride, int padding) {
  return (size + 2 * padding - kernel) / stride + 1;
}

}  // namespace

template <class T>
Conv2D<T>::Conv2D(Def def, Shape input)
    : def_(def),
      input_(input),
      out_h_(conv_extent(input.height, def.kernel, def.stride, def.padding)),
      out_w_(conv_extent(input.width, def.kernel, def.stride, def.padding)),
      patch_(input.channels * def.kernel * def.kernel),
      positions_(out_h_ * out_w_) {}

template <class T>
Shape Conv2D<T>::output_shape(const Def& d, const Params& options, Shape input) {
  if (input.height + 2 * d.padding < d.kernel || input.width + 2 * d.padding < d.kernel) {
    options.fail("kernel", "a " + std::to_string(d.kernel) + "x" + std::to_string(d.kernel) +
                               " kernel does not fit the input of shape " + input.to_string() +
                               " (channels x height x width) with padding " +
                               std::to_string(d.padding));
  }
  return {d.filters, conv_extent(input.height, d.kernel, d.stride, d.padding),
          conv_extent(input.width, d.kernel, d.stride, d.padding)};
}

template <class T>
void Conv2D<T>::bind(T* params, T* grads) {
  w_ = params;
  dw_ = grads;
}

template <class T>
void Conv2D<T>::initialize(InitScheme scheme, Rng& rng) {
  const auto weights = static_cast<std::size_t>(def_.filters) * patch_;
  init_weights(scheme, patch_, def_.filters * def_.kernel * def_.kernel, w_, weights, rng);
  std::fill(w_ + weights, w_ + weights + def_.filters, T(0));
}

template <class T>
void Conv2D<T>::reserve(int batch) {
  const Eigen::Index rows = static_cast<Eigen::Index>(positions_) * batch;
  if (cols_.rows() < rows) {
    cols_.resize(rows, patch_);
    z_.resize(rows, def_.filters);
    dcols_.resize(rows, patch_);
  }
}

template <class T>
void Conv2D<T>::valid_columns(int kj, int& lo, int& hi) const {
  const int s = def_.stride, first = def_.padding - kj, last = input_.width - 1 + def_.padding - kj;
  lo = first <= 0 ? 0 : (first + s - 1) / s;
  hi = last < 0 ? 0 : last / s + 1;
  hi = std::min(hi, out_w_);
  lo = std::min(lo, hi);
}

template <class T>
void Conv2D<T>::im2col(const T* image, T* cols, Eigen::Index stride) const {
  const int k = def_.kernel, H = input_.height, W = input_.width, s = def_.stride;
  int r = 0;
  for (int c = 0; c < input_.channels; ++c) {
    const T* plane = image + static_cast<std::size_t>(c) * H * W;
    for (int ki = 0; ki < k; ++ki) {
      for (int kj = 0; kj < k; ++kj, ++r) {
        T* row = cols + r * stride;
        int lo, hi;
        valid_columns(kj, lo, hi);
        for (int oh = 0; oh < out_h_; ++oh) {
          T* d = row + oh * out_w_;
          const int ih = oh * s - def_.padding + ki;
          if (ih < 0 || ih >= H) {
            std::fill(d, d + out_w_, T(0));
            continue;
          }
          const T* src = plane + ih * W - def_.padding + kj;
          std::fill(d, d + lo, T(0));
          for (int ow = lo; ow < hi; ++ow) d[ow] = src[ow * s];
          std::fill(d + hi, d + out_w_, T(0));
        }
      }
    }
  }
}

template <class T>
void Conv2D<T>::col2im_add(const T* cols, Eigen::Index stride, T* image) const {
  const int k = def_.kernel, H = input_.height, W = input_.width, s = def_.stride;
  int r = 0;
  for (int c = 0; c < input_.channels; ++c) {
    T* plane = image + static_cast<std::size_t>(c) * H * W;
    for (int ki = 0; ki < k; ++ki) {
      for (int kj = 0; kj < k; ++kj, ++r) {
        const T* row = cols + r * stride;
        int lo, hi;
        valid_columns(kj, lo, hi);
        for (int oh = 0; oh < out_h_; ++oh) {
          const int ih = oh * s - def_.padding + ki;
          if (ih < 0 || ih >= H) continue;
          const T* g = row + oh * out_w_;
          T* dst = plane + ih * W - def_.padding + kj;
          for (int ow = lo; ow < hi; ++ow) dst[ow * s] += g[ow];
        }
      }
    }
  }
}

template <class T>
void Conv2D<T>::forward(ConstRef<T> x, MutRef<T> y) {
  const auto batch = x.cols();
  reserve(static_cast<int>(batch));
  const Eigen::Index rows = positions_ * batch, stride = cols_.rows();
  const Eigen::Map<const Matrix<T>> w(w_, def_.filters, patch_);
  const T* b = w_ + static_cast<std::size_t>(def_.filters) * patch_;
  for (Eigen::Index s = 0; s < batch; ++s) {
    im2col(x.col(s).data(), cols_.data() + s * positions_, stride);
  }
  auto z = z_.topRows(rows);
  z.noalias() = cols_.topRows(rows) * w.transpose();
  // Row s * positions + p of z is position p of sample s; outputs are channel-major.
  for (Eigen::Index s = 0; s < batch; ++s) {
    T* out = y.col(s).data();
    for (int f = 0; f < def_.filters; ++f) {
      const T* src = z_.col(f).data() + s * positions_;
      T* dst = out + f * positions_;
      for (int p = 0; p < positions_; ++p) dst[p] = src[p] + b[f];
    }
  }
  apply_activation<T>(def_.activation, static_cast<T>(def_.leaky_slope), y);
}

template <class T>
void Conv2D<T>::backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  multiply_by_derivative<T>(def_.activation, static_cast<T>(def_.leaky_slope), y, dy);
  const auto batch = x.cols();
  const Eigen::Index rows = positions_ * batch, stride = cols_.rows();
  for (Eigen::Index s = 0; s < batch; ++s) {
    const T* g = dy.col(s).data();
    for (int f = 0; f < def_.filters; ++f) {
      std::copy(g + f * positions_, g + (f + 1) * positions_, z_.col(f).data() + s * positions_);
    }
  }
  const auto dz = z_.topRows(rows);
  Eigen::Map<Matrix<T>> dw(dw_, def_.filters, patch_);
  Eigen::Map<Vector<T>> db(dw_ + static_cast<std::size_t>(def_.filters) * patch_, def_.filters);
  dw.noalias() += dz.transpose() * cols_.topRows(rows);
  db += dz.colwise().sum().transpose();
  if (need_dx) {
    const Eigen::Map<const Matrix<T>> w(w_, def_.filters, patch_);
    dcols_.topRows(rows).noalias() = dz * w;
    dx.setZero();
    for (Eigen::Index s = 0; s < batch; ++s) {
      col2im_add(dcols_.data() + s * positions_, stride, dx.col(s).data());
    }
  }
}

template class Conv2D<float>;
template class Conv2D<double>;

namespace {
const Fields<ConvDef>& conv_fields() {
  static const Fields<ConvDef> fields = [] {
    Fields<ConvDef> f;
    f.add("conv", &ConvDef::filters, "number of filters").in_range(1, 1e5).required();
    f.add("kernel", &ConvDef::kernel, "kernel height and width").in_range(1, 1e3);
    f.add("stride", &ConvDef::stride, "step between kernel positions").in_range(1, 1e3);
    f.add("padding", &ConvDef::padding, "zero padding on every side").in_range(0, 1e3);
    f.choice("activation", &ConvDef::activation, activation_choices(), "activation function");
    f.add("leaky_slope", &ConvDef::leaky_slope, "slope of leaky_relu below zero")
        .greater_than(0)
        .less_than(1);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = LayerRegistry::global().add(
    LayerRegistry::component("conv", "2-D convolution over a channels x height x width input",
                             conv_fields(), &make_layer_builder<Conv2D, ConvDef>));
}  // namespace

}  // namespace marl::nn
