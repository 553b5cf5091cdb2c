#include "sim/vehicle.hpp"

#include "core/text.hpp"

namespace marl::sim {

BodyState VehicleParams::start_state(const Vec3& position) const {
  BodyState s;
  s.position = position;
  return s;
}

VehicleKindRegistry& VehicleKindRegistry::global() {
  static VehicleKindRegistry registry;
  return registry;
}

bool VehicleKindRegistry::add(VehicleKind kind) {
  if (find(kind.name)) throw std::logic_error("vehicle kind '" + kind.name + "' registered twice");
  kinds_.push_back(std::move(kind));
  std::sort(kinds_.begin(), kinds_.end(),
            [](const VehicleKind& a, const VehicleKind& b) { return a.name < b.name; });
  return true;
}

const VehicleKind* VehicleKindRegistry::find(std::string_view name) const {
  for (const auto& k : kinds_) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::vector<std::string> VehicleKindRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& k : kinds_) names.push_back(k.name);
  return names;
}

VehicleModel default_vehicle(std::string_view kind) {
  const VehicleKind* k = VehicleKindRegistry::global().find(kind);
  if (!k) {
    throw std::invalid_argument("unknown vehicle kind '" + std::string(kind) + "'; expected " +
                                join_alternatives(VehicleKindRegistry::global().names()));
  }
  return k->make_default();
}

VehicleSet default_vehicles() {
  VehicleSet set;
  for (const auto& k : VehicleKindRegistry::global().entries())
    set.emplace(k.name, k.make_default());
  return set;
}

}  // namespace marl::sim
