#include "nn/pooling.hpp"

namespace marl::nn {

namespace {
int pool_stride(const MaxPoolDef& d) {
  return d.stride == 0 ? d.size : d.stride;
}
}  // namespace

template <class T>
MaxPool<T>::MaxPool(int size, int stride, Shape input)
    : size_(size),
      stride_(stride),
      input_(input),
      out_h_((input.height - size) / stride + 1),
      out_w_((input.width - size) / stride + 1),
      cp_(kernels::whole_packets<T>(input.channels)),
      in_hwc_(static_cast<std::size_t>(input.height * input.width * cp_)),
      out_hwc_(static_cast<std::size_t>(out_h_ * out_w_ * cp_)) {}

template <class T>
MaxPool<T>::MaxPool(const MaxPoolDef& def, Shape input)
    : MaxPool(def.size, pool_stride(def), input) {}

template <class T>
Shape MaxPool<T>::output_shape(const MaxPoolDef& def, const Params& options, Shape input) {
  const int size = def.size;
  const int stride = pool_stride(def);
  if (input.height < size || input.width < size) {
    options.fail("maxpool", "a " + std::to_string(size) + "x" + std::to_string(size) +
                                " window does not fit the input of shape " + input.to_string() +
                                " (channels x height x width)");
  }
  return {input.channels, (input.height - size) / stride + 1, (input.width - size) / stride + 1};
}

template <class T>
double MaxPool<T>::scratch_size(const MaxPoolDef& def, Shape input, int batch) {
  const int stride = pool_stride(def);
  const double out =
      double((input.height - def.size) / stride + 1) * ((input.width - def.size) / stride + 1);
  const double cp = static_cast<double>(kernels::whole_packets<T>(input.channels));
  return (double(input.height) * input.width + out) * cp + out * cp * batch;
}

template <class T>
void MaxPool<T>::reserve(int batch) {
  const auto needed =
      static_cast<std::size_t>(out_h_ * out_w_ * cp_) * static_cast<std::size_t>(batch);
  if (first_.size() < needed) first_.resize(needed);
}

template <class T>
void MaxPool<T>::forward(ConstRef<T> x, MutRef<T> y) {
  reserve(static_cast<int>(x.cols()));
  const int C = input_.channels, HW = input_.height * input_.width, O = out_h_ * out_w_;
  // Position-major neighbours with whole packets of channels are read and written in place.
  const bool read_in_place = input_pm_ && cp_ == C, write_in_place = output_pm_ && cp_ == C;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const T* in = read_in_place ? x.col(s).data() : in_hwc_.data();
    if (!input_pm_) {
      kernels::to_position_major(x.col(s).data(), C, HW, cp_, in_hwc_.data());
    } else if (!read_in_place) {
      for (int p = 0; p < HW; ++p)
        std::copy_n(x.col(s).data() + p * C, C, in_hwc_.data() + p * cp_);
    }
    T* out = write_in_place ? y.col(s).data() : out_hwc_.data();
    kernels::max_pool(in, cp_, input_.height, input_.width, size_, stride_, out,
                      first_.data() + s * O * cp_);
    if (!output_pm_) {
      kernels::to_channel_major(out_hwc_.data(), C, O, cp_, y.col(s).data());
    } else if (!write_in_place) {
      for (int o = 0; o < O; ++o)
        std::copy_n(out_hwc_.data() + o * cp_, C, y.col(s).data() + o * C);
    }
  }
}

template <class T>
void MaxPool<T>::backward(ConstRef<T> x, ConstRef<T>, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  if (!need_dx) return;
  const int C = input_.channels, H = input_.height, W = input_.width, O = out_h_ * out_w_;
  // Tiling windows between position-major neighbours with whole packets: one vectorised pass.
  if (input_pm_ && output_pm_ && cp_ == C && stride_ == size_ && H % size_ == 0 && W % size_ == 0) {
    for (Eigen::Index s = 0; s < x.cols(); ++s) {
      kernels::max_pool_tiled_gradient(dy.col(s).data(), first_.data() + s * O * cp_, cp_, H, W,
                                       size_, dx.col(s).data());
    }
    return;
  }
  dx.setZero();
  // Where element (c, position) of the input and of the output lie in their layouts.
  const int in_c = input_pm_ ? 1 : H * W, in_p = input_pm_ ? C : 1;
  const int out_c = output_pm_ ? 1 : O, out_p = output_pm_ ? C : 1;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const T* first = first_.data() + s * O * cp_;
    const T* g = dy.col(s).data();
    T* d = dx.col(s).data();
    for (int o = 0; o < O; ++o) {
      const int corner = (o / out_w_) * stride_ * W + (o % out_w_) * stride_;
      for (int c = 0; c < C; ++c) {
        const int e = static_cast<int>(first[o * cp_ + c]);
        d[c * in_c + (corner + (e / size_) * W + e % size_) * in_p] += g[c * out_c + o * out_p];
      }
    }
  }
}

template class MaxPool<float>;
template class MaxPool<double>;
template class Flatten<float>;
template class Flatten<double>;

namespace {
const Fields<MaxPoolDef>& maxpool_fields() {
  static const Fields<MaxPoolDef> fields = [] {
    Fields<MaxPoolDef> f;
    f.add("maxpool", &MaxPoolDef::size, "window height and width").in_range(1, 1e3).required();
    f.add("stride", &MaxPoolDef::stride, "step between windows; 0 means the window size")
        .in_range(0, 1e3);
    return f;
  }();
  return fields;
}

const Fields<FlattenDef>& flatten_fields() {
  static const Fields<FlattenDef> fields = [] {
    Fields<FlattenDef> f;
    f.add("flatten", &FlattenDef::flatten, "write 'flatten' (or flatten: true) in the layer list");
    f.check([](const FlattenDef& d, const Params& p) {
      if (!d.flatten) p.fail("flatten", "'flatten: false' does nothing; remove the entry");
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered_pool = LayerRegistry::global().add(
    LayerRegistry::component("maxpool", "max pooling per channel", maxpool_fields(),
                             &make_layer_builder<MaxPool, MaxPoolDef>));
[[maybe_unused]] const bool registered_flatten =
    LayerRegistry::global().add(LayerRegistry::component(
        "flatten", "channels x height x width to a flat vector (dense layers also flatten)",
        flatten_fields(), &make_layer_builder<Flatten, FlattenDef>));
}  // namespace

}  // namespace marl::nn
