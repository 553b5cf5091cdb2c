#include "envs/blocksworld.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {

std::uint64_t blocksworld_state_count(BlocksWorldDef::Variant variant, int n) {
  if (variant == BlocksWorldDef::Variant::Report) {
    return n == 0 ? 1 : factorial(2 * n - 1) / factorial(n - 1);
  }
  // Sets of lists: sum over k stacks of the Lah numbers L(n, k) = C(n-1, k-1) n! / k!.
  std::uint64_t total = n == 0 ? 1 : 0;
  for (int k = 1; k <= n; ++k) total += binomial(n - 1, k - 1) * factorial(n) / factorial(k);
  return total;
}

namespace {

using Layout = BlocksWorldModel::Layout;

Layout to_layout(const Stacks& stacks, int blocks) {
  if (stacks.size() > static_cast<std::size_t>(Layout::kMax)) {
    throw std::invalid_argument("more than " + std::to_string(Layout::kMax) + " stacks");
  }
  Layout l;
  l.stacks = static_cast<int>(stacks.size());
  for (std::size_t i = 0; i < stacks.size(); ++i) {
    if (stacks[i].size() > static_cast<std::size_t>(Layout::kMax)) {
      throw std::invalid_argument("a stack of more than " + std::to_string(Layout::kMax) +
                                  " blocks");
    }
    l.height[i] = static_cast<std::int8_t>(stacks[i].size());
    for (std::size_t k = 0; k < stacks[i].size(); ++k) {
      const int b = stacks[i][k];
      if (b < 0 || b >= blocks) throw std::invalid_argument("block " + std::to_string(b));
      l.block[i][k] = static_cast<std::int8_t>(b);
    }
  }
  return l;
}

Stacks to_stacks(const Layout& l) {
  Stacks s(static_cast<std::size_t>(l.stacks));
  for (int i = 0; i < l.stacks; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    s[ui].assign(l.block[ui].begin(), l.block[ui].begin() + l.height[ui]);
  }
  return s;
}

// Where block b is: (stack, level).
std::pair<int, int> find(const Layout& l, int b) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(l.stacks); ++i) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(l.height[i]); ++k) {
      if (l.block[i][k] == b) return {static_cast<int>(i), static_cast<int>(k)};
    }
  }
  throw std::logic_error("block not found");
}

// RLPy's canonical form: the non-empty stacks ordered by their bottom block.
void canonicalize(Layout& l) {
  int kept = 0;
  for (int i = 0; i < l.stacks; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (l.height[ui] == 0) continue;
    l.height[static_cast<std::size_t>(kept)] = l.height[ui];
    l.block[static_cast<std::size_t>(kept)] = l.block[ui];
    ++kept;
  }
  l.stacks = kept;
  for (int i = 1; i < kept; ++i) {  // insertion sort: a handful of stacks
    for (int j = i; j > 0; --j) {
      const auto uj = static_cast<std::size_t>(j);
      if (l.block[uj - 1][0] < l.block[uj][0]) break;
      std::swap(l.block[uj - 1], l.block[uj]);
      std::swap(l.height[uj - 1], l.height[uj]);
    }
  }
}

std::atomic<std::uint64_t> next_model_id{1};

// The bits set in each byte: std::popcount is a library call in a build for the baseline x86-64,
// which has no popcnt instruction, and ranking counts bits for every block of every state.
constexpr std::array<std::uint8_t, 256> kBitsSet = [] {
  std::array<std::uint8_t, 256> t{};
  for (unsigned v = 0; v < 256; ++v) t[v] = static_cast<std::uint8_t>(std::popcount(v));
  return t;
}();

}  // namespace

