#include "core/joint_action_space.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace marl {

JointActionSpace::JointActionSpace(std::vector<int> actions_per_agent)
    : sizes_(std::move(actions_per_agent)) {
  for (int a : sizes_) {
    if (a < 1) throw std::invalid_argument("an agent needs at least one action");
    max_actions_ = std::max(max_actions_, a);
    total_actions_ += a;
    size_ *= a;
  }
}

JointActionSpace JointActionSpace::of(const Environment& env) {
  std::vector<int> sizes;
  for (int i = 0; i < env.num_agents(); ++i) sizes.push_back(env.num_actions(i));
  return JointActionSpace(std::move(sizes));
}

int JointActionSpace::encode(std::span<const int> per_agent) const {
  if (!indexable()) throw std::logic_error("the joint action space is too large to index");
  int joint = 0;
  for (std::size_t i = sizes_.size(); i-- > 0;) {
    if (per_agent[i] < 0 || per_agent[i] >= sizes_[i]) {
      throw std::out_of_range("agent " + std::to_string(i) + "'s action " +
                              std::to_string(per_agent[i]) + " is not in [0, " +
                              std::to_string(sizes_[i]) + ")");
    }
    joint = joint * sizes_[i] + per_agent[i];
  }
  return joint;
}

void JointActionSpace::decode(int joint, std::span<int> per_agent) const {
  if (!indexable()) throw std::logic_error("the joint action space is too large to index");
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    per_agent[i] = joint % sizes_[i];
    joint /= sizes_[i];
  }
}

}  // namespace marl
