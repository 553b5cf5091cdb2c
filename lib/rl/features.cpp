#include "rl/features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace marl::rl {

StateFeatures::StateFeatures(const TabularModel& model, FeatureDef def) {
  const int S = model.num_states();
  rows_.resize(static_cast<std::size_t>(S));
  if (def.kind == FeatureDef::Kind::State) {
    size_ = S;
    for (int s = 0; s < S; ++s) rows_[static_cast<std::size_t>(s)] = {{s, 1.0}};
    return;
  }
  std::vector<std::vector<std::int64_t>> coordinates(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s) coordinates[static_cast<std::size_t>(s)] = model.state_coordinates(s);
  const std::size_t d = coordinates.empty() ? 0 : coordinates[0].size();
  std::vector<std::int64_t> lo(d, INT64_MAX), hi(d, INT64_MIN);
  for (const auto& c : coordinates) {
    for (std::size_t k = 0; k < d; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  int next = 0;
  const int bias_index = def.bias ? next++ : -1;
  switch (def.kind) {
    case FeatureDef::Kind::State:
      break;
    case FeatureDef::Kind::Variables: {
      std::vector<int> offset(d);
      for (std::size_t k = 0; k < d; ++k) {
        offset[k] = next;
        next += static_cast<int>(hi[k] - lo[k] + 1);
      }
      for (int s = 0; s < S; ++s) {
        auto& row = rows_[static_cast<std::size_t>(s)];
        const auto& c = coordinates[static_cast<std::size_t>(s)];
        for (std::size_t k = 0; k < d; ++k) {
          row.emplace_back(offset[k] + static_cast<int>(c[k] - lo[k]), 1.0);
        }
      }
      break;
    }
    case FeatureDef::Kind::Tiles: {
      // Tiling t is shifted by t * width / tilings; a state activates one tile per tiling.
      std::vector<int> tiles_per_variable(d);
      long long per_tiling = 1;
      for (std::size_t k = 0; k < d; ++k) {
        tiles_per_variable[k] =
            static_cast<int>(std::floor(static_cast<double>(hi[k] - lo[k]) / def.tile_width)) + 2;
        per_tiling *= tiles_per_variable[k];
      }
      if (per_tiling * def.tilings > 50'000'000) {
        throw std::invalid_argument("tile coding would need more than 50 million features");
      }
      for (int s = 0; s < S; ++s) {
        auto& row = rows_[static_cast<std::size_t>(s)];
        const auto& c = coordinates[static_cast<std::size_t>(s)];
        for (int t = 0; t < def.tilings; ++t) {
          const double shift = def.tile_width * t / def.tilings;
          long long index = 0;
          for (std::size_t k = 0; k < d; ++k) {
            const auto tile = static_cast<long long>(
                std::floor((static_cast<double>(c[k] - lo[k]) + shift) / def.tile_width));
            index = index * tiles_per_variable[k] + tile;
          }
          row.emplace_back(next + static_cast<int>(t * per_tiling + index), 1.0);
        }
      }
      next += static_cast<int>(per_tiling * def.tilings);
      break;
    }
    case FeatureDef::Kind::Rbf: {
      const int m = std::max(def.rbf_per_variable, 1);
      long long centres = 1;
      for (std::size_t k = 0; k < d; ++k) centres *= m;
      if (centres > 100'000) throw std::invalid_argument("more than 100000 RBF centres");
      std::vector<int> digit(d);
      for (int s = 0; s < S; ++s) {
        auto& row = rows_[static_cast<std::size_t>(s)];
        const auto& c = coordinates[static_cast<std::size_t>(s)];
        for (long long j = 0; j < centres; ++j) {
          long long rest = j;
          double exponent = 0;
          for (std::size_t k = 0; k < d; ++k) {
            const int i = static_cast<int>(rest % m);
            rest /= m;
            const double range = static_cast<double>(hi[k] - lo[k]);
            const double centre = static_cast<double>(lo[k]) + (m > 1 ? range * i / (m - 1) : 0);
            const double width = m > 1 && range > 0 ? range / (m - 1) : 1.0;
            const double z = (static_cast<double>(c[k]) - centre) / width;
            exponent += z * z;
          }
          const double value = std::exp(-0.5 * exponent);
          if (value > 1e-6) row.emplace_back(next + static_cast<int>(j), value);
        }
      }
      next += static_cast<int>(centres);
      break;
    }
  }
  if (bias_index >= 0) {
    for (auto& row : rows_) row.emplace_back(bias_index, 1.0);
  }
  size_ = next;
}

}  // namespace marl::rl
