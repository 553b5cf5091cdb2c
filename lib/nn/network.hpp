#pragma once

#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "nn/layer.hpp"
#include "nn/topology.hpp"

namespace marl::nn {

/// A feed-forward network: the layers of a NetworkDef plus a dense output layer of `outputs`
/// units. Parameters and their gradients are each one flat vector. Buffers grow to the largest
/// batch seen and are reused, so after the first batch of a given size forward and backward
/// allocate nothing.
template <class T>
class Network {
 public:
  Network(const NetworkDef& spec, Shape input, int outputs);
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  /// Initialises every weight by the spec's scheme (biases 0) from `rng`.
  void initialize(Rng& rng);

  Shape input_shape() const { return input_; }
  int output_size() const { return outputs_; }
  int num_params() const { return static_cast<int>(params_.size()); }
  long long forward_macs() const;  ///< multiply-adds per sample
  const NetworkDef& spec() const { return spec_; }
  /// The topology with input and output sizes: equal texts mean compatible parameter vectors.
  const std::string& topology_text() const { return topology_text_; }
  /// "4 -> dense 64 relu -> dense 64 relu -> dense 5 linear (4,805 parameters)"
  std::string describe() const;

  void reserve(int batch);
  /// Whether a layer carries a state along a sequence (a gru), and that state's size.
  bool recurrent() const { return recurrent_layer_ >= 0; }
  int state_size() const;
  /// The forward of `sequences` sequences laid out step-major (column t * sequences + b is step t
  /// of sequence b), from the states `initial` (state_size() x sequences, column-major; null:
  /// zeros), each column whose `resets` entry is nonzero starting again from zero (Layer::
  /// set_sequences; both must outlive the backward). A feed-forward network takes it column by
  /// column, as forward() does; a recurrent network's forward(x) is this with every column a
  /// sequence of one step from zero.
  ConstRef<T> forward_sequences(ConstRef<T> x, int sequences, const T* initial,
                                std::span<const std::uint8_t> resets = {});
  /// The recurrent layer's state after the last step of the last forward (state_size() x its
  /// sequences): what the next step of each sequence starts from. A feed-forward network's is
  /// 0 x sequences, so a learner that trains sequences carries it the same way with or without
  /// a gru.
  ConstRef<T> final_state() const;
  /// One column per sample in, one column per sample out; the result stays valid until the next
  /// forward(). backward() refers to the most recent forward().
  ConstRef<T> forward(ConstRef<T> x);
  /// The network's own input buffer for a forward of `cols` samples: a caller that writes its
  /// input there and passes it to forward() saves forward()'s copy of it.
  MutRef<T> input_buffer(Eigen::Index cols);
  /// The first `cols` columns of that buffer as they are (after input_buffer(cols) or more).
  ConstRef<T> buffered_input(Eigen::Index cols) const { return activations_[0].leftCols(cols); }
  /// Adds dL/dparams for dL/doutput = dy (output_size x n) to grads(), for the first n samples
  /// of the last forward (n may be fewer than it had: one forward can serve a loss over some
  /// columns and a target over the rest); with input_gradient, also computes dL/dx of those n
  /// (see input_gradient()). A recurrent network's backward takes every column of its forward.
  void backward(ConstRef<T> dy, bool input_gradient = false);
  ConstRef<T> input_gradient() const;
  void zero_grad() { grads_.setZero(); }

  Vector<T>& params() { return params_; }
  const Vector<T>& params() const { return params_; }
  /// Throws marl::Divergence naming `what` (and the learner's `unit` and `step`) if a parameter
  /// is not finite: a learner checks after each update, since one NaN or infinity makes every
  /// later output garbage.
  void require_finite_params(const char* unit, long long step, const char* what) const {
    // x * 0 is 0 for every finite x and NaN for an infinity or NaN, so the sum is 0 exactly when
    // every parameter is finite; Eigen vectorises the sum, not allFinite(), which was a tenth of
    // a small DQN's step. The scan for the index runs only on failure.
    if ((params_.array() * T(0)).sum() == T(0)) return;
    for (Eigen::Index i = 0; i < params_.size(); ++i) {
      if (!std::isfinite(params_[i])) {
        throw Divergence(unit, step, std::string("parameter ") + std::to_string(i) + " of " + what,
                         static_cast<double>(params_[i]));
      }
    }
  }
  Vector<T>& grads() { return grads_; }
  const Vector<T>& grads() const { return grads_; }

  /// The target-network operations of DQN. Both throw std::invalid_argument for a network of
  /// another topology.
  void copy_params_from(const Network& source);
  /// theta <- tau * theta_source + (1 - tau) * theta (Polyak averaging).
  void soft_update_from(const Network& source, T tau);
  /// y <- scale * y + shift for every input: the dense output layer's weights and bias times
  /// `scale`, plus `shift` on the bias (PopArt's preservation of a critic's outputs).
  void rescale_output(T scale, T shift);

 private:
  void bind_layers();
  ConstRef<T> run_forward(ConstRef<T> x);

  NetworkDef spec_;
  Shape input_;
  int outputs_;
  std::vector<std::unique_ptr<Layer<T>>> layers_;
  std::vector<Shape> shapes_;  ///< shapes_[i] is the input of layer i; the last is the output
  Vector<T> params_, grads_;
  std::vector<Matrix<T>> activations_;  ///< [0] the input, [i + 1] the output of layer i
  std::vector<Matrix<T>> deltas_;       ///< gradients with respect to activations_
  Eigen::Index batch_ = 0;              ///< samples of the last forward
  Eigen::Index backward_batch_ = 0;     ///< samples of the last backward
  int recurrent_layer_ = -1;            ///< the gru's index, -1 for none
  Eigen::Index sequences_ = 0;          ///< sequences of the last forward
  Matrix<T> no_state_;                  ///< a feed-forward network's final_state(): 0 rows
  std::string topology_text_;
};

/// The parameter spec of a dense output layer, for code that builds topologies by hand.
LayerEntry dense_entry(int units, Activation activation);

}  // namespace marl::nn
