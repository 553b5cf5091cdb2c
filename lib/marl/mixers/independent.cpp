// iql: every agent's utility is its own DQN value (Tan 1993; Tampuu et al. 2017).
#include "marl/team_q_learner.hpp"

namespace marl::team {
namespace {

class IndependentMixer final : public Mixer {
 public:
  struct Def {
    bool own_reward = false;  ///< each agent learns from its own reward, not the team's
  };
  template <class D>
  static void add_keys(Fields<D>& f, Def D::*member) {
    f.choice("reward", nested(member, &Def::own_reward), {{"team", false}, {"own", true}},
             "each agent's target uses the team reward or the agent's own");
  }

  IndependentMixer(Def def, const TeamLayout& layout) : def_(def), agents_(layout.agents) {}

  bool per_agent() const override { return true; }
  bool own_rewards() const override { return def_.own_reward; }

  // Agent i's values are columns [i * batch, (i + 1) * batch).
  const nn::Matrix<float>& forward(const nn::Matrix<float>& q, const nn::Matrix<float>&) override {
    const Eigen::Index B = q.cols();
    values_.resize(1, q.size());
    for (Eigen::Index i = 0; i < agents_; ++i) values_.middleCols(i * B, B) = q.row(i);
    return values_;
  }
  // Each value is an agent's utility.
  void rescale_values(float scale, float shift,
                      std::span<nn::Network<float>* const> utilities) override {
    for (nn::Network<float>* net : utilities) net->rescale_output(scale, shift);
  }
  const nn::Matrix<float>& backward(const nn::Matrix<float>& grad) override {
    const Eigen::Index B = grad.cols() / agents_;
    dq_.resize(agents_, B);
    for (Eigen::Index i = 0; i < agents_; ++i) dq_.row(i) = grad.middleCols(i * B, B);
    return dq_;
  }

 private:
  Def def_;
  Eigen::Index agents_;
  nn::Matrix<float> values_, dq_;
};

[[maybe_unused]] const bool registered = register_mixer<IndependentMixer>(
    "iql",
    "independent Q-learners, one utility per agent on its own observation (decentralized "
    "execution)");

}  // namespace
}  // namespace marl::team
