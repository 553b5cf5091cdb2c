#include "core/observed_environment.hpp"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>

namespace marl {

namespace {

std::size_t size_of(const std::vector<int>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1},
                         [](std::size_t n, int d) { return n * static_cast<std::size_t>(d); });
}

// The buffers are the environment's own sizes; a caller's of another size is a logic error.
void copy_into(std::span<const float> from, std::span<float> to, const char* what) {
  if (from.size() != to.size()) {
    throw std::logic_error(std::string("ObservedEnvironment: ") + what + " of " +
                           std::to_string(from.size()) + " numbers asked into " +
                           std::to_string(to.size()));
  }
  std::copy(from.begin(), from.end(), to.begin());
}

}  // namespace

ObservedEnvironment::ObservedEnvironment(const Environment& like)
    : state_shape_(like.state_shape()),
      step_limit_(like.step_limit()),
      forbids_masked_(like.forbids_masked_actions()),
      state_(size_of(state_shape_), 0.0f) {
  for (int i = 0; i < like.num_agents(); ++i) {
    actions_.push_back(like.num_actions(i));
    observation_shapes_.push_back(like.observation_shape(i));
    observations_.emplace_back(size_of(observation_shapes_.back()), 0.0f);
    masks_.emplace_back(static_cast<std::size_t>(actions_.back()), std::uint8_t{1});
  }
}

std::span<float> ObservedEnvironment::observation(int agent) {
  return observations_.at(static_cast<std::size_t>(agent));
}

std::span<std::uint8_t> ObservedEnvironment::mask(int agent) {
  return masks_.at(static_cast<std::size_t>(agent));
}

int ObservedEnvironment::num_actions(int agent) const {
  return actions_.at(static_cast<std::size_t>(agent));
}

std::vector<int> ObservedEnvironment::observation_shape(int agent) const {
  return observation_shapes_.at(static_cast<std::size_t>(agent));
}

void ObservedEnvironment::reset(Rng&) {
  throw std::logic_error(
      "an ObservedEnvironment shows what its caller observed; it has no episode");
}

StepStatus ObservedEnvironment::step(std::span<const int>, std::span<double>, Rng&) {
  throw std::logic_error(
      "an ObservedEnvironment shows what its caller observed; it has no episode");
}

void ObservedEnvironment::observe(int agent, std::span<float> out) const {
  copy_into(observations_.at(static_cast<std::size_t>(agent)), out, "an observation");
}

void ObservedEnvironment::state(std::span<float> out) const {
  copy_into(state_, out, "the state");
}

void ObservedEnvironment::action_mask(int agent, std::span<std::uint8_t> mask) const {
  const std::vector<std::uint8_t>& m = masks_.at(static_cast<std::size_t>(agent));
  if (mask.size() != m.size()) {
    throw std::logic_error("ObservedEnvironment: a mask of " + std::to_string(m.size()) +
                           " actions asked into " + std::to_string(mask.size()));
  }
  std::copy(m.begin(), m.end(), mask.begin());
}

}  // namespace marl
