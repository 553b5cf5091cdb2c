#include "nn/network.hpp"

#include <algorithm>
#include <limits>

#include "core/memory.hpp"

#include <stdexcept>

#include "nn/dense.hpp"

namespace marl::nn {

LayerEntry dense_entry(int units, Activation activation) {
  const auto* entry = LayerRegistry::global().find("dense");
  Params options("network.output", SourceLocation{"<output layer>", 0, 0});
  for (const auto& p : entry->schema.params()) {
    if (p.default_value) options.set(p.name, *p.default_value, options.section_where());
  }
  options.set("dense", std::int64_t{units}, options.section_where());
  options.set("activation", activation_name(activation), options.section_where());
  return {"dense", options, std::shared_ptr<const LayerBuilder>(entry->build(options))};
}

template <class T>
Network<T>::Network(const NetworkDef& spec, Shape input, int outputs)
    : spec_(spec), input_(input), outputs_(outputs) {
  if (outputs < 1) throw std::invalid_argument("a network needs at least one output");
  shapes_.push_back(input);
  std::vector<LayerEntry> entries = spec_.layers;
  entries.push_back(dense_entry(outputs, spec_.output_activation));
  // Shapes and sizes first, so a network that cannot fit is refused before it is allocated.
  const double batch = std::max(1, spec_.batch);
  double params = 0, values = input.size(), scratch = 0;
  for (const auto& e : entries) {
    const Shape in = shapes_.back();
    params += e.builder->param_count(in);
    shapes_.push_back(e.builder->output_shape(in));  // InputError if the layer cannot take `in`
    values += shapes_.back().size();
    scratch += e.builder->scratch_size(in, spec_.batch);
  }
  if (params > static_cast<double>(std::numeric_limits<int>::max())) {
    throw InputError(spec_.where, "network.layers",
                     "the network would have " + std::to_string(static_cast<long long>(params)) +
                         " parameters, more than 2^31 - 1");
  }
  // Parameters and gradients; where trained, two optimizer moments, a layer's weight gradient
  // before it is added and the saved model's bytes (parameters and moments). For the largest batch
  // a pass takes, every layer's input and output (with their gradients where trained), the input
  // included (the learner's gathered states are as large), and the layers' working buffers. Each
  // copy a learner makes (a target, an acting replica) is added to the run's plan.
  const double copies = spec_.trained ? 2 : 1, per_param = spec_.trained ? 8 : 2;
  const double bytes = sizeof(T) * (per_param * params + copies * batch * values + scratch);
  MemoryBudget::current().require(
      bytes, "the network (" + std::to_string(static_cast<long long>(params)) + " parameters)",
      spec_.where, "network.layers", "use fewer or smaller layers");
  std::size_t total = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    layers_.push_back(entries[i].builder->template make<T>(shapes_[i]));
    total += static_cast<std::size_t>(layers_.back()->num_params());
    if (layers_.back()->state_size() > 0) {
      // One state per sequence step: what a learner carries, saves and resets is one vector.
      if (recurrent_layer_ >= 0) {
        throw InputError(spec_.where, "network.layers",
                         "a network takes one recurrent layer (gru), and this one has two");
      }
      recurrent_layer_ = static_cast<int>(i);
    }
  }
  // Between two layers that both can, the activations are position-major (layer.hpp).
  bool input_position_major = false;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const bool output_position_major = i + 1 < layers_.size() &&
                                       layers_[i]->writes_position_major() &&
                                       layers_[i + 1]->reads_position_major();
    if (input_position_major || output_position_major) {
      layers_[i]->set_layouts(input_position_major, output_position_major);
    }
    input_position_major = output_position_major;
  }
  params_ = Vector<T>::Zero(static_cast<Eigen::Index>(total));
  grads_ = Vector<T>::Zero(static_cast<Eigen::Index>(total));
  bind_layers();
  activations_.resize(shapes_.size());
  deltas_.resize(shapes_.size());
  // Appends rather than operator+ chains: GCC 12 gives a false -Wrestrict on those (PR 105329).
  topology_text_ = "input ";
  topology_text_ += input_.to_string();
  topology_text_ += '\n';
  topology_text_ += spec_.to_text();
  topology_text_ += "outputs ";
  topology_text_ += std::to_string(outputs_);
  topology_text_ += '\n';
}

template <class T>
void Network<T>::bind_layers() {
  std::size_t offset = 0;
  for (auto& layer : layers_) {
    layer->bind(params_.data() + offset, grads_.data() + offset);
    offset += static_cast<std::size_t>(layer->num_params());
  }
}

template <class T>
void Network<T>::initialize(Rng& rng) {
  for (auto& layer : layers_) layer->initialize(spec_.init, rng);
}

template <class T>
long long Network<T>::forward_macs() const {
  long long macs = 0;
  for (const auto& layer : layers_) macs += layer->forward_macs();
  return macs;
}