BlocksWorldModel::BlocksWorldModel(BlocksWorldDef def)
    : def_(std::move(def)), id_(next_model_id.fetch_add(1)) {
  const int n = def_.blocks;
  if (n < 2 || n > 8) throw std::invalid_argument("blocks must be between 2 and 8");
  for (int t = 0; t <= Layout::kMax; ++t) {
    factorials_[static_cast<std::size_t>(t)] = factorial(t);
    for (int k = 0; k <= Layout::kMax; ++k) {
      compositions_[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)] =
          envs::compositions(t, k);
    }
  }
  const bool report = def_.variant == BlocksWorldDef::Variant::Report;
  if (report) {
    num_states_ = static_cast<int>(blocksworld_state_count(def_.variant, n));
    num_actions_ = 1 + n + n * n;
  } else {
    std::vector<Stacks> all;
    Stacks work;
    enumerate_sets_of_lists(n, 0, work, all);
    for (const auto& s : all) rlpy_keys_.push_back(rlpy_key(to_layout(s, n)));
    std::sort(rlpy_keys_.begin(), rlpy_keys_.end());
    num_states_ = static_cast<int>(rlpy_keys_.size());
    num_actions_ = n * n;
  }
  Stacks goal = def_.goal;
  if (goal.empty()) {
    goal = report ? Stacks(static_cast<std::size_t>(n)) : Stacks(1);
    for (int b = 0; b < n; ++b) goal[0].push_back(b);
  }
  goal_ = rank(goal);
  if (!def_.random_start) {
    start_ = rank(def_.start);
    if (start_ == goal_) throw std::invalid_argument("the start is the goal");
  }
}

std::uint64_t BlocksWorldModel::rlpy_key(const Layout& l) const {
  // on[b] = the block under b, or b itself on the table; base-n digits.
  std::array<int, Layout::kMax> on{};
  for (std::size_t i = 0; i < static_cast<std::size_t>(l.stacks); ++i) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(l.height[i]); ++k) {
      on[static_cast<std::size_t>(l.block[i][k])] = k == 0 ? l.block[i][k] : l.block[i][k - 1];
    }
  }
  std::uint64_t key = 0;
  for (int b = def_.blocks; b-- > 0;)
    key = key * static_cast<std::uint64_t>(def_.blocks) + on[static_cast<std::size_t>(b)];
  return key;
}

int BlocksWorldModel::rank(const Stacks& stacks) const {
  Layout l = to_layout(stacks, def_.blocks);
  if (def_.variant == BlocksWorldDef::Variant::Report) {
    if (l.stacks > def_.blocks) throw std::invalid_argument("more stacks than slots");
    l.stacks = def_.blocks;  // the missing slots are empty
  }
  return rank(l);
}

int BlocksWorldModel::rank(const Layout& l) const {
  const int n = def_.blocks;
  if (def_.variant == BlocksWorldDef::Variant::Rlpy) {
    const std::uint64_t key = rlpy_key(l);
    const auto it = std::lower_bound(rlpy_keys_.begin(), rlpy_keys_.end(), key);
    if (it == rlpy_keys_.end() || *it != key) throw std::logic_error("not a BlocksWorld state");
    return static_cast<int>(it - rlpy_keys_.begin());
  }
  // Heights as a composition of n into n parts, in lexicographic order...
  std::uint64_t composition = 0;
  int remaining = n;
  for (int i = 0; i + 1 < n; ++i) {
    const int h = l.height[static_cast<std::size_t>(i)];
    for (int smaller = 0; smaller < h; ++smaller) {
      composition += compositions(remaining - smaller, n - i - 1);
    }
    remaining -= h;
  }
  // ...times the permutation read slot by slot, bottom to top (Lehmer code).
  std::uint64_t permutation = 0;
  unsigned used = 0;
  int i = 0;
  for (std::size_t slot = 0; slot < static_cast<std::size_t>(n); ++slot) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(l.height[slot]); ++k, ++i) {
      const int b = l.block[slot][k];
      const int smaller_unused = kBitsSet[~used & ((1u << b) - 1u)];
      used |= 1u << b;
      permutation += static_cast<std::uint64_t>(smaller_unused) *
                     factorials_[static_cast<std::size_t>(n - 1 - i)];
    }
  }
  if (i != n) throw std::logic_error("not a BlocksWorld state");
  return static_cast<int>(composition * factorials_[static_cast<std::size_t>(n)] + permutation);
}

Stacks BlocksWorldModel::unrank(int state) const {
  return to_stacks(unrank_layout(state));
}

