#pragma once

#include "core/checkpoint.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace marl::rl {

/// A tree over `capacity` non-negative leaf values in which every inner node holds the sum (and,
/// for importance-sampling normalisation, the minimum) of its children: O(log N) update and
/// O(log N) prefix-sum search, as prioritized replay needs (report section 4.14, Figure 15). Four
/// children per node rather than two halve the depth, so a search or an update makes half as
/// many dependent memory accesses.
class SumTree {
 public:
  explicit SumTree(std::size_t capacity);
  /// The bytes a tree of `capacity` leaves allocates.
  static double bytes(std::size_t capacity);
  /// Into and back from a checkpoint (a tree of the same capacity).
  void save(StateWriter& w) const;
  void load(StateReader& r);

  std::size_t capacity() const { return capacity_; }
  void set(std::size_t leaf, double value);
  double get(std::size_t leaf) const { return nodes_[first_leaf_ + leaf].sum; }
  double total() const { return nodes_[0].sum; }
  /// The smallest value among the leaves that were ever set (the others count as +infinity).
  double min() const { return nodes_[0].min; }
  /// The leaf i with prefix(i) <= mass < prefix(i) + value(i), where prefix(i) is the sum of the
  /// leaves before i; mass is clamped into [0, total). Leaves with value 0 are never returned
  /// while any leaf is positive.
  std::size_t find(double mass) const;
  /// find() for many masses at once (at most 64), level by level, so that the independent
  /// searches' memory accesses overlap instead of queueing one after another.
  void find_many(std::span<const double> masses, std::span<std::size_t> leaves) const;

 private:
  void descend(std::size_t& node, double& mass) const;
  std::size_t leaf_of(std::size_t node) const;

  std::size_t capacity_;
  std::size_t first_leaf_;  ///< node i has children 4i+1..4i+4; leaves from here on
  /// Sum and minimum side by side, so an update touches one cache line per level, and the four
  /// children a search compares share one or two.
  struct Node {
    double sum;
    double min;
  };
  std::vector<Node> nodes_;
};

}  // namespace marl::rl
