#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "nn/activation.hpp"
#include "nn/layer.hpp"

namespace marl::nn {

struct LayerEntry {
  std::string kind;
  Params options;
  std::shared_ptr<const LayerBuilder> builder;
};

/// A topology T = {L_1, ..., L_m} (report eq. 4.12) as written under `network:`:
///
///   network:
///     layers: [{conv: 8, kernel: 3, activation: relu}, {maxpool: 2}, flatten,
///              {dense: 64, activation: relu}]
///     init: he_uniform
///     output_activation: linear
///
/// The output layer is not listed: a dense layer with as many units as the problem needs
/// (one per action, say) is appended when the network is built.
struct NetworkDef {
  std::vector<LayerEntry> layers;
  InitScheme init = InitScheme::XavierUniform;
  Activation output_activation = Activation::Linear;
  SourceLocation where;
  /// The most samples one forward pass takes (a learner's minibatch, s and s' together where one
  /// pass serves both): not a config key, set by the learner for the memory estimate, which
  /// holds every layer's activations and gradients for that many samples.
  int batch = 64;
  /// Whether the network is trained (gradients of its activations, optimizer moments) or only
  /// runs forward passes; like `batch`, for the memory estimate.
  bool trained = true;

  /// One line per layer with every option, the same text for the same topology.
  std::string to_text() const;
  /// Whether a layer carries a state along a sequence (a gru).
  bool recurrent() const;
  /// The same topology with its recurrent layers left out (a critic of the Markov global state
  /// beside a recurrent actor).
  NetworkDef without_recurrent() const;
  /// The same topology for a copy that only runs forward passes of up to `batch` samples (a
  /// target network, an acting replica): its memory estimate leaves out what training holds.
  NetworkDef forward_only(int batch) const {
    NetworkDef copy = *this;
    copy.batch = batch;
    copy.trained = false;
    return copy;
  }
  /// Throws InputError on network.layers where recurrent(): for the learners that train on
  /// single transitions, whose gru would see every step as a sequence of one (no memory at all).
  /// `learner` names the one refusing.
  void refuse_recurrent(const std::string& learner) const;
};

/// The keys of `network:` besides `layers` (init, output_activation).
const Fields<NetworkDef>& network_fields();
std::string init_scheme_name(InitScheme scheme);

/// Validates a `network:` mapping; errors name file, line, column and key path
/// ("network.layers[2].kernel"). Throws InputError.
NetworkDef parse_network_def(const ConfigDocument& doc, const YAML::Node& node,
                             const std::string& path);
/// The same from YAML text, for code and tests: "{layers: [{dense: 64, activation: relu}]}".
NetworkDef parse_network_def(std::string_view yaml);

/// The layer types with their options, for `marl-run --list`.
void print_network_reference(std::ostream& out);

}  // namespace marl::nn
