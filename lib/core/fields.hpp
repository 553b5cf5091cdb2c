#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/schema.hpp"

namespace marl {

/// @file
/// One place per config key: a Fields<Def> table binds each key of a section to a member of
/// the section's definition struct, with its doc, its admissible range and, for a choice, the
/// map from names to values. The default of every key is the member's value in `Def{}` (or in
/// the prototype given to the table). The same table gives the Schema (validation and
/// `marl-run --list`), reads validated Params into a Def, and writes a Def back as the resolved
/// config.

/// The values of a section in table order, as they appear in a resolved config.
using FieldValues = std::vector<std::pair<std::string, Value>>;

/// Writes `values` as the entries of the current YAML mapping.
void emit_field_values(YAML::Emitter& out, const FieldValues& values);

/// The name of each value of a choice key: `{{"linear", Schedule::Linear}, ...}`.
template <class T>
using ChoiceNames = std::vector<std::pair<std::string, T>>;

/// An accessor of a member of a member, for keys bound inside nested structs:
/// `nested(&DqnDef::loss, &LossDef::huber_delta)`.
template <class Outer, class Inner, class T>
auto nested(Inner Outer::*outer, T Inner::*inner) {
  return [outer, inner](Outer& o) -> T& { return (o.*outer).*inner; };
}

/// The key table of one config section, bound to the members of `Def`.
template <class Def>
class Fields {
  /// The member type a key is bound to.
  template <class Access>
  using Member = std::remove_cvref_t<std::invoke_result_t<Access, Def&>>;

 public:
  /// Defaults come from `Def{}`.
  Fields() : Fields(Def{}) {}
  /// Defaults come from `prototype` (for a Def whose defaults depend on how it is made).
  explicit Fields(Def prototype) : prototype_(std::move(prototype)) {}

