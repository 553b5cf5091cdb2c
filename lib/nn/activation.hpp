#pragma once

#include <string>
#include <vector>

#include "core/fields.hpp"
#include "nn/tensor.hpp"

namespace marl::nn {

enum class Activation { Linear, Relu, LeakyRelu, Tanh, Sigmoid };

std::string activation_name(Activation a);
Activation activation_from_name(const std::string& name);  // throws std::invalid_argument
const std::vector<std::string>& activation_names();
/// The names of the activations, for a choice key of a Fields table.
ChoiceNames<Activation> activation_choices();

/// In place: y = f(y).
template <class T>
void apply_activation(Activation a, T leaky_slope, MutRef<T> y);

/// In place: d = d * f'(z), with f' written in terms of the output y = f(z) (every activation
/// here allows that), so layers keep only their outputs for the backward pass.
template <class T>
void multiply_by_derivative(Activation a, T leaky_slope, ConstRef<T> y, MutRef<T> d);

}  // namespace marl::nn
