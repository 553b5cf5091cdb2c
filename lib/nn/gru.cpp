#include "nn/gru.hpp"

#include <stdexcept>
#include <string>

namespace marl::nn {

template <class T>
Gru<T>::Gru(int inputs, int units) : inputs_(inputs), units_(units) {}

template <class T>
Gru<T>::Gru(const GruDef& def, Shape input) : Gru(input.size(), def.units) {}

template <class T>
Shape Gru<T>::output_shape(const GruDef& def, const Params&, Shape) {
  return {def.units, 1, 1};
}

template <class T>
void Gru<T>::bind(T* params, T* grads) {
  w_ = params;
  dw_ = grads;
}

template <class T>
void Gru<T>::initialize(InitScheme scheme, Rng& rng) {
  init_weights(scheme, inputs_, 3 * units_, w_input(w_).data(),
               static_cast<std::size_t>(3 * units_) * inputs_, rng);
  init_weights(scheme, units_, 3 * units_, w_hidden(w_).data(),
               static_cast<std::size_t>(3 * units_) * units_, rng);
  b_input(w_).setZero();
  b_hidden(w_).setZero();
}

template <class T>
void Gru<T>::set_sequences(int sequences, const T* initial, std::span<const std::uint8_t> resets) {
  sequences_ = sequences;
  initial_ = initial;
  resets_ = resets;
}

template <class T>
void Gru<T>::reserve(int batch) {
  if (input_pre_.cols() >= batch) return;
  input_pre_.resize(3 * units_, batch);
  gates_.resize(4 * units_, batch);
  previous_.resize(units_, batch);
  grad_input_pre_.resize(3 * units_, batch);
}

template <class T>
void Gru<T>::forward(ConstRef<T> x, MutRef<T> y) {
  const Eigen::Index cols = x.cols();
  const Eigen::Index B = sequences_ > 0 ? sequences_ : cols;
  if (B == 0 || cols % B != 0 ||
      (!resets_.empty() && resets_.size() != static_cast<std::size_t>(cols))) {
    throw std::invalid_argument("a gru forward of " + std::to_string(cols) +
                                " columns does not match its " + std::to_string(B) + " sequences");
  }
  reserve(static_cast<int>(cols));
  const Eigen::Index H = units_, steps = cols / B;
  auto pre = input_pre_.leftCols(cols);
  pre.noalias() = w_input(w_) * x;
  pre.colwise() += b_input(w_);
  step_pre_.resize(3 * H, B);
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Eigen::Index c0 = t * B;
    auto prev = previous_.middleCols(c0, B);
    if (t > 0) {
      prev = y.middleCols(c0 - B, B);
    } else if (initial_ != nullptr) {
      prev = Eigen::Map<const Matrix<T>>(initial_, H, B);
    } else {
      prev.setZero();
    }
    for (Eigen::Index b = 0; b < B; ++b) {
      if (resets_at(c0 + b)) prev.col(b).setZero();
    }
    step_pre_.noalias() = w_hidden(w_) * prev;
    step_pre_.colwise() += b_hidden(w_);
    auto g = gates_.middleCols(c0, B);
    const auto ip = pre.middleCols(c0, B);
    auto r = g.topRows(H), z = g.middleRows(H, H), n = g.middleRows(2 * H, H), hn = g.bottomRows(H);
    r = (T(1) + (-(ip.topRows(H) + step_pre_.topRows(H))).array().exp()).inverse().matrix();
    z = (T(1) + (-(ip.middleRows(H, H) + step_pre_.middleRows(H, H))).array().exp())
            .inverse()
            .matrix();
    hn = step_pre_.bottomRows(H);
    n = (ip.bottomRows(H).array() + r.array() * hn.array()).tanh().matrix();
    y.middleCols(c0, B) = ((T(1) - z.array()) * n.array() + z.array() * prev.array()).matrix();
  }
}

template <class T>
void Gru<T>::backward(ConstRef<T> x, ConstRef<T>, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  const Eigen::Index cols = x.cols();
  const Eigen::Index B = sequences_ > 0 ? sequences_ : cols;
  const Eigen::Index H = units_, steps = cols / B;
  auto gi = grad_input_pre_.leftCols(cols);
  grad_hidden_pre_.resize(3 * H, B);
  carried_.setZero(H, B);
  Map dwh = w_hidden(dw_);
  VecMap dbh = b_hidden(dw_);
  for (Eigen::Index t = steps; t-- > 0;) {
    const Eigen::Index c0 = t * B;
    const auto g = gates_.middleCols(c0, B);
    const auto r = g.topRows(H).array(), z = g.middleRows(H, H).array(),
               n = g.middleRows(2 * H, H).array(), hn = g.bottomRows(H).array();
    const auto prev = previous_.middleCols(c0, B);
    auto dh = dy.middleCols(c0, B);
    dh += carried_;
    auto gib = gi.middleCols(c0, B);
    // dL/d(pre-activation of n), of z and of r; the hidden part of n's is r times n's.
    gib.bottomRows(H) = (dh.array() * (T(1) - z) * (T(1) - n * n)).matrix();
    gib.middleRows(H, H) = (dh.array() * (prev.array() - n) * z * (T(1) - z)).matrix();
    gib.topRows(H) = (gib.bottomRows(H).array() * hn * r * (T(1) - r)).matrix();
    grad_hidden_pre_.topRows(2 * H) = gib.topRows(2 * H);
    grad_hidden_pre_.bottomRows(H) = (gib.bottomRows(H).array() * r).matrix();
    dwh.noalias() += grad_hidden_pre_ * prev.transpose();
    dbh += grad_hidden_pre_.rowwise().sum();
    carried_ = (dh.array() * z).matrix();
    carried_.noalias() += w_hidden(w_).transpose() * grad_hidden_pre_;
    for (Eigen::Index b = 0; b < B; ++b) {
      if (resets_at(c0 + b)) carried_.col(b).setZero();
    }
  }
  Map dwi = w_input(dw_);
  dwi.noalias() += gi * x.transpose();
  b_input(dw_) += gi.rowwise().sum();
  if (need_dx) dx.noalias() = w_input(w_).transpose() * gi;
}

template class Gru<float>;
template class Gru<double>;

namespace {
const Fields<GruDef>& gru_fields() {
  static const Fields<GruDef> fields = [] {
    Fields<GruDef> f;
    f.add("gru", &GruDef::units, "units (the state carried from step to step)")
        .in_range(1, 1e5)
        .required();
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = LayerRegistry::global().add(LayerRegistry::component(
    "gru",
    "gated recurrent unit: the learners that train it on sequences (drqn, iql, vdn, qmix, "
    "policy_gradient's actor) carry its state through each episode",
    gru_fields(), &make_layer_builder<Gru, GruDef>));
}  // namespace

}  // namespace marl::nn