BlocksWorldModel::Layout BlocksWorldModel::unrank_layout(int state) const {
  const int n = def_.blocks;
  Layout l;
  if (def_.variant == BlocksWorldDef::Variant::Rlpy) {
    std::uint64_t key = rlpy_keys_.at(static_cast<std::size_t>(state));
    std::array<int, Layout::kMax> on{};
    for (int b = 0; b < n; ++b) {
      on[static_cast<std::size_t>(b)] = static_cast<int>(key % static_cast<std::uint64_t>(n));
      key /= static_cast<std::uint64_t>(n);
    }
    for (int b = 0; b < n; ++b) {
      if (on[static_cast<std::size_t>(b)] != b) continue;  // bottoms first, in order
      const auto i = static_cast<std::size_t>(l.stacks++);
      l.block[i][0] = static_cast<std::int8_t>(b);
      l.height[i] = 1;
      for (bool grew = true; grew;) {
        grew = false;
        const int top = l.block[i][static_cast<std::size_t>(l.height[i] - 1)];
        for (int c = 0; c < n; ++c) {
          if (c != top && on[static_cast<std::size_t>(c)] == top) {
            l.block[i][static_cast<std::size_t>(l.height[i]++)] = static_cast<std::int8_t>(c);
            grew = true;
            break;
          }
        }
      }
    }
    return l;
  }
  if (state < 0 || state >= num_states_) throw std::out_of_range("not a BlocksWorld state");
  const std::uint64_t f = factorials_[static_cast<std::size_t>(n)];
  std::uint64_t composition = static_cast<std::uint64_t>(state) / f;
  std::uint64_t permutation = static_cast<std::uint64_t>(state) % f;
  l.stacks = n;
  int remaining = n;
  for (int i = 0; i + 1 < n; ++i) {
    int h = 0;
    while (true) {
      const std::uint64_t c = compositions(remaining - h, n - i - 1);
      if (composition < c) break;
      composition -= c;
      ++h;
    }
    l.height[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(h);
    remaining -= h;
  }
  l.height[static_cast<std::size_t>(n - 1)] = static_cast<std::int8_t>(remaining);
  std::array<std::int8_t, Layout::kMax> unused{};
  // n <= kMax (the constructor refuses more); the bound is spelled out for the vectoriser, which
  // otherwise warns of a write past the array.
  for (std::size_t b = 0; b < std::min<std::size_t>(static_cast<std::size_t>(n), Layout::kMax);
       ++b) {
    unused[b] = static_cast<std::int8_t>(b);
  }
  int left = n, i = 0;
  for (std::size_t slot = 0; slot < static_cast<std::size_t>(n); ++slot) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(l.height[slot]); ++k, ++i) {
      const std::uint64_t weight = factorials_[static_cast<std::size_t>(n - 1 - i)];
      const auto pick = static_cast<std::size_t>(permutation / weight);
      permutation %= weight;
      l.block[slot][k] = unused[pick];
      std::copy(unused.begin() + static_cast<std::ptrdiff_t>(pick) + 1, unused.begin() + left,
                unused.begin() + static_cast<std::ptrdiff_t>(pick));
      --left;
    }
  }
  return l;
}

const BlocksWorldModel::Layout& BlocksWorldModel::layout_of(int state) const {
  thread_local std::uint64_t model = 0;
  thread_local int cached = -1;
  thread_local Layout layout;
  if (model != id_ || cached != state) {
    layout = unrank_layout(state);
    model = id_;
    cached = state;
  }
  return layout;
}

