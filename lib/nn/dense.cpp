#include "nn/dense.hpp"

namespace marl::nn {

template <class T>
Dense<T>::Dense(int inputs, int outputs, Activation activation, T leaky_slope)
    : inputs_(inputs), outputs_(outputs), activation_(activation), leaky_slope_(leaky_slope) {}

template <class T>
Dense<T>::Dense(const DenseDef& def, Shape input)
    : Dense(input.size(), def.units, def.activation, static_cast<T>(def.leaky_slope)) {}

template <class T>
Shape Dense<T>::output_shape(const DenseDef& def, const Params&, Shape) {
  return {def.units, 1, 1};
}

template <class T>
void Dense<T>::bind(T* params, T* grads) {
  w_ = params;
  dw_ = grads;
}

template <class T>
void Dense<T>::initialize(InitScheme scheme, Rng& rng) {
  const auto weights = static_cast<std::size_t>(outputs_) * inputs_;
  init_weights(scheme, inputs_, outputs_, w_, weights, rng);
  std::fill(w_ + weights, w_ + weights + outputs_, T(0));
}

template <class T>
void Dense<T>::forward(ConstRef<T> x, MutRef<T> y) {
  kernels::dense_forward(w_, outputs_, inputs_, x.data(), x.outerStride(), x.cols(), y.data(),
                         y.outerStride(), activation_, leaky_slope_, scratch_);
}

template <class T>
void Dense<T>::backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  multiply_by_derivative<T>(activation_, leaky_slope_, y, dy);
  kernels::add_outer_products(dy.data(), dy.outerStride(), outputs_, x.data(), x.outerStride(),
                              inputs_, x.cols(), dw_);
  VecMap db(dw_ + static_cast<std::size_t>(outputs_) * inputs_, outputs_);
  db += dy.rowwise().sum();
  if (need_dx) {
    kernels::transposed_product(w_, outputs_, inputs_, dy.data(), dy.outerStride(), dy.cols(),
                                dx.data(), dx.outerStride(), scratch_);
  }
}

template class Dense<float>;
template class Dense<double>;

namespace {
const Fields<DenseDef>& dense_fields() {
  static const Fields<DenseDef> fields = [] {
    Fields<DenseDef> f;
    f.add("dense", &DenseDef::units, "number of units").in_range(1, 1e7).required();
    f.choice("activation", &DenseDef::activation, activation_choices(), "activation function");
    f.add("leaky_slope", &DenseDef::leaky_slope, "slope of leaky_relu below zero")
        .greater_than(0)
        .less_than(1);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = LayerRegistry::global().add(
    LayerRegistry::component("dense", "fully connected layer, y = f(W x + b)", dense_fields(),
                             &make_layer_builder<Dense, DenseDef>));
}  // namespace

}  // namespace marl::nn