  /// A key bound to a bool, integer, floating-point or string member. `access` is a member
  /// pointer (`&Def::gamma`) or a callable returning a reference into the Def (`nested(...)`
  /// for members of nested structs). The returned spec is for chaining a range: `.in_range(0, 1)`.
  template <class Access>
  ParamSpec& add(std::string name, Access access, std::string doc) {
    using T = Member<Access>;
    ParamSpec spec;
    spec.name = std::move(name);
    spec.doc = std::move(doc);
    if constexpr (std::is_same_v<T, bool>) {
      spec.kind = ParamKind::Bool;
    } else if constexpr (std::is_integral_v<T>) {
      spec.kind = ParamKind::Int;
    } else if constexpr (std::is_floating_point_v<T>) {
      spec.kind = ParamKind::Real;
    } else {
      static_assert(std::is_same_v<T, std::string>,
                    "a field is a bool, an integer, a real or a string; use choice() for enums");
      spec.kind = ParamKind::String;
    }
    Binding b;
    b.read = [access](Def& d, const Value& v) {
      T& m = std::invoke(access, d);
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
        m = std::get<T>(v);
      } else if constexpr (std::is_integral_v<T>) {
        m = static_cast<T>(std::get<std::int64_t>(v));
      } else {
        m = static_cast<T>(std::get<double>(v));
      }
    };
    b.write = [access](const Def& d) -> Value {
      const T& m = std::invoke(access, const_cast<Def&>(d));
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
        return m;
      } else if constexpr (std::is_integral_v<T>) {
        return static_cast<std::int64_t>(m);
      } else {
        return static_cast<double>(m);
      }
    };
    b.equal = [access](const Def& a, const Def& c) {
      return std::invoke(access, const_cast<Def&>(a)) == std::invoke(access, const_cast<Def&>(c));
    };
    return bind(std::move(spec), std::move(b));
  }

  /// A key whose value is one of `names`; each name stands for one value of the member (an
  /// enum, or a bool such as `start: map | random`). A name missing from the table cannot be
  /// given (validation rejects it), and a member value missing from it cannot be written.
  template <class Access>
  ParamSpec& choice(std::string name, Access access,
                    std::type_identity_t<ChoiceNames<Member<Access>>> names, std::string doc) {
    using T = Member<Access>;
    ParamSpec spec;
    spec.name = std::move(name);
    spec.kind = ParamKind::Choice;
    spec.doc = std::move(doc);
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (names[j].first == names[i].first || names[j].second == names[i].second) {
          throw std::logic_error("choice '" + spec.name + "' names a value twice");
        }
      }
      spec.choices.push_back(names[i].first);
    }
    auto shared = std::make_shared<const ChoiceNames<T>>(std::move(names));
    const std::string key = spec.name;
    Binding b;
    b.read = [access, shared, key](Def& d, const Value& v) {
      const std::string& text = std::get<std::string>(v);
      for (const auto& [n, value] : *shared) {
        if (n == text) {
          std::invoke(access, d) = value;
          return;
        }
      }
      throw std::logic_error("'" + text + "' is not a choice of '" + key + "'");
    };
    b.write = [access, shared, key](const Def& d) -> Value {
      const T& m = std::invoke(access, const_cast<Def&>(d));
      for (const auto& [n, value] : *shared) {
        if (value == m) return n;
      }
      throw std::logic_error("a value of '" + key + "' has no name in its choice table");
    };
    b.equal = [access](const Def& a, const Def& c) {
      return std::invoke(access, const_cast<Def&>(a)) == std::invoke(access, const_cast<Def&>(c));
    };
    return bind(std::move(spec), std::move(b));
  }

  /// A required path of an existing file, relative to the config's folder; the member holds
  /// the absolute path.
  template <class Access>
  ParamSpec& input_file(std::string name, Access access, std::string doc) {
    static_assert(std::is_same_v<Member<Access>, std::string>, "an input file is a string");
    ParamSpec& spec = add(std::move(name), access, std::move(doc));
    spec.kind = ParamKind::InputFile;
    spec.default_value.reset();
    return spec;
  }

  /// A key worked out from others after every key is read and before the checks (a schedule
  /// given as a fraction of the budget becomes its number of steps), so that the checks, the
  /// learner and the resolved config all see the value the run uses.
  void derive(std::function<void(Def&)> derive) { derivations_.push_back(std::move(derive)); }

  /// A check across keys, run after every key is read (`p.fail(key, why)` names the key).
  void check(std::function<void(const Def&, const Params&)> check) {
    checks_.push_back(std::move(check));
  }

  /// The schema of the keys: validation and `marl-run --list`.
  const Schema& schema() const { return schema_; }

  /// The Def of a validated section (every key present, as ConfigDocument::validate_section
  /// leaves it); runs the checks.
  Def read(const Params& params) const {
    Def d = prototype_;
    for (std::size_t i = 0; i < bindings_.size(); ++i) {
      const Params::Entry* e = params.find(schema_.params()[i].name);
      if (!e) {
        throw std::logic_error("parameter '" + schema_.params()[i].name + "' is not in '" +
                               params.section() + "'");
      }
      bindings_[i].read(d, e->value);
    }
    for (const auto& derive : derivations_) derive(d);
    for (const auto& c : checks_) c(d, params);
    return d;
  }

  /// Every key of `d` in table order: the section as a resolved config writes it.
  FieldValues write(const Def& d) const {
    FieldValues values;
    for (std::size_t i = 0; i < bindings_.size(); ++i) {
      values.emplace_back(schema_.params()[i].name, bindings_[i].write(d));
    }
    return values;
  }

  /// Whether the members bound to keys are equal.
  bool equal(const Def& a, const Def& b) const {
    for (const auto& binding : bindings_) {
      if (!binding.equal(a, b)) return false;
    }
    return true;
  }

 private:
  struct Binding {
    std::function<void(Def&, const Value&)> read;
    std::function<Value(const Def&)> write;
    std::function<bool(const Def&, const Def&)> equal;
  };

  ParamSpec& bind(ParamSpec spec, Binding binding) {
    spec.default_value = binding.write(prototype_);
    bindings_.push_back(std::move(binding));
    return schema_.add(std::move(spec));
  }

  Def prototype_;
  Schema schema_;
  std::vector<Binding> bindings_;
  std::vector<std::function<void(Def&)>> derivations_;
  std::vector<std::function<void(const Def&, const Params&)>> checks_;
};

}  // namespace marl
