#pragma once

// The combinatorics of BlocksWorld: configurations of numbered blocks as stacks, their text
// form, and the counts behind the perfect state index.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace marl::envs {

/// Blocks bottom to top, one list per stack.
using Stacks = std::vector<std::vector<int>>;

/// Parses "0 1 2 | | 3": stacks separated by '|', blocks bottom to top; with slots > 0 exactly
/// that many stacks (padded with empty ones). Throws std::invalid_argument naming what is wrong.
Stacks parse_stacks(const std::string& text, int blocks, int slots);
std::string format_stacks(const Stacks& stacks);

std::uint64_t factorial(int n);
std::uint64_t binomial(int n, int k);
/// Compositions of `total` into `parts` non-negative parts.
std::uint64_t compositions(int total, int parts);
/// Where block b is: (stack index, level).
std::pair<int, int> find_block(const Stacks& s, int b);
/// RLPy's canonical form: the non-empty stacks ordered by their bottom block.
Stacks canonical(Stacks s);
/// Every set of lists of the blocks next..n-1 added to `s` (insert each block in turn at every
/// position), appended to `out`.
void enumerate_sets_of_lists(int n, int next, Stacks& s, std::vector<Stacks>& out);

}  // namespace marl::envs
