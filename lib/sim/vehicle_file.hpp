#pragma once

#include <filesystem>

#include "sim/vehicle.hpp"

namespace marl::sim {

/// The vehicle models read from a YAML file (configs/vehicles.yaml) with one section per
/// registered kind (`multirotor:`, `helicopter:`, `fixed_wing:`); a missing section or key keeps
/// the built-in value (default_vehicle). Unknown sections or keys, wrong types, out-of-range
/// values and models that cannot fly (a fixed-wing whose min_speed is not above its stall speed)
/// are InputErrors naming the file, line and key.
VehicleSet load_vehicle_file(const std::filesystem::path& path);

}  // namespace marl::sim
