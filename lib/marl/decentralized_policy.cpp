#include "marl/decentralized_policy.hpp"

#include <memory>
#include <stdexcept>

namespace marl::team {

int masked_argmax(std::span<const float> values, std::span<const std::uint8_t> mask) {
  int best = -1;
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] && (best < 0 || values[a] > values[static_cast<std::size_t>(best)])) {
      best = static_cast<int>(a);
    }
  }
  if (best < 0) throw std::logic_error("an agent has no valid action");
  return best;
}

int random_valid_action(std::span<const std::uint8_t> mask, Rng& rng) {
  std::uint64_t valid = 0;
  for (auto m : mask) valid += m ? 1 : 0;
  if (valid == 0) throw std::logic_error("an agent has no valid action");
  std::uint64_t pick = rng.below(valid);
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] && pick-- == 0) return static_cast<int>(a);
  }
  return -1;  // unreachable
}

JointPolicy as_joint_policy(DecentralizedPolicy& policy, Rng& rng) {
  // Scratch shared by the calls; the function is used from one thread at a time.
  struct Scratch {
    std::vector<float> observation;
    std::vector<std::uint8_t> mask;
  };
  auto scratch = std::make_shared<Scratch>();
  return [&policy, &rng, scratch](const Environment& env, std::span<int> joint) {
    for (int i = 0; i < env.num_agents(); ++i) {
      std::size_t size = 1;
      for (int d : env.observation_shape(i)) size *= static_cast<std::size_t>(d);
      scratch->observation.resize(size);
      scratch->mask.resize(static_cast<std::size_t>(env.num_actions(i)));
      env.observe(i, scratch->observation);
      env.action_mask(i, scratch->mask);
      joint[static_cast<std::size_t>(i)] = policy.act(i, scratch->observation, scratch->mask, rng);
    }
  };
}

}  // namespace marl::team
