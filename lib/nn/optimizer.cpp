#include "nn/optimizer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl::nn {

std::string optimizer_name(OptimizerKind kind) {
  switch (kind) {
    case OptimizerKind::Sgd:
      return "sgd";
    case OptimizerKind::RmsProp:
      return "rmsprop";
    case OptimizerKind::Adam:
      return "adam";
  }
  return "unknown";
}

const Fields<OptimizerDef>& optimizer_fields() {
  static const Fields<OptimizerDef> fields = [] {
    Fields<OptimizerDef> f;
    f.choice("type", &OptimizerDef::kind,
             {{"sgd", OptimizerKind::Sgd},
              {"rmsprop", OptimizerKind::RmsProp},
              {"adam", OptimizerKind::Adam}},
             "update rule");
    f.add("learning_rate", &OptimizerDef::learning_rate, "step size").greater_than(0);
    f.add("momentum", &OptimizerDef::momentum, "sgd: heavy-ball momentum").at_least(0).less_than(1);
    f.add("rho", &OptimizerDef::rho, "rmsprop: decay of the mean square").at_least(0).less_than(1);
    f.add("beta1", &OptimizerDef::beta1, "adam: decay of the first moment")
        .at_least(0)
        .less_than(1);
    f.add("beta2", &OptimizerDef::beta2, "adam: decay of the second moment")
        .at_least(0)
        .less_than(1);
    f.add("epsilon", &OptimizerDef::epsilon, "rmsprop and adam: added to the root").greater_than(0);
    f.add("clip_norm", &OptimizerDef::clip_norm,
          "clip the gradient's global L2 norm to this; 0 is off")
        .at_least(0);
    f.add("decay_steps", &OptimizerDef::decay_steps,
          "updates over which the rate falls linearly to final_learning_rate; 0 is constant")
        .in_range(0, 1e12);
    f.add("decay_fraction", &OptimizerDef::decay_fraction,
          "share of the run's updates over which the rate falls to final_learning_rate, the "
          "decay's length following the budget; 0: decay_steps as given")
        .in_range(0, 1);
    f.add("final_learning_rate", &OptimizerDef::final_learning_rate, "the rate after the decay")
        .at_least(0);
    f.check([](const OptimizerDef& d, const Params& p) {
      if (d.decay_steps > 0 && d.decay_fraction > 0) {
        p.fail("decay_fraction", "gives the decay's length, as decay_steps " +
                                     std::to_string(d.decay_steps) + " already does; keep one");
      }
      if (d.decay_steps == 0 && d.decay_fraction == 0 && d.final_learning_rate != 0) {
        p.fail("final_learning_rate", "has no effect without decay_steps or decay_fraction > 0");
      }
    });
    return f;
  }();
  return fields;
}

double OptimizerDef::learning_rate_at(long long update) const {
  if (decay_steps <= 0) return learning_rate;
  const double progress =
      std::min(1.0, static_cast<double>(update) / static_cast<double>(decay_steps));
  return learning_rate + (final_learning_rate - learning_rate) * progress;
}

template <class T>
T clip_gradient_norm(Vector<T>& grads, T max_norm) {
  const T norm = grads.norm();
  if (max_norm > T(0) && norm > max_norm) grads *= max_norm / norm;
  return norm;
}

template <class T>
Optimizer<T>::Optimizer(OptimizerDef def, Eigen::Index num_params) : def_(def) {
  a_ = Vector<T>::Zero(num_params);
  if (def_.kind == OptimizerKind::Adam) b_ = Vector<T>::Zero(num_params);
}

template <class T>
T Optimizer<T>::step(Vector<T>& params, Vector<T>& grads) {
  if (params.size() != a_.size() || grads.size() != a_.size()) {
    throw std::invalid_argument("optimizer built for " + std::to_string(a_.size()) +
                                " parameters, got " + std::to_string(params.size()));
  }
  // The norm costs a pass over the gradient; it is only taken when clipping needs it.
  const T norm = def_.clip_norm > 0 ? clip_gradient_norm(grads, static_cast<T>(def_.clip_norm))
                 : measure_norm_    ? grads.norm()
                                    : std::numeric_limits<T>::quiet_NaN();
  last_norm_ = norm;
  ++t_;
  const T lr = static_cast<T>(def_.learning_rate_at(t_));
  switch (def_.kind) {
    case OptimizerKind::Sgd:
      if (def_.momentum > 0) {
        a_ = static_cast<T>(def_.momentum) * a_ + grads;
        params -= lr * a_;
      } else {
        params -= lr * grads;
      }
      break;
    case OptimizerKind::RmsProp: {
      const T rho = static_cast<T>(def_.rho);
      a_.array() = rho * a_.array() + (T(1) - rho) * grads.array().square();
      params.array() -= lr * grads.array() / (a_.array().sqrt() + static_cast<T>(def_.epsilon));
      break;
    }
    case OptimizerKind::Adam: {
      const T b1 = static_cast<T>(def_.beta1), b2 = static_cast<T>(def_.beta2);
      const T c1 = T(1) - static_cast<T>(std::pow(def_.beta1, static_cast<double>(t_)));
      const T c2 = T(1) - static_cast<T>(std::pow(def_.beta2, static_cast<double>(t_)));
      a_ = b1 * a_ + (T(1) - b1) * grads;
      b_.array() = b2 * b_.array() + (T(1) - b2) * grads.array().square();
      // lr m / c1 / (sqrt(v / c2) + eps) with the corrections folded into scalars, as PyTorch
      // does: one division and one root per parameter instead of three divisions.
      const T step_size = lr / c1, root_c2 = T(1) / std::sqrt(c2);
      params.array() -=
          step_size * a_.array() / (b_.array().sqrt() * root_c2 + static_cast<T>(def_.epsilon));
      break;
    }
  }
  return norm;
}

template <class T>
std::vector<Vector<T>*> Optimizer<T>::state() {
  if (def_.kind == OptimizerKind::Adam) return {&a_, &b_};
  return {&a_};
}

template float clip_gradient_norm<float>(Vector<float>&, float);
template double clip_gradient_norm<double>(Vector<double>&, double);
template class Optimizer<float>;
template class Optimizer<double>;

}  // namespace marl::nn
