#include "sim/wind.hpp"

#include <cmath>
#include <numbers>

namespace marl::sim {

Vec3 WindDef::mean() const {
  const double from = direction * std::numbers::pi / 180;
  return -speed * Vec3(std::sin(from), std::cos(from), 0);
}

Gusts::Gusts(const WindDef& def, int vehicles)
    : def_(def),
      mean_(def.mean()),
      sigma_(def.gust_intensity, def.gust_intensity, def.gust_vertical_intensity),
      gust_(static_cast<std::size_t>(vehicles), Vec3::Zero()) {}

void Gusts::reset(Rng& rng) {
  for (Vec3& g : gust_) {
    g.setZero();
    if (!def_.has_gusts()) continue;
    for (int k = 0; k < 3; ++k) g[k] = sigma_[k] * rng.normal();
  }
}

void Gusts::step(double dt, Rng& rng) {
  if (!def_.has_gusts()) return;
  const double a = std::exp(-dt / def_.gust_time_constant);
  const double spread = std::sqrt(1 - a * a);
  for (Vec3& g : gust_) {
    for (int k = 0; k < 3; ++k) g[k] = a * g[k] + sigma_[k] * spread * rng.normal();
  }
}

}  // namespace marl::sim
