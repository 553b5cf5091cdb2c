#include "core/sections.hpp"

namespace marl {

SectionRegistry& SectionRegistry::global() {
  static SectionRegistry registry;
  return registry;
}

bool SectionRegistry::add(SectionDef def) {
  if (find(def.name)) throw std::logic_error("section '" + def.name + "' registered twice");
  entries_.push_back(std::move(def));
  return true;
}

const SectionDef* SectionRegistry::find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace marl
