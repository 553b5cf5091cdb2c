#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/tabular_model.hpp"

namespace marl::rl {

/// State features phi(s) for linear value functions, computed from the state's coordinates
/// (TabularModel::state_coordinates: row and column, or one pair per agent).
struct FeatureDef {
  enum class Kind {
    State,      ///< one-hot over the whole state: the tabular representation in linear form
    Variables,  ///< one-hot per state variable (no interactions between variables)
    Tiles,      ///< tile coding over all variables jointly, several offset tilings
    Rbf,        ///< Gaussian radial basis functions on a grid over all variables
  };
  Kind kind = Kind::Variables;
  int tilings = 4;           ///< Tiles: number of offset tilings
  double tile_width = 2.0;   ///< Tiles: tile size in cells
  int rbf_per_variable = 5;  ///< Rbf: centres along each variable
  bool bias = true;          ///< a constant feature (not for State)
};

/// How many features a FeatureDef makes on a model, and how many of them a state has at most.
struct FeatureCount {
  double features = 0;
  double per_state = 0;
  /// The bytes of the precomputed features of `states` states and a weight per (action,
  /// feature) for `actions` actions.
  double bytes(double states, double actions) const;
};

/// Sparse features of every state, precomputed.
class StateFeatures {
 public:
  /// The features' count, from the state variables' ranges, without building them;
  /// std::invalid_argument where there would be too many to index (50 million tile features,
  /// 100,000 RBF centres).
  static FeatureCount count(const TabularModel& model, const FeatureDef& def);

  StateFeatures(const TabularModel& model, FeatureDef def);

  int size() const { return size_; }
  const std::vector<std::pair<int, double>>& of(int state) const {
    return rows_[static_cast<std::size_t>(state)];
  }

 private:
  int size_ = 0;
  std::vector<std::vector<std::pair<int, double>>> rows_;
};

}  // namespace marl::rl
