#include "nn/topology.hpp"

#include <ostream>

#include "core/text.hpp"

namespace marl::nn {

namespace {
const ChoiceNames<InitScheme>& init_choices() {
  static const ChoiceNames<InitScheme> choices = {{"xavier_uniform", InitScheme::XavierUniform},
                                                  {"xavier_normal", InitScheme::XavierNormal},
                                                  {"he_uniform", InitScheme::HeUniform},
                                                  {"he_normal", InitScheme::HeNormal}};
  return choices;
}
}  // namespace

std::string init_scheme_name(InitScheme scheme) {
  for (const auto& [name, value] : init_choices()) {
    if (value == scheme) return name;
  }
  throw std::logic_error("an initialisation scheme without a name");
}

bool NetworkDef::recurrent() const {
  for (const auto& e : layers) {
    if (e.builder->recurrent()) return true;
  }
  return false;
}

NetworkDef NetworkDef::without_recurrent() const {
  NetworkDef out = *this;
  std::erase_if(out.layers, [](const LayerEntry& e) { return e.builder->recurrent(); });
  return out;
}

void NetworkDef::refuse_recurrent(const std::string& learner) const {
  if (recurrent()) {
    throw InputError(where, "network.layers",
                     learner +
                         " trains on single steps, so a gru would remember nothing; drqn, iql, "
                         "vdn, qmix and policy_gradient train one on sequences");
  }
}

const Fields<NetworkDef>& network_fields() {
  static const Fields<NetworkDef> fields = [] {
    Fields<NetworkDef> f;
    f.choice("init", &NetworkDef::init, init_choices(),
             "weight initialisation (biases start at 0), drawn from the 'init' random stream");
    f.choice("output_activation", &NetworkDef::output_activation, activation_choices(),
             "activation of the output layer the problem adds");
    return f;
  }();
  return fields;
}

std::string NetworkDef::to_text() const {
  std::string text;
  for (const auto& layer : layers) {
    text += layer.kind;
    for (const auto& e : layer.options.entries()) {
      text += " " + e.name + "=" + value_to_string(e.value);
    }
    text += "\n";
  }
  text += "output activation=" + activation_name(output_activation) + "\n";
  text += "init " + init_scheme_name(init) + "\n";
  return text;
}

NetworkDef parse_network_def(const ConfigDocument& doc, const YAML::Node& node,
                             const std::string& path) {
  static const std::vector<std::string> reserved = {"layers"};
  const Params params = doc.validate_section(node, path, network_fields().schema(), reserved);
  NetworkDef spec = network_fields().read(params);
  spec.where = params.section_where();

  const auto& registry = LayerRegistry::global();
  YAML::Node layers;
  for (const auto& [key, value] : doc.mapping_entries(node, path)) {
    if (key == "layers") layers = value;
  }
  const std::string layers_path = path + ".layers";
  if (!layers.IsDefined() || layers.IsNull()) return spec;  // a linear model
  if (!layers.IsSequence()) {
    throw InputError(doc.location(layers, layers_path), layers_path,
                     "expected a list of layers, such as [{dense: 64, activation: relu}]");
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const YAML::Node item = layers[i];
    const std::string item_path = layers_path + "[" + std::to_string(i) + "]";
    std::string kind;
    if (item.IsScalar()) {
      kind = item.Scalar();
    } else if (item.IsMap()) {
      for (const auto& [key, value] : doc.mapping_entries(item, item_path)) {
        if (!registry.find(key)) continue;
        if (!kind.empty()) {
          throw InputError(doc.location(item, item_path), item_path,
                           "one layer per entry, found both '" + kind + "' and '" + key + "'");
        }
        kind = key;
      }
      if (kind.empty()) {
        const auto entries = doc.mapping_entries(item, item_path);
        const std::string first = entries.empty() ? std::string() : entries.front().first;
        std::string message = "no layer type in this entry";
        const std::string guess = closest_match(first, registry.names());
        message += guess.empty()
                       ? "; layer types are " + join_alternatives(registry.names())
                       : "; did you mean '" + guess + "' instead of '" + printable(first) + "'?";
        throw InputError(doc.location(item, item_path), item_path, message);
      }
    } else {
      throw InputError(doc.location(item, item_path), item_path,
                       "expected a layer such as {dense: 64, activation: relu}");
    }
    const auto* entry = registry.find(kind);
    if (!entry) {
      std::string message = "unknown layer type '" + printable(kind) + "'";
      const std::string guess = closest_match(kind, registry.names());
      message += guess.empty() ? "; layer types are " + join_alternatives(registry.names())
                               : "; did you mean '" + guess + "'?";
      throw InputError(doc.location(item, item_path), item_path, message);
    }
    Params options;
    if (item.IsScalar()) {
      // A bare name stands for the layer with its type key at the default ("flatten").
      options = Params(item_path, doc.location(item, item_path));
      for (const auto& spec_entry : entry->schema.params()) {
        if (!spec_entry.default_value) {
          throw InputError(doc.location(item, item_path), item_path,
                           "a '" + kind + "' layer needs options; write {" + kind + ": ...}");
        }
        options.set(spec_entry.name, *spec_entry.default_value, options.section_where());
      }
    } else {
      options = doc.validate_section(item, item_path, entry->schema);
    }
    spec.layers.push_back(
        {kind, options, std::shared_ptr<const LayerBuilder>(entry->build(options))});
  }
  return spec;
}

NetworkDef parse_network_def(std::string_view yaml) {
  const ConfigDocument doc =
      ConfigDocument::from_string(std::string("network: ") + std::string(yaml), "<network>", ".");
  return parse_network_def(doc, doc.root()["network"], "network");
}

void print_network_reference(std::ostream& out) {
  out << "network (for algorithms that use one; the output layer is added to fit the problem):\n";
  out << "    layers    a list of entries such as {dense: 64, activation: relu}\n";
  print_schema(out, network_fields().schema(), "    ");
  out << "  layer types (one type key per entry):\n";
  for (const auto& e : LayerRegistry::global().entries()) {
    out << "    " << e.name << ": " << e.summary << "\n";
    print_schema(out, e.schema, "      ");
  }
}

}  // namespace marl::nn
