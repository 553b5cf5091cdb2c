#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/registry.hpp"
#include "core/rng.hpp"
#include "core/schema.hpp"
#include "nn/tensor.hpp"

namespace marl::nn {

enum class InitScheme { XavierUniform, XavierNormal, HeUniform, HeNormal };

/// Fills `weights` for a layer with the given fan-in and fan-out.
template <class T>
void init_weights(InitScheme scheme, int fan_in, int fan_out, T* weights, std::size_t count,
                  Rng& rng);

/// One layer of a network. Parameters live in the network's flat arrays (bind() hands the layer
/// its slices), so optimizers, target copies and save/load work on one vector. All buffers are
/// sized by reserve(), so forward and backward allocate nothing for batches up to that size.
template <class T>
class Layer {
 public:
  virtual ~Layer() = default;

  virtual Shape output_shape() const = 0;
  virtual int num_params() const { return 0; }
  /// Multiply-adds per sample of one forward pass (for FLOP counts).
  virtual long long forward_macs() const { return 0; }
  virtual void bind(T* /*params*/, T* /*grads*/) {}
  virtual void initialize(InitScheme /*scheme*/, Rng& /*rng*/) {}
  virtual void reserve(int /*batch*/) {}

  /// Position-major activations between two layers that both work position-major (element
  /// (p, c) of an image at p * channels + c instead of c * positions + p), which saves the
  /// transposes on either side: whether this layer can read its input so, and write its output
  /// so. The network asks for a position-major output only where the next layer reads it; its
  /// input, and what a dense layer reads, stay channel-major.
  virtual bool reads_position_major() const { return false; }
  virtual bool writes_position_major() const { return false; }
  /// Called once by the network, before any forward, where either is position-major.
  virtual void set_layouts(bool /*input_position_major*/, bool /*output_position_major*/) {}

  /// A recurrent layer's state, carried from one step of a sequence to the next (0: none).
  virtual int state_size() const { return 0; }
  /// Before a forward of a recurrent layer: the columns are `sequences` sequences laid out
  /// step-major (column t * sequences + b is step t of sequence b); `initial` (state_size x
  /// sequences, column-major; null: zeros) is the state before step 0, and a nonzero `resets[c]`
  /// restarts column c from a zero state (an episode's first step). Both stay the caller's and
  /// must outlive the forward and its backward.
  virtual void set_sequences(int /*sequences*/, const T* /*initial*/,
                             std::span<const std::uint8_t> /*resets*/) {}

  /// y = layer(x), one column per sample.
  virtual void forward(ConstRef<T> x, MutRef<T> y) = 0;
  /// From dy = dL/dy for the last forward(x) -> y: adds the parameter gradients to the bound
  /// gradient slice and, when need_dx, writes dL/dx. dy may be used as scratch.
  virtual void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) = 0;
};

/// What a topology entry builds: validated options in, layers of either precision out.
class LayerBuilder {
 public:
  virtual ~LayerBuilder() = default;
  /// The output shape for an input shape; throws InputError (through the options' Params) when
  /// the layer cannot take that input.
  virtual Shape output_shape(Shape input) const = 0;
  /// The layer's parameter count for an input shape, computed without building it (the network
  /// checks its memory first); 0 for layers without parameters.
  virtual double param_count(Shape input) const = 0;
  /// The elements of the working buffers a layer keeps beside its activations, for a forward
  /// pass of `batch` samples (a convolution's padded image and position-major copies, a pooling
  /// layer's argmax per sample); 0 for layers with none worth counting.
  virtual double scratch_size(Shape input, int batch) const = 0;
  /// Whether the layer carries a state along a sequence (Layer::state_size()).
  virtual bool recurrent() const { return false; }
  virtual std::unique_ptr<Layer<float>> make_float(Shape input) const = 0;
  virtual std::unique_ptr<Layer<double>> make_double(Shape input) const = 0;

  template <class T>
  std::unique_ptr<Layer<T>> make(Shape input) const {
    if constexpr (std::is_same_v<T, float>) {
      return make_float(input);
    } else {
      return make_double(input);
    }
  }
};

/// Layer types by name. A topology entry is a mapping whose one type key names the layer
/// ({dense: 64, activation: relu}); the entry's schema includes that key.
using LayerRegistry = Registry<LayerBuilder>;

/// A builder for a layer template L<T> constructed as L<T>(def, input), with a static
/// L<float>::output_shape(def, options, input) that names the offending key through `options`.
template <template <class> class L, class Def>
class LayerBuilderFor final : public LayerBuilder {
 public:
  LayerBuilderFor(Def def, Params options) : def_(std::move(def)), options_(std::move(options)) {}
  Shape output_shape(Shape input) const override {
    return L<float>::output_shape(def_, options_, input);
  }
  double param_count(Shape input) const override {
    if constexpr (requires { L<float>::param_count(def_, input); }) {
      return L<float>::param_count(def_, input);
    } else {
      return 0;
    }
  }
  double scratch_size(Shape input, int batch) const override {
    if constexpr (requires { L<float>::scratch_size(def_, input, batch); }) {
      return L<float>::scratch_size(def_, input, batch);
    } else {
      return 0;
    }
  }
  bool recurrent() const override {
    if constexpr (requires { L<float>::kRecurrent; }) {
      return L<float>::kRecurrent;
    } else {
      return false;
    }
  }
  std::unique_ptr<Layer<float>> make_float(Shape input) const override {
    return std::make_unique<L<float>>(def_, input);
  }
  std::unique_ptr<Layer<double>> make_double(Shape input) const override {
    return std::make_unique<L<double>>(def_, input);
  }

 private:
  Def def_;
  Params options_;
};

/// The build function of a layer type's registry entry (LayerRegistry::component).
template <template <class> class L, class Def>
std::unique_ptr<LayerBuilder> make_layer_builder(const Def& def, const Params& options) {
  return std::make_unique<LayerBuilderFor<L, Def>>(def, options);
}

}  // namespace marl::nn
