#pragma once

#include <any>
#include <functional>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/config.hpp"

namespace marl {

// A top-level config section that a module owns (`network:`, `optimizer:`, later `replay:`):
// it validates its own YAML into a value of its own type and writes it back fully resolved.
struct SectionDef {
  std::string name;
  std::string summary;
  // Validates the section (a null node when the config leaves it out: the defaults).
  std::function<std::any(const ConfigDocument&, const YAML::Node&, const std::string& path)> parse;
  std::function<void(YAML::Emitter&, const std::any&)> emit;
  std::function<void(std::ostream&)> describe;  // for marl-run --list
};

class SectionRegistry {
 public:
  static SectionRegistry& global();
  bool add(SectionDef def);
  const SectionDef* find(const std::string& name) const;
  const std::vector<SectionDef>& entries() const { return entries_; }

 private:
  std::vector<SectionDef> entries_;
};

// The parsed module sections of one config. A component reads the ones it uses with get();
// a section the config gives but no component reads is an input error (never silently ignored).
class SectionValues {
 public:
  struct Entry {
    std::any value;
    bool present = false;  // written in the config (or an override)
    SourceLocation where;
    mutable bool used = false;
  };

  template <class T>
  const T& get(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) throw std::logic_error("no section '" + name + "' is registered");
    it->second.used = true;
    return std::any_cast<const T&>(it->second.value);
  }

  void set(const std::string& name, Entry entry) { entries_[name] = std::move(entry); }
  const std::map<std::string, Entry>& entries() const { return entries_; }
  void reset_use() const {
    for (const auto& [name, e] : entries_) e.used = false;
  }

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace marl
