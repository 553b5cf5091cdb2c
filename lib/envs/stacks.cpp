#include "envs/stacks.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/text.hpp"

namespace marl::envs {

std::uint64_t factorial(int n) {
  std::uint64_t f = 1;
  for (int i = 2; i <= n; ++i) f *= static_cast<std::uint64_t>(i);
  return f;
}

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  std::uint64_t r = 1;
  for (int i = 1; i <= k; ++i)
    r = r * static_cast<std::uint64_t>(n - k + i) / static_cast<std::uint64_t>(i);
  return r;
}

// Compositions of `total` into `parts` non-negative parts.
std::uint64_t compositions(int total, int parts) {
  if (parts == 0) return total == 0 ? 1 : 0;
  return binomial(total + parts - 1, parts - 1);
}

// Where block b is: (stack index, level).
std::pair<int, int> find_block(const Stacks& s, int b) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t l = 0; l < s[i].size(); ++l) {
      if (s[i][l] == b) return {static_cast<int>(i), static_cast<int>(l)};
    }
  }
  throw std::logic_error("block not found");
}

// Rlpy canonical form: the non-empty stacks ordered by their bottom block.
Stacks canonical(Stacks s) {
  s.erase(std::remove_if(s.begin(), s.end(), [](const auto& x) { return x.empty(); }), s.end());
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  return s;
}

// Every set of lists of blocks 0..n-1: insert each block in turn at every position.
void enumerate_sets_of_lists(int n, int next, Stacks& s, std::vector<Stacks>& out) {
  if (next == n) {
    out.push_back(canonical(s));
    return;
  }
  const std::size_t stacks = s.size();
  for (std::size_t i = 0; i < stacks; ++i) {
    for (std::size_t pos = 0; pos <= s[i].size(); ++pos) {
      s[i].insert(s[i].begin() + static_cast<std::ptrdiff_t>(pos), next);
      enumerate_sets_of_lists(n, next + 1, s, out);
      s[i].erase(s[i].begin() + static_cast<std::ptrdiff_t>(pos));
    }
  }
  s.push_back({next});
  enumerate_sets_of_lists(n, next + 1, s, out);
  s.pop_back();
}

Stacks parse_stacks(const std::string& text, int blocks, int slots) {
  Stacks stacks(1);
  std::vector<int> seen(static_cast<std::size_t>(blocks), 0);
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    std::size_t start = 0;
    while (start < token.size()) {
      if (token[start] == '|') {
        stacks.emplace_back();
        ++start;
        continue;
      }
      std::size_t end = token.find('|', start);
      if (end == std::string::npos) end = token.size();
      const std::string number = token.substr(start, end - start);
      int b = -1;
      try {
        std::size_t used = 0;
        b = std::stoi(number, &used);
        if (used != number.size()) b = -1;
      } catch (const std::exception&) {
        b = -1;
      }
      if (b < 0 || b >= blocks) {
        throw std::invalid_argument("'" + printable(number) + "' is not a block number (0 to " +
                                    std::to_string(blocks - 1) + ")");
      }
      if (seen[static_cast<std::size_t>(b)]++) {
        throw std::invalid_argument("block " + number + " appears twice");
      }
      stacks.back().push_back(b);
      start = end;
    }
  }
  for (int b = 0; b < blocks; ++b) {
    if (!seen[static_cast<std::size_t>(b)]) {
      throw std::invalid_argument("block " + std::to_string(b) + " is missing");
    }
  }
  if (slots > 0) {
    if (static_cast<int>(stacks.size()) > slots) {
      throw std::invalid_argument("more stacks than the " + std::to_string(slots) + " slots");
    }
    stacks.resize(static_cast<std::size_t>(slots));
  }
  return stacks;
}

std::string format_stacks(const Stacks& stacks) {
  std::string s;
  for (std::size_t i = 0; i < stacks.size(); ++i) {
    if (i) s += " |";
    for (int b : stacks[i]) s += " " + std::to_string(b);
  }
  return s.empty() ? s : s.substr(s[0] == ' ' ? 1 : 0);
}

}  // namespace marl::envs
