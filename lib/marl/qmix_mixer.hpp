#pragma once

#include <array>
#include <memory>

#include "core/fields.hpp"
#include "core/rng.hpp"
#include "marl/mixer.hpp"
#include "nn/network.hpp"

namespace marl::team {

/// The QMIX mixing network (Rashid et al. 2018, section 4.3): Q_tot(q, s) =
/// w2(s) . elu(W1(s)^T q + b1(s)) + V(s), where q holds the agents' chosen utilities. The
/// weights W1 (agents x embed) and w2 (embed) are the absolute values of hypernetworks' outputs
/// on the global state s, so dQ_tot/dq_i >= 0 (monotonic mixing: the joint argmax is the tuple of
/// per-agent argmaxes); the biases b1 (a linear hypernetwork) and V (one hidden ReLU layer of
/// embed units) are state-dependent and unconstrained.
template <class T>
class QMixer {
 public:
  struct Def {
    int embed = 32;            ///< mixing width (the paper's 32)
    int hypernet_hidden = 64;  ///< the weight hypernetworks' hidden ReLU layer; 0: linear
  };

  QMixer(Def def, int agents, int state_size);
  QMixer(const QMixer&) = delete;
  QMixer& operator=(const QMixer&) = delete;

  int agents() const { return agents_; }
  int state_size() const { return state_size_; }
  long long num_params() const;

  /// Q_tot (1 x batch) of the utilities `q` (agents x batch) in the states `s` (state x batch);
  /// valid until the next forward().
  const nn::Matrix<T>& forward(nn::ConstRef<T> q, nn::ConstRef<T> s);
  /// For dL/dQ_tot = `g` (1 x batch) after forward(): adds the hypernetworks' parameter
  /// gradients and returns dL/dq (agents x batch).
  const nn::Matrix<T>& backward(nn::ConstRef<T> g);

  /// The four hypernetworks (W1, b1, w2, V), for the optimizer and the target copies.
  static constexpr int kNetworks = 4;
  nn::Network<T>& net(int k) { return *nets_[static_cast<std::size_t>(k)]; }
  const nn::Network<T>& net(int k) const { return *nets_[static_cast<std::size_t>(k)]; }
  void initialize(Rng& rng);
  void zero_grad();
  void copy_params_from(const QMixer& other);
  void soft_update_from(const QMixer& other, T tau);

 private:
  Def def_;
  int agents_, state_size_;
  std::array<std::unique_ptr<nn::Network<T>>, kNetworks> nets_;
  // The forward pass, kept for backward: hypernetwork outputs, utilities, pre-activations.
  nn::Matrix<T> w1_, b1_, w2_, v_, q_, pre_, hidden_, out_;
  nn::Matrix<T> dw1_, db1_, dw2_, dv_, dq_;
};

/// QMixer as the team learner's Mixer: qmix, and the base of Weighted QMIX (which adds its
/// unrestricted value to the networks).
class QmixMixerBase : public Mixer {
 public:
  QmixMixerBase(QMixer<float>::Def def, const TeamLayout& layout)
      : mixer_(def, layout.agents, layout.state_size) {}

  bool reads_state() const override { return true; }
  const nn::Matrix<float>& forward(const nn::Matrix<float>& q,
                                   const nn::Matrix<float>& s) override {
    return mixer_.forward(q, s);
  }
  const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) override {
    return mixer_.backward(grad);
  }
  std::vector<nn::Network<float>*> networks() override {
    std::vector<nn::Network<float>*> nets;
    for (int k = 0; k < QMixer<float>::kNetworks; ++k) nets.push_back(&mixer_.net(k));
    return nets;
  }
  void initialize(Rng& rng) override { mixer_.initialize(rng); }
  // Q_tot = |w2(s)| . hidden + V(s): w2's and V's output layers scaled, the shift on V; the
  // utilities and the hidden layer stay as they are.
  void rescale_values(float scale, float shift, std::span<nn::Network<float>* const>) override {
    mixer_.net(2).rescale_output(scale, 0.0f);
    mixer_.net(3).rescale_output(scale, shift);
  }

 private:
  QMixer<float> mixer_;
};

/// The mixing network's keys (mixing_embed, hypernet_hidden) bound to the QMixer Def that
/// `def` (D& -> QMixer<float>::Def&) reaches in a learner's Def: qmix's, and Weighted QMIX's.
template <class D, class Access>
void add_qmix_keys(Fields<D>& f, Access def) {
  using Def = QMixer<float>::Def;
  f.add(
       "mixing_embed", [def](D& d) -> int& { return static_cast<Def&>(def(d)).embed; },
       "width of the mixing network's hidden layer")
      .in_range(1, 4096);
  f.add(
       "hypernet_hidden", [def](D& d) -> int& { return static_cast<Def&>(def(d)).hypernet_hidden; },
       "hidden ReLU units of the weight hypernetworks; 0 makes them linear")
      .in_range(0, 4096);
}

}  // namespace marl::team
