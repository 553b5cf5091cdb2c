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

const Schema& optimizer_schema() {
  static const Schema schema = [] {
    Schema s;
    s.choice("type", "adam", {"sgd", "rmsprop", "adam"}, "update rule");
    s.real("learning_rate", 1e-3, "step size").greater_than(0);
    s.real("momentum", 0.0, "sgd: heavy-ball momentum").at_least(0).less_than(1);
    s.real("rho", 0.99, "rmsprop: decay of the mean square").at_least(0).less_than(1);
    s.real("beta1", 0.9, "adam: decay of the first moment").at_least(0).less_than(1);
    s.real("beta2", 0.999, "adam: decay of the second moment").at_least(0).less_than(1);
    s.real("epsilon", 1e-8, "rmsprop and adam: added to the root").greater_than(0);
    s.real("clip_norm", 0.0, "clip the gradient's global L2 norm to this; 0 is off").at_least(0);
    s.integer("decay_steps", 0,
              "updates over which the rate falls linearly to final_learning_rate; 0 is constant")
        .in_range(0, 1e12);
    s.real("final_learning_rate", 0.0, "the rate after decay_steps updates").at_least(0);
    return s;
  }();
  return schema;
}

OptimizerDef optimizer_def_from(const Params& p) {
  OptimizerDef d;
  const std::string& type = p.string("type");
  d.kind = type == "sgd"       ? OptimizerKind::Sgd
           : type == "rmsprop" ? OptimizerKind::RmsProp
                               : OptimizerKind::Adam;
  d.learning_rate = p.real("learning_rate");
  d.momentum = p.real("momentum");
  d.rho = p.real("rho");
  d.beta1 = p.real("beta1");
  d.beta2 = p.real("beta2");
  d.epsilon = p.real("epsilon");
  d.clip_norm = p.real("clip_norm");
  d.decay_steps = p.integer("decay_steps");
  d.final_learning_rate = p.real("final_learning_rate");
  if (d.decay_steps == 0 && d.final_learning_rate != 0) {
    p.fail("final_learning_rate", "has no effect without decay_steps > 0");
  }
  return d;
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
                                    : std::numeric_limits<T>::quiet_NaN();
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
      params.array() -=
          lr * (a_.array() / c1) / ((b_.array() / c2).sqrt() + static_cast<T>(def_.epsilon));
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
