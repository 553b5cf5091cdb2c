#include "core/sections.hpp"

#include <algorithm>

namespace marl {

SectionRegistry& SectionRegistry::global() {
  static SectionRegistry registry;
  return registry;
}

bool SectionRegistry::add(SectionDef def) {
  if (find(def.name)) throw std::logic_error("section '" + def.name + "' registered twice");
  entries_.push_back(std::move(def));
  // By name, so that what lists and checks them does not depend on the link order.
  std::sort(entries_.begin(), entries_.end(),
            [](const SectionDef& a, const SectionDef& b) { return a.name < b.name; });
  return true;
}

const SectionDef* SectionRegistry::find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace marl
