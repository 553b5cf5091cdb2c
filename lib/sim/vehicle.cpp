#include "sim/vehicle.hpp"

namespace marl::sim {

std::string vehicle_type_name(VehicleType type) {
  switch (type) {
    case VehicleType::MultiRotor:
      return "multirotor";
    case VehicleType::Helicopter:
      return "helicopter";
    case VehicleType::FixedWing:
      return "fixed_wing";
  }
  return "?";
}

double VehicleModel::mass() const {
  switch (type) {
    case VehicleType::MultiRotor:
      return multirotor.mass;
    case VehicleType::Helicopter:
      return helicopter.mass;
    case VehicleType::FixedWing:
      return fixed_wing.mass;
  }
  return 0;
}

Vec3 VehicleModel::inertia() const {
  switch (type) {
    case VehicleType::MultiRotor:
      return multirotor.inertia;
    case VehicleType::Helicopter:
      return helicopter.inertia;
    case VehicleType::FixedWing:
      return fixed_wing.inertia;
  }
  return Vec3::Ones();
}

VehicleModel default_vehicle(VehicleType type) {
  VehicleModel v;
  v.type = type;
  switch (type) {
    case VehicleType::MultiRotor:
      v.energy_capacity = 5.0 * 14.8 * 3600;  // 5 Ah, 4S lithium-polymer: 266 kJ
      v.refuel_power = 2000;
      break;
    case VehicleType::Helicopter:
      v.energy_capacity = 10.0 * 22.2 * 3600;  // 10 Ah, 6S: 799 kJ
      v.refuel_power = 4000;
      break;
    case VehicleType::FixedWing:
      v.energy_capacity = 4.0 * 0.25 * 43e6;  // 4 kg of fuel at 43 MJ/kg, 25% engine efficiency
      v.refuel_power = 40000;
      break;
  }
  return v;
}

}  // namespace marl::sim
