#include "rl/q_network.hpp"

#include <algorithm>
#include <stdexcept>

#include "nn/serialization.hpp"

namespace marl::rl {

QNetwork::QNetwork(const Environment& env, const nn::NetworkDef& spec, bool one_hot_input)
    : one_hot_input_(one_hot_input), space_(JointActionSpace::of(env)) {
  if (!space_.indexable()) {
    throw std::invalid_argument("a joint-action Q-network needs fewer than 2^31 joint actions");
  }
  if (one_hot_input_) {
    input_size_ = env.tabular_model()->num_states();
  } else {
    for (int d : env.state_shape()) input_size_ *= d;
  }
  const std::vector<int> shape = env.state_shape();
  input_shape_ = !one_hot_input_ && shape.size() == 3 ? nn::Shape{shape[0], shape[1], shape[2]}
                                                      : nn::Shape{input_size_, 1, 1};
  net_ = std::make_unique<nn::Network<float>>(spec, input_shape_, joint_actions());
  single_.resize(input_size_, 1);
}

void QNetwork::encode(const Environment& env, std::span<float> out) const {
  if (one_hot_input_) {
    std::fill(out.begin(), out.end(), 0.0f);
    out[static_cast<std::size_t>(env.tabular_state())] = 1.0f;
  } else {
    env.state(out);
  }
}

void QNetwork::decode_action(int joint, std::span<int> per_agent) const {
  space_.decode(joint, per_agent);
}

int QNetwork::greedy(const Environment& env) {
  encode(env, {single_.data(), static_cast<std::size_t>(input_size_)});
  Eigen::Index best = 0;
  net_->forward(single_).col(0).maxCoeff(&best);
  return static_cast<int>(best);
}

JointPolicy QNetwork::greedy_policy() {
  return [this](const Environment& e, std::span<int> action) { decode_action(greedy(e), action); };
}

ReturnStats QNetwork::evaluate_saved(const std::filesystem::path& run_dir, Environment& env,
                                     const RngStreams& rngs, int episodes, double gamma) {
  nn::load_network(run_dir / "model.bin", *net_);
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, greedy_policy(), episodes, gamma, rng);
}

}  // namespace marl::rl
