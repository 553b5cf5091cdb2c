#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "nn/tensor.hpp"

namespace marl {
class SectionValues;
}  // namespace marl

namespace marl::nn {

enum class OptimizerKind { Sgd, RmsProp, Adam };

struct OptimizerDef {
  OptimizerKind kind = OptimizerKind::Adam;
  double learning_rate = 1e-3;
  double momentum = 0.0;  ///< SGD: v <- momentum v + g; theta <- theta - lr v
  double rho = 0.99;      ///< RMSProp: s <- rho s + (1 - rho) g^2
  double beta1 = 0.9;     ///< Adam
  double beta2 = 0.999;
  double epsilon = 1e-8;  ///< RMSProp and Adam: added to the root, outside it
  double clip_norm = 0;   ///< clip the global gradient L2 norm to this; 0 turns clipping off
  /// Linear decay from learning_rate to final_learning_rate over the first decay_steps updates,
  /// then held; 0 keeps the rate constant. A decaying rate lets a value learner settle on the
  /// argmax of nearly tied actions instead of flipping between them.
  long long decay_steps = 0;
  /// Above 0: the decay spans this share of the updates the run makes, which the learner counts
  /// from its budget (rl::fit_learning_rate_decay sets decay_steps).
  double decay_fraction = 0;
  double final_learning_rate = 0;

  double learning_rate_at(long long update) const;  ///< update counts from 1
};

/// The `optimizer:` section's key table.
const Fields<OptimizerDef>& optimizer_fields();
/// The config's `optimizer:` section (its defaults when absent); marks it used.
const OptimizerDef& optimizer_section(const marl::SectionValues& sections);
std::string optimizer_name(OptimizerKind kind);

/// Scales `grads` so that its L2 norm is at most max_norm; returns the norm before clipping.
template <class T>
T clip_gradient_norm(Vector<T>& grads, T max_norm);

/// Gradient descent on a flat parameter vector (report eq. 4.16 for plain SGD), with the state
/// (momentum, moment estimates, step count) that save and load carry along.
template <class T>
class Optimizer {
 public:
  Optimizer(OptimizerDef def, Eigen::Index num_params);

  /// Clips (if configured) and applies one update; returns the gradient norm before clipping,
  /// or NaN when clipping is off and the norm is not measured (it then costs nothing).
  T step(Vector<T>& params, Vector<T>& grads);
  /// Whether step() measures the gradient norm without clipping (for the training statistics).
  void measure_norm(bool on) { measure_norm_ = on; }
  /// The gradient norm before clipping of the last step (NaN where it was not measured).
  T last_norm() const { return last_norm_; }
  /// The learning rate of the last step (the first step's before any).
  double learning_rate() const { return def_.learning_rate_at(std::max(t_, 1LL)); }

  const OptimizerDef& def() const { return def_; }
  std::string name() const { return optimizer_name(def_.kind); }
  long long steps() const { return t_; }
  /// The state vectors, in a fixed order (SGD: velocity; RMSProp: mean square; Adam: m, v).
  std::vector<Vector<T>*> state();
  void set_steps(long long t) { t_ = t; }

 private:
  OptimizerDef def_;
  Vector<T> a_, b_;
  long long t_ = 0;
  bool measure_norm_ = false;
  T last_norm_ = std::numeric_limits<T>::quiet_NaN();
};

}  // namespace marl::nn
