#include "rl/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl {

SumTree::SumTree(std::size_t capacity) : capacity_(capacity), base_(1) {
  if (capacity == 0) throw std::invalid_argument("a sum tree needs a capacity of at least 1");
  while (base_ < capacity) base_ *= 2;
  nodes_.assign(2 * base_, Node{0.0, std::numeric_limits<double>::infinity()});
}

void SumTree::set(std::size_t leaf, double value) {
  if (leaf >= capacity_) throw std::out_of_range("sum tree leaf out of range");
  if (!(value >= 0)) throw std::invalid_argument("sum tree values must be non-negative");
  std::size_t node = base_ + leaf;
  nodes_[node] = Node{value, value};
  for (node /= 2; node >= 1; node /= 2) {
    const Node& left = nodes_[2 * node];
    const Node& right = nodes_[2 * node + 1];
    nodes_[node] = Node{left.sum + right.sum, std::min(left.min, right.min)};
  }
}

std::size_t SumTree::find(double mass) const {
  mass = std::clamp(mass, 0.0, std::nextafter(total(), 0.0));
  std::size_t node = 1;
  // Branch-free descent: which child a random mass falls into is a coin flip the branch
  // predictor cannot learn, and mispredictions cost more than the loads.
  while (node < base_) {
    const double left = nodes_[2 * node].sum;
    const bool go_right = !(mass < left) && nodes_[2 * node + 1].sum != 0.0;
    mass -= go_right ? left : 0.0;
    node = 2 * node + static_cast<std::size_t>(go_right);
  }
  std::size_t leaf = node - base_;
  // Rounding can land on an empty leaf at a boundary; step back to the nearest positive one.
  while (leaf > 0 && nodes_[base_ + leaf].sum == 0.0) --leaf;
  return leaf;
}

}  // namespace marl
