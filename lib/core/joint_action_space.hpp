#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/environment.hpp"

namespace marl {

/// The joint action space A = A_0 x ... x A_{n-1} of a team, and its mixed-radix index with agent
/// 0 fastest: a = a_0 + |A_0| (a_1 + |A_1| (a_2 + ...)). The one place that index is built, for
/// the tabular models, the centralized learners and the factorized ones that only need sizes.
class JointActionSpace {
 public:
  /// The joint space of `actions_per_agent` (each at least 1).
  explicit JointActionSpace(std::vector<int> actions_per_agent);
  /// The joint space of an environment's agents.
  static JointActionSpace of(const Environment& env);

  /// The number of agents.
  int agents() const { return static_cast<int>(sizes_.size()); }
  /// |A_agent|.
  int actions(int agent) const { return sizes_[static_cast<std::size_t>(agent)]; }
  /// The per-agent sizes.
  const std::vector<int>& sizes() const { return sizes_; }
  /// The largest |A_i| (the width of a shared per-agent output layer).
  int max_actions() const { return max_actions_; }
  /// sum_i |A_i|: the outputs of a factorized policy.
  int total_actions() const { return total_actions_; }
  /// prod_i |A_i|, exact up to 2^53 (a double, as 6^16 does not fit an int).
  double size() const { return size_; }
  /// Whether every joint index fits an int (encode and decode need it).
  bool indexable() const { return size_ <= 2147483647.0; }

  /// The joint index of one action per agent (indexable() spaces only).
  int encode(std::span<const int> per_agent) const;
  /// The per-agent actions of a joint index (indexable() spaces only).
  void decode(int joint, std::span<int> per_agent) const;

 private:
  std::vector<int> sizes_;
  int max_actions_ = 0;
  int total_actions_ = 0;
  double size_ = 1;
};

}  // namespace marl
