// vdn: Q_tot = sum_i Q_i (Sunehag et al. 2018).
#include "marl/team_q_learner.hpp"

namespace marl::team {
namespace {

class SumMixer final : public Mixer {
 public:
  struct Def {};
  template <class D>
  static void add_keys(Fields<D>&, Def D::*) {}

  SumMixer(Def, int agents, int) : agents_(agents) {}

  const nn::Matrix<float>& forward(const nn::Matrix<float>& q, const nn::Matrix<float>&) override {
    q_tot_ = q.colwise().sum();
    return q_tot_;
  }
  // dQ_tot/dQ_i = 1: every agent's utility gets the team value's gradient.
  const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) override {
    dq_ = grad.replicate(agents_, 1);
    return dq_;
  }

 private:
  Eigen::Index agents_;
  nn::Matrix<float> q_tot_, dq_;
};

[[maybe_unused]] const bool registered = register_mixer<SumMixer>(
    "vdn", "value decomposition: Q_tot = sum of per-agent utilities (Sunehag et al. 2018)");

}  // namespace
}  // namespace marl::team
