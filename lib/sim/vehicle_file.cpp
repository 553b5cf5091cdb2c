#include "sim/vehicle_file.hpp"

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace marl::sim {

VehicleSet load_vehicle_file(const std::filesystem::path& path) {
  const ConfigDocument doc = ConfigDocument::from_file(path);
  const VehicleKindRegistry& kinds = VehicleKindRegistry::global();
  const auto entries = doc.mapping_entries(doc.root(), "");
  for (const auto& [key, node] : entries) {
    if (!kinds.find(key)) {
      throw InputError(
          doc.location(node, key), key,
          "unknown vehicle type; the sections are " + join_alternatives(kinds.names()));
    }
  }
  VehicleSet set;
  for (const auto& kind : kinds.entries()) {
    YAML::Node section;
    for (const auto& [key, node] : entries) {
      if (key == kind.name) section = node;
    }
    set.emplace(kind.name,
                VehicleModel(kind.build(doc.validate_section(section, kind.name, kind.schema))));
  }
  return set;
}

}  // namespace marl::sim
