#include "core/registry.hpp"

#include "core/environment.hpp"

namespace marl {

std::vector<std::string> traits_of(const Environment& env) {
  std::vector<std::string> t;
  if (env.tabular_model() != nullptr) t.push_back(traits::kTabularModel);
  if (env.factored_model() != nullptr) t.push_back(traits::kFactoredModel);
  if (env.has_heuristic()) t.push_back(traits::kHeuristicPolicy);
  if (env.forbids_masked_actions()) t.push_back(traits::kForbidsMaskedActions);
  return t;
}

std::optional<std::string> runs_on(const AlgorithmRegistry::Entry& algorithm,
                                   const EnvironmentRegistry::Entry& environment) {
  const auto trait = [&](const std::string& name) -> const Trait* {
    for (const Trait& t : environment.traits) {
      if (t.name == name) return &t;
    }
    return nullptr;
  };
  std::string conditions;
  const auto add = [&](const std::string& condition) {
    conditions += (conditions.empty() ? "" : "; ") + condition;
  };
  for (const std::string& need : algorithm.needs) {
    const Trait* t = trait(need);
    if (t == nullptr) return std::nullopt;
    if (!t->condition.empty()) add(t->condition);
  }
  for (const std::string& refused : algorithm.refuses) {
    const Trait* t = trait(refused);
    if (t == nullptr) continue;
    if (t->condition.empty()) return std::nullopt;
    add("unless " + t->condition);
  }
  return conditions;
}

}  // namespace marl
