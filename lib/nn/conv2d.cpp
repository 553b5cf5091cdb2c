#include "nn/conv2d.hpp"

namespace marl::nn {

namespace {
int conv_extent(int size, int kernel, int stride, int padding) {
  return (size + 2 * padding - kernel) / stride + 1;
}

template <class T>
typename Conv2D<T>::Def def_from(const Params& p) {
  typename Conv2D<T>::Def d;
  d.filters = static_cast<int>(p.integer("conv"));
  d.kernel = static_cast<int>(p.integer("kernel"));
  d.stride = static_cast<int>(p.integer("stride"));
  d.padding = static_cast<int>(p.integer("padding"));
  d.activation = activation_from_name(p.string("activation"));
  d.leaky_slope = static_cast<T>(p.real("leaky_slope"));
  return d;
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
Conv2D<T>::Conv2D(const Params& options, Shape input) : Conv2D(def_from<T>(options), input) {}

template <class T>
Shape Conv2D<T>::output_shape(const Params& options, Shape input) {
  const auto d = def_from<T>(options);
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
  if (cols_.cols() < static_cast<Eigen::Index>(positions_) * batch) {
    cols_.resize(patch_, static_cast<Eigen::Index>(positions_) * batch);
  }
  if (dcols_.size() == 0) dcols_.resize(patch_, positions_);
}

template <class T>
void Conv2D<T>::im2col(const T* image, T* cols) const {
  const int k = def_.kernel, H = input_.height, W = input_.width;
  for (int oh = 0; oh < out_h_; ++oh) {
    for (int ow = 0; ow < out_w_; ++ow) {
      T* column = cols + static_cast<std::size_t>(oh * out_w_ + ow) * patch_;
      int r = 0;
      for (int c = 0; c < input_.channels; ++c) {
        const T* plane = image + static_cast<std::size_t>(c) * H * W;
        for (int ki = 0; ki < k; ++ki) {
          const int ih = oh * def_.stride - def_.padding + ki;
          for (int kj = 0; kj < k; ++kj, ++r) {
            const int iw = ow * def_.stride - def_.padding + kj;
            column[r] = (ih >= 0 && ih < H && iw >= 0 && iw < W) ? plane[ih * W + iw] : T(0);
          }
        }
      }
    }
  }
}

template <class T>
void Conv2D<T>::col2im_add(const T* cols, T* image) const {
  const int k = def_.kernel, H = input_.height, W = input_.width;
  for (int oh = 0; oh < out_h_; ++oh) {
    for (int ow = 0; ow < out_w_; ++ow) {
      const T* column = cols + static_cast<std::size_t>(oh * out_w_ + ow) * patch_;
      int r = 0;
      for (int c = 0; c < input_.channels; ++c) {
        T* plane = image + static_cast<std::size_t>(c) * H * W;
        for (int ki = 0; ki < k; ++ki) {
          const int ih = oh * def_.stride - def_.padding + ki;
          for (int kj = 0; kj < k; ++kj, ++r) {
            const int iw = ow * def_.stride - def_.padding + kj;
            if (ih >= 0 && ih < H && iw >= 0 && iw < W) plane[ih * W + iw] += column[r];
          }
        }
      }
    }
  }
}

template <class T>
void Conv2D<T>::forward(ConstRef<T> x, MutRef<T> y) {
  const auto batch = x.cols();
  reserve(static_cast<int>(batch));
  const Eigen::Map<const Matrix<T>> w(w_, def_.filters, patch_);
  const Eigen::Map<const Vector<T>> b(w_ + static_cast<std::size_t>(def_.filters) * patch_,
                                      def_.filters);
  for (Eigen::Index s = 0; s < batch; ++s) {
    auto cols = cols_.middleCols(s * positions_, positions_);
    im2col(x.col(s).data(), cols.data());
    // The sample's output, channel-major, is the positions x filters matrix cols^T W^T.
    Eigen::Map<Matrix<T>> out(y.col(s).data(), positions_, def_.filters);
    out.noalias() = cols.transpose() * w.transpose();
    out.rowwise() += b.transpose();
  }
  apply_activation<T>(def_.activation, def_.leaky_slope, y);
}

template <class T>
void Conv2D<T>::backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  multiply_by_derivative<T>(def_.activation, def_.leaky_slope, y, dy);
  const Eigen::Map<const Matrix<T>> w(w_, def_.filters, patch_);
  Eigen::Map<Matrix<T>> dw(dw_, def_.filters, patch_);
  Eigen::Map<Vector<T>> db(dw_ + static_cast<std::size_t>(def_.filters) * patch_, def_.filters);
  if (need_dx) dx.setZero();
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const auto cols = cols_.middleCols(s * positions_, positions_);
    const Eigen::Map<const Matrix<T>> g(dy.col(s).data(), positions_, def_.filters);
    dw.noalias() += g.transpose() * cols.transpose();
    db += g.colwise().sum().transpose();
    if (need_dx) {
      dcols_.noalias() = w.transpose() * g.transpose();
      col2im_add(dcols_.data(), dx.col(s).data());
    }
  }
}

template class Conv2D<float>;
template class Conv2D<double>;

namespace {
Schema conv_schema() {
  Schema s;
  s.integer("conv", 0, "number of filters").in_range(1, 1e5).required();
  s.integer("kernel", 3, "kernel height and width").in_range(1, 1e3);
  s.integer("stride", 1, "step between kernel positions").in_range(1, 1e3);
  s.integer("padding", 0, "zero padding on every side").in_range(0, 1e3);
  s.choice("activation", "linear", activation_names(), "activation function");
  s.real("leaky_slope", 0.01, "slope of leaky_relu below zero").greater_than(0).less_than(1);
  return s;
}

[[maybe_unused]] const bool registered =
    LayerRegistry::global().add({"conv", "2-D convolution over a channels x height x width input",
                                 conv_schema(), &make_layer_builder<Conv2D>});
}  // namespace

}  // namespace marl::nn
