#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/schema.hpp"

namespace marl {

// Components of one kind (environments, algorithms, ...) by name. Each implementation file adds
// itself with one static registration, so adding a component touches no central list:
//
//   const bool registered = EnvironmentRegistry::global().add({"gridworld", "...", schema(),
//                                                              &build});
//
// The registry is filled during static initialisation and only read afterwards.
template <class Product, class... BuildArgs>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(const Params&, BuildArgs...)>;

  struct Entry {
    std::string name;
    std::string summary;
    Schema schema;
    Factory build;
  };

  static Registry& global() {
    static Registry registry;
    return registry;
  }

  bool add(Entry entry) {
    if (find(entry.name)) throw std::logic_error("component '" + entry.name + "' registered twice");
    entries_.push_back(std::move(entry));
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.name < b.name; });
    return true;
  }

  const Entry* find(std::string_view name) const {
    for (const auto& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }

  const std::vector<Entry>& entries() const { return entries_; }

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

// What an algorithm is built from besides its own parameters: the environment, so that it can
// check before any output is written that the environment offers what it needs (a tabular
// model, discrete actions, ...), and the module sections of the config (network, optimizer).
struct AlgorithmContext {
  const Environment& env;
  const SectionValues& sections;
};

using EnvironmentRegistry = Registry<Environment>;
using AlgorithmRegistry = Registry<Algorithm, const AlgorithmContext&>;

}  // namespace marl
