#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"

namespace marl {
class Params;
}  // namespace marl

namespace marl::envs {

enum class Cell : std::uint8_t { Empty = 0, Blocked = 1, Start = 2, Goal = 3, Pit = 4 };

/// A grid map in RLPy's numeric format: whitespace-separated digits, one map row per line (row 0
/// is the first line), 0 empty, 1 blocked, 2 start, 3 goal, 4 pit. Blank lines and text after
/// '#' are ignored. A goal or pit may carry its own reward, written "3=0.5" or "4=-2" (in
/// Rendezvous the goals are the meeting points). Several goals and pits are allowed; at most one
/// start unless the domain allows several.
/// Where a cell was written in its map file (the file name is kept once, by the caller: a
/// SourceLocation per cell made a 5000x5000 map take 1.6 GB).
struct CellPosition {
  int line = 0;    ///< 1-based
  int column = 0;  ///< 1-based
};

struct GridMap {
  int rows = 0;
  int cols = 0;
  std::vector<Cell> cells;          ///< row-major
  std::vector<double> cell_reward;  ///< the "=r" reward of each cell, NaN where none was written
  std::vector<CellPosition> where;  ///< where each cell was written
  std::vector<int> starts;          ///< start cells in reading order

  Cell at(int row, int col) const { return cells[static_cast<std::size_t>(row * cols + col)]; }
  bool has_start() const { return !starts.empty(); }
};

struct GridMapOptions {
  bool several_starts = false;
};

/// Throws InputError naming the file, line and column of the first problem.
GridMap parse_grid_map(std::string_view text, const std::string& file_name,
                       GridMapOptions options = {});
GridMap load_grid_map(const std::filesystem::path& path, GridMapOptions options = {});

/// The map named by the parameter `key` of a component's section; errors in the map file name its
/// line and column, the key, and where the config names the map.
GridMap load_grid_map_param(const Params& params, const std::string& key,
                            GridMapOptions options = {});

}  // namespace marl::envs
