#include "core/factored_model.hpp"

namespace marl {

FactoredIndex::FactoredIndex(const FactoredModel& model) {
  for (int i = 0; i < model.num_agents(); ++i) {
    sizes_.push_back(model.local_states(i));
    size_ *= sizes_.back();
  }
}

std::size_t FactoredIndex::encode(std::span<const int> local) const {
  std::size_t s = 0;
  for (std::size_t i = sizes_.size(); i-- > 0;) {
    s = s * static_cast<std::size_t>(sizes_[i]) + static_cast<std::size_t>(local[i]);
  }
  return s;
}

void FactoredIndex::decode(std::size_t state, std::span<int> local) const {
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    const auto n = static_cast<std::size_t>(sizes_[i]);
    local[i] = static_cast<int>(state % n);
    state /= n;
  }
}

void factored_transitions(const FactoredModel& model, const FactoredIndex& index,
                          std::span<const int> local, std::span<const int> actions,
                          std::vector<Transition>& out) {
  out.clear();
  const std::size_t n = local.size();
  if (model.is_terminal(local)) {
    out.push_back({static_cast<int>(index.encode(local)), 1.0, 0.0});
    return;
  }
  std::vector<std::vector<Transition>> per(n);
  for (std::size_t i = 0; i < n; ++i) {
    model.local_transitions(static_cast<int>(i), local[i], actions[i], per[i]);
  }
  const double base = model.state_reward(local);
  std::vector<std::size_t> pick(n, 0);
  std::vector<int> next(n);
  // Every combination of the agents' outcomes (an odometer over `pick`, agent 0 fastest).
  while (true) {
    double p = 1, r = base;
    for (std::size_t i = 0; i < n; ++i) {
      const Transition& t = per[i][pick[i]];
      next[i] = t.next_state;
      p *= t.probability;
      r += t.reward;
    }
    r += model.arrival_reward(next);
    out.push_back({static_cast<int>(index.encode(next)), p, r});
    std::size_t i = 0;
    while (i < n && ++pick[i] == per[i].size()) pick[i++] = 0;
    if (i == n) break;
  }
}

}  // namespace marl
