#include "rl/features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace marl::rl {

namespace {

// Each state variable's smallest and largest value over the model's states.
struct Ranges {
  std::vector<std::int64_t> lo, hi;
};

Ranges ranges(const TabularModel& model) {
  Ranges r;
  for (int s = 0; s < model.num_states(); ++s) {
    const std::vector<std::int64_t> c = model.state_coordinates(s);
    if (s == 0) {
      r.lo = c;
      r.hi = c;
    }
    for (std::size_t k = 0; k < c.size(); ++k) {
      r.lo[k] = std::min(r.lo[k], c[k]);
      r.hi[k] = std::max(r.hi[k], c[k]);
    }
  }
  return r;
}

// Tiles of `def` along each variable.
std::vector<int> tiles_per_variable(const Ranges& r, const FeatureDef& def) {
  std::vector<int> tiles(r.lo.size());
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    tiles[k] =
        static_cast<int>(std::floor(static_cast<double>(r.hi[k] - r.lo[k]) / def.tile_width)) + 2;
  }
  return tiles;
}

FeatureCount count_of(const Ranges& r, const FeatureDef& def, int states) {
  FeatureCount n;
  const std::size_t d = r.lo.size();
  switch (def.kind) {
    case FeatureDef::Kind::State:
      return {static_cast<double>(states), 1};
    case FeatureDef::Kind::Variables:
      for (std::size_t k = 0; k < d; ++k) n.features += static_cast<double>(r.hi[k] - r.lo[k] + 1);
      n.per_state = static_cast<double>(d);
      break;
    case FeatureDef::Kind::Tiles: {
      double per_tiling = 1;
      for (const int t : tiles_per_variable(r, def)) per_tiling *= t;
      n.features = per_tiling * def.tilings;
      if (n.features > 50'000'000) {
        throw std::invalid_argument("tile coding would need more than 50 million features");
      }
      n.per_state = def.tilings;
      break;
    }
    case FeatureDef::Kind::Rbf: {
      n.features =
          std::pow(static_cast<double>(std::max(def.rbf_per_variable, 1)), static_cast<double>(d));
      if (n.features > 100'000) throw std::invalid_argument("more than 100000 RBF centres");
      n.per_state = n.features;
      break;
    }
  }
  if (def.bias) {
    n.features += 1;
    n.per_state += 1;
  }
  return n;
}

}  // namespace

double FeatureCount::bytes(double states, double actions) const {
  using Row = std::vector<std::pair<int, double>>;
  return states * (sizeof(Row) + per_state * sizeof(Row::value_type)) +
         actions * features * sizeof(double);
}

FeatureCount StateFeatures::count(const TabularModel& model, const FeatureDef& def) {
  if (def.kind == FeatureDef::Kind::State) return count_of({}, def, model.num_states());
  return count_of(ranges(model), def, model.num_states());
}

StateFeatures::StateFeatures(const TabularModel& model, FeatureDef def) {
  const int S = model.num_states();
  rows_.resize(static_cast<std::size_t>(S));
  if (def.kind == FeatureDef::Kind::State) {
    size_ = S;
    for (int s = 0; s < S; ++s) rows_[static_cast<std::size_t>(s)] = {{s, 1.0}};
    return;
  }
  const Ranges r = ranges(model);
  // Refuses too many features before any is built; each row is reserved at its final length, so
  // that the memory is what count() estimates, without the slack of growing vectors.
  const FeatureCount n = count_of(r, def, S);
  for (auto& row : rows_) row.reserve(static_cast<std::size_t>(n.per_state));
  const std::vector<std::int64_t>&lo = r.lo, &hi = r.hi;
  const std::size_t d = lo.size();
  std::vector<std::int64_t> c;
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
        c = model.state_coordinates(s);
        for (std::size_t k = 0; k < d; ++k) {
          row.emplace_back(offset[k] + static_cast<int>(c[k] - lo[k]), 1.0);
        }
      }
      break;
    }
    case FeatureDef::Kind::Tiles: {
      // Tiling t is shifted by t * width / tilings; a state activates one tile per tiling.
      const std::vector<int> tiles = tiles_per_variable(r, def);
      long long per_tiling = 1;
      for (const int t : tiles) per_tiling *= t;
      for (int s = 0; s < S; ++s) {
        auto& row = rows_[static_cast<std::size_t>(s)];
        c = model.state_coordinates(s);
        for (int t = 0; t < def.tilings; ++t) {
          const double shift = def.tile_width * t / def.tilings;
          long long index = 0;
          for (std::size_t k = 0; k < d; ++k) {
            const auto tile = static_cast<long long>(
                std::floor((static_cast<double>(c[k] - lo[k]) + shift) / def.tile_width));
            index = index * tiles[k] + tile;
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
      std::vector<int> digit(d);
      for (int s = 0; s < S; ++s) {
        auto& row = rows_[static_cast<std::size_t>(s)];
        c = model.state_coordinates(s);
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
