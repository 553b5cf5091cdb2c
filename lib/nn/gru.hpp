#pragma once

#include <cstdint>
#include <span>

#include "nn/layer.hpp"

namespace marl::nn {

/// A `{gru: units}` entry of a topology.
struct GruDef {
  int units = 0;
};

/// A gated recurrent unit (Cho et al. 2014, in PyTorch's form):
///   r = sigmoid(W_ir x + b_ir + W_hr h + b_hr)
///   z = sigmoid(W_iz x + b_iz + W_hz h + b_hz)
///   n = tanh(W_in x + b_in + r * (W_hn h + b_hn))
///   h' = (1 - z) * n + z * h
/// Its output is h'. A forward runs the sequences the network laid out step-major (column
/// t * sequences + b is step t of sequence b: Layer::set_sequences), from each sequence's initial
/// state, restarting at zero where a column is marked as an episode's start; the backward is
/// backpropagation through time over the whole forward. No gradient reaches the initial state:
/// what came before a sequence (its burn-in) is a constant of the update.
template <class T>
class Gru final : public Layer<T> {
 public:
  static constexpr bool kRecurrent = true;
  Gru(const GruDef& def, Shape input);
  Gru(int inputs, int units);
  static Shape output_shape(const GruDef& def, const Params& options, Shape input);
  static double param_count(const GruDef& def, Shape input) {
    return 3.0 * def.units * (input.size() + def.units + 2);
  }

  Shape output_shape() const override { return {units_, 1, 1}; }
  int num_params() const override { return 3 * units_ * (inputs_ + units_ + 2); }
  long long forward_macs() const override {
    return 3LL * units_ * (static_cast<long long>(inputs_) + units_);
  }
  int state_size() const override { return units_; }
  void set_sequences(int sequences, const T* initial,
                     std::span<const std::uint8_t> resets) override;
  void bind(T* params, T* grads) override;
  void initialize(InitScheme scheme, Rng& rng) override;
  void reserve(int batch) override;
  void forward(ConstRef<T> x, MutRef<T> y) override;
  void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) override;

 private:
  using Map = Eigen::Map<Matrix<T>>;
  using VecMap = Eigen::Map<Vector<T>>;
  Map w_input(T* base) const { return Map(base, 3 * units_, inputs_); }
  Map w_hidden(T* base) const { return Map(base + 3 * units_ * inputs_, 3 * units_, units_); }
  VecMap b_input(T* base) const {
    return VecMap(base + 3 * units_ * (inputs_ + units_), 3 * units_);
  }
  VecMap b_hidden(T* base) const {
    return VecMap(base + 3 * units_ * (inputs_ + units_ + 1), 3 * units_);
  }
  /// Whether column `c` starts an episode (its previous state is zero).
  bool resets_at(Eigen::Index c) const {
    return !resets_.empty() && resets_[static_cast<std::size_t>(c)] != 0;
  }

  int inputs_, units_;
  T* w_ = nullptr;
  T* dw_ = nullptr;
  int sequences_ = 0;  ///< 0: every column its own one-step sequence from zero
  const T* initial_ = nullptr;
  std::span<const std::uint8_t> resets_;
  /// Per column of the last forward: the input pre-activations W_i x + b_i (3 units), then the
  /// gates r, z, n and the hidden candidate W_hn h + b_hn; the state each step started from.
  Matrix<T> input_pre_, gates_, previous_;
  Matrix<T> step_pre_, grad_input_pre_, grad_hidden_pre_, carried_;  ///< per-step scratch
};

}  // namespace marl::nn
