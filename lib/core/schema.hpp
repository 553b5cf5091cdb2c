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

// A typed scalar: a config parameter's value, or a metric in summary.json.
using Value = std::variant<bool, std::int64_t, double, std::string>;

std::string value_to_string(const Value& value);

enum class ParamKind {
  Bool,
  Int,
  Real,
  String,
  Choice,     // a string from a fixed list
  InputFile,  // a path to an existing file, resolved against the config file's folder
};

// One parameter of a component: name, type, default, admissible range. The same spec drives
// validation and `marl-run --list`; components declare it in their Fields table.
struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Real;
  std::string doc;
  std::optional<Value> default_value;  // none: the key is required
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;

  ParamSpec& at_least(double v) { return min = v, min_exclusive = false, *this; }
  ParamSpec& greater_than(double v) { return min = v, min_exclusive = true, *this; }
  ParamSpec& at_most(double v) { return max = v, max_exclusive = false, *this; }
  ParamSpec& less_than(double v) { return max = v, max_exclusive = true, *this; }
  ParamSpec& in_range(double lo, double hi) { return at_least(lo).at_most(hi); }
  // No default: the key must be given.
  ParamSpec& required() { return default_value.reset(), *this; }

  // "a real number in [0, 1]", "an integer >= 1", "one of map or random", ...
  std::string expectation() const;
};

class Schema;
// One entry per parameter: name, default (or "required"), admissible values, then the doc line
// (marl-run --list).
void print_schema(std::ostream& out, const Schema& schema, const std::string& indent);

class Schema {
 public:
  // Adds a parameter; a name may appear once.
  ParamSpec& add(ParamSpec spec);
  const std::vector<ParamSpec>& params() const { return params_; }
  const ParamSpec* find(std::string_view name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<ParamSpec> params_;
};

// The validated parameters of one config section, each with the place it was written, so a
// component can still reject a value it can only judge later (a map file's contents, say) with
// the same kind of message the validator gives.
class Params {
 public:
  struct Entry {
    std::string name;
    Value value;
    SourceLocation where;  // for a default: the section's own location
  };

  Params() = default;
  Params(std::string section, SourceLocation section_where)
      : section_(std::move(section)), section_where_(std::move(section_where)) {}

  bool boolean(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;
  double real(std::string_view name) const;
  // String, Choice and InputFile values (an InputFile is an absolute path).
  const std::string& string(std::string_view name) const;

  const std::string& section() const { return section_; }
  const SourceLocation& section_where() const { return section_where_; }
  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(std::string_view name) const;

  // An InputError pointing at the parameter's value in the config.
  [[noreturn]] void fail(std::string_view name, const std::string& message) const;
  [[noreturn]] void fail_section(const std::string& message) const;

  void set(std::string name, Value value, SourceLocation where);

 private:
  const Entry& get(std::string_view name) const;

  std::string section_;
  SourceLocation section_where_;
  std::vector<Entry> entries_;
};

}  // namespace marl
