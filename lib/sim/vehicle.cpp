#include "sim/vehicle.hpp"

#include "core/text.hpp"

namespace marl::sim {

BodyState VehicleParams::start_state(const Vec3& position) const {
  BodyState s;
  s.position = position;
  return s;
}

VehicleModel default_vehicle(std::string_view kind) {
  const auto* k = VehicleKindRegistry::global().find(kind);
  if (!k) {
    throw std::invalid_argument("unknown vehicle kind '" + std::string(kind) + "'; expected " +
                                join_alternatives(VehicleKindRegistry::global().names()));
  }
  return VehicleModel(k->build(k->schema.defaults(k->name)));
}

VehicleSet default_vehicles() {
  VehicleSet set;
  for (const auto& k : VehicleKindRegistry::global().entries())
    set.emplace(k.name, VehicleModel(k.build(k.schema.defaults(k.name))));
  return set;
}

}  // namespace marl::sim
