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
      out_w_((input.width - size) / stride + 1) {}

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
void MaxPool<T>::reserve(int batch) {
  const std::size_t needed =
      static_cast<std::size_t>(input_.channels) * out_h_ * out_w_ * static_cast<std::size_t>(batch);
  if (argmax_.size() < needed) argmax_.resize(needed);
}

template <class T>
void MaxPool<T>::forward(ConstRef<T> x, MutRef<T> y) {
  reserve(static_cast<int>(x.cols()));
  const int H = input_.height, W = input_.width;
  const std::size_t out_size = static_cast<std::size_t>(input_.channels) * out_h_ * out_w_;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const T* in = x.col(s).data();
    T* out = y.col(s).data();
    int* arg = argmax_.data() + static_cast<std::size_t>(s) * out_size;
    for (int c = 0; c < input_.channels; ++c) {
      for (int oh = 0; oh < out_h_; ++oh) {
        const int row_start = c * H * W + oh * stride_ * W;
        for (int ow = 0; ow < out_w_; ++ow) {
          const int corner = row_start + ow * stride_;
          int best = corner;
          T value = in[corner];
          for (int i = 0; i < size_; ++i) {
            const int row = corner + i * W;
            for (int j = 0; j < size_; ++j) {
              // Selects instead of a branch: which element wins is data-dependent and
              // unpredictable, and a mispredicted branch per element dominated the layer.
              const T v = in[row + j];
              const bool larger = v > value;
              value = larger ? v : value;
              best = larger ? row + j : best;
            }
          }
          *out++ = value;
          *arg++ = best;
        }
      }
    }
  }
}

template <class T>
void MaxPool<T>::backward(ConstRef<T> x, ConstRef<T>, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  if (!need_dx) return;
  dx.setZero();
  const std::size_t out_size = static_cast<std::size_t>(input_.channels) * out_h_ * out_w_;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const int* arg = argmax_.data() + static_cast<std::size_t>(s) * out_size;
    for (std::size_t o = 0; o < out_size; ++o) {
      dx(arg[o], s) += dy(static_cast<Eigen::Index>(o), s);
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
