#pragma once

#include <span>

#include "nn/tensor.hpp"

namespace marl::nn {

enum class LossKind { SquaredError, Huber };

struct LossDef {
  LossKind kind = LossKind::SquaredError;
  double huber_delta = 1.0;
};

/// The minibatch loss (1/B) sum_d w_d sum_i l(o_id - y_id) with l(e) = e^2 / 2 (report eq. 4.14)
/// or Huber's l(e) = e^2 / 2 for |e| <= delta and delta (|e| - delta / 2) beyond; writes
/// dL/doutput into `grad` (same shape as `output`) and returns the loss.
///
/// `weights` (importance-sampling weights) is empty for w_d = 1. With `actions` non-empty only
/// output actions[d] of sample d counts (the DQN case: the target exists for the taken action
/// only); `target` is then one row, target(0, d) for that action.
template <class T>
T loss_and_gradient(const LossDef& loss, ConstRef<T> output, ConstRef<T> target,
                    std::span<const T> weights, std::span<const int> actions, MutRef<T> grad);

}  // namespace marl::nn