void BlocksWorldModel::outcomes(const Layout& s, int action, Outcomes& out) const {
  out.count = 0;
  const auto add = [&](const Layout& l, double p) {
    out.layout[static_cast<std::size_t>(out.count)] = l;
    out.probability[static_cast<std::size_t>(out.count++)] = p;
  };
  const int n = def_.blocks;
  if (def_.variant == BlocksWorldDef::Variant::Rlpy) {
    const int a = action / n, b = action % n;
    // Plain ints, not a structured binding: the lambda below captures them (clang 14 cannot
    // capture bindings).
    const auto found_a = find(s, a);
    const int sa = found_a.first, la = found_a.second;
    const bool clear_a = la + 1 == s.height[static_cast<std::size_t>(sa)];
    auto moved = [&](int onto) {  // onto == a: the table
      Layout t = s;
      --t.height[static_cast<std::size_t>(sa)];
      std::size_t i = 0;
      if (onto == a) {
        i = static_cast<std::size_t>(t.stacks++);
      } else {
        i = static_cast<std::size_t>(find(t, onto).first);
      }
      t.block[i][static_cast<std::size_t>(t.height[i]++)] = static_cast<std::int8_t>(a);
      canonicalize(t);
      return t;
    };
    if (a == b) {
      add(!clear_a || la == 0 ? s : moved(a), 1.0);
      return;
    }
    const auto [sb, lb] = find(s, b);
    const bool clear_b = lb + 1 == s.height[static_cast<std::size_t>(sb)];
    if (!clear_a || !clear_b) {
      add(s, 1.0);
      return;
    }
    add(moved(b), 1.0 - def_.drop);
    if (def_.drop > 0) add(moved(a), def_.drop);
    return;
  }
  if (action == 0) {
    add(s, 1.0);
    return;
  }
  int b, target;
  if (action <= n) {
    b = action - 1;
    target = -1;
  } else {
    b = (action - n - 1) / n;
    target = (action - n - 1) % n;
  }
  const auto found = find(s, b);
  const int from = found.first, level = found.second;
  const int height = s.height[static_cast<std::size_t>(from)];
  if (level + 1 != height) {  // not on top
    add(s, 1.0);
    return;
  }
  if (target < 0) {  // unstack: to the nearest free slot
    if (height < 2) {
      add(s, 1.0);
      return;
    }
    for (int d = 1; d < n && target < 0; ++d) {
      for (int t : {from - d, from + d}) {
        if (t >= 0 && t < n && s.height[static_cast<std::size_t>(t)] == 0) {
          target = t;
          break;
        }
      }
    }
  } else if (target == from) {
    add(s, 1.0);
    return;
  }
  auto landed = [&](int slot) {
    Layout t = s;
    --t.height[static_cast<std::size_t>(from)];
    const auto u = static_cast<std::size_t>(slot);
    t.block[u][static_cast<std::size_t>(t.height[u]++)] = static_cast<std::int8_t>(b);
    return t;
  };
  const int neighbours = (target > 0 ? 1 : 0) + (target + 1 < n ? 1 : 0);
  const double drop = neighbours == 0 ? 0.0 : def_.drop;
  add(landed(target), 1.0 - drop);
  if (drop > 0) {
    if (target > 0) add(landed(target - 1), drop / neighbours);
    if (target + 1 < n) add(landed(target + 1), drop / neighbours);
  }
}

// An action is masked when its only outcome is the state itself (outcomes() above). Decided here
// from the heights alone, without building the outcome layouts: compile_model asks this of
// every row before asking for its transitions, which build them
// (BlocksWorld.ValidityIsWhetherTheActionChangesTheState holds the two to the same answer).
bool BlocksWorldModel::action_valid(int state, int action) const {
  const Layout& s = layout_of(state);
  const int n = def_.blocks;
  if (def_.variant == BlocksWorldDef::Variant::Rlpy) {
    const int a = action / n, b = action % n;
    const auto [sa, la] = find(s, a);
    if (la + 1 != s.height[static_cast<std::size_t>(sa)]) return false;  // a is covered
    if (a == b) return la > 0;                                           // to the table
    const auto [sb, lb] = find(s, b);
    return lb + 1 == s.height[static_cast<std::size_t>(sb)];  // onto a clear b
  }
  if (action == 0) return false;
  const int b = action <= n ? action - 1 : (action - n - 1) / n;
  const int target = action <= n ? -1 : (action - n - 1) % n;
  const auto [from, level] = find(s, b);
  const int height = s.height[static_cast<std::size_t>(from)];
  if (level + 1 != height) return false;  // not on top
  if (target < 0) return height >= 2;     // unstack: only a block on another
  return target != from;
}

void BlocksWorldModel::transitions(int state, int action, std::vector<Transition>& out) const {
  out.clear();
  if (state == goal_) {
    out.push_back({state, 1.0, 0.0});
    return;
  }
  Outcomes raw;
  outcomes(layout_of(state), action, raw);
  const bool rlpy = def_.variant == BlocksWorldDef::Variant::Rlpy;
  for (int k = 0; k < raw.count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const int next = rank(raw.layout[uk]);
    const double p = raw.probability[uk];
    const double reward = next == goal_
                              ? (rlpy ? def_.goal_reward : def_.step_reward + def_.goal_reward)
                              : def_.step_reward;
    auto same_next =
        std::find_if(out.begin(), out.end(), [&](const auto& t) { return t.next_state == next; });
    if (same_next != out.end()) {
      same_next->probability += p;
    } else {
      out.push_back({next, p, reward});
    }
  }
}

std::vector<std::pair<int, double>> BlocksWorldModel::initial_distribution() const {
  if (!def_.random_start) return {{start_, 1.0}};
  std::vector<std::pair<int, double>> d;
  const double p = 1.0 / (num_states_ - 1);
  for (int s = 0; s < num_states_; ++s) {
    if (s != goal_) d.emplace_back(s, p);
  }
  return d;
}

