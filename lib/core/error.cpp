#include "core/error.hpp"

#include "core/text.hpp"

namespace marl {

std::string SourceLocation::to_string() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ':' + std::to_string(line);
    if (column > 0) s += ':' + std::to_string(column);
  }
  return s;
}

namespace {
std::string format_input_error(const SourceLocation& where, const std::string& key,
                               const std::string& message) {
  std::string s = where.to_string() + ": error: ";
  if (!key.empty()) s += key + ": ";
  // Always one line, and never megabytes: the places that echo a value cut it to a readable
  // length, and this catches what they miss.
  return printable(s + message, 4000);
}
}  // namespace

InputError::InputError(SourceLocation where, std::string key, const std::string& message)
    : std::runtime_error(format_input_error(where, key, message)),
      where_(std::move(where)),
      key_(std::move(key)),
      message_(message) {}

Divergence::Divergence(std::string unit, long long step, std::string quantity, double value)
    : std::runtime_error("diverged at " + unit + " " + std::to_string(step) + ": " + quantity +
                         " is " + format_real(value)),
      unit_(std::move(unit)),
      step_(step),
      quantity_(std::move(quantity)),
      value_(value) {}

}  // namespace marl
