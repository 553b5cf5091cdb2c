#include "core/schema.hpp"

#include <iomanip>
#include <ostream>
#include <stdexcept>

#include "core/text.hpp"

namespace marl {

std::string value_to_string(const Value& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_real(d); }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::expectation() const {
  std::string s;
  switch (kind) {
    case ParamKind::Bool:
      return "true or false";
    case ParamKind::String:
      return "a string";
    case ParamKind::InputFile:
      return "the path of an existing file";
    case ParamKind::Choice:
      return "one of " + join_alternatives(choices);
    case ParamKind::Int:
      s = "an integer";
      break;
    case ParamKind::Real:
      s = "a real number";
      break;
  }
  auto num = [this](double v) {
    return kind == ParamKind::Int ? std::to_string(static_cast<std::int64_t>(v)) : format_real(v);
  };
  if (min && max) {
    s += std::string(" in ") + (min_exclusive ? "(" : "[") + num(*min) + ", " + num(*max) +
         (max_exclusive ? ")" : "]");
  } else if (min) {
    s += (min_exclusive ? " > " : " >= ") + num(*min);
  } else if (max) {
    s += (max_exclusive ? " < " : " <= ") + num(*max);
  }
  return s;
}

ParamSpec& Schema::add(ParamSpec spec) {
  if (find(spec.name)) throw std::logic_error("schema declares '" + spec.name + "' twice");
  params_.push_back(std::move(spec));
  return params_.back();
}

const ParamSpec* Schema::find(std::string_view name) const {
  for (const auto& p : params_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<std::string> Schema::names() const {
  std::vector<std::string> names;
  for (const auto& p : params_) names.push_back(p.name);
  return names;
}

Params Schema::defaults(const std::string& section) const {
  Params p(section, {});
  for (const auto& spec : params_) {
    if (!spec.default_value) {
      throw std::logic_error("'" + section + "." + spec.name + "' has no default");
    }
    p.set(spec.name, *spec.default_value, {}, false);
  }
  return p;
}

const Params::Entry* Params::find(std::string_view name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const Params::Entry& Params::get(std::string_view name) const {
  const Entry* e = find(name);
  if (!e) {
    throw std::logic_error("parameter '" + std::string(name) + "' is not in section '" + section_ +
                           "'");
  }
  return *e;
}

namespace {
template <class T>
const T& value_as(const Params::Entry& e, const std::string& section) {
  if (const T* v = std::get_if<T>(&e.value)) return *v;
  throw std::logic_error("parameter '" + section + "." + e.name + "' read with the wrong type");
}
}  // namespace

bool Params::boolean(std::string_view name) const {
  return value_as<bool>(get(name), section_);
}
std::int64_t Params::integer(std::string_view name) const {
  return value_as<std::int64_t>(get(name), section_);
}
double Params::real(std::string_view name) const {
  return value_as<double>(get(name), section_);
}
const std::string& Params::string(std::string_view name) const {
  return value_as<std::string>(get(name), section_);
}

void Params::fail(std::string_view name, const std::string& message) const {
  const Entry* e = find(name);
  throw InputError(e ? e->where : section_where_, section_ + "." + std::string(name), message);
}

void Params::warn(std::string_view name, const std::string& message) const {
  const Entry* e = find(name);
  marl::warn(e ? e->where : section_where_, section_ + "." + std::string(name), message);
}

void Params::fail_section(const std::string& message) const {
  throw InputError(section_where_, section_, message);
}

void Params::set(std::string name, Value value, SourceLocation where, bool given) {
  for (auto& e : entries_) {
    if (e.name == name) {
      e.value = std::move(value);
      e.where = std::move(where);
      e.given = given;
      return;
    }
  }
  entries_.push_back({std::move(name), std::move(value), std::move(where), given});
}

void print_schema(std::ostream& out, const Schema& schema, const std::string& indent) {
  std::size_t width = 4;
  for (const auto& p : schema.params()) width = std::max(width, p.name.size());
  for (const auto& p : schema.params()) {
    out << indent << std::left << std::setw(static_cast<int>(width) + 2) << p.name;
    out << (p.default_value ? "default " + (p.kind == ParamKind::String &&
                                                    value_to_string(*p.default_value).empty()
                                                ? std::string("\"\"")
                                                : value_to_string(*p.default_value))
                            : std::string("required"));
    out << "; " << p.expectation() << "\n"
        << indent << std::string(width + 2, ' ') << p.doc << "\n";
  }
}

}  // namespace marl