std::vector<std::string> BlocksWorldModel::state_columns() const {
  std::vector<std::string> columns;
  const bool rlpy = def_.variant == BlocksWorldDef::Variant::Rlpy;
  for (int b = 0; b < def_.blocks; ++b) {
    columns.push_back((rlpy ? "on" : "slot") + std::to_string(b));
    columns.push_back("level" + std::to_string(b));
  }
  return columns;
}

std::vector<std::int64_t> BlocksWorldModel::state_coordinates(int state) const {
  const Layout& s = layout_of(state);
  const bool rlpy = def_.variant == BlocksWorldDef::Variant::Rlpy;
  std::vector<std::int64_t> c(2 * static_cast<std::size_t>(def_.blocks));
  for (std::size_t i = 0; i < static_cast<std::size_t>(s.stacks); ++i) {
    for (std::size_t l = 0; l < static_cast<std::size_t>(s.height[i]); ++l) {
      const auto b = static_cast<std::size_t>(s.block[i][l]);
      c[2 * b] = rlpy ? (l == 0 ? -1 : s.block[i][l - 1]) : static_cast<std::int64_t>(i);
      c[2 * b + 1] = static_cast<std::int64_t>(l);
    }
  }
  return c;
}

std::string BlocksWorldModel::action_name(int action) const {
  const int n = def_.blocks;
  if (action < 0 || action >= num_actions_) return "none";
  if (def_.variant == BlocksWorldDef::Variant::Rlpy) {
    const int a = action / n, b = action % n;
    return a == b ? "move " + std::to_string(a) + " to table"
                  : "move " + std::to_string(a) + " onto " + std::to_string(b);
  }
  if (action == 0) return "do-nothing";
  if (action <= n) return "unstack " + std::to_string(action - 1);
  return "stack " + std::to_string((action - n - 1) / n) + " on slot " +
         std::to_string((action - n - 1) % n);
}

std::string BlocksWorldModel::render_policy(std::span<const int> greedy,
                                            std::span<const double> values) const {
  std::string text = "goal: " + format_stacks(unrank(goal_)) + "\n";
  int state = start_;
  if (state < 0) {
    // A representative start: every block alone (Report) or all on the table (Rlpy).
    Stacks s(def_.variant == BlocksWorldDef::Variant::Report ? static_cast<std::size_t>(def_.blocks)
                                                             : 0);
    for (int b = 0; b < def_.blocks; ++b) {
      if (s.empty() || def_.variant == BlocksWorldDef::Variant::Rlpy) {
        if (def_.variant == BlocksWorldDef::Variant::Rlpy) s.push_back({b});
      } else {
        s[static_cast<std::size_t>(b)].push_back(b);
      }
    }
    state = rank(def_.variant == BlocksWorldDef::Variant::Rlpy ? canonical(s) : s);
    if (state == goal_) state = goal_ == 0 ? 1 : 0;
  }
  text += "greedy plan from " + format_stacks(unrank(state)) + " (value " +
          std::to_string(values[static_cast<std::size_t>(state)]) + "), nominal outcomes:\n";
  Outcomes raw;
  for (int step = 0; step < 4 * def_.blocks && state != goal_; ++step) {
    const int a = greedy[static_cast<std::size_t>(state)];
    text += "  " + action_name(a);
    outcomes(unrank_layout(state), a, raw);
    state = rank(raw.layout[0]);
    text += " -> " + format_stacks(unrank(state)) + "\n";
  }
  if (state == goal_) text += "  goal reached\n";
  return text;
}

BlocksWorld::BlocksWorld(std::shared_ptr<const BlocksWorldModel> model)
    : TabularEpisode("BlocksWorld"), model_(std::move(model)) {}

void BlocksWorld::reset(Rng& rng) {
  const auto& def = model_->def();
  if (def.random_start) {
    // Uniform over the states other than the goal.
    state_ = static_cast<int>(rng.below(static_cast<std::uint64_t>(model_->num_states() - 1)));
    if (state_ >= model_->goal_state()) ++state_;
  } else {
    state_ = model_->initial_distribution().front().first;
  }
  steps_ = 0;
  done_ = false;
}

