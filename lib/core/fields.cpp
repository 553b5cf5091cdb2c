#include "core/fields.hpp"

#include "core/text.hpp"

namespace marl {

void emit_field_values(YAML::Emitter& out, const FieldValues& values) {
  for (const auto& [name, value] : values) {
    out << YAML::Key << name << YAML::Value;
    if (const bool* b = std::get_if<bool>(&value)) {
      out << (*b ? "true" : "false");
    } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
      out << *i;
    } else if (const double* d = std::get_if<double>(&value)) {
      out << format_real(*d);
    } else {
      out << std::get<std::string>(value);
    }
  }
}

}  // namespace marl
