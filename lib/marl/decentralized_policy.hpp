#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "core/rng.hpp"

namespace marl::team {

/// A policy for decentralized execution (the Dec-POMDP setting of the report's section 1):
/// each agent acts on its own observation and its own action mask, and that is all `act` is
/// given. It cannot reach the environment, the global state or another agent's observation, so
/// decentralization holds by the type, not by convention. Centralized training may use
/// anything; what is executed is this.
class DecentralizedPolicy {
 public:
  virtual ~DecentralizedPolicy() = default;
  /// Agent `agent`'s action from its observation (observation_shape(agent) numbers) and its mask
  /// (num_actions(agent) entries, 1 where the action is valid). `rng` is for stochastic policies.
  virtual int act(int agent, std::span<const float> observation, std::span<const std::uint8_t> mask,
                  Rng& rng) = 0;
};

/// The index of the largest of `values` among the entries where `mask` is 1 (the first of
/// equal ones); an all-zero mask is a logic error, since the agent could not act at all.
int masked_argmax(std::span<const float> values, std::span<const std::uint8_t> mask);
/// A uniformly random valid action.
int random_valid_action(std::span<const std::uint8_t> mask, Rng& rng);

/// A joint policy that gives every agent its own observation and mask and asks `policy`, for
/// evaluate_policy and the exact policy value; `rng` serves stochastic policies (greedy ones
/// never draw from it). The returned function holds references to both.
JointPolicy as_joint_policy(DecentralizedPolicy& policy, Rng& rng);

}  // namespace marl::team