template <class T>
std::string Network<T>::describe() const {
  std::string s = input_.to_string();
  for (const auto& e : spec_.layers) {
    s += " -> ";
    s += e.kind;
    if (const auto* units = e.options.find(e.kind)) {
      if (!std::holds_alternative<bool>(units->value)) {
        s += ' ';
        s += value_to_string(units->value);
      }
    }
    if (const auto* act = e.options.find("activation")) {
      s += ' ';
      s += value_to_string(act->value);
    }
  }
  s += " -> dense ";
  s += std::to_string(outputs_);
  s += ' ';
  s += activation_name(spec_.output_activation);
  s += " (";
  s += std::to_string(num_params());
  s += " parameters)";
  return s;
}

template <class T>
void Network<T>::reserve(int batch) {
  if (batch <= 0) return;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (activations_[i].cols() < batch) {
      activations_[i].resize(shapes_[i].size(), batch);
      deltas_[i].resize(shapes_[i].size(), batch);
    }
  }
  for (auto& layer : layers_) layer->reserve(batch);
}

template <class T>
int Network<T>::state_size() const {
  return recurrent() ? layers_[static_cast<std::size_t>(recurrent_layer_)]->state_size() : 0;
}

template <class T>
ConstRef<T> Network<T>::forward(ConstRef<T> x) {
  if (recurrent()) return forward_sequences(x, static_cast<int>(x.cols()), nullptr);
  return run_forward(x);
}

template <class T>
ConstRef<T> Network<T>::forward_sequences(ConstRef<T> x, int sequences, const T* initial,
                                          std::span<const std::uint8_t> resets) {
  if (sequences < 1 || x.cols() % sequences != 0) {
    throw std::invalid_argument("a forward of " + std::to_string(x.cols()) +
                                " columns cannot hold " + std::to_string(sequences) +
                                " sequences of equal length");
  }
  sequences_ = sequences;
  if (recurrent()) {
    layers_[static_cast<std::size_t>(recurrent_layer_)]->set_sequences(sequences, initial, resets);
  } else {
    no_state_.resize(0, sequences);
  }
  return run_forward(x);
}

template <class T>
ConstRef<T> Network<T>::final_state() const {
  if (!recurrent()) return no_state_;
  const auto& out = activations_[static_cast<std::size_t>(recurrent_layer_) + 1];
  return out.middleCols(batch_ - sequences_, sequences_);
}

template <class T>
ConstRef<T> Network<T>::run_forward(ConstRef<T> x) {
  if (x.rows() != input_.size()) {
    throw std::invalid_argument("network input has " + std::to_string(x.rows()) +
                                " rows, expected " + std::to_string(input_.size()));
  }
  // The network's own input buffer (input_buffer()) is used where it lies.
  const bool in_place = x.data() == activations_[0].data() && activations_[0].cols() >= x.cols();
  batch_ = x.cols();
  reserve(static_cast<int>(batch_));
  auto input = activations_[0].leftCols(batch_);
  // Eigen copies a strided block element by element; a contiguous one is one memcpy.
  if (!in_place && x.outerStride() == x.rows()) {
    std::copy_n(x.data(), x.size(), input.data());
  } else if (!in_place) {
    input = x;
  }
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i]->forward(activations_[i].leftCols(batch_), activations_[i + 1].leftCols(batch_));
  }
  return activations_.back().leftCols(batch_);
}

template <class T>
MutRef<T> Network<T>::input_buffer(Eigen::Index cols) {
  reserve(static_cast<int>(cols));
  return activations_[0].leftCols(cols);
}

template <class T>
void Network<T>::backward(ConstRef<T> dy, bool input_gradient) {
  if (dy.rows() != outputs_ || dy.cols() > batch_ || dy.cols() < 1) {
    throw std::invalid_argument("output gradient does not match the last forward batch");
  }
  if (recurrent() && dy.cols() != batch_) {
    throw std::invalid_argument("a recurrent network's backward takes every column of its forward");
  }
  // Every layer keeps its per-sample forward state sample-major, so the first n samples' state
  // is the first n columns (or n blocks) of it.
  const Eigen::Index n = dy.cols();
  backward_batch_ = n;
  deltas_.back().leftCols(n) = dy;
  for (std::size_t i = layers_.size(); i-- > 0;) {
    layers_[i]->backward(activations_[i].leftCols(n), activations_[i + 1].leftCols(n),
                         deltas_[i + 1].leftCols(n), deltas_[i].leftCols(n),
                         i > 0 || input_gradient);
  }
}

template <class T>
ConstRef<T> Network<T>::input_gradient() const {
  return deltas_[0].leftCols(backward_batch_);
}

template <class T>
void Network<T>::copy_params_from(const Network& source) {
  if (source.topology_text() != topology_text()) {
    throw std::invalid_argument("copy_params_from: the networks have different topologies");
  }
  params_ = source.params_;
}

template <class T>
void Network<T>::rescale_output(T scale, T shift) {
  // The output layer is the last one, a dense layer: its weights, then its outputs_ biases.
  params_.tail(layers_.back()->num_params()) *= scale;
  params_.tail(outputs_).array() += shift;
}

template <class T>
void Network<T>::soft_update_from(const Network& source, T tau) {
  if (source.topology_text() != topology_text()) {
    throw std::invalid_argument("soft_update_from: the networks have different topologies");
  }
  params_ = tau * source.params_ + (T(1) - tau) * params_;
}

template class Network<float>;
template class Network<double>;

}  // namespace marl::nn
