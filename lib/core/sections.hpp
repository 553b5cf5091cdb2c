#pragma once

#include <any>
#include <functional>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/config.hpp"
#include "core/fields.hpp"

namespace marl {

/// A top-level config section that a module owns (`network:`, `optimizer:`, later `replay:`):
/// it validates its own YAML into a value of its own type and writes it back fully resolved.
struct SectionDef {
  std::string name;     ///< the top-level key
  std::string summary;  ///< one line for --list
  /// Validates the section (a null node when the config leaves it out: the defaults).
  std::function<std::any(const ConfigDocument&, const YAML::Node&, const std::string& path)> parse;
  std::function<void(YAML::Emitter&, const std::any&)> emit;  ///< writes the resolved section
  std::function<void(std::ostream&)> describe;                ///< for marl-run --list
  /// Whether two parsed values are the same definition (the round-trip check of the tables).
  std::function<bool(const std::any&, const std::any&)> same;
  /// The section's scalar keys (for the round-trip checks of its choices).
  const Schema* schema = nullptr;
};

/// A section that is one key table: it parses into a Def (held in the std::any), writes the Def
/// back, and lists the table under `heading`. `fields` must outlive the registry.
template <class Def>
SectionDef table_section(std::string name, std::string summary, std::string heading,
                         const Fields<Def>& fields) {
  const Fields<Def>* f = &fields;
  return {std::move(name),
          std::move(summary),
          [f](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) {
            return std::any(f->read(doc.validate_section(node, path, f->schema())));
          },
          [f](YAML::Emitter& out, const std::any& value) {
            out << YAML::BeginMap;
            emit_field_values(out, f->write(std::any_cast<const Def&>(value)));
            out << YAML::EndMap;
          },
          [f, heading](std::ostream& out) {
            out << heading << ":\n";
            print_schema(out, f->schema(), "    ");
          },
          [f](const std::any& a, const std::any& b) {
            return f->equal(std::any_cast<const Def&>(a), std::any_cast<const Def&>(b));
          },
          &f->schema()};
}

/// The module sections, registered by their modules during static initialisation.
class SectionRegistry {
 public:
  /// The one registry.
  static SectionRegistry& global();
  /// Adds a section; a name may be registered once.
  bool add(SectionDef def);
  /// The section of that name, or nullptr.
  const SectionDef* find(const std::string& name) const;
  /// Every section.
  const std::vector<SectionDef>& entries() const { return entries_; }

 private:
  std::vector<SectionDef> entries_;
};

/// The parsed module sections of one config. A component reads the ones it uses with get();
/// a section the config gives but no component reads is an input error (never silently ignored).
class SectionValues {
 public:
  /// A parsed section.
  struct Entry {
    std::any value;             ///< the section's own type
    bool present = false;       ///< written in the config (or an override)
    SourceLocation where;       ///< where it was written
    mutable bool used = false;  ///< read by a component
  };

  template <class T>
  /// The parsed value of a section, marking it used.
  const T& get(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) throw std::logic_error("no section '" + name + "' is registered");
    it->second.used = true;
    return std::any_cast<const T&>(it->second.value);
  }

  /// Where the config wrote the section (its own location when it was left out).
  const SourceLocation& where(const std::string& name) const { return entries_.at(name).where; }
  /// Sets a parsed section.
  void set(const std::string& name, Entry entry) { entries_[name] = std::move(entry); }
  /// Every parsed section by name.
  const std::map<std::string, Entry>& entries() const { return entries_; }
  /// Forgets which sections were used (before building the components again).
  void reset_use() const {
    for (const auto& [name, e] : entries_) e.used = false;
  }

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace marl
