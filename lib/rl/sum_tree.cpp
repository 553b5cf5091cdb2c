#include "rl/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl {

SumTree::SumTree(std::size_t capacity) : capacity_(capacity), base_(1) {
  if (capacity == 0) throw std::invalid_argument("a sum tree needs a capacity of at least 1");
  while (base_ < capacity) base_ *= 2;
  sum_.assign(2 * base_, 0.0);
  min_.assign(2 * base_, std::numeric_limits<double>::infinity());
}

void SumTree::set(std::size_t leaf, double value) {
  if (leaf >= capacity_) throw std::out_of_range("sum tree leaf out of range");
  if (!(value >= 0)) throw std::invalid_argument("sum tree values must be non-negative");
  std::size_t node = base_ + leaf;
  sum_[node] = value;
  min_[node] = value;
  for (node /= 2; node >= 1; node /= 2) {
    sum_[node] = sum_[2 * node] + sum_[2 * node + 1];
    min_[node] = std::min(min_[2 * node], min_[2 * node + 1]);
  }
}

std::size_t SumTree::find(double mass) const {
  mass = std::clamp(mass, 0.0, std::nextafter(total(), 0.0));
  std::size_t node = 1;
  while (node < base_) {
    const double left = sum_[2 * node];
    if (mass < left || sum_[2 * node + 1] == 0.0) {
      node = 2 * node;
    } else {
      mass -= left;
      node = 2 * node + 1;
    }
  }
  std::size_t leaf = node - base_;
  // Rounding can land on an empty leaf at a boundary; step back to the nearest positive one.
  while (leaf > 0 && sum_[base_ + leaf] == 0.0) --leaf;
  return leaf;
}

}  // namespace marl