StepStatus BlocksWorld::step(std::span<const int> joint_action, std::span<double> rewards,
                             Rng& rng) {
  if (done_) throw std::logic_error("BlocksWorld::step called on a finished episode; call reset()");
  const int a = joint_action[0];
  if (a < 0 || a >= model_->num_actions())
    throw std::out_of_range("BlocksWorld action out of range");
  std::vector<Transition> out;
  model_->transitions(state_, a, out);
  std::size_t pick = 0;
  if (out.size() > 1) {
    std::vector<double> p(out.size());
    for (std::size_t k = 0; k < out.size(); ++k) p[k] = out[k].probability;
    pick = static_cast<std::size_t>(rng.categorical(p));
  }
  state_ = out[pick].next_state;
  rewards[0] = out[pick].reward;
  ++steps_;
  StepStatus status;
  status.terminated = model_->is_terminal(state_);
  status.truncated = !status.terminated && steps_ >= model_->def().max_steps;
  done_ = status.terminated || status.truncated;
  return status;
}

void BlocksWorld::observe(int, std::span<float> out) const {
  const auto c = model_->state_coordinates(state_);
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = static_cast<float>(c[i]);
}

void BlocksWorld::action_mask(int, std::span<std::uint8_t> mask) const {
  for (int a = 0; a < model_->num_actions(); ++a) {
    mask[static_cast<std::size_t>(a)] = model_->action_valid(state_, a) ? 1 : 0;
  }
}

namespace {

// The `environment:` section: the definition, with the goal and start stacks as written.
struct BlocksWorldConfig {
  BlocksWorldDef def;
  std::string goal;              // empty: one tower 0..n-1 on the first slot
  std::string start = "random";  // stacks, or random
};

const Fields<BlocksWorldConfig>& blocksworld_fields() {
  static const Fields<BlocksWorldConfig> fields = [] {
    using Variant = BlocksWorldDef::Variant;
    Fields<BlocksWorldConfig> f;
    f.choice("variant", nested(&BlocksWorldConfig::def, &BlocksWorldDef::variant),
             {{"report", Variant::Report}, {"rlpy", Variant::Rlpy}},
             "report: n blocks on n slots, unstack/stack/do-nothing, drops to a neighbouring "
             "slot; rlpy: RLPy's 'move A onto B', drops onto the table");
    f.add("blocks", nested(&BlocksWorldConfig::def, &BlocksWorldDef::blocks),
          "number of blocks (and of slots in the report variant); one block has a single state, "
          "the goal, so there would be nothing to plan")
        .in_range(2, 8);
    f.add("drop", nested(&BlocksWorldConfig::def, &BlocksWorldDef::drop),
          "probability that the moved block is dropped (RLPy uses 0.3)")
        .in_range(0, 1);
    f.add("goal_reward", nested(&BlocksWorldConfig::def, &BlocksWorldDef::goal_reward),
          "reward for reaching the goal");
    f.add("step_reward", nested(&BlocksWorldConfig::def, &BlocksWorldDef::step_reward),
          "reward of every other step (RLPy uses -0.001)");
    f.add("goal", &BlocksWorldConfig::goal,
          "goal stacks, bottom to top, separated by '|' (\"0 1 | | 2\"); empty: one tower "
          "0..n-1 on the first slot");
    f.add("start", &BlocksWorldConfig::start,
          "start stacks in the same form, or random (uniform over non-goal states)");
    f.add("max_steps", nested(&BlocksWorldConfig::def, &BlocksWorldDef::max_steps),
          "episode step cap (RLPy uses 1000)")
        .in_range(1, 1e9);
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_blocksworld(const BlocksWorldConfig& config, const Params& p) {
  BlocksWorldDef def = config.def;
  const int slots = def.variant == BlocksWorldDef::Variant::Report ? def.blocks : 0;
  try {
    if (!config.goal.empty()) def.goal = parse_stacks(config.goal, def.blocks, slots);
  } catch (const std::invalid_argument& e) {
    p.fail("goal", e.what());
  }
  def.random_start = config.start == "random";
  try {
    if (!def.random_start) def.start = parse_stacks(config.start, def.blocks, slots);
  } catch (const std::invalid_argument& e) {
    p.fail("start", e.what());
  }
  return environment_on_model<BlocksWorld, BlocksWorldModel>(p, "start", def);
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "blocksworld", "stacking numbered blocks with uncertain moves (report Figures 2 and 3)",
        blocksworld_fields(), &build_blocksworld)
        .with_traits({{traits::kTabularModel, ""}}));

}  // namespace
}  // namespace marl::envs
