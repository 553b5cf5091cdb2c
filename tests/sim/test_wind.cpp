// The wind model against its definition: a first-order Gauss-Markov gust has mean 0, variance
// sigma^2 and autocorrelation exp(-lag / tau); the mean wind and the gusts act through the
// vehicles' aerodynamic forces.
#include "sim/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/fixed_wing.hpp"
#include "sim/multirotor.hpp"
#include "sim/uav_team.hpp"
#include "sim/world.hpp"

namespace marl::sim {
namespace {

TEST(Wind, TheMeanWindBlowsFromItsDirection) {
  WindDef d;
  d.speed = 5;
  d.direction = 0;  // from the north
  EXPECT_LT((d.mean() - Vec3(0, -5, 0)).norm(), 1e-12);
  d.direction = 270;  // from the west: towards the east
  EXPECT_LT((d.mean() - Vec3(5, 0, 0)).norm(), 1e-12);
}

// Over 2 x 10^6 steps of 10 ms (11 hours of gusts, 20,000 correlation times) per axis, the
// sample mean, variance and the autocorrelation at one tau lie within 4 standard errors of the
// process's values; the standard errors are those of an AR(1) series with phi = exp(-dt / tau)
// (effective sample size N (1 - phi) / (1 + phi); Bartlett's formula for the autocorrelation).
TEST(Wind, GustsHaveTheirMeanVarianceAndCorrelationTime) {
  WindDef d;
  d.gust_intensity = 3;
  d.gust_vertical_intensity = 1;
  d.gust_time_constant = 2;
  const double dt = 0.01;
  const int n = 2'000'000, lag = 200;  // lag = tau / dt
  Gusts gusts(d, 1);
  Rng rng(11);
  gusts.reset(rng);
  std::vector<double> x(static_cast<std::size_t>(n)), z(x.size());
  for (int k = 0; k < n; ++k) {
    x[static_cast<std::size_t>(k)] = gusts.gust(0).x();
    z[static_cast<std::size_t>(k)] = gusts.gust(0).z();
    gusts.step(dt, rng);
  }
  const double phi = std::exp(-dt / d.gust_time_constant);
  for (const auto& [series, sigma] : {std::pair{&x, 3.0}, std::pair{&z, 1.0}}) {
    double mean = 0;
    for (double v : *series) mean += v;
    mean /= n;
    double var = 0, cov = 0;
    for (int k = 0; k < n; ++k) {
      const double a = (*series)[static_cast<std::size_t>(k)] - mean;
      var += a * a;
      if (k + lag < n) cov += a * ((*series)[static_cast<std::size_t>(k + lag)] - mean);
    }
    var /= n;
    const double rho = cov / n / var;
    const double n_eff = n * (1 - phi) / (1 + phi);
    EXPECT_NEAR(mean, 0, 4 * sigma / std::sqrt(n_eff));
    const double var_se = sigma * sigma * std::sqrt(2.0 / n * (1 + phi * phi) / (1 - phi * phi));
    EXPECT_NEAR(var, sigma * sigma, 4 * var_se);
    const double p2k = std::pow(phi, 2 * lag);
    const double rho_se =
        std::sqrt(((1 + phi * phi) * (1 - p2k) / (1 - phi * phi) - 2 * lag * p2k) / n);
    EXPECT_NEAR(rho, std::exp(-1.0), 4 * rho_se) << "correlation at one time constant";
  }
}

TEST(Wind, StillAirDrawsNothing) {
  Gusts gusts(WindDef{}, 3);
  Rng rng(1), untouched(1);
  gusts.reset(rng);
  for (int k = 0; k < 10; ++k) gusts.step(0.01, rng);
  EXPECT_TRUE(rng == untouched);
  EXPECT_EQ(gusts.wind(2), Vec3::Zero());
}

// A fixed-wing holding its cruise airspeed flies faster over the ground with a tailwind: ground
// speed = airspeed + wind, the wind acting only through the aerodynamic forces.
TEST(Wind, ATailwindAddsToTheFixedWingsGroundSpeed) {
  auto team = std::make_shared<TeamModel>();
  team->vehicles.push_back(default_vehicle("fixed_wing"));
  const auto& p = params_of<FixedWingParams>(team->vehicles[0]);
  World w(team);
  const BodyState start = level_cruise(p, Vec3(0, 0, 100), 0.0);
  const Vec3 wind(5, 0, 0);
  BodyState in_air = start;
  in_air.velocity += wind;  // start at the cruise airspeed
  w.reset({&in_air, 1});
  const Goal far{Vec3(1e6, 0, 100), 0};
  for (int k = 0; k < 6000; ++k) w.step({&far, 1}, {&wind, 1});
  const AirData air = air_data(w.body(0), wind);
  EXPECT_NEAR(air.airspeed, p.cruise_speed, 0.5);
  EXPECT_NEAR(w.body(0).velocity.x(), p.cruise_speed + 5, 0.6);
  EXPECT_NEAR(w.body(0).position.z(), 100, 2);
}

// A hovering multi-rotor in a steady wind holds its position by tilting into the wind until its
// thrust's horizontal part cancels the drag of the air: tan(tilt) = drag * wind / (m g).
TEST(Wind, AMultiRotorTiltsIntoTheWindAndHoldsItsPosition) {
  auto team = std::make_shared<TeamModel>();
  team->vehicles.push_back(default_vehicle("multirotor"));
  const auto& p = params_of<MultiRotorParams>(team->vehicles[0]);
  World w(team);
  BodyState start;
  start.position = Vec3(0, 0, 40);
  w.reset({&start, 1});
  const Vec3 wind(0, 6, 0);  // from the south
  const Goal hold{Vec3(0, 0, 40), 0};
  for (int k = 0; k < 3000; ++k) w.step({&hold, 1}, {&wind, 1});
  const Vec3 up = w.body(0).rotation.col(2);
  const double tilt_south = std::atan2(-up.y(), up.z());
  EXPECT_NEAR(tilt_south, std::atan(p.linear_drag * 6 / (p.mass * kGravity)), 0.01);
  EXPECT_LT((w.body(0).position - start.position).norm(), 1.0);
  // Still air, the same vehicle: level.
  World still(team);
  still.reset({&start, 1});
  for (int k = 0; k < 3000; ++k) still.step({&hold, 1});
  EXPECT_NEAR(still.body(0).rotation(2, 2), 1.0, 1e-6);
}

// The mission with gusts: one seed gives the same episode twice, another seed another, and the
// Rng is the only source (the wind the vehicles met is what the environment reports).
TEST(Wind, GustyEpisodesAreReproducibleFromTheSeed) {
  UavTeamDef d;
  d.team = {"multirotor", "fixed_wing"};
  d.wind.speed = 4;
  d.wind.direction = 45;
  d.wind.gust_intensity = 1.5;
  d.wind.gust_vertical_intensity = 0.5;
  d.max_decisions = 5;
  const auto model = std::make_shared<const UavTeamModel>(d);
  const auto run = [&](std::uint64_t seed) {
    UavTeam env(model);
    Rng rng(seed);
    env.reset(rng);
    std::vector<int> a(2);
    std::vector<double> r(2);
    std::vector<double> trace;
    StepStatus s;
    do {
      env.heuristic_action(a);
      s = env.step(a, r, rng);
      for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 3; ++k) trace.push_back(env.world().body(i).position[k]);
        for (int k = 0; k < 3; ++k) trace.push_back(env.wind(i)[k]);
      }
    } while (!s.terminated && !s.truncated);
    return trace;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

}  // namespace
}  // namespace marl::sim
