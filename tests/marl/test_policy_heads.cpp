// The factorized policy's loss against finite differences: the policy term (A2C and the PPO
// surrogate on both sides of the clip), the entropy bonus, and masked actions.
#include "marl/policy_heads.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/topology.hpp"

namespace marl::team {
namespace {

// The loss the gradient is of: surrogate(logp) * weight - entropy_coef * H * weight.
double head_loss(const std::vector<float>& z, const std::vector<std::uint8_t>& mask, int action,
                 double logp_old, double adv, double clip, double entropy_coef, double weight) {
  std::vector<double> p(z.size());
  const double logp = head_log_prob(z, mask, action, p);
  double loss = 0;
  bool clipped = false;
  surrogate_gradient(logp, logp_old, adv, clip, loss, clipped);
  double h = 0;
  for (double q : p) h -= q > 0 ? q * std::log(q) : 0;
  return weight * (loss - entropy_coef * h);
}

void check(double clip, double logp_old, double adv, bool expect_clipped) {
  const std::vector<float> z{0.3f, -1.2f, 0.8f, 2.0f, -0.4f};
  const std::vector<std::uint8_t> mask{1, 1, 0, 1, 1};  // logit 2 is masked
  const int action = 1;
  const double entropy_coef = 0.05, weight = 0.5;
  std::vector<double> p(z.size());
  const double logp = head_log_prob(z, mask, action, p);
  double loss = 0;
  bool clipped = false;
  const double g = surrogate_gradient(logp, logp_old, adv, clip, loss, clipped);
  EXPECT_EQ(clipped, expect_clipped);
  std::vector<float> grad(z.size(), 0.0f);
  add_head_gradient(z, mask, action, g, entropy_coef, weight, grad, p);
  EXPECT_EQ(grad[2], 0.0f);
  const float h = 1e-3f;
  for (std::size_t a = 0; a < z.size(); ++a) {
    if (!mask[a]) continue;
    auto up = z, down = z;
    up[a] += h;
    down[a] -= h;
    const double numeric =
        (head_loss(up, mask, action, logp_old, adv, clip, entropy_coef, weight) -
         head_loss(down, mask, action, logp_old, adv, clip, entropy_coef, weight)) /
        (static_cast<double>(up[a]) - static_cast<double>(down[a]));
    EXPECT_NEAR(grad[a], numeric, 2e-4) << "logit " << a << " clip " << clip;
  }
}

TEST(PolicyHeads, AdvantageActorCriticGradient) {
  check(0.0, 0.0, 1.7, false);
}

TEST(PolicyHeads, PpoSurrogateGradientInsideAndOutsideTheClip) {
  std::vector<double> p(5);
  const std::vector<float> z{0.3f, -1.2f, 0.8f, 2.0f, -0.4f};
  const std::vector<std::uint8_t> mask{1, 1, 0, 1, 1};
  const double logp = head_log_prob(z, mask, 1, p);
  check(0.2, logp + 0.05, 1.3, false);  // ratio 0.95: inside the band
  check(0.2, logp - 0.5, 1.3, true);    // ratio 1.65 > 1.2 with A > 0: cut
  check(0.2, logp - 0.5, -1.3, false);  // the same ratio with A < 0 keeps its gradient
  check(0.2, logp + 0.5, -0.7, true);   // ratio 0.61 < 0.8 with A < 0: cut
}

TEST(PolicyHeads, SamplingFollowsTheMaskedSoftmax) {
  const std::vector<float> z{0.0f, std::log(3.0f), 5.0f};
  const std::vector<std::uint8_t> mask{1, 1, 0};
  std::vector<double> p(3);
  masked_softmax(z, mask, p);
  EXPECT_NEAR(p[0], 0.25, 1e-7);
  EXPECT_NEAR(p[1], 0.75, 1e-7);
  EXPECT_EQ(p[2], 0.0);
  Rng rng(4);
  int ones = 0;
  for (int k = 0; k < 4000; ++k) {
    const int a = sample_head(z, mask, p, rng);
    ASSERT_NE(a, 2);
    ones += a == 1;
  }
  EXPECT_NEAR(ones / 4000.0, 0.75, 0.025);
}

// The critic's loss, 0.5 (V(s) - return)^2 averaged over the minibatch, as the learner computes
// it (the squared-error loss of lib/nn on a 1-output network), against finite differences in
// every parameter.
TEST(PolicyHeads, ValueLossGradientMatchesFiniteDifferences) {
  nn::Network<double> critic(nn::parse_network_def("{layers: [{dense: 6, activation: tanh}]}"),
                             {3, 1, 1}, 1);
  Rng rng(9);
  critic.initialize(rng);
  nn::Matrix<double> s(3, 4), returns(1, 4), grad(1, 4);
  for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < returns.size(); ++i) returns.data()[i] = rng.normal();
  auto loss = [&] {
    nn::Matrix<double> g(1, 4);
    return nn::loss_and_gradient<double>(nn::LossDef{}, critic.forward(s), returns, {}, {}, g);
  };
  critic.zero_grad();
  const double at =
      nn::loss_and_gradient<double>(nn::LossDef{}, critic.forward(s), returns, {}, {}, grad);
  const nn::Matrix<double> v = critic.forward(s);
  EXPECT_NEAR(at, 0.5 * (v - returns).squaredNorm() / 4, 1e-12);  // the definition
  (void)critic.forward(s);
  critic.backward(grad);
  const nn::Vector<double> analytic = critic.grads();
  const double h = 1e-6;
  for (Eigen::Index p = 0; p < critic.params().size(); ++p) {
    const double keep = critic.params()[p];
    critic.params()[p] = keep + h;
    const double up = loss();
    critic.params()[p] = keep - h;
    const double down = loss();
    critic.params()[p] = keep;
    EXPECT_NEAR(analytic[p], (up - down) / (2 * h), 1e-7) << "parameter " << p;
  }
}

}  // namespace
}  // namespace marl::team
