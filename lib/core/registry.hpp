#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/fields.hpp"
#include "core/schema.hpp"

namespace marl {

/// What decides which algorithms run on which environments, as --list shows it: an environment
/// type declares the traits that some algorithms need or refuse (traits::*), each with the
/// condition under which an instance has it where only some do; an algorithm declares the
/// traits it needs and those it refuses (runs_on). The builders decide, on the built
/// environment; tests/core/test_registry.cpp builds every pair on a shipped config of each
/// environment and holds the declarations to what the builders do.
struct Trait {
  std::string name;       ///< one of traits::*
  std::string condition;  ///< where only some instances have it; empty: every one
};

namespace traits {
inline const std::string kTabularModel = "a tabular model";
inline const std::string kFactoredModel = "a factored model";
inline const std::string kHeuristicPolicy = "a heuristic policy";
/// Masked actions that must never be chosen (a learner that maximises over every action would).
inline const std::string kForbidsMaskedActions = "forbidden actions";
}  // namespace traits

/// Components of one kind (environments, algorithms, ...) by name. Each implementation file adds
/// itself with one static registration, so adding a component touches no central list:
///
///   const bool registered = EnvironmentRegistry::global().add(
///       EnvironmentRegistry::component("gridworld", "...", fields(), &build));
///
/// where fields() is the component's key table (a Fields<Def>) and build(def, params, ...) makes
/// it from the Def the table read.
///
/// The registry is filled during static initialisation and only read afterwards.
template <class Product, class... BuildArgs>
class Registry {
 public:
  /// Builds the product from its validated section.
  using Factory = std::function<std::unique_ptr<Product>(const Params&, BuildArgs...)>;

  /// One registered component.
  struct Entry {
    std::string name;     ///< the `type:` that selects it
    std::string summary;  ///< one line for --list
    Schema schema;        ///< its keys
    Factory build;        ///< makes it
    /// The section as a resolved config writes it: the Def the table reads from `params`,
    /// written back by the same table.
    std::function<FieldValues(const Params&)> resolve;
    /// Whether two validated sections read into equal Defs (the round-trip check of the tables).
    std::function<bool(const Params&, const Params&)> same_def;
    std::vector<Trait> traits;         ///< an environment's (Trait)
    std::vector<std::string> needs;    ///< an algorithm's: it runs where all of these are
    std::vector<std::string> refuses;  ///< an algorithm's: it runs where none of these is

    /// The entry with an environment's traits, as its registration declares them.
    Entry&& with_traits(std::vector<Trait> t) && {
      traits = std::move(t);
      return std::move(*this);
    }
    /// The entry with the traits an algorithm needs.
    Entry&& needing(std::vector<std::string> n) && {
      needs = std::move(n);
      return std::move(*this);
    }
    /// The entry with the traits an algorithm refuses.
    Entry&& refusing(std::vector<std::string> r) && {
      refuses = std::move(r);
      return std::move(*this);
    }
  };

  /// An entry whose schema, reader and writer are one key table; `build(def, params, args...)`
  /// makes the product (params is there for errors that name a key: params.fail(key, why)).
  /// `fields` must outlive the registry (a function-local static).
  template <class Def, class Build>
  static Entry component(std::string name, std::string summary, const Fields<Def>& fields,
                         Build build) {
    const Fields<Def>* f = &fields;
    return {
        std::move(name),
        std::move(summary),
        fields.schema(),
        [f, build](const Params& p, BuildArgs... args) { return build(f->read(p), p, args...); },
        [f](const Params& p) { return f->write(f->read(p)); },
        [f](const Params& a, const Params& b) { return f->equal(f->read(a), f->read(b)); },
        {},
        {},
        {}};
  }

  /// The one registry of this kind of component.
  static Registry& global() {
    static Registry registry;
    return registry;
  }

  /// Adds a component; a name may be registered once, and only from a key table.
  bool add(Entry entry) {
    if (find(entry.name)) throw std::logic_error("component '" + entry.name + "' registered twice");
    if (!entry.resolve || !entry.same_def) {
      throw std::logic_error("component '" + entry.name + "' registered without a key table");
    }
    entries_.push_back(std::move(entry));
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.name < b.name; });
    return true;
  }

  /// The component of that name, or nullptr.
  const Entry* find(std::string_view name) const {
    for (const auto& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }

  /// Every component, by name.
  const std::vector<Entry>& entries() const { return entries_; }

  /// The names of every component.
  std::vector<std::string> names() const {
    std::vector<std::string> names;
    for (const auto& e : entries_) names.push_back(e.name);
    return names;
  }

 private:
  std::vector<Entry> entries_;
};

class Environment;
class Algorithm;
class SectionValues;

/// What an algorithm is built from besides its own parameters: the environment, so that it can
/// check before any output is written that the environment offers what it needs (a tabular
/// model, discrete actions, ...), and the module sections of the config (network, optimizer).
struct AlgorithmContext {
  const Environment& env;         ///< the built environment
  const SectionValues& sections;  ///< the config's module sections
  /// The worker threads the algorithm may use while it is built (experiment.threads resolved;
  /// RunContext::threads() while it runs). Results never depend on it.
  int threads = 1;
};

/// The environments by `environment.type`.
using EnvironmentRegistry = Registry<Environment>;

/// The environment Env on a constant Model made from `args`, as an environment's build returns
/// it: a model that refuses its definition (std::invalid_argument) is an InputError on `key`.
template <class Env, class Model, class... Args>
std::unique_ptr<Environment> environment_on_model(const Params& p, std::string_view key,
                                                  Args&&... args) {
  try {
    return std::make_unique<Env>(std::make_shared<const Model>(std::forward<Args>(args)...));
  } catch (const std::invalid_argument& e) {
    p.fail(key, e.what());
  }
}
/// The algorithms by `algorithm.type`; they are built knowing the environment.
using AlgorithmRegistry = Registry<Algorithm, const AlgorithmContext&>;

/// Whether `algorithm` runs on `environment` by their declarations (Trait): nullopt where on no
/// instance, else the conditions of the instances it runs on ("" where on every one).
std::optional<std::string> runs_on(const AlgorithmRegistry::Entry& algorithm,
                                   const EnvironmentRegistry::Entry& environment);
/// The traits (traits::*) a built environment has, as the builders see them.
std::vector<std::string> traits_of(const Environment& env);

}  // namespace marl
