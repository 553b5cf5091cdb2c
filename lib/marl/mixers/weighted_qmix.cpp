// cw_qmix, ow_qmix: Weighted QMIX (Rashid et al. 2020). QMIX's monotonic Q_tot, trained with a
// loss that weighs the joint actions that may be optimal fully and the others by alpha, on targets
// from an unrestricted joint-action value Q*^ (marl/central_value.hpp) trained alongside. The
// weighting lets the greedy joint action be the optimal one even where the payoff is not
// monotonic in the agents' utilities, which QMIX's unweighted projection misses.
#include "marl/central_value.hpp"
#include "marl/qmix_mixer.hpp"
#include "marl/team_q_learner.hpp"

namespace marl::team {
namespace {

template <CentralValue::Weighting W>
class WeightedQmixMixer final : public QmixMixerBase {
 public:
  struct Def {
    QMixer<float>::Def qmix;
    CentralValue::Def central;
  };
  template <class D>
  static void add_keys(Fields<D>& f, Def D::*member) {
    add_qmix_keys(f, [member](D& d) -> QMixer<float>::Def& { return (d.*member).qmix; });
    f.add(
         "central_hidden", [member](D& d) -> int& { return (d.*member).central.hidden; },
         "ReLU units of each of the two hidden layers of the unrestricted joint-action value "
         "Q*^(s, u), a network of the global state and every agent's one-hot action")
        .in_range(1, 4096);
    f.add(
         "weight", [member](D& d) -> double& { return (d.*member).central.weight; },
         W == CentralValue::Weighting::Central
             ? "alpha: the loss weight of a transition whose joint action is not the greedy one "
               "and whose target does not beat Q*^ at the greedy joint action (the others weigh "
               "1)"
             : "alpha: the loss weight of a transition whose target Q_tot does not underestimate "
               "(the others weigh 1)")
        .in_range(1e-6, 1);
  }

  WeightedQmixMixer(Def def, const TeamLayout& layout)
      : QmixMixerBase(def.qmix, layout), central_(def.central, W, layout) {}

  std::vector<nn::Network<float>*> networks() override {
    std::vector<nn::Network<float>*> nets = QmixMixerBase::networks();
    nets.push_back(&central_.network());
    return nets;
  }
  void initialize(Rng& rng) override {
    QmixMixerBase::initialize(rng);
    central_.network().initialize(rng);
  }
  // Q*^ learns the same targets as Q_tot, so it keeps their units too.
  void rescale_values(float scale, float shift,
                      std::span<nn::Network<float>* const> utilities) override {
    QmixMixerBase::rescale_values(scale, shift, utilities);
    central_.network().rescale_output(scale, shift);
  }
  CentralValue* central() override { return &central_; }

 private:
  CentralValue central_;
};

[[maybe_unused]] const bool central_registered =
    register_mixer<WeightedQmixMixer<CentralValue::Weighting::Central>>(
        "cw_qmix",
        "centrally weighted QMIX: QMIX's loss weighs fully the greedy joint action and those "
        "whose target beats the unrestricted value Q*^ there (Rashid et al. 2020)");
[[maybe_unused]] const bool optimistic_registered =
    register_mixer<WeightedQmixMixer<CentralValue::Weighting::Optimistic>>(
        "ow_qmix",
        "optimistically weighted QMIX: QMIX's loss weighs fully the joint actions whose target "
        "Q_tot underestimates, on targets of an unrestricted value Q*^ (Rashid et al. 2020)");

}  // namespace
}  // namespace marl::team
