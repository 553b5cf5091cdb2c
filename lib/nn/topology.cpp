#include "nn/topology.hpp"

#include <ostream>

#include "core/text.hpp"

namespace marl::nn {

namespace {
const std::vector<std::string>& init_names() {
  static const std::vector<std::string> names = {"xavier_uniform", "xavier_normal", "he_uniform",
                                                 "he_normal"};
  return names;
}
}  // namespace

std::string init_scheme_name(InitScheme scheme) {
  return init_names()[static_cast<std::size_t>(scheme)];
}

const Schema& network_schema() {
  static const Schema schema = [] {
    Schema s;
    s.choice("init", "xavier_uniform", init_names(),
             "weight initialisation (biases start at 0), drawn from the 'init' random stream");
    s.choice("output_activation", "linear", activation_names(),
             "activation of the output layer the problem adds");
    return s;
  }();
  return schema;
}

std::string NetworkSpec::to_text() const {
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

NetworkSpec parse_network_spec(const ConfigDocument& doc, const YAML::Node& node,
                               const std::string& path) {
  static const std::vector<std::string> reserved = {"layers"};
  const Params params = doc.validate_section(node, path, network_schema(), reserved);
  NetworkSpec spec;
  spec.where = params.section_where();
  const std::string init = params.string("init");
  for (std::size_t i = 0; i < init_names().size(); ++i) {
    if (init_names()[i] == init) spec.init = static_cast<InitScheme>(i);
  }
  spec.output_activation = activation_from_name(params.string("output_activation"));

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
        message += guess.empty() ? "; layer types are " + join_alternatives(registry.names())
                                 : "; did you mean '" + guess + "' instead of '" + first + "'?";
        throw InputError(doc.location(item, item_path), item_path, message);
      }
    } else {
      throw InputError(doc.location(item, item_path), item_path,
                       "expected a layer such as {dense: 64, activation: relu}");
    }
    const auto* entry = registry.find(kind);
    if (!entry) {
      std::string message = "unknown layer type '" + kind + "'";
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
    if (kind == "flatten" && !options.boolean("flatten")) {
      options.fail("flatten", "'flatten: false' does nothing; remove the entry");
    }
    spec.layers.push_back(
        {kind, options, std::shared_ptr<const LayerBuilder>(entry->build(options))});
  }
  return spec;
}

NetworkSpec parse_network_spec(std::string_view yaml) {
  const ConfigDocument doc =
      ConfigDocument::from_string(std::string("network: ") + std::string(yaml), "<network>", ".");
  return parse_network_spec(doc, doc.root()["network"], "network");
}

void print_network_reference(std::ostream& out) {
  out << "network (for algorithms that use one; the output layer is added to fit the problem):\n";
  out << "    layers    a list of entries such as {dense: 64, activation: relu}\n";
  print_schema(out, network_schema(), "    ");
  out << "  layer types (one type key per entry):\n";
  for (const auto& e : LayerRegistry::global().entries()) {
    out << "    " << e.name << ": " << e.summary << "\n";
    print_schema(out, e.schema, "      ");
  }
}

}  // namespace marl::nn
