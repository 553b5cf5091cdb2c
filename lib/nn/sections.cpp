// The `network:` and `optimizer:` config sections, for the algorithms that use a network.
#include <ostream>

#include "core/sections.hpp"
#include "nn/optimizer.hpp"
#include "nn/topology.hpp"

namespace marl::nn {

namespace {

void emit_value(YAML::Emitter& out, const Value& value) {
  if (const bool* b = std::get_if<bool>(&value)) {
    out << (*b ? "true" : "false");
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    out << *i;
  } else {
    out << value_to_string(value);
  }
}

void emit_network(YAML::Emitter& out, const std::any& value) {
  const auto& spec = std::any_cast<const NetworkSpec&>(value);
  out << YAML::BeginMap << YAML::Key << "layers" << YAML::Value << YAML::BeginSeq;
  for (const auto& layer : spec.layers) {
    out << YAML::Flow << YAML::BeginMap;
    // The type key first, as it is written by hand.
    out << YAML::Key << layer.kind << YAML::Value;
    emit_value(out, layer.options.find(layer.kind)->value);
    for (const auto& e : layer.options.entries()) {
      if (e.name == layer.kind) continue;
      out << YAML::Key << e.name << YAML::Value;
      emit_value(out, e.value);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "init" << YAML::Value << init_scheme_name(spec.init);
  out << YAML::Key << "output_activation" << YAML::Value << activation_name(spec.output_activation);
  out << YAML::EndMap;
}

struct OptimizerSection {
  OptimizerDef def;
  Params params;
};

void emit_optimizer(YAML::Emitter& out, const std::any& value) {
  const auto& section = std::any_cast<const OptimizerSection&>(value);
  out << YAML::BeginMap;
  for (const auto& e : section.params.entries()) {
    out << YAML::Key << e.name << YAML::Value;
    emit_value(out, e.value);
  }
  out << YAML::EndMap;
}

void describe_optimizer(std::ostream& out) {
  out << "optimizer (for algorithms that train a network):\n";
  print_schema(out, optimizer_schema(), "    ");
}

[[maybe_unused]] const bool registered_network = SectionRegistry::global().add(
    {"network", "network topology",
     [](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) -> std::any {
       return parse_network_spec(doc, node, path);
     },
     &emit_network, &print_network_reference});

[[maybe_unused]] const bool registered_optimizer = SectionRegistry::global().add(
    {"optimizer", "gradient-descent settings",
     [](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) -> std::any {
       Params params = doc.validate_section(node, path, optimizer_schema());
       return OptimizerSection{optimizer_def_from(params), params};
     },
     &emit_optimizer, &describe_optimizer});

}  // namespace

const OptimizerDef& optimizer_section(const SectionValues& sections) {
  return sections.get<OptimizerSection>("optimizer").def;
}

}  // namespace marl::nn
