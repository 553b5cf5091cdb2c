#pragma once

#include <cmath>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace marl {

/// Where a piece of user input came from. line == 0 means the position inside `file` is unknown
/// (a file that could not be opened, a command-line argument).
struct SourceLocation {
  std::string file;  ///< a path, or a description such as "command line override ..."
  int line = 0;      ///< 1-based; 0 is unknown
  int column = 0;    ///< 1-based; 0 is unknown

  /// "file:line:col", or the file alone when the position is unknown.
  std::string to_string() const;
};

/// Bad user input (config, map, command line, model file). main() prints what() as the one
/// message and exits with code 2; nothing else in the program decides how input errors look.
class InputError : public std::runtime_error {
 public:
  /// `key` is the dotted key path the error is about ("algorithm.gamma"); it may be empty.
  InputError(SourceLocation where, std::string key, const std::string& message);

  /// Where the bad input is.
  const SourceLocation& where() const { return where_; }
  /// The dotted key path (may be empty).
  const std::string& key() const { return key_; }
  /// What is wrong, without the location.
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string key_;
  std::string message_;
};

/// Input that is accepted but is probably not what was meant (a schedule longer than the run,
/// evaluations that outweigh the training): one line, "file:line:col: warning: key: message".
/// Where warnings go is the program's choice: marl-run's runs print them on stderr and list them
/// in summary.json (ScopedWarnings); with no sink installed (eval, view, the tests' direct
/// builds) they are dropped, so a saved run's evaluation does not repeat its run's warnings.
void warn(const SourceLocation& where, const std::string& key, const std::string& message);

/// Collects the warnings of a run while it lives (each distinct line once, in order); one at a
/// time in a process. They are held back until echo() (a config that fails its checks says one
/// line, its error), then written to its stream as they come.
class ScopedWarnings {
 public:
  /// Installs this collector: marl::warn adds to it until it is destroyed.
  ScopedWarnings();
  ~ScopedWarnings();
  ScopedWarnings(const ScopedWarnings&) = delete;
  ScopedWarnings& operator=(const ScopedWarnings&) = delete;
  /// The distinct warning lines so far, in the order they came.
  const std::vector<std::string>& lines() const { return lines_; }
  /// One formatted warning line; a repeat of an earlier line is dropped.
  void add(const std::string& line);
  /// Writes the warnings so far to `out`, and every later one as it comes.
  void echo(std::ostream& out);

 private:
  std::ostream* echo_ = nullptr;
  std::vector<std::string> lines_;
};

/// A learner met a non-finite loss, value, parameter or priority. The runner stops the run there,
/// keeps its curve and writes summary.json with status "diverged", the step and the quantity;
/// marl-run exits 1.
class Divergence : public std::runtime_error {
 public:
  /// `step` counts in the learner's own `unit` ("step", "iteration", "trajectory"); `quantity`
  /// names what went non-finite ("the TD loss", "a parameter of the Q-network").
  Divergence(std::string unit, long long step, std::string quantity, double value);

  /// The learner's unit of progress.
  const std::string& unit() const { return unit_; }
  /// When it happened, in that unit.
  long long step() const { return step_; }
  /// What went non-finite.
  const std::string& quantity() const { return quantity_; }
  /// The offending value (NaN or an infinity).
  double value() const { return value_; }

 private:
  std::string unit_;
  long long step_;
  std::string quantity_;
  double value_;
};

/// Throws Divergence(unit, step, quantity, value) unless `value` is finite.
inline void require_finite(double value, const char* unit, long long step, const char* quantity) {
  if (!std::isfinite(value)) throw Divergence(unit, step, quantity, value);
}

}  // namespace marl
