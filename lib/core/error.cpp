#include "core/error.hpp"

#include <algorithm>
#include <ostream>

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
std::string format_input_message(const char* kind, const SourceLocation& where,
                                 const std::string& key, const std::string& message) {
  std::string s = where.to_string() + ": " + kind + ": ";
  if (!key.empty()) s += key + ": ";
  // Always one line, and never megabytes: the places that echo a value cut it to a readable
  // length, and this catches what they miss.
  return printable(s + message, 4000);
}
std::string format_input_error(const SourceLocation& where, const std::string& key,
                               const std::string& message) {
  return format_input_message("error", where, key, message);
}

ScopedWarnings* current_warnings = nullptr;
}  // namespace

void warn(const SourceLocation& where, const std::string& key, const std::string& message) {
  if (current_warnings) current_warnings->add(format_input_message("warning", where, key, message));
}

ScopedWarnings::ScopedWarnings() {
  current_warnings = this;
}

ScopedWarnings::~ScopedWarnings() {
  if (current_warnings == this) current_warnings = nullptr;
}

void ScopedWarnings::add(const std::string& line) {
  // A config is checked more than once on its way to a run (resolved, then built).
  if (std::find(lines_.begin(), lines_.end(), line) != lines_.end()) return;
  lines_.push_back(line);
  if (echo_) *echo_ << line << std::endl;
}

void ScopedWarnings::echo(std::ostream& out) {
  echo_ = &out;
  for (const std::string& line : lines_) out << line << std::endl;
}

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
