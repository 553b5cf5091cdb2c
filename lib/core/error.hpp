#pragma once

#include <stdexcept>
#include <string>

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

}  // namespace marl
