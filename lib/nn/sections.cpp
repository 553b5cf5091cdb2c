// The `network:` and `optimizer:` config sections, for the algorithms that use a network.
#include <ostream>

#include "core/sections.hpp"
#include "nn/optimizer.hpp"
#include "nn/topology.hpp"

namespace marl::nn {

namespace {

void emit_network(YAML::Emitter& out, const std::any& value) {
  const auto& spec = std::any_cast<const NetworkDef&>(value);
  out << YAML::BeginMap << YAML::Key << "layers" << YAML::Value << YAML::BeginSeq;
  for (const auto& layer : spec.layers) {
    out << YAML::Flow << YAML::BeginMap;
    // The type key first, as it is written by hand.
    const FieldValues values = LayerRegistry::global().find(layer.kind)->resolve(layer.options);
    for (const auto& entry : values) {
      if (entry.first == layer.kind) emit_field_values(out, {entry});
    }
    for (const auto& entry : values) {
      if (entry.first != layer.kind) emit_field_values(out, {entry});
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  emit_field_values(out, network_fields().write(spec));
  out << YAML::EndMap;
}

[[maybe_unused]] const bool registered_network = SectionRegistry::global().add(
    {"network", "network topology",
     [](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) -> std::any {
       return parse_network_def(doc, node, path);
     },
     &emit_network, &print_network_reference,
     [](const std::any& a, const std::any& b) {
       return std::any_cast<const NetworkDef&>(a).to_text() ==
              std::any_cast<const NetworkDef&>(b).to_text();
     },
     &network_fields().schema()});

[[maybe_unused]] const bool registered_optimizer = SectionRegistry::global().add(
    table_section("optimizer", "gradient-descent settings",
                  "optimizer (for algorithms that train a network)", optimizer_fields()));

}  // namespace

const OptimizerDef& optimizer_section(const SectionValues& sections) {
  return sections.get<OptimizerDef>("optimizer");
}

}  // namespace marl::nn
