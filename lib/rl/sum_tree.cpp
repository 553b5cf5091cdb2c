#include "rl/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl::rl {

void SumTree::save(StateWriter& w) const {
  w.put_vector(nodes_);
}

void SumTree::load(StateReader& r) {
  std::vector<Node> nodes(nodes_.size());
  r.get_array(std::span<Node>(nodes));
  // A tree that set() could have built: leaves non-negative and finite (unset ones 0 with an
  // infinite minimum), every inner node exactly the sum and minimum of its children, as set()
  // computes them. Anything else would send find() past the leaves.
  for (std::size_t i = first_leaf_; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    const bool set = std::isfinite(n.sum) && n.sum >= 0 && n.min == n.sum;
    const bool unset = n.sum == 0 && n.min == std::numeric_limits<double>::infinity();
    if (!(set && i - first_leaf_ < capacity_) && !unset) r.fail("holds an invalid priority");
  }
  for (std::size_t node = first_leaf_; node-- > 0;) {
    const Node* c = &nodes[4 * node + 1];
    const double sum = (c[0].sum + c[1].sum) + (c[2].sum + c[3].sum);
    const double min = std::min(std::min(c[0].min, c[1].min), std::min(c[2].min, c[3].min));
    if (nodes[node].sum != sum || nodes[node].min != min) {
      r.fail("holds a priority tree whose sums do not add up");
    }
  }
  nodes_ = std::move(nodes);
}

double SumTree::bytes(std::size_t capacity) {
  double leaves = 1;
  while (leaves < static_cast<double>(capacity)) leaves *= 4;
  return ((leaves - 1) / 3 + leaves) * sizeof(Node);
}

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

// One level of the descent: the child of `node` whose prefix range [p_k, p_k+1) holds the mass,
// counted without branches (which child a random mass falls into is a coin flip the branch
// predictor cannot learn); rounding that points past the last positive child steps back to it.
inline void SumTree::descend(std::size_t& node, double& mass) const {
  const Node* c = &nodes_[4 * node + 1];
  const double p[4] = {0.0, c[0].sum, c[0].sum + c[1].sum, c[0].sum + c[1].sum + c[2].sum};
  std::size_t k = static_cast<std::size_t>(mass >= p[1]) + static_cast<std::size_t>(mass >= p[2]) +
                  static_cast<std::size_t>(mass >= p[3]);
  while (k > 0 && c[k].sum == 0.0) --k;
  mass -= p[k];
  node = 4 * node + 1 + k;
}

std::size_t SumTree::leaf_of(std::size_t node) const {
  std::size_t leaf = node - first_leaf_;
  // Rounding can land on an empty leaf at a boundary; step back to the nearest positive one.
  while (leaf > 0 && nodes_[first_leaf_ + leaf].sum == 0.0) --leaf;
  return leaf;
}

std::size_t SumTree::find(double mass) const {
  mass = std::clamp(mass, 0.0, std::nextafter(total(), 0.0));
  std::size_t node = 0;
  while (node < first_leaf_) descend(node, mass);
  return leaf_of(node);
}

void SumTree::find_many(std::span<const double> masses, std::span<std::size_t> leaves) const {
  constexpr std::size_t kMax = 64;
  if (masses.size() > kMax || leaves.size() != masses.size()) {
    throw std::invalid_argument("find_many takes at most 64 masses and as many leaves");
  }
  const std::size_t n = masses.size();
  double mass[kMax];
  std::size_t node[kMax];
  const double top = std::nextafter(total(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    mass[i] = std::clamp(masses[i], 0.0, top);
    node[i] = 0;
  }
  // Every leaf is at the same depth, so all searches step down together.
  for (std::size_t level = 0; node[0] < first_leaf_ && n > 0; ++level) {
    for (std::size_t i = 0; i < n; ++i) descend(node[i], mass[i]);
  }
  for (std::size_t i = 0; i < n; ++i) leaves[i] = leaf_of(node[i]);
}

}  // namespace marl::rl
