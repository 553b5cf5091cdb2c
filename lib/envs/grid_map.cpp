#include "envs/grid_map.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include "core/schema.hpp"

namespace marl::envs {

GridMap parse_grid_map(std::string_view text, const std::string& file_name,
                       GridMapOptions options) {
  GridMap map;
  int line_number = 0;
  int first_row_line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    pos = end + 1;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    int cols = 0;
    for (std::size_t i = 0; i < line.size();) {
      const char c = line[i];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      const std::string_view token = line.substr(i, j - i);
      const int column = static_cast<int>(i) + 1;
      // Built only for an error: a string per cell is most of the time of a large map.
      const auto where = [&] { return SourceLocation{file_name, line_number, column}; };
      const bool rewarded =
          token.size() > 2 && token[1] == '=' && (token[0] == '3' || token[0] == '4');
      if ((token.size() != 1 && !rewarded) || token[0] < '0' || token[0] > '4') {
        throw InputError(where(), "",
                         "invalid map cell '" + std::string(token) +
                             "'; expected 0 (empty), 1 (blocked), 2 (start), 3 (goal) or 4 (pit), "
                             "a goal or pit optionally with its reward as 3=1.5");
      }
      double reward = std::numeric_limits<double>::quiet_NaN();
      if (rewarded) {
        const std::string_view number = token.substr(2);
        const auto [ptr, ec] =
            std::from_chars(number.data(), number.data() + number.size(), reward);
        if (ec != std::errc() || ptr != number.data() + number.size() || !std::isfinite(reward)) {
          throw InputError(where(), "",
                           "invalid reward '" + std::string(number) + "' in map cell '" +
                               std::string(token) + "'");
        }
      }
      const auto cell = static_cast<Cell>(token[0] - '0');
      if (cell == Cell::Start) {
        if (!map.starts.empty() && !options.several_starts) {
          const CellPosition& first = map.where[static_cast<std::size_t>(map.starts[0])];
          throw InputError(where(), "",
                           "a second start cell; the first is at line " +
                               std::to_string(first.line) + ", column " +
                               std::to_string(first.column));
        }
        map.starts.push_back(static_cast<int>(map.cells.size()));
      }
      map.cells.push_back(cell);
      map.cell_reward.push_back(reward);
      map.where.push_back({line_number, column});
      ++cols;
      i = j;
    }
    if (cols == 0) continue;
    if (map.rows == 0) {
      map.cols = cols;
      first_row_line = line_number;
    } else if (cols != map.cols) {
      throw InputError({file_name, line_number, 1}, "",
                       "row has " + std::to_string(cols) + " cells, but the first row (line " +
                           std::to_string(first_row_line) + ") has " + std::to_string(map.cols));
    }
    ++map.rows;
  }
  if (map.rows == 0) throw InputError({file_name, 0, 0}, "", "the map has no cells");
  return map;
}

GridMap load_grid_map(const std::filesystem::path& path, GridMapOptions options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path.string(), 0, 0}, "",
                     "cannot read map file: " + std::generic_category().message(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_grid_map(text.str(), path.string(), options);
}

}  // namespace marl::envs

namespace marl::envs {

GridMap load_grid_map_param(const Params& params, const std::string& key, GridMapOptions options) {
  try {
    return load_grid_map(params.string(key), options);
  } catch (const InputError& e) {
    throw InputError(e.where(), params.section() + "." + key,
                     e.message() + " (map named at " + params.find(key)->where.to_string() + ")");
  }
}

}  // namespace marl::envs
