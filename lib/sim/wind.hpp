#pragma once

#include <vector>

#include "core/rng.hpp"
#include "sim/vehicle.hpp"

namespace marl::sim {

/// The air the team flies through: a steady mean wind plus a gust per vehicle, each axis a
/// first-order Gauss-Markov process (the Dryden model's longitudinal form: an exponential
/// autocorrelation sigma^2 exp(-|t| / tau)). Horizontal and vertical gusts have their own
/// intensity; all zero is still air.
struct WindDef {
  double speed = 0;                    ///< m/s, mean wind
  double direction = 0;                ///< deg clockwise from north the mean wind comes from
  double gust_intensity = 0;           ///< m/s, standard deviation of each horizontal gust axis
  double gust_vertical_intensity = 0;  ///< m/s, standard deviation of the vertical gust
  double gust_time_constant = 2;       ///< s, tau: the correlation time of the gusts

  bool has_gusts() const { return gust_intensity > 0 || gust_vertical_intensity > 0; }
  /// The mean wind's velocity (world frame: x east, y north, z up): a wind from the north (0 deg)
  /// blows towards the south, -y.
  Vec3 mean() const;
};

/// The gust states of a team, advanced by the exact discretisation of the Gauss-Markov process
/// (w <- a w + sigma sqrt(1 - a^2) n, a = exp(-dt / tau), n standard normal), so the variance
/// and correlation do not depend on the step. Gusts start from the stationary distribution.
/// Every draw comes from the Rng passed; still air draws nothing.
class Gusts {
 public:
  Gusts(const WindDef& def, int vehicles);

  void reset(Rng& rng);
  void step(double dt, Rng& rng);
  /// The air velocity at vehicle i (world frame): mean wind plus its gust.
  Vec3 wind(int i) const { return mean_ + gust_[static_cast<std::size_t>(i)]; }
  const Vec3& gust(int i) const { return gust_[static_cast<std::size_t>(i)]; }

 private:
  WindDef def_;
  Vec3 mean_, sigma_;
  std::vector<Vec3> gust_;
};

}  // namespace marl::sim
