// docs/design.md, "How to add a mixer": a weighted sum of the agents' utilities with learned
// non-negative weights, Q_tot = sum_i |w_i| Q_i (the absolute value keeps Q_tot monotonic in
// every utility, as QMIX's hypernetwork weights are). The class and one registration are all it
// takes: the algorithm example_weighted_vdn then has every team learner's keys, its own, resume,
// copies of the environment and saved models.
#include <cmath>

#include "marl/team_q_learner.hpp"
#include "nn/topology.hpp"

namespace marl::examples {
namespace {

using team::Mixer;

class WeightedSumMixer final : public Mixer {
 public:
  // The mixer's own keys: the weights' starting value.
  struct Def {
    double initial_weight = 1.0;
  };
  template <class D>
  static void add_keys(Fields<D>& f, Def D::*member) {
    f.add("initial_weight", nested(member, &Def::initial_weight),
          "every agent's weight before training")
        .greater_than(0);
  }

  // The weights are the outputs of a network without hidden layers on a constant input: the
  // learner then trains, copies, checkpoints and saves them like any other parameters.
  WeightedSumMixer(Def def, const team::TeamLayout& layout)
      : def_(def),
        weights_(nn::parse_network_def("{layers: []}"), nn::Shape{1, 1, 1}, layout.agents),
        one_(nn::Matrix<float>::Ones(1, 1)) {}

  const nn::Matrix<float>& forward(const nn::Matrix<float>& q, const nn::Matrix<float>&) override {
    raw_ = weights_.forward(one_);
    q_ = q;
    q_tot_ = raw_.cwiseAbs().transpose() * q;
    return q_tot_;
  }
  // dQ_tot/dQ_i = |w_i|; dQ_tot/dw_i = sign(w_i) Q_i.
  const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) override {
    dq_ = raw_.cwiseAbs() * grad;
    const nn::Matrix<float> dw = raw_.cwiseSign().cwiseProduct(q_ * grad.transpose());
    weights_.backward(dw);
    return dq_;
  }
  // Q_tot is linear in the utilities, so it scales with them; a shift c of every utility adds
  // c sum_i |w_i| to it.
  void rescale_values(float scale, float shift,
                      std::span<nn::Network<float>* const> utilities) override {
    const float total = weights_.forward(one_).cwiseAbs().sum();
    const float each = total > 0 ? shift / total : 0.0f;
    for (nn::Network<float>* net : utilities) net->rescale_output(scale, each);
  }
  std::vector<nn::Network<float>*> networks() override { return {&weights_}; }
  // Every weight starts at initial_weight (half in the layer's weight, half in its bias): the
  // mixer starts as VDN.
  void initialize(Rng&) override {
    weights_.params().setConstant(static_cast<float>(def_.initial_weight / 2));
  }

  const nn::Matrix<float>& weights() const { return raw_; }

 private:
  Def def_;
  nn::Network<float> weights_;
  nn::Matrix<float> one_, raw_, q_, q_tot_, dq_;
};

[[maybe_unused]] const bool registered = team::register_mixer<WeightedSumMixer>(
    "example_weighted_vdn", "how-to example: a weighted sum of utilities, weights learned >= 0");

}  // namespace
}  // namespace marl::examples
