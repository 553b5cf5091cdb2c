#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/error.hpp"

namespace marl {

/// A typed scalar: a config parameter's value, or a metric in summary.json.
using Value = std::variant<bool, std::int64_t, double, std::string>;

/// The value as a resolved config writes it (reals with round-trip precision).
std::string value_to_string(const Value& value);

/// The type of a parameter.
enum class ParamKind {
  Bool,
  Int,
  Real,
  String,
  Choice,     ///< a string from a fixed list
  InputFile,  ///< a path to an existing file, resolved against the config file's folder
};

/// One parameter of a component: name, type, default, admissible range. The same spec drives
/// validation and `marl-run --list`; components declare it in their Fields table.
struct ParamSpec {
  std::string name;                    ///< the key
  ParamKind kind = ParamKind::Real;    ///< its type
  std::string doc;                     ///< one line for --list
  std::optional<Value> default_value;  ///< none: the key is required
  std::optional<double> min;           ///< the lower bound of a number, if any
  std::optional<double> max;           ///< the upper bound of a number, if any
  bool min_exclusive = false;          ///< whether the lower bound is excluded
  bool max_exclusive = false;          ///< whether the upper bound is excluded
  std::vector<std::string> choices;    ///< the names a Choice admits

  /// Range: value >= v.
  ParamSpec& at_least(double v) { return min = v, min_exclusive = false, *this; }
  /// Range: value > v.
  ParamSpec& greater_than(double v) { return min = v, min_exclusive = true, *this; }
  /// Range: value <= v.
  ParamSpec& at_most(double v) { return max = v, max_exclusive = false, *this; }
  /// Range: value < v.
  ParamSpec& less_than(double v) { return max = v, max_exclusive = true, *this; }
  /// Range: lo <= value <= hi.
  ParamSpec& in_range(double lo, double hi) { return at_least(lo).at_most(hi); }
  /// No default: the key must be given.
  ParamSpec& required() { return default_value.reset(), *this; }

  /// "a real number in [0, 1]", "an integer >= 1", "one of map or random", ...
  std::string expectation() const;
};

class Schema;
class Params;
/// One entry per parameter: name, default (or "required"), admissible values, then the doc line
/// (marl-run --list).
void print_schema(std::ostream& out, const Schema& schema, const std::string& indent);

/// The parameters of one section, in the order they are listed and resolved.
class Schema {
 public:
  /// Adds a parameter; a name may appear once.
  ParamSpec& add(ParamSpec spec);
  /// Every parameter in order.
  const std::vector<ParamSpec>& params() const { return params_; }
  /// The parameter of that name, or nullptr.
  const ParamSpec* find(std::string_view name) const;
  /// The names in order.
  std::vector<std::string> names() const;
  /// Every parameter at its default, as the section `section` (a logic error if one is
  /// required).
  Params defaults(const std::string& section) const;

 private:
  std::vector<ParamSpec> params_;
};

/// The validated parameters of one config section, each with the place it was written, so a
/// component can still reject a value it can only judge later (a map file's contents, say) with
/// the same kind of message the validator gives.
class Params {
 public:
  /// One validated value.
  struct Entry {
    std::string name;      ///< the key
    Value value;           ///< its typed value
    SourceLocation where;  ///< for a default: the section's own location
    bool given = true;     ///< written in the config or an override, not its default
  };

  Params() = default;
  /// An empty set for `section`, written at `section_where`.
  Params(std::string section, SourceLocation section_where)
      : section_(std::move(section)), section_where_(std::move(section_where)) {}

  /// A Bool value (a logic error for a missing key or another type).
  bool boolean(std::string_view name) const;
  /// An Int value.
  std::int64_t integer(std::string_view name) const;
  /// A Real value.
  double real(std::string_view name) const;
  /// String, Choice and InputFile values (an InputFile is an absolute path).
  const std::string& string(std::string_view name) const;

  /// The dotted path of the section.
  const std::string& section() const { return section_; }
  /// Where the section was written.
  const SourceLocation& section_where() const { return section_where_; }
  /// Every value, in schema order.
  const std::vector<Entry>& entries() const { return entries_; }
  /// The value of a key, or nullptr.
  const Entry* find(std::string_view name) const;
  /// Whether key `name` was written (in the config or an override) rather than defaulted.
  bool given(std::string_view name) const {
    const Entry* e = find(name);
    return e && e->given;
  }

  /// An InputError pointing at the parameter's value in the config.
  [[noreturn]] void fail(std::string_view name, const std::string& message) const;
  /// A warning (marl::warn) about entry `name`, at its location (or the section's for a default).
  void warn(std::string_view name, const std::string& message) const;
  /// An InputError about the section as a whole.
  [[noreturn]] void fail_section(const std::string& message) const;

  /// Sets (or replaces) a value; `given` false for a default.
  void set(std::string name, Value value, SourceLocation where, bool given = true);

 private:
  const Entry& get(std::string_view name) const;

  std::string section_;
  SourceLocation section_where_;
  std::vector<Entry> entries_;
};

}  // namespace marl
