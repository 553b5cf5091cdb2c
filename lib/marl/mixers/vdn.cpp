// vdn: Q_tot = sum_i Q_i (Sunehag et al. 2018), optionally plus a state value V(s).
#include "marl/team_q_learner.hpp"

namespace marl::team {
namespace {

class SumMixer final : public Mixer {
 public:
  struct Def {
    int state_value = 0;  ///< hidden ReLU units of V(s); 0: no V(s)
  };
  template <class D>
  static void add_keys(Fields<D>& f, Def D::*member) {
    f.add("state_value", nested(member, &Def::state_value),
          "hidden ReLU units of a state value V(s) added to the sum (Q_tot = sum_i Q_i + V(s), "
          "the part of the team's value no agent's utility sees); 0: the sum alone")
        .in_range(0, 4096);
  }

  SumMixer(Def def, const TeamLayout& layout) : agents_(layout.agents) {
    if (def.state_value > 0) {
      nn::NetworkDef v;
      v.layers.push_back(nn::dense_entry(def.state_value, nn::Activation::Relu));
      value_ = std::make_unique<nn::Network<float>>(v, nn::Shape{layout.state_size, 1, 1}, 1);
    }
  }

  bool reads_state() const override { return value_ != nullptr; }
  const nn::Matrix<float>& forward(const nn::Matrix<float>& q,
                                   const nn::Matrix<float>& s) override {
    q_tot_ = q.colwise().sum();
    if (value_) q_tot_ += value_->forward(s);
    return q_tot_;
  }
  // dQ_tot/dQ_i = 1: every agent's utility gets the team value's gradient, and so does V(s).
  const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) override {
    dq_ = grad.replicate(agents_, 1);
    if (value_) value_->backward(grad);
    return dq_;
  }
  // Every utility scaled scales the sum; the shift goes to V(s), or a share of it to each of
  // the agents' utilities (a shared network adds its share to each agent's).
  void rescale_values(float scale, float shift,
                      std::span<nn::Network<float>* const> utilities) override {
    const float each = value_ ? 0.0f : shift / static_cast<float>(agents_);
    for (nn::Network<float>* net : utilities) net->rescale_output(scale, each);
    if (value_) value_->rescale_output(scale, shift);
  }
  std::vector<nn::Network<float>*> networks() override {
    if (!value_) return {};
    return {value_.get()};
  }

 private:
  Eigen::Index agents_;
  std::unique_ptr<nn::Network<float>> value_;  ///< V(s), with state_value > 0
  nn::Matrix<float> q_tot_, dq_;
};

[[maybe_unused]] const bool registered = register_mixer<SumMixer>(
    "vdn",
    "value decomposition: Q_tot = sum of per-agent utilities (Sunehag et al. 2018), with "
    "state_value plus a state value V(s)");

}  // namespace
}  // namespace marl::team
