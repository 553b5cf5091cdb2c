#include "rl/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl {

SumTree::SumTree(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("a sum tree needs a capacity of at least 1");
  std::size_t leaves = 1;
  while (leaves < capacity) leaves *= 4;
  first_leaf_ = (leaves - 1) / 3;
  nodes_.assign(first_leaf_ + leaves, Node{0.0, std::numeric_limits<double>::infinity()});
}

void SumTree::set(std::size_t leaf, double value) {
  if (leaf >= capacity_) throw std::out_of_range("sum tree leaf out of range");
  if (!(value >= 0)) throw std::invalid_argument("sum tree values must be non-negative");
  std::size_t node = first_leaf_ + leaf;
  nodes_[node] = Node{value, value};
  while (node > 0) {
    node = (node - 1) / 4;
    const Node* c = &nodes_[4 * node + 1];
    nodes_[node] = Node{(c[0].sum + c[1].sum) + (c[2].sum + c[3].sum),
                        std::min(std::min(c[0].min, c[1].min), std::min(c[2].min, c[3].min))};
  }
}

std::size_t SumTree::find(double mass) const {
  mass = std::clamp(mass, 0.0, std::nextafter(total(), 0.0));
  std::size_t node = 0;
  while (node < first_leaf_) {
    const Node* c = &nodes_[4 * node + 1];
    // The child whose prefix range [p_k, p_k+1) holds the mass, counted without branches (which
    // child a random mass falls into is a coin flip the branch predictor cannot learn).
    const double p[4] = {0.0, c[0].sum, c[0].sum + c[1].sum, c[0].sum + c[1].sum + c[2].sum};
    std::size_t k = static_cast<std::size_t>(mass >= p[1]) +
                    static_cast<std::size_t>(mass >= p[2]) + static_cast<std::size_t>(mass >= p[3]);
    // Rounding can point past the last positive child; step back to it.
    while (k > 0 && c[k].sum == 0.0) --k;
    mass -= p[k];
    node = 4 * node + 1 + k;
  }
  std::size_t leaf = node - first_leaf_;
  // Rounding can land on an empty leaf at a boundary; step back to the nearest positive one.
  while (leaf > 0 && nodes_[first_leaf_ + leaf].sum == 0.0) --leaf;
  return leaf;
}

}  // namespace marl
