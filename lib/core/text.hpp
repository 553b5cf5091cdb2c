#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace marl {

/// Shortest text that parses back to exactly the same double ("0.1", "1e-08", "nan", "inf").
std::string format_real(double value);

/// The candidate nearest to `word` by edit distance (transpositions count as one edit), or an
/// empty string when nothing is close enough to be a plausible misspelling.
std::string closest_match(std::string_view word, std::span<const std::string> candidates);

/// "a, b or c"
std::string join_alternatives(std::span<const std::string> words);

/// `text` as it may appear inside a one-line message: newlines, tabs and other control bytes
/// written as escapes (\\n, \\t, \\x01), and anything past `max` bytes cut off, with the full
/// length noted, so a value of megabytes is not echoed whole.
std::string printable(std::string_view text, std::size_t max = 200);

/// The pieces of `text` between separators (empty pieces kept).
std::vector<std::string> split(std::string_view text, char separator);

}  // namespace marl
