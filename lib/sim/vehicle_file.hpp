#pragma once

#include <array>
#include <filesystem>

#include "sim/vehicle.hpp"

namespace marl::sim {

// The three vehicle models read from a YAML file (configs/vehicles.yaml) with sections
// `multirotor:`, `helicopter:` and `fixed_wing:`; a missing section or key keeps the built-in
// value (default_vehicle). Unknown keys, wrong types, out-of-range values and a fixed-wing whose
// min_speed is not above its stall speed are InputErrors naming the file, line and key.
// Indexed by VehicleType.
std::array<VehicleModel, 3> load_vehicle_file(const std::filesystem::path& path);

}  // namespace marl::sim
